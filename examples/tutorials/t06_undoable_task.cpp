// Tutorial 6: an undoable task. can_undo() says it can; on_undo() reverses what it did. The
// interpreter's UNDO ("undo that") asks the speaker and then calls undo() on the last such task.
#include <cstdio>
#include <droidlet/droidlet.hpp>

class PlantFlags : public droidlet::task::Task {
 public:
  PlantFlags(int n, int* planted) : Task("plant"), n_(n), planted_(planted) {}

  bool can_undo() const override { return true; }

 protected:
  droidlet::task::StepStatus on_step(droidlet::AgentContext& ctx) override {
    ++*planted_;
    ++done_;
    return done_ == n_ ? droidlet::task::StepStatus::kFinished
                       : droidlet::task::StepStatus::kRunning;
  }
  droidlet::Result<void> on_undo(droidlet::AgentContext& ctx) override {
    *planted_ -= done_;  // take back exactly what this task planted
    ctx.say("pulled up " + std::to_string(done_) + " flags");
    return droidlet::ok();
  }

 private:
  int n_, done_ = 0;
  int* planted_;
};

int main() {
  droidlet::Agent agent;
  int planted = 0;
  agent.tasks().add(agent.context(), std::make_shared<PlantFlags>(3, &planted));
  agent.run_until([](const droidlet::Agent& a) { return a.idle(); }, 100);
  std::printf("planted %d\n", planted);
  droidlet::task::Task* last = agent.tasks().last_undoable();
  if (last == nullptr || !last->undo(agent.context())) return 1;
  for (const auto& c : agent.said()) std::printf("agent: %s\n", c.text.c_str());
  std::printf("after undo: %d planted\n", planted);
  return planted == 0 ? 0 : 1;
}
