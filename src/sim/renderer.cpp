// Renderer. Per frame: one ray per pixel (camera-z component 1, so the hit parameter is the
// metric depth) for the floor (analytically) and the boxes; a box is slab-tested only on the
// pixels of each row that its projected outline (the convex hull of its corners, clipped at the
// near plane) covers, widened by a pixel, so the culling never changes a pixel and the result is
// bit for bit the brute-force reference's. Then the scene mesh is rasterised into the same
// depth buffer, which beats ray casting thousands of small triangles. Threads own interleaved
// blocks of rows, so the busy lower half of the image is shared.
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

using namespace droidlet::geometry;  // block names

namespace {

using Vec3 = Eigen::Vector3f;

using Rgb8 = std::array<std::uint8_t, 3>;

Rgb8 to_rgb8(const Vec3& c) {
  Rgb8 out;
  for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::clamp(c[k], 0.0f, 255.0f));
  return out;
}

// Three stores (std::copy of 3 bytes may become a memmove call per pixel).
inline void put_rgb(std::uint8_t* out, const Rgb8& c) noexcept {
  out[0] = c[0];
  out[1] = c[1];
  out[2] = c[2];
}

struct BoxPrim {
  Vec3 lo, hi;
  std::array<Rgb8, 3> shaded;  // the colour of a face normal to x, y, z (precomputed: no per-pixel shading)
  std::int32_t id = 0;
};

// A photo billboard in render form: a plane through `at` with normal `n`; the photo's columns
// run along `left` (the picture's own left is the viewer's right, as a person's) and its rows
// down from the top edge.
struct BoardPrim {
  Vec3 at, left, n;
  float half_w = 0, h = 0;
  const std::vector<Image>* mips = nullptr;  // the photo, then halved by 2 x 2 means down to a pixel
  float texels_per_metre = 0;  // of the full photo along its width, over the camera's fx: x depth = texels per pixel
  std::int32_t id = 0;
};

// The photo and its halvings (each texel the mean of 2 x 2 of the level above), so that a far
// billboard shows the photo's mean colours instead of the aliasing of every n-th texel.
std::vector<Image> make_mips(const Image& photo) {
  std::vector<Image> mips{photo};
  while (mips.back().width > 1 && mips.back().height > 1) {
    const Image& a = mips.back();
    Image b = Image::make(a.width / 2, a.height / 2, 3, PixelType::kU8);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x)
        for (int c = 0; c < 3; ++c)
          b.at<std::uint8_t>(x, y, c) = static_cast<std::uint8_t>(
              (a.at<std::uint8_t>(2 * x, 2 * y, c) + a.at<std::uint8_t>(2 * x + 1, 2 * y, c) +
               a.at<std::uint8_t>(2 * x, 2 * y + 1, c) + a.at<std::uint8_t>(2 * x + 1, 2 * y + 1, c) + 2) / 4);
    mips.push_back(std::move(b));
  }
  return mips;
}

// The back of a billboard: plain board.
const Rgb8 kBoardBack = {120, 110, 100};

// Ray against a billboard nearer than `tmax`: its hit parameter and the photo's pixel there
// (nearest texel; the back shows kBoardBack). One function for both render paths, so they agree.
inline bool hit_board(const BoardPrim& b, const Vec3& o, const Vec3& d, float tmax, float& t, Rgb8& colour) {
  const float denom = d.dot(b.n);
  if (std::abs(denom) < 1e-9f) return false;
  const float tt = (b.at - o).dot(b.n) / denom;
  if (!(tt > 1e-5f && tt < tmax)) return false;
  const Vec3 p = o + tt * d - b.at;
  const float s = p.dot(b.left), y = p.y();
  if (s < -b.half_w || s > b.half_w || y < 0 || y > b.h) return false;
  t = tt;
  if (denom > 0) {
    colour = kBoardBack;
    return true;
  }
  // The level whose texels are about a pixel wide at this depth (the ray's camera-z is 1, so tt
  // is the depth).
  const float texels = tt * b.texels_per_metre;
  std::size_t level = 0;
  for (float k = 2.0f; k <= texels && level + 1 < b.mips->size(); k *= 2.0f) ++level;
  const Image& img = (*b.mips)[level];
  const int col = std::clamp(static_cast<int>((s + b.half_w) / (2 * b.half_w) * static_cast<float>(img.width)), 0, img.width - 1);
  const int row = std::clamp(static_cast<int>((1.0f - y / b.h) * static_cast<float>(img.height)), 0, img.height - 1);
  const std::uint8_t* px = img.row<std::uint8_t>(row) + 3 * static_cast<std::size_t>(col);
  colour = {px[0], px[1], px[2]};
  return true;
}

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

