// Renderer. Per frame: one ray per pixel (camera-z component 1, so the hit parameter is the
// metric depth) for the floor (analytically) and the boxes (only inside their screen
// rectangles); then the scene mesh is rasterised into the same depth buffer, which on 2 cores
// beats ray casting thousands of small triangles. Each thread owns one band of rows.
#include "droidlet/sim/renderer.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include "droidlet/core/error.hpp"

namespace droidlet::sim {

namespace {

using Vec3 = Eigen::Vector3f;

struct BoxPrim {
  Vec3 lo, hi;
  Vec3 colour;  // 0..255
  std::int32_t id = 0;
};

struct Tri {
  Vec3 a, e1, e2;  // vertex and edges, for Moller-Trumbore
  Vec3 normal;
  Vec3 colour;
  std::int32_t id = 0;
};

// The scene mesh in render form, cached while the world keeps the same mesh.
struct SceneCache {
  std::vector<Tri> tris;
  const geometry::TriangleMesh* source = nullptr;
  std::size_t source_size = 0;
};

const std::map<std::string, Vec3>& colour_table() {
  static const std::map<std::string, Vec3> t = {
      {"white", {235, 235, 235}}, {"orange", {240, 130, 30}},  {"magenta", {200, 60, 190}},
      {"light blue", {110, 170, 230}}, {"yellow", {240, 220, 40}}, {"lime", {130, 210, 40}},
      {"pink", {240, 150, 180}},  {"gray", {110, 110, 110}},   {"grey", {110, 110, 110}},
      {"light gray", {170, 170, 170}}, {"light grey", {170, 170, 170}}, {"cyan", {30, 160, 170}},
      {"purple", {130, 50, 180}}, {"blue", {40, 60, 200}},     {"brown", {120, 75, 40}},
      {"green", {40, 140, 40}},   {"red", {200, 35, 35}},      {"black", {25, 25, 25}},
      {"silver", {190, 190, 200}}, {"gold", {220, 180, 50}},   {"beige", {220, 205, 170}},
      {"tan", {200, 170, 120}}};
  return t;
}

bool slab(const Vec3& o, const Vec3& inv, const Vec3& lo, const Vec3& hi, float tmax, float& t_hit, int& axis) {
  float t0 = 0, t1 = tmax;
  int ax = -1;
  for (int a = 0; a < 3; ++a) {
    float ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      ax = a;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (ax < 0) return false;  // the camera is inside the box: see its far side? no, skip it
  t_hit = t0;
  axis = ax;
  return true;
}

bool hit_tri(const Tri& t, const Vec3& o, const Vec3& d, float tmax, float& out) {
  const Vec3 p = d.cross(t.e2);
  const float det = t.e1.dot(p);
  if (std::abs(det) < 1e-12f) return false;
  const float inv = 1.0f / det;
  const Vec3 s = o - t.a;
  const float u = s.dot(p) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 q = s.cross(t.e1);
  const float v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  const float tt = t.e2.dot(q) * inv;
  if (tt <= 1e-5f || tt >= tmax) return false;
  out = tt;
  return true;
}

void build_cache(SceneCache& bvh, const RobotWorld& world) {
  const geometry::TriangleMesh& m = *world.scene();
  bvh.tris.clear();
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 a = m.vertices[static_cast<std::size_t>(t[0])], b = m.vertices[static_cast<std::size_t>(t[1])],
               c = m.vertices[static_cast<std::size_t>(t[2])];
    Tri tri{a, b - a, c - a, (b - a).cross(c - a).normalized(), m.colours[i] * 255.0f, world.scene_part_id(m.parts[i])};
    bvh.tris.push_back(tri);
  }
  bvh.source = &m;
  bvh.source_size = m.triangles.size();
}

const Vec3 kLight = Vec3(0.3f, 0.85f, 0.45f).normalized();

float shade(const Vec3& normal, const Vec3& dir) {
  // Two-sided Lambert plus ambient, so faces are told apart in the RGB.
  const float n_dot_l = std::abs(normal.dot(kLight));
  (void)dir;
  return 0.45f + 0.55f * n_dot_l;
}

// Rasterises the scene triangles into rows [v0, v1) of a frame whose depth buffer already holds
// the floor and boxes (0 = nothing): near-plane clipping, perspective-correct depth (1/z is
// linear on screen), flat shading per triangle.
// The scene wins near-ties with the floor plane and boxes (its own floor lies in the plane y = 0).
constexpr float kSceneTie = 1.0f + 1e-4f;

void rasterise(const std::vector<Tri>& tris, const geometry::CameraModel& cam, int v0, int v1, float* depth,
               std::int32_t* seg, std::uint8_t* rgb, std::int32_t first_scene_id, std::int32_t end_scene_id) {
  const auto& K = cam.intrinsics();
  const int W = K.width;
  const Eigen::Matrix3f Rt = cam.world_from_camera().linear().transpose().cast<float>();
  const Vec3 o = cam.position().cast<float>();
  const Vec3 view = cam.forward().cast<float>();
  constexpr float kNear = 0.05f;
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy), cx = static_cast<float>(K.cx),
              cy = static_cast<float>(K.cy);
  for (const Tri& t : tris) {
    const Vec3 w[3] = {t.a, Vec3(t.a + t.e1), Vec3(t.a + t.e2)};
    Vec3 c[3];
    int behind = 0;
    for (int k = 0; k < 3; ++k) {
      c[k] = Rt * (w[k] - o);
      behind += c[k].z() < kNear;
    }
    if (behind == 3) continue;
    // Clip against z = kNear: at most 4 vertices.
    Vec3 poly[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = c[k];
      const Vec3& b = c[(k + 1) % 3];
      const bool ina = a.z() >= kNear, inb = b.z() >= kNear;
      if (ina) poly[n++] = a;
      if (ina != inb && n < 4) poly[n++] = a + (b - a) * ((kNear - a.z()) / (b.z() - a.z()));
    }
    if (n < 3) continue;
    const Vec3 colour = t.colour * shade(t.normal, view);
    float su[4], sv[4], iz[4];
    for (int k = 0; k < n; ++k) {
      iz[k] = 1.0f / poly[k].z();
      su[k] = fx * poly[k].x() * iz[k] + cx;
      sv[k] = fy * poly[k].y() * iz[k] + cy;
    }
    for (int f = 1; f + 1 < n; ++f) {
      const int i0 = 0, i1 = f, i2 = f + 1;
      const float area = (su[i1] - su[i0]) * (sv[i2] - sv[i0]) - (sv[i1] - sv[i0]) * (su[i2] - su[i0]);
      if (std::abs(area) < 1e-12f) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({su[i0], su[i1], su[i2]}))));
      const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({su[i0], su[i1], su[i2]}))));
      const int y0 = std::max(v0, static_cast<int>(std::floor(std::min({sv[i0], sv[i1], sv[i2]}))));
      const int y1 = std::min(v1 - 1, static_cast<int>(std::ceil(std::max({sv[i0], sv[i1], sv[i2]}))));
      const float inv_area = 1.0f / area;
      for (int y = y0; y <= y1; ++y) {
        const float py = y + 0.5f;
        for (int x = x0; x <= x1; ++x) {
          const float px = x + 0.5f;
          const float b0 = ((su[i1] - px) * (sv[i2] - py) - (sv[i1] - py) * (su[i2] - px)) * inv_area;
          const float b1 = ((su[i2] - px) * (sv[i0] - py) - (sv[i2] - py) * (su[i0] - px)) * inv_area;
          const float b2 = 1.0f - b0 - b1;
          if (b0 < 0 || b1 < 0 || b2 < 0) continue;
          const float z = 1.0f / (b0 * iz[i0] + b1 * iz[i1] + b2 * iz[i2]);
          const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
          const bool scene = seg[i] >= first_scene_id && seg[i] < end_scene_id;
          const float limit = scene ? depth[i] : depth[i] * kSceneTie;
          if (depth[i] != 0.0f && z >= limit) continue;
          depth[i] = z;
          seg[i] = t.id;
          for (int k = 0; k < 3; ++k)
            rgb[3 * i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::clamp(colour[k], 0.0f, 255.0f));
        }
      }
    }
  }
}

