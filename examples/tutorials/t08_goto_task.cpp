// Tutorial 8: a task that drives the body without blocking (docs/writing_a_task.md's GoTo). It
// issues one command and polls its handle each step, so "stop" (pause) takes effect at once and
// "resume" picks the move up again.
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/testing/fake_mover.hpp>
#include <string>

class GoTo : public droidlet::task::Task {
 public:
  explicit GoTo(droidlet::Pose2 target) : Task("move"), target_(target) {}

 protected:
  void on_start(droidlet::AgentContext& ctx) override {
    handle_ = ctx.mover().base()->move_absolute(target_);
  }
  droidlet::task::StepStatus on_step(droidlet::AgentContext& ctx) override {
    auto s = ctx.mover().poll(handle_);
    if (!s.done()) return droidlet::task::StepStatus::kRunning;
    if (s.status != droidlet::lowlevel::CommandStatus::kSucceeded) return fail(s.message);
    return droidlet::task::StepStatus::kFinished;
  }
  void on_pause(droidlet::AgentContext& ctx) override { ctx.mover().stop(); }
  void on_resume(droidlet::AgentContext& ctx) override {
    handle_ = ctx.mover().base()->move_absolute(target_);  // pick up where we left off
  }
  void on_cancel(droidlet::AgentContext& ctx) override { ctx.mover().stop(); }

 private:
  droidlet::Pose2 target_;
  droidlet::lowlevel::MoveHandle handle_;
};

int main() {
  // A fake body whose every command takes 1 s of agent time (10 steps at dt 0.1).
  droidlet::Agent agent;
  auto body =
      std::make_shared<droidlet::testing::FakeMover>(droidlet::testing::FakeMover::Config{1.0, {}});
  agent.set_mover(body);
  auto go = std::make_shared<GoTo>(droidlet::Pose2{2.0, 1.0, 0.0});
  agent.tasks().add(agent.context(), go);
  agent.run(3);
  agent.tasks().pause_all(agent.context());  // "stop": on_pause stops the body this step
  std::printf("after stop: %s\n", droidlet::task::to_string(go->status()));
  agent.tasks().resume_all(agent.context());  // "resume": on_resume sends the move again
  agent.run_until([](const droidlet::Agent& a) { return a.idle(); }, 100);
  const droidlet::Pose2 at = body->base_state();
  std::string sent;
  for (const auto& name : body->command_names()) sent += " " + name;
  std::printf("move %s at (%.1f, %.1f), body commands:%s\n",
              droidlet::task::to_string(go->status()), at.x, at.z, sent.c_str());

  // A body that refuses: the task fails with the body's reason, and the agent goes on.
  droidlet::Agent agent2;
  agent2.set_mover(std::make_shared<droidlet::testing::FakeMover>(
      droidlet::testing::FakeMover::Config{0.0, {"move_absolute"}}));
  auto refused = std::make_shared<GoTo>(droidlet::Pose2{5.0, 0.0, 0.0});
  agent2.tasks().add(agent2.context(), refused);
  agent2.run(5);
  std::printf("refused move %s: %s\n", droidlet::task::to_string(refused->status()),
              refused->failure().c_str());
  return go->status() == droidlet::task::TaskStatus::kFinished &&
                 refused->status() == droidlet::task::TaskStatus::kFailed
             ? 0
             : 1;
}
