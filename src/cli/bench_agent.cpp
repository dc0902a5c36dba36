// `droidlet bench agent [--agent core|voxel|locobot] [--steps N] [--json]`: agent steps per
// second with one running task and the share of each loop phase, next to a baseline measured
// in the same run (core: a bare loop calling the task body; voxel/locobot: the same agent with
// its task scheduler idle, i.e. the cost of perception and memory alone).
#include <chrono>
#include <cstdio>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/agents/voxel_tasks.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/fake_mover.hpp"

namespace droidlet::cli {

namespace {
double time_steps(Agent& agent, std::uint64_t steps) {
  auto t0 = std::chrono::steady_clock::now();
  agent.run(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A task that walks back and forth between two cells forever (one running task).
std::shared_ptr<task::Task> patrol(Eigen::Vector3d a, Eigen::Vector3d b) {
  return std::make_shared<task::Repeat>(
      "move", [a, b](AgentContext&, int i) -> std::shared_ptr<task::Task> {
        return std::make_shared<agents::VoxelMoveTask>(i % 2 ? a : b, 1.0);
      },
      -1);
}
}  // namespace

int bench_agent(const std::vector<std::string>& args) {
  bool json = false;
  std::uint64_t steps = 0;
  std::string kind = "voxel";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--steps" && i + 1 < args.size()) steps = std::stoull(args[++i]);
    else if (args[i] == "--agent" && i + 1 < args.size()) kind = args[++i];
    else return usage_error("bench agent: unknown argument '" + args[i] + "'");
  }
  double run_s = 0, base_s = 0;
  PhaseTimes pt;
  std::string setup;
  if (kind == "core") {
    if (!steps) steps = 200000;
    Agent agent;
    agent.set_mover(std::make_shared<testing::FakeMover>());
    agent.tasks().add(agent.context(), task::make_task("spin", [](AgentContext&) { return task::StepStatus::kRunning; }));
    run_s = time_steps(agent, steps);
    pt = agent.phase_times();
    volatile std::uint64_t n = 0;
    auto t1 = std::chrono::steady_clock::now();
    for (std::uint64_t i = 0; i < steps; ++i) n = n + 1;
    base_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    setup = "bare loop, fake body, one spinning task; baseline: a plain loop";
  } else if (kind == "voxel") {
    if (!steps) steps = 20000;
    auto make = [] {
      auto world = std::make_shared<sim::VoxelWorld>();
      // 100 objects of 100 blocks each (10 x 10 plates in 12 layers): 10,000 blocks, all in memory.
      int k = 0;
      for (int y = 63; y <= 85 && k < 100; y += 2)
        for (int x0 : {-16, -5, 6})
          for (int z0 : {-16, -5, 6}) {
            if (k >= 100) break;
            sim::WorldObject o;
            for (int dx = 0; dx < 10; ++dx)
              for (int dz = 0; dz < 10; ++dz) o.blocks.push_back({Eigen::Vector3i(x0 + dx, y, z0 + dz), "stone"});
            o.name = "plate";
            o.tags = {"plate", "p" + std::to_string(k++)};
            world->add_object(std::move(o));
          }
      world->add_player("speaker", Eigen::Vector3i(-6, 64, -6), Eigen::Vector3i(0, 62, 0));
      world->agent().at = Eigen::Vector3i(5, 64, -14);
      world->mark_start();
      return std::make_unique<agents::VoxelAgent>(world);
    };
    auto a = make();
    a->agent().tasks().add(a->agent().context(), patrol({5, 64, -14}, {5, 64, 14}));
    a->agent().run(100);  // warm up: caches, first plans
    run_s = time_steps(a->agent(), steps);
    pt = a->agent().phase_times();
    auto b = make();
    b->agent().run(100);
    base_s = time_steps(b->agent(), steps);
    setup = fmt::format("voxel agent, {} memory nodes, 10,000 blocks in 100 objects, one running task (patrol); "
                        "baseline: the same agent idle", a->memory().node_count());
  } else if (kind == "locobot") {
    if (!steps) steps = 5000;
    auto make = [] {
      auto world = std::make_shared<sim::RobotWorld>();
      for (int k = 0; k < 20; ++k) {
        sim::RobotObject o;
        o.name = "box" + std::to_string(k);
        o.at = {-8.0 + 0.8 * k, 0, 6};
        o.colour = "red";
        o.tags = {"box"};
        world->add_object(o);
      }
      sim::RobotHuman h;
      h.name = "speaker";
      h.at = {-3, 0, 2};
      world->add_human(h);
      return std::make_unique<agents::RobotAgent>(world);
    };
    auto a = make();
    a->agent().tasks().add(a->agent().context(), std::make_shared<task::Repeat>(
        "turn", [](AgentContext&, int) -> std::shared_ptr<task::Task> {
          return std::make_shared<agents::BodyCommandTask>("turn", [](lowlevel::LowLevelMover& m) { return m.base()->turn(0.5); });
        }, -1));
    run_s = time_steps(a->agent(), steps);
    pt = a->agent().phase_times();
    auto b = make();
    base_s = time_steps(b->agent(), steps);
    setup = "locobot agent (ground truth), 20 objects, one running task (turning); baseline: the same agent idle";
  } else {
    return usage_error("bench agent: unknown agent '" + kind + "' (known: core, voxel, locobot)");
  }
  double total = pt.perceive + pt.controller + pt.tasks;
  double sps = steps / run_s, base_sps = steps / std::max(base_s, 1e-12);
  nlohmann::json out = {{"agent", kind},
                        {"steps", steps},
                        {"steps_per_s", sps},
                        {"us_per_step", 1e6 * run_s / steps},
                        {"baseline_steps_per_s", base_sps},
                        {"phase_share", {{"perceive", pt.perceive / total}, {"controller", pt.controller / total}, {"tasks", pt.tasks / total}}},
                        {"setup", setup}};
  if (json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("agent loop: %s\n", setup.c_str());
    std::printf("  %-34s %12.0f steps/s  (%.2f us/step)\n", "with the running task", sps, 1e6 * run_s / steps);
    std::printf("  %-34s %12.0f steps/s\n", "baseline", base_sps);
    std::printf("  phases: perceive %.0f%%, controller %.0f%%, tasks %.0f%%\n", 100 * pt.perceive / total,
                100 * pt.controller / total, 100 * pt.tasks / total);
  }
  return 0;
}

}  // namespace droidlet::cli
