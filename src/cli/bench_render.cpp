// `droidlet bench render`: RGB + depth + segmentation frames per second at 640x480 from the
// robot camera, for the floor world and the habitat-like mesh scene, next to a brute-force
// baseline (every primitive and triangle for every pixel) measured in the same run.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/geometry/mesh.hpp"
#include "droidlet/sim/renderer.hpp"

namespace droidlet::cli {

namespace {

sim::RobotWorld floor_world() {
  // A locobot-like room: walls, furniture, small objects, two people.
  sim::RobotWorld w;
  w.add_obstacle({-6, 5.8}, {6, 6}, 1.2);
  w.add_obstacle({-6, -6}, {-5.8, 6}, 1.2);
  w.add_obstacle({5.8, -6}, {6, 6}, 1.2);
  w.add_obstacle({1, 2}, {2.5, 2.6}, 0.8);
  w.add_obstacle({-3, 3}, {-2.2, 4}, 1.5);
  w.add_obstacle({-1, -4}, {1, -3.5}, 0.5);
  const char* colours[] = {"red", "blue", "yellow", "green", "white", "orange"};
  for (int i = 0; i < 6; ++i) {
    sim::RobotObject o;
    o.name = "thing" + std::to_string(i);
    o.at = {-2.5 + i, 0, 1.5 + 0.3 * (i % 2)};
    o.size = {0.3, 0.2 + 0.1 * i, 0.3};
    o.colour = colours[i];
    w.add_object(o);
  }
  for (int i = 0; i < 2; ++i) {
    sim::RobotHuman h;
    h.name = "person" + std::to_string(i);
    h.at = {-1.0 + 2.5 * i, 0, 4};
    w.add_human(h);
  }
  return w;
}

struct Figures {
  double fps = 0, fps_one_thread = 0, baseline_fps = 0;
  double cpu_ms_per_frame = 0;  // process CPU time of the fast renderer: the machine's load
                                // does not inflate it, unlike frames/s
};

Figures measure(sim::RobotWorld& world, int frames, int baseline_frames, int threads) {
  sim::Renderer fast(sim::RenderOptions{640, 480, 1.2, threads, 20});
  sim::Renderer one(sim::RenderOptions{640, 480, 1.2, 1, 20});
  auto time_frames = [&](int n, auto&& render) {
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t sink = 0;
    for (int i = 0; i < n; ++i) {
      world.step_base(0, 0, 0.1);  // a new view each frame
      sink += render().segmentation.width;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return sink ? n / std::max(s, 1e-9) : 0.0;
  };
  Figures f;
  (void)fast.render(world);  // builds the BVH outside the timing
  const std::clock_t c0 = std::clock();
  f.fps = time_frames(frames, [&] { return fast.render(world); });
  f.cpu_ms_per_frame = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / frames;
  f.fps_one_thread = time_frames(std::max(1, frames / 2), [&] { return one.render(world); });
  // Brute force costs the same per pixel at any size: time it at 160x120 and scale to 640x480,
  // so the baseline of the mesh scene takes seconds rather than minutes.
  sim::Renderer small(sim::RenderOptions{160, 120, 1.2, 1, 20});
  f.baseline_fps = time_frames(baseline_frames, [&] { return small.render_naive(world, small.agent_camera(world)); }) / 16.0;
  return f;
}

}  // namespace

int bench_render(const std::vector<std::string>& args) {
  bool json = false;
  int frames = 60, threads = 2;
  std::filesystem::path scene = std::filesystem::path(DROIDLET_SOURCE_DIR) / "tests" / "data" / "apartment.obj";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--frames" && i + 1 < args.size()) frames = std::max(1, std::stoi(args[++i]));
    else if (args[i] == "--threads" && i + 1 < args.size()) threads = std::max(1, std::stoi(args[++i]));
    else if (args[i] == "--scene" && i + 1 < args.size()) scene = args[++i];
    else return usage_error("bench render: unknown argument '" + args[i] + "'");
  }
  sim::RobotWorld floor = floor_world();
  const Figures ff = measure(floor, frames, 8, threads);
  sim::RobotWorld mesh_world = floor_world();
  geometry::TriangleMesh mesh;
  try {
    mesh = geometry::load_mesh(scene);
  } catch (const Error& e) {
    std::fprintf(stderr, "droidlet: bench render: %s\n", e.what());
    return 1;
  }
  const std::size_t tris = mesh.size();
  mesh_world.set_scene(std::move(mesh), scene.string());
  const Figures fm = measure(mesh_world, frames, 2, threads);
  nlohmann::json out = {
      {"resolution", {640, 480}},
      {"threads", threads},
      {"floor_world", {{"fps", ff.fps}, {"fps_one_thread", ff.fps_one_thread}, {"baseline_fps", ff.baseline_fps},
                       {"cpu_ms_per_frame", ff.cpu_ms_per_frame}}},
      {"mesh_scene", {{"fps", fm.fps}, {"fps_one_thread", fm.fps_one_thread}, {"baseline_fps", fm.baseline_fps},
                      {"cpu_ms_per_frame", fm.cpu_ms_per_frame}, {"triangles", tris}, {"scene", scene.filename().string()}}}};
  if (json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("render RGB + depth + segmentation, 640x480, robot camera\n");
    std::printf("  %-34s %9s %10s %10s %14s\n", "", "frames/s", "1 thread", "baseline", "CPU ms/frame");
    std::printf("  %-34s %9.1f %10.1f %10.2f %14.1f\n", "floor world (14 boxes)", ff.fps, ff.fps_one_thread,
                ff.baseline_fps, ff.cpu_ms_per_frame);
    std::printf("  %-34s %9.1f %10.1f %10.2f %14.1f\n", ("mesh scene (" + std::to_string(tris) + " triangles)").c_str(),
                fm.fps, fm.fps_one_thread, fm.baseline_fps, fm.cpu_ms_per_frame);
    std::printf("  baseline: brute force, every primitive and triangle per pixel, one thread (timed at\n"
                "  160x120 and scaled by the pixel count)\n");
  }
  return 0;
}

}  // namespace droidlet::cli
