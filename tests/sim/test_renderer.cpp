#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <utility>
#include <cstring>
#include <filesystem>
#include <random>

#include "droidlet/geometry/mesh.hpp"
#include "droidlet/sim/renderer.hpp"

using namespace droidlet::sim;
using droidlet::geometry::CameraModel;

namespace {
std::filesystem::path data_dir() { return std::filesystem::path(DROIDLET_SOURCE_DIR) / "tests" / "data"; }

// Pixels where two images differ in any byte.
int differing_pixels(const droidlet::Image& a, const droidlet::Image& b) {
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  REQUIRE(a.stride() == b.stride());
  const std::size_t px = a.stride() / static_cast<std::size_t>(a.width);
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      n += std::memcmp(a.row<std::uint8_t>(y) + px * static_cast<std::size_t>(x),
                       b.row<std::uint8_t>(y) + px * static_cast<std::size_t>(x), px) != 0;
  return n;
}

// Renders `w` from the agent's camera the fast way and by brute force; every byte of depth,
// segmentation and colour must agree. Returns the fast frame.
auto render_checked(Renderer& r, const RobotWorld& w) {
  const CameraModel cam = r.agent_camera(w);
  auto fast = r.render(w, cam);
  const auto ref = r.render_naive(w, cam);
  CHECK(differing_pixels(fast.depth, ref.depth) == 0);
  CHECK(differing_pixels(fast.segmentation, ref.segmentation) == 0);
  CHECK(differing_pixels(fast.rgb, ref.rgb) == 0);
  return fast;
}

// A cluttered random room: walls and furniture, small and thin objects (some right next to the
// camera), people (one sometimes standing where the camera is), a random camera pose.
RobotWorld random_room(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * U(rng); };
  RobotWorld w;
  w.set_bounds({-6, -6}, {6, 6});
  RobotAgent a;
  a.base = {in(-3, 3), in(-3, 3), in(-3.2, 3.2)};
  a.pan = in(-1.5, 1.5);
  a.tilt = in(-1.0, 1.0);
  w.set_agent(a);
  w.add_obstacle({-6, 5.8}, {6, 6}, 1.2);
  w.add_obstacle({-6, -6}, {-5.8, 6}, in(0.5, 2.5));
  const int furniture = 2 + static_cast<int>(U(rng) * 4);
  for (int i = 0; i < furniture; ++i) {
    const double x = in(-5, 4), z = in(-5, 4);
    w.add_obstacle({x, z}, {x + in(0.02, 1.5), z + in(0.02, 1.5)}, in(0.1, 2.0));
  }
  const int objects = 3 + static_cast<int>(U(rng) * 5);
  const char* colours[] = {"red", "blue", "yellow", "green", "white", "orange", "purple", "unknown"};
  for (int i = 0; i < objects; ++i) {
    RobotObject o;
    o.name = "thing" + std::to_string(i);
    if (i == 0) {  // right in front of the camera, close enough to cross the near plane
      const double r = in(0.05, 0.3), yaw = a.base.yaw + a.pan + in(-0.4, 0.4);
      o.at = {a.base.x + r * std::sin(yaw), in(0.0, 0.5), a.base.z + r * std::cos(yaw)};
    } else {
      o.at = {in(-5, 5), in(0.0, 0.8), in(-5, 5)};
    }
    o.size = {in(0.005, 0.6), in(0.005, 0.8), in(0.005, 0.6)};
    o.colour = colours[i % 8];
    w.add_object(o);
  }
  RobotHuman h;
  h.name = "here";  // half the time the camera is inside this person's box: never drawn
  h.at = U(rng) < 0.5 ? Eigen::Vector3d(a.base.x, 0, a.base.z) : Eigen::Vector3d(in(-5, 5), 0, in(-5, 5));
  w.add_human(h);
  return w;
}
}  // namespace