// The scene wins near-ties with the floor plane and boxes (its own floor lies in the plane y = 0).
constexpr float kSceneTie = 1.0f + 1e-4f;
// Rows are dealt to threads in blocks of this many.
constexpr int kRowBlock = 8;
// Nearest depth a box outline is computed for; closer boxes are tested on every pixel.
constexpr double kNear = 0.05;

// Which rows a thread owns: blocks of kRowBlock rows dealt round-robin to `of` threads.
struct RowShare {
  int index = 0, of = 1;
  bool owns(int v) const noexcept { return (v / kRowBlock) % of == index; }
  // The first owned row at or after v.
  int next(int v) const noexcept {
    if (of == 1 || owns(v)) return v;
    const int block = v / kRowBlock;
    const int ahead = ((index - block % of) + of) % of;
    return (block + ahead) * kRowBlock;
  }
};

// Rasterises the scene triangles into the rows a thread owns of a frame whose depth buffer
// already holds the floor and boxes (0 = nothing): near-plane clipping, perspective-correct
// depth (1/z is linear on screen), flat shading per triangle.
void rasterise(const std::vector<Tri>& tris, const geometry::CameraModel& cam, RowShare share, float* depth,
               std::int32_t* seg, std::uint8_t* rgb, std::int32_t first_scene_id, std::int32_t end_scene_id) {
  const auto& K = cam.intrinsics();
  const int W = K.width, H = K.height;
  const Eigen::Matrix3f Rt = cam.world_from_camera().linear().transpose().cast<float>();
  const Vec3 o = cam.position().cast<float>();
  const Vec3 view = cam.forward().cast<float>();
  constexpr float kClip = static_cast<float>(kNear);
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy), cx = static_cast<float>(K.cx),
              cy = static_cast<float>(K.cy);
  for (const Tri& t : tris) {
    const Vec3 w[3] = {t.a, Vec3(t.a + t.e1), Vec3(t.a + t.e2)};
    Vec3 c[3];
    int behind = 0;
    for (int k = 0; k < 3; ++k) {
      c[k] = Rt * (w[k] - o);
      behind += c[k].z() < kClip;
    }
    if (behind == 3) continue;
    // Clip against z = kClip: at most 4 vertices.
    Vec3 poly[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = c[k];
      const Vec3& b = c[(k + 1) % 3];
      const bool ina = a.z() >= kClip, inb = b.z() >= kClip;
      if (ina) poly[n++] = a;
      if (ina != inb && n < 4) poly[n++] = a + (b - a) * ((kClip - a.z()) / (b.z() - a.z()));
    }
    if (n < 3) continue;
    const Rgb8 colour = to_rgb8(t.colour * shade(t.normal, view));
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
      const float umin = std::min({su[i0], su[i1], su[i2]}), umax = std::max({su[i0], su[i1], su[i2]});
      const float vmin = std::min({sv[i0], sv[i1], sv[i2]}), vmax = std::max({sv[i0], sv[i1], sv[i2]});
      if (umax < 0 || vmax < 0 || umin > static_cast<float>(W) || vmin > static_cast<float>(H)) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(umin)));
      const int x1 = std::min(W - 1, static_cast<int>(std::ceil(umax)));
      const int y0 = std::max(0, static_cast<int>(std::floor(vmin)));
      const int y1 = std::min(H - 1, static_cast<int>(std::ceil(vmax)));
      const float inv_area = 1.0f / area;
      const int tri[3] = {i0, i1, i2};
      for (int y = share.next(y0); y <= y1; y = share.next(y + 1)) {
        const float py = y + 0.5f;
        // Only the columns near where the row crosses the triangle's edges (a pixel either
        // side): the inside test below decides, this only skips what cannot pass it.
        float cmin = std::numeric_limits<float>::infinity(), cmax = -cmin;
        for (int e = 0; e < 3; ++e) {
          const int a = tri[e], b = tri[(e + 1) % 3];
          const float lo = std::min(sv[a], sv[b]), hi = std::max(sv[a], sv[b]);
          if (py < lo || py > hi) continue;
          if (hi - lo < 1e-6f) {
            cmin = std::min({cmin, su[a], su[b]});
            cmax = std::max({cmax, su[a], su[b]});
            continue;
          }
          const float x = su[a] + (su[b] - su[a]) * ((py - sv[a]) / (sv[b] - sv[a]));
          cmin = std::min(cmin, x);
          cmax = std::max(cmax, x);
        }
        if (!(cmin <= cmax)) continue;
        const int xa = std::max(x0, static_cast<int>(std::floor(std::max(cmin, -1.0f) - 0.5f)) - 1);
        const int xb = std::min(x1, static_cast<int>(std::ceil(std::min(cmax, static_cast<float>(W) + 1) - 0.5f)) + 1);
        for (int x = xa; x <= xb; ++x) {
          const float px = x + 0.5f;
          const float b0 = ((su[i1] - px) * (sv[i2] - py) - (sv[i1] - py) * (su[i2] - px)) * inv_area;
          const float b1 = ((su[i2] - px) * (sv[i0] - py) - (sv[i2] - py) * (su[i0] - px)) * inv_area;
          const float b2 = 1.0f - b0 - b1;
          if (b0 < 0 || b1 < 0 || b2 < 0) continue;
          const float w = b0 * iz[i0] + b1 * iz[i1] + b2 * iz[i2];  // 1 / depth
          const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
          const bool scene = seg[i] >= first_scene_id && seg[i] < end_scene_id;
          const float limit = scene ? depth[i] : depth[i] * kSceneTie;
          // depth >= limit, without dividing for the (many) pixels that are hidden
          if (depth[i] != 0.0f && limit * w <= 1.0f) continue;
          depth[i] = 1.0f / w;
          seg[i] = t.id;
          put_rgb(rgb + 3 * i, colour);
        }
      }
    }
  }
}

