#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/task/task.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"

using namespace droidlet;
using task::StepStatus;
using task::TaskStatus;

namespace {
class Hooks : public task::Task {
 public:
  std::vector<std::string> calls;
  int finish_after = 3;
  Hooks() : Task("hooks") {}

 protected:
  void on_start(AgentContext&) override { calls.push_back("start"); }
  StepStatus on_step(AgentContext&) override {
    calls.push_back("step");
    return --finish_after == 0 ? StepStatus::kFinished : StepStatus::kRunning;
  }
  void on_pause(AgentContext&) override { calls.push_back("pause"); }
  void on_resume(AgentContext&) override { calls.push_back("resume"); }
  void on_cancel(AgentContext&) override { calls.push_back("cancel"); }
};

class Undoable : public task::Task {
 public:
  bool undone = false;
  Undoable() : Task("build") {}
  bool can_undo() const override { return true; }

 protected:
  StepStatus on_step(AgentContext&) override { return StepStatus::kFinished; }
  Result<void> on_undo(AgentContext&) override {
    undone = true;
    return ok();
  }
};
}  // namespace

TEST_CASE("the driver calls hooks in lifecycle order", "[task]") {
  Agent agent;
  auto& ctx = agent.context();
  Hooks t;
  REQUIRE(t.status() == TaskStatus::kCreated);
  t.step(ctx);
  REQUIRE(t.status() == TaskStatus::kRunning);
  t.pause(ctx);
  REQUIRE(t.status() == TaskStatus::kPaused);
  REQUIRE(t.step(ctx) == TaskStatus::kPaused);  // paused tasks do not step
  t.resume(ctx);
  t.step(ctx);
  t.step(ctx);
  REQUIRE(t.status() == TaskStatus::kFinished);
  REQUIRE(t.calls == std::vector<std::string>{"start", "step", "pause", "resume", "step", "step"});
  REQUIRE(t.run_count() == 1);
  REQUIRE(task::is_terminal(t.status()));
}

TEST_CASE("cancel stops a task, undo works only where supported", "[task]") {
  testing::CapturingLogSink quiet(LogLevel::kOff);
  Agent agent;
  auto& ctx = agent.context();
  Hooks h;
  h.step(ctx);
  h.cancel(ctx);
  REQUIRE(h.status() == TaskStatus::kStopped);
  REQUIRE(h.calls.back() == "cancel");
  auto r = h.undo(ctx);
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.error().code == ErrorCode::kUnsupported);
  Undoable u;
  u.step(ctx);
  REQUIRE(u.undo(ctx).ok());
  REQUIRE(u.undone);
}

TEST_CASE("fail() records the reason", "[task]") {
  Agent agent;
  auto t = task::make_task("reach", [](AgentContext&) { return StepStatus::kFailed; });
  t->step(agent.context());
  REQUIRE(t->status() == TaskStatus::kFailed);
  REQUIRE(t->failure() == "failed");
  REQUIRE(std::string(task::to_string(TaskStatus::kPaused)) == "paused");
}