TEST_CASE("renderer: depth of a box face matches the analytic depth") {
  RobotWorld w;
  w.add_obstacle({-1, 2}, {1, 3}, 1.5);  // its near face is the plane z = 2
  Renderer r(RenderOptions{640, 480, 1.2, 2, 20});
  const auto frame = r.render(w);
  const CameraModel cam = r.agent_camera(w);
  const std::int32_t id = w.obstacles()[0].id;
  int checked = 0;
  for (int v = 0; v < 480; v += 7)
    for (int u = 0; u < 640; u += 7) {
      const Eigen::Vector3d d = cam.ray_direction(u + 0.5, v + 0.5);
      // Analytic: the ray hits z = 2 at depth 2 / d.z (camera looks along +z, so depth = t).
      const double t = 2.0 / d.z();
      const Eigen::Vector3d p = cam.position() + t * d;
      const bool on_face = std::abs(p.x()) < 0.99 && p.y() > 0.01 && p.y() < 1.49;
      if (!on_face) continue;
      ++checked;
      CHECK(frame.depth.at<float>(u, v) == Approx(t).epsilon(1e-4));
      CHECK(frame.segmentation.at<std::int32_t>(u, v) == id);
    }
  CHECK(checked > 500);
  // Floor below the horizon: depth from the camera height; sky above has no reading.
  const Eigen::Vector3d d = cam.ray_direction(320.5, 470.5);
  CHECK(frame.depth.at<float>(320, 470) == Approx(-0.6 / d.y()).epsilon(1e-4));
  CHECK(frame.segmentation.at<std::int32_t>(320, 470) == 0);
  w.step_base(0, 0, 3.14159);  // turn round: only floor and sky
  const auto back = r.render(w);
  CHECK(back.depth.at<float>(320, 5) == 0.0f);
}

TEST_CASE("renderer: objects get their colour and instance id, fast and naive renders agree") {
  RobotWorld w;
  RobotObject cube;
  cube.name = "cube";
  cube.at = {0, 0.3, 2};
  cube.size = {0.4, 0.4, 0.4};
  cube.colour = "red";
  const auto id = w.add_object(cube);
  RobotHuman h;
  h.name = "bob";
  h.at = {-1.5, 0, 4};
  const auto hid = w.add_human(h);
  Renderer r(RenderOptions{160, 120, 1.2, 2, 20});
  const auto frame = r.render(w);
  auto px = r.agent_camera(w).world_to_pixel({0, 0.5, 1.8});
  REQUIRE(px);
  const int u = static_cast<int>(px->u), v = static_cast<int>(px->v);
  CHECK(frame.segmentation.at<std::int32_t>(u, v) == id);
  const auto* rgb = &frame.rgb.at<std::uint8_t>(u, v, 0);
  CHECK(rgb[0] > 2 * rgb[1]);  // red dominates
  CHECK(frame.depth.at<float>(u, v) == Approx(1.8).epsilon(1e-4));
  bool saw_human = false;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) saw_human |= frame.segmentation.at<std::int32_t>(x, y) == hid;
  CHECK(saw_human);
  const auto naive = r.render_naive(w, r.agent_camera(w));
  int differ = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      differ += naive.segmentation.at<std::int32_t>(x, y) != frame.segmentation.at<std::int32_t>(x, y);
  CHECK(differ == 0);
}

TEST_CASE("renderer: the apartment scene loads from OBJ and glTF, renders and blocks motion") {
  for (const char* file : {"apartment.obj", "apartment.gltf"}) {
    INFO(file);
    const auto mesh = droidlet::geometry::load_mesh(data_dir() / file);
    CHECK(mesh.part_names.size() == 9);
    CHECK(mesh.size() == 9704);  // faces tessellated into 0.25 m quads
    RobotWorld w;
    w.set_scene(mesh, file);
    RobotAgent a;
    a.base = {2.0, 0.0, 0.0};  // east room, facing the north wall at z = 2.9
    w.set_agent(a);
    Renderer r(RenderOptions{160, 120, 1.2, 1, 20});
    const auto f = r.render(w);
    const auto id = f.segmentation.at<std::int32_t>(80, 60);
    CHECK(w.kind_of(id) == "scene");
    CHECK(w.name_of(id) == "wall_north");
    CHECK(f.depth.at<float>(80, 60) == Approx(2.9).epsilon(1e-3));
    Renderer small(RenderOptions{40, 30, 1.2, 1, 20});  // brute force over ~10k triangles is slow
    const auto naive = small.render_naive(w, small.agent_camera(w));
    const auto fast = small.render(w);
    CHECK(naive.depth.at<float>(20, 15) == Approx(2.9).epsilon(1e-3));
    // Ray casting and rasterising agree except on a few pixels along triangle edges.
    int differ = 0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) differ += naive.segmentation.at<std::int32_t>(x, y) != fast.segmentation.at<std::int32_t>(x, y);
    CHECK(differ <= 24);
    CHECK(w.name_of(fast.segmentation.at<std::int32_t>(20, 29)) == "floor");
    // Drive into the wall: the base stops short of it.
    for (int i = 0; i < 20; ++i) w.step_base(0.25, 0, 0);
    CHECK(w.agent().base.z == Approx(2.9 - kBaseRadius).margin(0.011));
    CHECK(w.blocker_at(2.0, 2.8) == "a wall of the scene");
  }
  CHECK_THROWS_WITH(droidlet::geometry::load_mesh(data_dir() / "missing.obj"), Catch::StartsWith("scene mesh not found"));
}