// floor() for the checkerboard without a libm call (x86-64 without SSE4.1 has no rounding
// instruction); exact for |x| < 2^31.
inline int floor_to_int(float x) noexcept {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// Per-frame constants of the floor and the background, shared by the fast and reference paths
// so both compute every pixel with the same operations.
struct Backdrop {
  Vec3 o;                           // camera centre
  float max_depth = 20;
  float x0 = 0, x1 = 0, z0 = 0, z1 = 0;  // the floor's extent (the world's bounds)
  Rgb8 sky{}, even{}, odd{};

  // The floor (a 1 m checkerboard) or the background for a ray: its hit parameter (max_depth
  // when nothing) and colour.
  const Rgb8* hit(const Vec3& d, float& t) const noexcept { return hit(d, d.y() < -1e-7f ? -o.y() / d.y() : 0.0f, t); }
  // The same with the floor's hit parameter `tf` = -o.y / d.y given (the fast path computes it
  // once per row when d.y does not change along the row); ignored when d.y >= -1e-7.
  const Rgb8* hit(const Vec3& d, float tf, float& t) const noexcept {
    t = max_depth;
    if (d.y() < -1e-7f) {
      const float px = o.x() + tf * d.x(), pz = o.z() + tf * d.z();
      if (tf < max_depth && px >= x0 && px <= x1 && pz >= z0 && pz <= z1) {
        t = tf;
        return ((floor_to_int(px) + floor_to_int(pz)) & 1) ? &odd : &even;
      }
    }
    return &sky;
  }
};

// Per-row ray directions: the ray of pixel (u, v) is row(v) + u * du, its camera-z component 1.
struct RayGrid {
  Eigen::Matrix3f r;
  Vec3 du;
  float a = 0;  // camera-x of the first column's ray
  explicit RayGrid(const geometry::CameraModel& cam) {
    const auto& K = cam.intrinsics();
    r = cam.world_from_camera().linear().cast<float>();
    du = r.col(0) / static_cast<float>(K.fx);
    a = static_cast<float>((0.5 - K.cx) / K.fx);
  }
  Vec3 row(int v, const CameraIntrinsics& K) const {
    return r * Vec3(a, static_cast<float>((v + 0.5 - K.cy) / K.fy), 1.0f);
  }
};

// The pixels of each row a box can cover: its outline on screen is the convex hull of the
// projections of its corners (and, when it reaches behind the near plane, of its edges'
// crossings of that plane). Rows and columns are widened by a pixel, far more than the rounding
// of a ray direction, so culling with them never changes the image.
struct BoxSpans {
  int v0 = 0, v1 = -1;                     // rows covered, inclusive (empty when v0 > v1)
  std::vector<std::pair<int, int>> cols;   // per row from v0: first and last column, inclusive
};

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

// x extent of a convex polygon (or a segment or point) inside the band y0 <= y <= y1.
bool band_extent(const std::vector<Eigen::Vector2d>& hull, double y0, double y1, double& xmin, double& xmax) {
  xmin = std::numeric_limits<double>::infinity();
  xmax = -xmin;
  const std::size_t n = hull.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % n];
    if (a.y() >= y0 && a.y() <= y1) {
      xmin = std::min(xmin, a.x());
      xmax = std::max(xmax, a.x());
    }
    for (double y : {y0, y1})
      if ((a.y() - y) * (b.y() - y) < 0) {
        const double x = a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y());
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
      }
  }
  return xmin <= xmax;
}

