// `droidlet bench agent`: steps per second of the bare loop with one running task, next to a
// baseline loop that calls the same task hook directly (the cost of the framework itself).
#include <chrono>
#include <cstdio>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/core/agent.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/fake_mover.hpp"

namespace droidlet::cli {

int bench_agent(const std::vector<std::string>& args) {
  bool json = false;
  std::uint64_t steps = 200000;
  std::string agent_kind = "core";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--steps" && i + 1 < args.size()) steps = std::stoull(args[++i]);
    else if (args[i] == "--agent" && i + 1 < args.size()) agent_kind = args[++i];
    else return usage_error("bench agent: unknown argument '" + args[i] + "'");
  }
  if (agent_kind != "core") return usage_error("bench agent: unknown agent '" + agent_kind + "' (known: core)");

  Agent agent;
  agent.set_mover(std::make_shared<testing::FakeMover>());
  std::uint64_t counter = 0;
  agent.tasks().add(agent.context(), task::make_task("spin", [&counter](AgentContext&) {
    ++counter;
    return task::StepStatus::kRunning;
  }));
  auto t0 = std::chrono::steady_clock::now();
  agent.run(steps);
  double loop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Baseline: the same work without the framework (a plain loop calling the hook's body).
  volatile std::uint64_t base_counter = 0;
  auto t1 = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < steps; ++i) base_counter = base_counter + 1;
  double base_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

  const auto& pt = agent.phase_times();
  double total = pt.perceive + pt.controller + pt.tasks;
  double sps = steps / loop_s;
  nlohmann::json out = {{"agent", agent_kind},
                        {"steps", steps},
                        {"steps_per_s", sps},
                        {"us_per_step", 1e6 * loop_s / steps},
                        {"baseline_steps_per_s", steps / std::max(base_s, 1e-9)},
                        {"phase_share", {{"perceive", pt.perceive / total},
                                         {"controller", pt.controller / total},
                                         {"tasks", pt.tasks / total}}}};
  if (json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("agent loop (%s, one running task, %llu steps)\n", agent_kind.c_str(),
                static_cast<unsigned long long>(steps));
    std::printf("  %-28s %12.0f steps/s  (%.2f us/step)\n", "droidlet agent", sps, 1e6 * loop_s / steps);
    std::printf("  %-28s %12.0f steps/s\n", "baseline: bare loop", steps / std::max(base_s, 1e-9));
    std::printf("  phases: perceive %.0f%%, controller %.0f%%, tasks %.0f%%\n", 100 * pt.perceive / total,
                100 * pt.controller / total, 100 * pt.tasks / total);
  }
  return counter == steps ? 0 : 1;
}

}  // namespace droidlet::cli