TEST_CASE("renderer: the culled fast path is bit for bit the brute-force reference on random rooms") {
  std::mt19937 rng(20261217);
  int seen_boxes = 0;
  for (int scene = 0; scene < 24; ++scene) {
    INFO("scene " << scene);
    RobotWorld w = random_room(rng);
    for (int threads : {1, 3}) {
      INFO("threads " << threads);
      Renderer r(RenderOptions{160, 120, 1.2, threads, 20});
      const auto fast = render_checked(r, w);
      for (int y = 0; y < 120; y += 3)
        for (int x = 0; x < 160; x += 3) seen_boxes += fast.segmentation.at<std::int32_t>(x, y) != 0;
    }
  }
  CHECK(seen_boxes > 1000);  // the rooms are not empty views of the floor
  // Full size, once: the outlines' pixel margins are the same at any resolution.
  RobotWorld w = random_room(rng);
  Renderer r(RenderOptions{640, 480, 1.2, 2, 20});
  (void)render_checked(r, w);
}

TEST_CASE("renderer: a billboard shows its photo the right way round, with depth, and its back as board") {
  // A 2 x 2 photo: top-left red, top-right green, bottom-left blue, bottom-right white.
  droidlet::Image photo = droidlet::Image::make(2, 2, 3, droidlet::PixelType::kU8);
  const std::uint8_t px[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) photo.at<std::uint8_t>(k % 2, k / 2, c) = px[k][c];
  RobotWorld w;
  RobotBillboard b;
  b.photo = "quadrants";
  b.at = {0, 0, 3};
  b.size = {2, 2};
  b.yaw = M_PI;  // faces -z, towards the agent at the origin looking along +z
  b.image = photo;
  const std::int32_t id = w.add_billboard(b);
  CHECK(w.kind_of(id) == "billboard");
  Renderer r(RenderOptions{640, 480, 1.2, 2, 20});
  const auto frame = render_checked(r, w);
  const CameraModel cam = r.agent_camera(w);
  // Sample the picture's four quadrants where they are in the world: x left is the viewer's
  // left (the agent faces +z, so its left is +x).
  auto pixel_of = [&](double x, double y) {
    const auto p = cam.world_to_pixel(Eigen::Vector3d(x, y, 3));
    REQUIRE(p);
    return std::pair<int, int>(static_cast<int>(p->u), static_cast<int>(p->v));
  };
  auto rgb_at = [&](std::pair<int, int> uv) {
    return std::array<int, 3>{frame.rgb.at<std::uint8_t>(uv.first, uv.second, 0), frame.rgb.at<std::uint8_t>(uv.first, uv.second, 1),
                              frame.rgb.at<std::uint8_t>(uv.first, uv.second, 2)};
  };
  CHECK(rgb_at(pixel_of(0.5, 1.5)) == std::array<int, 3>{255, 0, 0});      // viewer's upper left
  CHECK(rgb_at(pixel_of(-0.5, 1.5)) == std::array<int, 3>{0, 255, 0});     // upper right
  CHECK(rgb_at(pixel_of(0.5, 0.5)) == std::array<int, 3>{0, 0, 255});      // lower left
  CHECK(rgb_at(pixel_of(-0.5, 0.5)) == std::array<int, 3>{255, 255, 255}); // lower right
  const auto c = pixel_of(0.3, 0.8);
  CHECK(frame.segmentation.at<std::int32_t>(c.first, c.second) == id);
  CHECK(frame.depth.at<float>(c.first, c.second) == Approx(3.0).epsilon(1e-4));
  // Outside the rectangle: floor.
  const auto beside = pixel_of(1.3, 0.05);
  CHECK(frame.segmentation.at<std::int32_t>(beside.first, beside.second) == 0);
  // Seen from behind it is plain board, not a mirrored photo.
  RobotWorld behind = std::move(w);
  RobotAgent a;
  a.base = droidlet::Pose2{0, 6, M_PI};
  behind.set_agent(a);
  const auto back = render_checked(r, behind);
  const auto cb = r.agent_camera(behind).world_to_pixel(Eigen::Vector3d(0.5, 1.5, 3));
  REQUIRE(cb);
  const int u = static_cast<int>(cb->u), v = static_cast<int>(cb->v);
  CHECK(back.segmentation.at<std::int32_t>(u, v) == id);
  CHECK(back.rgb.at<std::uint8_t>(u, v, 0) == 120);
  CHECK(back.rgb.at<std::uint8_t>(u, v, 1) == 110);
}
