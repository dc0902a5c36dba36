// `droidlet bench voxel`: the voxel world's hot paths next to baselines measured in the same
// run: agent steps with the voxel body and heuristic perception (baseline: the same loop
// without perception; droidlet's Python loop takes 521 us per step), bare world steps with walking mobs, and 3-D path finding around a wall
// (baseline: a plain breadth-first search over a hash set).
#include <chrono>
#include <cstdio>
#include <deque>
#include <unordered_map>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/geometry/voxel_path.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/perception/voxel_perception.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A task that walks the body back and forth between two cells, one step command per step.
std::shared_ptr<task::Task> shuttle() {
  return task::make_task("shuttle", [](AgentContext& ctx) {
    auto* v = ctx.mover().voxel();
    const Eigen::Vector3i c = v->cell();
    v->step_to({c.x() == 0 ? 1 : 0, c.y(), c.z()});
    return task::StepStatus::kRunning;
  });
}

std::shared_ptr<sim::VoxelWorld> bench_world() {
  auto w = std::make_shared<sim::VoxelWorld>();
  for (int i = 0; i < 20; ++i) {
    std::vector<Eigen::Vector3i> path;
    for (int k = -8; k <= 8; ++k) path.push_back({k, 63, i - 10});
    w->spawn_mob("sheep", path.front(), path, true);
  }
  w->add_player("speaker", {5, 63, 5});  // no look target: attention casts a ray each step
  for (int z = -12; z <= 12; ++z)
    for (int y = 63; y <= 70; ++y) w->set_block({4, y, z}, "stone");
  w->mark_start();
  return w;
}

// Plain BFS over 26 neighbours with a hash set: the baseline for A*.
std::size_t bfs_length(const VoxelView& view, const Eigen::Vector3i& s, const Eigen::Vector3i& g) {
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x()) << 40) ^ (static_cast<std::int64_t>(c.y()) << 20) ^ c.z();
  };
  std::unordered_map<std::int64_t, int> dist;
  std::deque<Eigen::Vector3i> q{s};
  dist[key(s)] = 0;
  while (!q.empty()) {
    const Eigen::Vector3i c = q.front();
    q.pop_front();
    if (c == g) return static_cast<std::size_t>(dist[key(c)]);
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(x, y, z);
          if (!view.in_bounds(n) || view.solid(n) || dist.count(key(n))) continue;
          dist[key(n)] = dist[key(c)] + 1;
          q.push_back(n);
        }
  }
  return 0;
}

}  // namespace

int bench_voxel(const std::vector<std::string>& args) {
  bool json = false;
  std::uint64_t steps = 50000;
  int paths = 200;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--steps" && i + 1 < args.size()) steps = std::stoull(args[++i]);
    else if (args[i] == "--paths" && i + 1 < args.size()) paths = std::max(1, std::stoi(args[++i]));
    else return usage_error("bench voxel: unknown argument '" + args[i] + "'");
  }

  // 1. Agent loop with the voxel body and heuristic perception.
  auto world = bench_world();
  Agent agent;
  auto body = std::make_shared<sim::VoxelSimMover>(world);
  agent.set_mover(body);
  agent.add_world_step("world", [sim = body->simulation()] { sim->step(); });
  agent.add_perception(std::make_shared<perception::VoxelHeuristicPerception>());
  agent.tasks().add(agent.context(), shuttle());
  auto t0 = std::chrono::steady_clock::now();
  agent.run(steps);
  const double voxel_s = seconds_since(t0);

  Agent base;
  auto base_body = std::make_shared<sim::VoxelSimMover>(bench_world());
  base.set_mover(base_body);
  base.add_world_step("world", [sim = base_body->simulation()] { sim->step(); });
  base.tasks().add(base.context(), shuttle());
  t0 = std::chrono::steady_clock::now();
  base.run(steps);
  const double fake_s = seconds_since(t0);

  // 2. Bare world steps (20 walking mobs).
  const std::uint64_t world_steps = steps * 10;
  t0 = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < world_steps; ++i) world->step();
  const double world_s = seconds_since(t0);

  // 3. Paths around the wall at x = 4.
  const Eigen::Vector3i from(0, 63, 0), to(8, 63, 0);
  std::size_t cells = 0, expanded = 0;
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < paths; ++i) {
    auto p = geometry::find_voxel_path(*world, from, to).value();
    cells += p.cells.size();
    expanded += p.expanded;
  }
  const double astar_s = seconds_since(t0);
  std::size_t bfs_cells = 0;
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < paths; ++i) bfs_cells += bfs_length(*world, from, to);
  const double bfs_s = seconds_since(t0);

  const double agent_sps = steps / voxel_s, fake_sps = steps / fake_s;
  nlohmann::json out = {{"steps", steps},
                        {"voxel_agent_steps_per_s", agent_sps},
                        {"baseline_no_perception_steps_per_s", fake_sps},
                        {"world_steps_per_s", world_steps / world_s},
                        {"astar_paths_per_s", paths / astar_s},
                        {"baseline_bfs_paths_per_s", paths / bfs_s},
                        {"path_cells", cells / paths},
                        {"astar_expanded", expanded / paths}};
  if (json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("voxel world (32x32x32, 20 walking mobs, a wall; %llu agent steps)\n",
                static_cast<unsigned long long>(steps));
    std::printf("  %-40s %12.0f steps/s  (%.2f us/step)\n", "agent: voxel body + heuristic perception", agent_sps,
                1e6 / agent_sps);
    std::printf("  %-40s %12.0f steps/s  (%.2f us/step)\n", "baseline: same loop, no perception", fake_sps, 1e6 / fake_sps);
    std::printf("  %-40s %12.0f steps/s\n", "world.step()", world_steps / world_s);
    std::printf("  %-40s %12.0f paths/s  (%zu cells, %zu expanded)\n", "A* around the wall", paths / astar_s,
                cells / paths, expanded / paths);
    std::printf("  %-40s %12.0f paths/s\n", "baseline: BFS with a hash set", paths / bfs_s);
  }
  return cells > 0 && bfs_cells > 0 ? 0 : 1;
}

}  // namespace droidlet::cli
