// Tutorial 2: subclass Task. The scheduler drives the state machine; you write on_step().
#include <droidlet/droidlet.hpp>

#include <cstdio>

class Countdown : public droidlet::task::Task {
 public:
  explicit Countdown(int n) : Task("countdown"), left_(n) {}

 protected:
  // Called once before the first step.
  void on_start(droidlet::AgentContext& ctx) override { ctx.say("starting the countdown"); }
  // One unit of work per agent step; kRunning means "call me again".
  droidlet::task::StepStatus on_step(droidlet::AgentContext& ctx) override {
    ctx.say(std::to_string(left_));
    return --left_ == 0 ? droidlet::task::StepStatus::kFinished : droidlet::task::StepStatus::kRunning;
  }

 private:
  int left_;
};

int main() {
  droidlet::Agent agent;
  auto id = agent.tasks().add(agent.context(), std::make_shared<Countdown>(3));
  agent.run_until([](const droidlet::Agent& a) { return a.idle(); }, 100);
  const auto* t = agent.tasks().find(id);
  for (const auto& c : agent.said()) std::printf("agent: %s\n", c.text.c_str());
  std::printf("countdown %s after %llu steps\n", droidlet::task::to_string(t->status()),
              static_cast<unsigned long long>(t->steps_run()));
  return t->status() == droidlet::task::TaskStatus::kFinished ? 0 : 1;
}