// Fills `out` with the pixels `b` may cover seen from `cam`; false when no pixel can see it.
bool box_spans(const BoxPrim& b, const geometry::CameraModel& cam, float max_depth, BoxSpans& out) {
  const auto& K = cam.intrinsics();
  const int W = K.width, H = K.height;
  out.v0 = 0;
  out.v1 = -1;
  out.cols.clear();
  // The slab test never hits a box whose closed volume holds the ray origin.
  const Vec3 of = cam.position().cast<float>();
  if ((of.array() >= b.lo.array()).all() && (of.array() <= b.hi.array()).all()) return false;
  const Eigen::Vector3d o = cam.position();
  const Eigen::Vector3d lo = b.lo.cast<double>(), hi = b.hi.cast<double>();
  // A point of the image lies within `reach` times its depth of the camera; a box closer than
  // reach * kNear may show points in front of the near plane, so it is tested everywhere.
  const double reach = std::sqrt(std::pow((W / 2.0 + 2) / K.fx, 2) + std::pow((H / 2.0 + 2) / K.fy, 2) + 1.0);
  const double dist = (o.cwiseMax(lo).cwiseMin(hi) - o).norm();
  if (dist < 1.01 * reach * kNear) {
    out.v0 = 0;
    out.v1 = H - 1;
    out.cols.assign(static_cast<std::size_t>(H), {0, W - 1});
    return true;
  }
  const Eigen::Matrix3d rt = cam.world_from_camera().linear().transpose();
  Eigen::Vector3d c[8];
  for (int k = 0; k < 8; ++k)
    c[k] = rt * (Eigen::Vector3d((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z()) - o);
  std::vector<Eigen::Vector2d> pts;
  double zmin = std::numeric_limits<double>::infinity();
  auto add = [&](const Eigen::Vector3d& p) {
    pts.emplace_back(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
    zmin = std::min(zmin, p.z());
  };
  for (int k = 0; k < 8; ++k) {
    if (c[k].z() >= kNear) add(c[k]);
    for (int bit : {1, 2, 4}) {
      if (k & bit) continue;
      const Eigen::Vector3d& p = c[k];
      const Eigen::Vector3d& q = c[k | bit];
      if ((p.z() >= kNear) != (q.z() >= kNear)) add(p + (q - p) * ((kNear - p.z()) / (q.z() - p.z())));
    }
  }
  // Nothing in front, or all of it beyond the farthest depth the floor leaves to boxes.
  if (pts.empty() || zmin > 1.001 * static_cast<double>(max_depth) + 1e-3) return false;
  const auto hull = convex_hull(std::move(pts));
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (const auto& p : hull) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  constexpr double kMargin = 1.0;  // pixels
  const double vlo = std::max(0.0, std::floor(ymin - 0.5 - kMargin)), vhi = std::min(H - 1.0, std::ceil(ymax - 0.5 + kMargin));
  if (vlo > vhi) return false;
  out.v0 = static_cast<int>(vlo);
  out.v1 = static_cast<int>(vhi);
  out.cols.reserve(static_cast<std::size_t>(out.v1 - out.v0 + 1));
  for (int v = out.v0; v <= out.v1; ++v) {
    double xmin, xmax;
    if (!band_extent(hull, v + 0.5 - kMargin, v + 0.5 + kMargin, xmin, xmax)) {
      out.cols.emplace_back(1, 0);
      continue;
    }
    const double ulo = std::max(0.0, std::floor(xmin - 0.5 - kMargin)), uhi = std::min(W - 1.0, std::ceil(xmax - 0.5 + kMargin));
    out.cols.emplace_back(ulo <= uhi ? std::pair<int, int>(static_cast<int>(ulo), static_cast<int>(uhi)) : std::pair<int, int>(1, 0));
  }
  return true;
}

struct Frame {
  RgbdFrame out;
  float* depth = nullptr;
  std::int32_t* seg = nullptr;
  std::uint8_t* rgb = nullptr;
  int w = 0;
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

  static BoxPrim prim(const geometry::Aabb& b, const Vec3& colour, std::int32_t id) {
    BoxPrim p{b.min.cast<float>(), b.max.cast<float>(), {}, id};
    for (int a = 0; a < 3; ++a) p.shaded[static_cast<std::size_t>(a)] = to_rgb8(colour * shade(Vec3::Unit(a), Vec3::Zero()));
    return p;
  }

  std::vector<BoxPrim> boxes(const RobotWorld& world) const {
    std::vector<BoxPrim> out;
    for (const auto& o : world.obstacles()) out.push_back(prim(o.box(), Vec3(160, 140, 120), o.id));
    for (const auto& o : world.objects()) out.push_back(prim(o.box(), colour_rgb(o.colour), o.id));
    for (const auto& h : world.humans()) out.push_back(prim(h.box(), Vec3(220, 170, 140), h.id));
    return out;
  }

  // Mip chains of the photos seen, by pixel buffer (billboards share a photo's buffer when copied).
  std::map<const void*, std::vector<Image>> mips;

  std::vector<BoardPrim> boards(const RobotWorld& world, const geometry::CameraModel& camera) {
    std::vector<BoardPrim> out;
    std::map<const void*, std::vector<Image>> used;
    for (const auto& b : world.billboards()) {
      const void* key = b.image.data.get();
      if (used.count(key)) continue;
      auto it = mips.find(key);
      used[key] = it != mips.end() ? std::move(it->second) : make_mips(b.image);
    }
    mips = std::move(used);  // photos no longer in the world are let go
    for (const auto& b : world.billboards())
      out.push_back({b.at.cast<float>(), left_of(b.yaw).cast<float>(), forward_of(b.yaw).cast<float>(),
                     static_cast<float>(0.5 * b.size.x()), static_cast<float>(b.size.y()), &mips.at(b.image.data.get()),
                     static_cast<float>(b.image.width / b.size.x() / camera.intrinsics().fx), b.id});
    return out;
  }

  Backdrop backdrop(const RobotWorld& world, const geometry::CameraModel& camera) const {
    Backdrop b;
    b.o = camera.position().cast<float>();
    b.max_depth = static_cast<float>(options.max_depth);
    b.x0 = static_cast<float>(world.bounds_min().x());
    b.x1 = static_cast<float>(world.bounds_max().x());
    b.z0 = static_cast<float>(world.bounds_min().y());
    b.z1 = static_cast<float>(world.bounds_max().y());
    b.sky = to_rgb8(Vec3(200, 220, 240));
    b.odd = to_rgb8(Vec3(150, 150, 140));
    b.even = to_rgb8(Vec3(175, 175, 165));
    return b;
  }

  // The pixel buffers of the last frame: when its caller has let go of them (nobody else
  // holds them), the next frame reuses them instead of allocating and zeroing 3.4 MB again.
  std::array<std::shared_ptr<std::vector<std::uint8_t>>, 3> spare;

  // An image of the frame's size, on a spare buffer when one is free. Every pixel is written.
  Image image(std::size_t slot, int width, int height, int channels, PixelType type) {
    auto& buf = spare[slot];
    const std::size_t bytes = static_cast<std::size_t>(width) * height * channels * pixel_type_size(type);
    if (buf && buf.use_count() == 1 && buf->size() == bytes) {
      Image img;
      img.width = width;
      img.height = height;
      img.channels = channels;
      img.type = type;
      img.data = buf;
      return img;
    }
    Image img = Image::make(width, height, channels, type);
    buf = img.data;
    return img;
  }

  Frame make_frame(const geometry::CameraModel& camera) {
    const auto& k = camera.intrinsics();
    if (k.width != options.width || k.height != options.height)
      throw LogicError("Renderer: the camera's image size differs from the renderer's");
    Frame f;
    f.out.rgb = image(0, k.width, k.height, 3, PixelType::kU8);
    f.out.depth = image(1, k.width, k.height, 1, PixelType::kF32);
    f.out.segmentation = image(2, k.width, k.height, 1, PixelType::kI32);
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
  const std::vector<BoxPrim> all = I.boxes(world);
  const std::vector<BoardPrim> boards = I.boards(world, camera);
  const Backdrop back = I.backdrop(world, camera);
  const RayGrid rays(camera);
  const auto& K = camera.intrinsics();
  const int W = I.options.width, H = I.options.height;

  // Keep only the boxes some pixel may see, in their original order (ties resolve as in the
  // reference: the later box wins an exactly equal depth).
  std::vector<BoxPrim> boxes;
  std::vector<BoxSpans> spans;
  {
    BoxSpans s;
    for (const auto& b : all)
      if (box_spans(b, camera, back.max_depth, s)) {
        boxes.push_back(b);
        spans.push_back(std::move(s));
        s = BoxSpans{};
      }
  }

  auto rows = [&](RowShare share) {
    struct Active {
      const BoxPrim* box;
      int u0, u1;
    };
    std::vector<Active> active;
    active.reserve(boxes.size());
    for (int v = share.next(0); v < H; v = share.next(v + 1)) {
      active.clear();
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        const BoxSpans& s = spans[b];
        if (v < s.v0 || v > s.v1) continue;
        const auto [u0, u1] = s.cols[static_cast<std::size_t>(v - s.v0)];
        if (u0 <= u1) active.push_back({&boxes[b], u0, u1});
      }
      const Vec3 d0 = rays.row(v, K);
      const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(W);
      float* depth = f.depth + row;
      std::int32_t* seg = f.seg + row;
      std::uint8_t* rgb = f.rgb + 3 * row;
      // Without camera roll the rays' height does not change along a row (du.y == 0 exactly),
      // so neither does the floor's hit parameter: one division per row, the same value.
      const bool level = rays.du.y() == 0.0f;
      const float tf_row = d0.y() < -1e-7f ? -back.o.y() / d0.y() : 0.0f;
      for (int u = 0; u < W; ++u) {
        const Vec3 d = d0 + static_cast<float>(u) * rays.du;
        float t;
        const Rgb8* c = level ? back.hit(d, tf_row, t) : back.hit(d, t);
        std::int32_t id = 0;
        bool have_inv = false;
        Vec3 inv;
        for (const Active& a : active) {
          if (u < a.u0 || u > a.u1) continue;
          if (!have_inv) {
            inv = d.cwiseInverse();
            have_inv = true;
          }
          float tb;
          int axis;
          if (slab(back.o, inv, a.box->lo, a.box->hi, t, tb, axis)) {
            t = tb;
            id = a.box->id;
            c = &a.box->shaded[static_cast<std::size_t>(axis)];
          }
        }
        Rgb8 board_colour;
        for (const BoardPrim& b : boards)
          if (hit_board(b, back.o, d, t, t, board_colour)) {
            id = b.id;
            c = &board_colour;
          }
        depth[u] = (id == 0 && t >= back.max_depth) ? 0.0f : t;
        seg[u] = id;
        put_rgb(rgb + 3 * static_cast<std::size_t>(u), *c);
      }
    }
    if (world.scene())
      rasterise(I.bvh.tris, camera, share, f.depth, f.seg, f.rgb, world.scene_part_id(0),
                world.scene_part_id(static_cast<std::int32_t>(world.scene()->part_names.size())));
  };
  const int n = std::clamp(I.options.threads, 1, std::max(1, (H + kRowBlock - 1) / kRowBlock));
  if (n <= 1) {
    rows(RowShare{0, 1});
  } else {
    std::vector<std::thread> pool;
    for (int k = 1; k < n; ++k) pool.emplace_back([&, k] { rows(RowShare{k, n}); });
    rows(RowShare{0, n});  // the caller's thread takes a share too
    for (auto& th : pool) th.join();
  }
  return f.out;
}

RgbdFrame Renderer::render_naive(const RobotWorld& world, const geometry::CameraModel& camera) {
  Impl& I = *impl_;
  Frame f = I.make_frame(camera);
  I.ensure_scene(world);
  const auto boxes = I.boxes(world);
  const auto boards = I.boards(world, camera);
  const Backdrop back = I.backdrop(world, camera);
  const RayGrid rays(camera);
  const auto& K = camera.intrinsics();
  const Vec3 view = camera.forward().cast<float>();
  const int W = I.options.width;
  for (int v = 0; v < I.options.height; ++v) {
    const Vec3 d0 = rays.row(v, K);
    for (int u = 0; u < W; ++u) {
      const Vec3 d = d0 + static_cast<float>(u) * rays.du;
      float t;
      const Rgb8* c = back.hit(d, t);
      std::int32_t id = 0;
      const Vec3 inv = d.cwiseInverse();
      for (const auto& b : boxes) {
        float tb;
        int axis;
        if (slab(back.o, inv, b.lo, b.hi, t, tb, axis)) {
          t = tb;
          id = b.id;
          c = &b.shaded[static_cast<std::size_t>(axis)];
        }
      }
      Rgb8 board_colour;
      for (const BoardPrim& b : boards)
        if (hit_board(b, back.o, d, t, t, board_colour)) {
          id = b.id;
          c = &board_colour;
        }
      bool scene_hit = false;
      Rgb8 scene_colour{};
      if (world.scene())
        for (const Tri& tr : I.bvh.tris) {
          float tt;
          if (hit_tri(tr, back.o, d, scene_hit ? t : t * kSceneTie, tt)) {
            scene_hit = true;
            t = tt;
            id = tr.id;
            scene_colour = to_rgb8(tr.colour * shade(tr.normal, view));
          }
        }
      if (scene_hit) c = &scene_colour;
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(W) + static_cast<std::size_t>(u);
      f.depth[i] = (id == 0 && t >= back.max_depth) ? 0.0f : t;
      f.seg[i] = id;
      put_rgb(f.rgb + 3 * i, *c);
    }
  }
  return f.out;
}

}  // namespace droidlet::sim