struct Frame {
  RgbdFrame out;
  float* depth = nullptr;
  std::int32_t* seg = nullptr;
  std::uint8_t* rgb = nullptr;
  int w = 0;
  void put(int u, int v, float t, std::int32_t id, const Vec3& c) {
    const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
    depth[i] = t;
    seg[i] = id;
    for (int k = 0; k < 3; ++k) rgb[3 * i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::clamp(c[k], 0.0f, 255.0f));
  }
};

}  // namespace

Eigen::Vector3f colour_rgb(const std::string& name) {
  std::string n;
  for (char ch : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const auto& t = colour_table();
  auto it = t.find(n);
  return it == t.end() ? Vec3(150, 150, 150) : it->second;
}

struct Renderer::Impl {
  RenderOptions options;
  CameraIntrinsics intrinsics;
  SceneCache bvh;

  std::vector<BoxPrim> boxes(const RobotWorld& world) const {
    std::vector<BoxPrim> out;
    for (const auto& o : world.obstacles()) {
      const auto b = o.box();
      out.push_back({b.min.cast<float>(), b.max.cast<float>(), Vec3(160, 140, 120), o.id});
    }
    for (const auto& o : world.objects()) {
      const auto b = o.box();
      out.push_back({b.min.cast<float>(), b.max.cast<float>(), colour_rgb(o.colour), o.id});
    }
    for (const auto& h : world.humans()) {
      const auto b = h.box();
      out.push_back({b.min.cast<float>(), b.max.cast<float>(), Vec3(220, 170, 140), h.id});
    }
    return out;
  }

  Frame make_frame(const geometry::CameraModel& camera) const {
    const auto& k = camera.intrinsics();
    if (k.width != options.width || k.height != options.height)
      throw LogicError("Renderer: the camera's image size differs from the renderer's");
    Frame f;
    f.out.rgb = Image::make(k.width, k.height, 3, PixelType::kU8);
    f.out.depth = Image::make(k.width, k.height, 1, PixelType::kF32);
    f.out.segmentation = Image::make(k.width, k.height, 1, PixelType::kI32);
    f.out.intrinsics = k;
    f.out.world_from_camera = camera.world_from_camera();
    f.depth = f.out.depth.row<float>(0);
    f.seg = f.out.segmentation.row<std::int32_t>(0);
    f.rgb = f.out.rgb.row<std::uint8_t>(0);
    f.w = k.width;
    return f;
  }

  void ensure_scene(const RobotWorld& world) {
    const auto* scene = world.scene();
    if (!scene) return;
    if (bvh.source != scene || bvh.source_size != scene->triangles.size()) build_cache(bvh, world);
  }

  // Floor colour (a 1 m checkerboard) and the background, for a ray.
  static void floor_or_background(const RobotWorld& world, const Vec3& o, const Vec3& d, float max_depth,
                                  float& t, Vec3& c) {
    t = max_depth;
    c = Vec3(200, 220, 240);  // sky
    if (d.y() < -1e-7f) {
      const float tf = -o.y() / d.y();
      const Vec3 p = o + tf * d;
      if (tf < max_depth && p.x() >= world.bounds_min().x() && p.x() <= world.bounds_max().x() &&
          p.z() >= world.bounds_min().y() && p.z() <= world.bounds_max().y()) {
        t = tf;
        const bool odd = (static_cast<int>(std::floor(p.x())) + static_cast<int>(std::floor(p.z()))) & 1;
        c = odd ? Vec3(150, 150, 140) : Vec3(175, 175, 165);
      }
    }
  }
};

Renderer::Renderer(RenderOptions options) : impl_(std::make_unique<Impl>()) {
  if (options.width <= 0 || options.height <= 0) throw ConfigError("width", "image size must be positive");
  if (options.threads < 1) throw ConfigError("threads", "must be >= 1");
  if (!(options.hfov > 0 && options.hfov < 3.1)) throw ConfigError("hfov", "must be in (0, 3.1) radians");
  impl_->options = options;
  impl_->intrinsics = geometry::CameraModel::make_intrinsics(options.width, options.height, options.hfov);
}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RenderOptions& Renderer::options() const noexcept { return impl_->options; }

geometry::CameraModel Renderer::agent_camera(const RobotWorld& world) const {
  const auto& a = world.agent();
  return geometry::CameraModel::for_robot(a.base, a.pan, a.tilt, impl_->intrinsics);
}

RgbdFrame Renderer::render(const RobotWorld& world) { return render(world, agent_camera(world)); }

RgbdFrame Renderer::render(const RobotWorld& world, const geometry::CameraModel& camera) {
  Impl& I = *impl_;
  Frame f = I.make_frame(camera);
  I.ensure_scene(world);
  const auto boxes = I.boxes(world);
  const int W = I.options.width, H = I.options.height;
  const Vec3 o = camera.position().cast<float>();
  const float max_depth = static_cast<float>(I.options.max_depth);

  // Screen rectangle of each box: the projection of its corners, or the whole image when a
  // corner is behind the camera (then the projection is not bounded by the corners).
  struct Rect { int u0, v0, u1, v1; };
  std::vector<Rect> rects;
  for (const auto& b : boxes) {
    Rect r{W, H, -1, -1};
    bool behind = false;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(), (k & 4) ? b.hi.z() : b.lo.z());
      auto px = camera.world_to_pixel(p);
      if (!px || px->depth < 0.05) {
        behind = true;
        break;
      }
      r.u0 = std::min(r.u0, static_cast<int>(std::floor(px->u)));
      r.v0 = std::min(r.v0, static_cast<int>(std::floor(px->v)));
      r.u1 = std::max(r.u1, static_cast<int>(std::ceil(px->u)));
      r.v1 = std::max(r.v1, static_cast<int>(std::ceil(px->v)));
    }
    if (behind) r = {0, 0, W - 1, H - 1};
    r.u0 = std::max(r.u0, 0);
    r.v0 = std::max(r.v0, 0);
    r.u1 = std::min(r.u1, W - 1);
    r.v1 = std::min(r.v1, H - 1);
    rects.push_back(r);
  }

  const Eigen::Matrix3f R = camera.world_from_camera().linear().cast<float>();
  const auto& K = camera.intrinsics();
  auto rows = [&](int v_begin, int v_end) {
    std::vector<std::size_t> row_boxes;
    row_boxes.reserve(boxes.size());
    const Vec3 du = R.col(0) / static_cast<float>(K.fx);
    for (int v = v_begin; v < v_end; ++v) {
      row_boxes.clear();  // boxes whose screen rectangle covers this row
      for (std::size_t b = 0; b < boxes.size(); ++b)
        if (v >= rects[b].v0 && v <= rects[b].v1) row_boxes.push_back(b);
      const Vec3 d0 = R * Vec3(static_cast<float>((0.5 - K.cx) / K.fx), static_cast<float>((v + 0.5 - K.cy) / K.fy), 1.0f);
      for (int u = 0; u < W; ++u) {
        const Vec3 d = d0 + static_cast<float>(u) * du;
        float t;
        Vec3 c;
        Impl::floor_or_background(world, o, d, max_depth, t, c);
        std::int32_t id = 0;
        bool have_inv = false;
        Vec3 inv;
        for (std::size_t b : row_boxes) {
          const Rect& r = rects[b];
          if (u < r.u0 || u > r.u1) continue;
          if (!have_inv) {
            inv = d.cwiseInverse();
            have_inv = true;
          }
          float tb;
          int axis;
          if (slab(o, inv, boxes[b].lo, boxes[b].hi, t, tb, axis)) {
            t = tb;
            id = boxes[b].id;
            c = boxes[b].colour * shade(Vec3::Unit(axis), d);
          }
        }
        f.put(u, v, (id == 0 && t >= max_depth) ? 0.0f : t, id, c);
      }
    }
    if (world.scene()) rasterise(I.bvh.tris, camera, v_begin, v_end, f.depth, f.seg, f.rgb, world.scene_part_id(0),
                                    world.scene_part_id(static_cast<std::int32_t>(world.scene()->part_names.size())));
  };
  const int n = std::min(I.options.threads, H);
  if (n <= 1) {
    rows(0, H);
  } else {
    std::vector<std::thread> pool;
    const int band = (H + n - 1) / n;  // one band per thread: each rasterises every triangle once
    for (int k = 0; k < n; ++k)
      pool.emplace_back([&, k] {
        for (int v = k * band; v < H; v += n * band) rows(v, std::min(H, v + band));
      });
    for (auto& th : pool) th.join();
  }
  return f.out;
}

