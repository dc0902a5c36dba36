// Tutorial 1: the smallest agent. A fake body from droidlet::testing, no memory, no parser:
// just the loop (perceive → controller → tasks → clock) running a few steps.
#include <droidlet/droidlet.hpp>
#include <droidlet/testing/fake_mover.hpp>

#include <cstdio>

int main() {
  droidlet::Agent agent(droidlet::AgentConfig{"hello"});
  agent.set_mover(std::make_shared<droidlet::testing::FakeMover>());
  agent.run(3);
  std::printf("hello agent: %llu steps, %.1f s of simulated time, idle=%s\n",
              static_cast<unsigned long long>(agent.step_count()), agent.now(),
              agent.idle() ? "yes" : "no");
  return agent.step_count() == 3 ? 0 : 1;
}
