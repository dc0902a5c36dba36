// A user's program: links the installed droidlet, runs an agent with a task on the fake body.
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/testing/fake_mover.hpp>

int main() {
  droidlet::Agent agent;
  agent.set_mover(std::make_shared<droidlet::testing::FakeMover>());
  int n = 0;
  agent.tasks().add(agent.context(),
                    droidlet::task::make_task("count", [&n](droidlet::AgentContext&) {
                      return ++n == 3 ? droidlet::task::StepStatus::kFinished
                                      : droidlet::task::StepStatus::kRunning;
                    }));
  agent.run(5);
  bool ok = n == 3 && agent.idle();
  std::printf("%s (droidlet %s, %d steps of the task)\n", ok ? "consumer ok" : "consumer FAILED",
              droidlet::kVersion, n);
  return ok ? 0 : 1;
}
