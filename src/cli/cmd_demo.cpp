// `droidlet demo`: a tiny agent on the testing kit's fake body, narrating what it does.
// (Replaced by the voxel agent with the dashboard once those exist.)
#include <cstdio>

#include "cli/commands.hpp"
#include "droidlet/core/agent.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "droidlet/testing/scripted_perception.hpp"

namespace droidlet::cli {
namespace {

// Walks to a point through the non-blocking base facet, polling the handle each step.
class WalkTask : public task::Task {
 public:
  WalkTask(Pose2 target) : Task("move"), target_(target) {}

 protected:
  void on_start(AgentContext& ctx) override { handle_ = ctx.mover().base()->move_absolute(target_); }
  task::StepStatus on_step(AgentContext& ctx) override {
    auto s = ctx.mover().poll(handle_);
    if (!s.done()) return task::StepStatus::kRunning;
    if (s.status != lowlevel::CommandStatus::kSucceeded) return fail(s.message);
    auto p = ctx.mover().base()->base_state();
    ctx.say(fmt::format("I am at ({:.1f}, {:.1f}) now.", p.x, p.z));
    return task::StepStatus::kFinished;
  }

 private:
  Pose2 target_;
  lowlevel::MoveHandle handle_;
};

class Narrator : public AgentObserver {
 public:
  void on_event(const AgentEvent& e) override {
    if (e.kind == EventKind::kTaskStatus)
      std::printf("step %3llu  task %-6s %s\n", static_cast<unsigned long long>(e.step),
                  e.data["name"].get<std::string>().c_str(), e.data["status"].get<std::string>().c_str());
    else if (e.kind == EventKind::kChatOut)
      std::printf("step %3llu  agent says: %s\n", static_cast<unsigned long long>(e.step),
                  e.data["text"].get<std::string>().c_str());
    else if (e.kind == EventKind::kComponentError)
      std::printf("step %3llu  %s failed (the agent goes on): %s\n",
                  static_cast<unsigned long long>(e.step), e.data["component"].get<std::string>().c_str(),
                  e.data["message"].get<std::string>().c_str());
  }
};

}  // namespace

int cmd_demo(const std::vector<std::string>& args) {
  if (!args.empty()) return usage_error("demo takes no arguments (yet)");
  std::printf("libdroidlet demo: a tiny agent on the fake body of droidlet::testing\n");
  Agent agent(AgentConfig{"demo", 0, false});
  auto mover = std::make_shared<testing::FakeMover>(testing::FakeMover::Config{0.5, {}});
  agent.set_mover(mover);
  perception::PerceptionOutput seen;
  perception::ObjectPercept chair;
  chair.label = "chair";
  chair.position = {2, 0, 3};
  seen.objects.push_back(chair);
  auto eyes = std::make_shared<testing::ScriptedPerception>(
      "eyes", std::map<std::uint64_t, perception::PerceptionOutput>{{2, seen}});
  agent.add_perception(eyes);
  agent.add_observer(std::make_shared<Narrator>());
  auto& ctx = agent.context();
  agent.tasks().add(ctx, std::make_shared<WalkTask>(Pose2{2, 2.5, 0}));
  int countdown = 3;
  agent.tasks().add(ctx, task::make_task("countdown", [&countdown](AgentContext& c) {
    c.say(fmt::format("countdown {}", countdown));
    return --countdown == 0 ? task::StepStatus::kFinished : task::StepStatus::kRunning;
  }));
  agent.tasks().add(ctx, task::make_task("broken", [](AgentContext&) -> task::StepStatus {
    throw std::runtime_error("this task always throws");
  }));
  bool done = agent.run_until([](const Agent& a) { return a.idle(); }, 50);
  std::printf("ran %llu steps (%.1f s of simulated time); the body received %zu commands; "
              "%zu failure(s) recorded; %s\n",
              static_cast<unsigned long long>(agent.step_count()), agent.now(),
              mover->commands().size(), agent.errors().size(), done ? "idle at the end" : "still busy");
  return 0;
}

}  // namespace droidlet::cli
