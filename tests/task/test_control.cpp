#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/task/conditions.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/task/task_scheduler.hpp"

using namespace droidlet;
using namespace droidlet::task;

namespace {
std::shared_ptr<Task> counted(std::string name, std::vector<std::string>& log, int steps) {
  auto left = std::make_shared<int>(steps);
  return make_task(name, [name, &log, left](AgentContext&) {
    log.push_back(name);
    return --*left == 0 ? StepStatus::kFinished : StepStatus::kRunning;
  });
}
}  // namespace

TEST_CASE("a sequence runs its parts in order", "[task][control]") {
  Agent agent;
  std::vector<std::string> log;
  auto seq = std::make_shared<Sequence>(std::vector<std::shared_ptr<Task>>{counted("a", log, 2), counted("b", log, 1)});
  REQUIRE(seq->name() == "a");
  agent.tasks().add(agent.context(), seq);
  agent.run_until([](const Agent& a) { return a.idle(); }, 20);
  REQUIRE(log == std::vector<std::string>{"a", "a", "b"});
  REQUIRE(seq->status() == TaskStatus::kFinished);
}

TEST_CASE("a failing part fails the sequence and the rest never runs", "[task][control]") {
  Agent agent;
  std::vector<std::string> log;
  std::shared_ptr<Task> bad = make_task("bad", [](AgentContext&) { return StepStatus::kFailed; });
  auto seq = std::make_shared<Sequence>(std::vector<std::shared_ptr<Task>>{bad, counted("b", log, 1)}, "seq");
  agent.tasks().add(agent.context(), seq);
  agent.run(10);
  REQUIRE(seq->status() == TaskStatus::kFailed);
  REQUIRE_THAT(seq->failure(), Catch::Contains("bad"));
  REQUIRE(log.empty());
}

TEST_CASE("repeat N times and repeat until a time condition", "[task][control]") {
  Agent agent;
  std::vector<std::string> log;
  auto rep = std::make_shared<Repeat>("dance", [&](AgentContext&, int i) { return counted("hop" + std::to_string(i), log, 1); }, 3);
  agent.tasks().add(agent.context(), rep);
  agent.run_until([](const Agent& a) { return a.idle(); }, 50);
  REQUIRE(log == std::vector<std::string>{"hop0", "hop1", "hop2"});
  REQUIRE(rep->iterations() == 3);
  REQUIRE(rep->run_count() == 1);

  Agent agent2;  // dt 0.1
  int hops = 0;
  auto forever = std::make_shared<Repeat>("follow", [&](AgentContext&, int) {
    return make_task("step", [&](AgentContext&) { ++hops; return StepStatus::kFinished; });
  }, -1);
  forever->set_stop_condition(time_condition(1.0));
  agent2.tasks().add(agent2.context(), forever);
  agent2.run_until([](const Agent& a) { return a.idle(); }, 100);
  REQUIRE(forever->status() == TaskStatus::kFinished);
  REQUIRE(agent2.now() == Approx(1.1).margin(0.11));
  REQUIRE(hops >= 4);
}

TEST_CASE("an undoable sequence undoes its parts in reverse", "[task][control]") {
  struct U : Task {
    std::vector<std::string>& log;
    U(std::string n, std::vector<std::string>& l) : Task(std::move(n)), log(l) {}
    bool can_undo() const override { return true; }
    StepStatus on_step(AgentContext&) override { return StepStatus::kFinished; }
    Result<void> on_undo(AgentContext&) override { log.push_back("undo " + name()); return ok(); }
  };
  Agent agent;
  std::vector<std::string> log;
  auto seq = std::make_shared<Sequence>(std::vector<std::shared_ptr<Task>>{std::make_shared<U>("a", log), std::make_shared<U>("b", log)});
  agent.tasks().add(agent.context(), seq);
  agent.run(10);
  REQUIRE(agent.tasks().last_undoable() == seq.get());
  REQUIRE(seq->undo(agent.context()).ok());
  REQUIRE(log == std::vector<std::string>{"undo b", "undo a"});
}
