// `droidlet bench render`: RGB + depth + segmentation frames per second at 640x480 from the
// robot camera, for the floor world and the habitat-like mesh scene, next to a brute-force
// baseline (every primitive and triangle for every pixel) measured in the same run.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <string>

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
  // Process CPU time per frame (all threads): the machine's load does not inflate it, unlike
  // frames/s, so it is the figure to compare on a shared machine.
  double cpu_ms_per_frame = 0, cpu_ms_one_thread = 0, baseline_cpu_ms_per_frame = 0;
};

struct Timing {
  double fps = 0, cpu_ms = 0;
};

Figures measure(sim::RobotWorld& world, int frames, int baseline_frames, int threads) {
  sim::Renderer fast(sim::RenderOptions{640, 480, 1.2, threads, 20});
  sim::Renderer one(sim::RenderOptions{640, 480, 1.2, 1, 20});
  auto time_frames = [&](int n, auto&& render) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    std::size_t sink = 0;
    for (int i = 0; i < n; ++i) {
      world.step_base(0, 0, 0.1);  // a new view each frame
      sink += render().segmentation.width;
    }
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return Timing{sink ? n / std::max(s, 1e-9) : 0.0, 1e3 * cpu / n};
  };
  Figures f;
  (void)fast.render(world);  // prepares the scene's triangles outside the timing
  const Timing t = time_frames(frames, [&] { return fast.render(world); });
  f.fps = t.fps;
  f.cpu_ms_per_frame = t.cpu_ms;
  const Timing t1 = time_frames(std::max(1, frames / 2), [&] { return one.render(world); });
  f.fps_one_thread = t1.fps;
  f.cpu_ms_one_thread = t1.cpu_ms;
  // Brute force costs the same per pixel at any size: time it at 160x120 and scale to 640x480,
  // so the baseline of the mesh scene takes seconds rather than minutes.
  sim::Renderer small(sim::RenderOptions{160, 120, 1.2, 1, 20});
  const Timing tb = time_frames(baseline_frames, [&] { return small.render_naive(world, small.agent_camera(world)); });
  f.baseline_fps = tb.fps / 16.0;
  f.baseline_cpu_ms_per_frame = tb.cpu_ms * 16.0;
  return f;
}

nlohmann::json figures_json(const Figures& f) {
  return {{"fps", f.fps},
          {"fps_one_thread", f.fps_one_thread},
          {"baseline_fps", f.baseline_fps},
          {"cpu_ms_per_frame", f.cpu_ms_per_frame},
          {"cpu_ms_per_frame_one_thread", f.cpu_ms_one_thread},
          {"baseline_cpu_ms_per_frame", f.baseline_cpu_ms_per_frame}};
}

void print_row(const std::string& name, const Figures& f) {
  std::printf("  %-30s %8.1f %8.1f %9.2f %9.1f %9.1f %10.0f\n", name.c_str(), f.fps, f.fps_one_thread, f.baseline_fps,
              f.cpu_ms_per_frame, f.cpu_ms_one_thread, f.baseline_cpu_ms_per_frame);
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
  nlohmann::json floor_json = figures_json(ff), mesh_json = figures_json(fm);
  floor_json["boxes"] = floor.obstacles().size() + floor.objects().size() + floor.humans().size();
  mesh_json["triangles"] = tris;
  mesh_json["scene"] = scene.filename().string();
  const nlohmann::json out = {{"resolution", {640, 480}}, {"threads", threads}, {"floor_world", floor_json}, {"mesh_scene", mesh_json}};
  if (json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("render RGB + depth + segmentation, 640x480, robot camera, %d threads\n", threads);
    std::printf("  %-30s %8s %8s %9s %9s %9s %10s\n", "", "frames/s", "1 thread", "baseline", "CPU ms", "CPU ms", "baseline");
    std::printf("  %-30s %8s %8s %9s %9s %9s %10s\n", "", "", "frames/s", "frames/s", "/frame", "1 thread", "CPU ms");
    print_row("floor world (" + std::to_string(floor_json["boxes"].get<std::size_t>()) + " boxes)", ff);
    print_row("mesh scene (" + std::to_string(tris) + " triangles)", fm);
    std::printf("  baseline: brute force, every primitive and triangle per pixel, one thread (timed at\n"
                "  160x120 and scaled by the pixel count). CPU ms: process CPU time per frame, all threads.\n");
  }
  return 0;
}

}  // namespace droidlet::cli