RgbdFrame Renderer::render_naive(const RobotWorld& world, const geometry::CameraModel& camera) {
  Impl& I = *impl_;
  Frame f = I.make_frame(camera);
  I.ensure_scene(world);
  const auto boxes = I.boxes(world);
  const Vec3 o = camera.position().cast<float>();
  const float max_depth = static_cast<float>(I.options.max_depth);
  for (int v = 0; v < I.options.height; ++v)
    for (int u = 0; u < I.options.width; ++u) {
      const Vec3 d = camera.ray_direction(u + 0.5, v + 0.5).cast<float>();
      float t;
      Vec3 c;
      Impl::floor_or_background(world, o, d, max_depth, t, c);
      std::int32_t id = 0;
      const Vec3 inv = d.cwiseInverse();
      for (const auto& b : boxes) {
        float tb;
        int axis;
        if (slab(o, inv, b.lo, b.hi, t, tb, axis)) {
          t = tb;
          id = b.id;
          c = b.colour * shade(Vec3::Unit(axis), d);
        }
      }
      bool scene_hit = false;
      for (const Tri& tr : I.bvh.tris) {
        float tt;
        if (world.scene() && hit_tri(tr, o, d, scene_hit ? t : t * kSceneTie, tt)) {
          scene_hit = true;
          t = tt;
          id = tr.id;
          c = tr.colour * shade(tr.normal, d);
        }
      }
      f.put(u, v, (id == 0 && t >= max_depth) ? 0.0f : t, id, c);
    }
  return f.out;
}

}  // namespace droidlet::sim
