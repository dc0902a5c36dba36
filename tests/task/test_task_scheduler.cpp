#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"

using namespace droidlet;
using task::StepStatus;
using task::TaskStatus;

TEST_CASE("scheduler transitions: waiting on init, running, finished", "[task][scheduler]") {
  Agent agent;
  bool open = false;
  int steps = 0;
  auto t = task::make_task("gate", [&](AgentContext&) { return ++steps == 2 ? StepStatus::kFinished : StepStatus::kRunning; });
  t->set_init_condition(task::make_condition([&](AgentContext&) { return open; }, "door open"));
  auto id = agent.tasks().add(agent.context(), std::move(t));
  agent.run(3);
  REQUIRE(agent.tasks().find(id)->status() == TaskStatus::kWaiting);
  REQUIRE(steps == 0);
  REQUIRE(agent.tasks().idle() == false);  // waiting counts as busy
  open = true;
  agent.run(2);
  REQUIRE(agent.tasks().find(id)->status() == TaskStatus::kFinished);
  REQUIRE(agent.tasks().find(id)->ended_step() == 4);
  REQUIRE(agent.tasks().idle());
}

TEST_CASE("stop and remove conditions finish a running task", "[task][scheduler]") {
  Agent agent;
  int n = 0;
  auto t = task::make_task("forever", [&](AgentContext&) { ++n; return StepStatus::kRunning; });
  t->set_stop_condition(task::make_condition([&](AgentContext& c) { return c.now() >= 0.5 - 1e-9; }, "time >= 0.5"));
  auto id = agent.tasks().add(agent.context(), std::move(t));
  agent.run(10);
  REQUIRE(agent.tasks().find(id)->status() == TaskStatus::kFinished);
  REQUIRE(n == 5);
}

TEST_CASE("pause_all and resume_all: paused tasks do not count as running", "[task][scheduler]") {
  Agent agent;
  int n = 0;
  auto id = agent.tasks().add(agent.context(), task::make_task("walk", [&](AgentContext&) {
    return ++n == 10 ? StepStatus::kFinished : StepStatus::kRunning;
  }));
  agent.run(3);
  REQUIRE(agent.tasks().pause_all(agent.context()) == 1);
  agent.run(5);
  REQUIRE(n == 3);
  REQUIRE(agent.tasks().idle());
  REQUIRE(agent.tasks().find(id)->status() == TaskStatus::kPaused);
  REQUIRE(agent.tasks().resume_all(agent.context()) == 1);
  agent.run(10);
  REQUIRE(agent.tasks().find(id)->status() == TaskStatus::kFinished);
  REQUIRE(n == 10);
}

TEST_CASE("a parent waits while its child runs, and higher priority runs first", "[task][scheduler]") {
  Agent agent;
  std::vector<std::string> order;
  class Parent : public task::Task {
   public:
    std::vector<std::string>& order;
    bool spawned = false;
    explicit Parent(std::vector<std::string>& o) : Task("parent"), order(o) {}

   protected:
    StepStatus on_step(AgentContext& ctx) override {
      order.push_back("parent");
      if (!spawned) {
        spawned = true;
        add_child(ctx, task::make_task("child", [this](AgentContext&) {
          order.push_back("child");
          return StepStatus::kFinished;
        }));
        return StepStatus::kRunning;
      }
      return StepStatus::kFinished;
    }
  };
  auto low = task::make_task("low", [&](AgentContext&) { order.push_back("low"); return StepStatus::kFinished; });
  auto high = std::make_shared<Parent>(order);
  high->set_priority(5);
  agent.tasks().add(agent.context(), std::move(low));
  agent.tasks().add(agent.context(), high);
  agent.run(3);
  REQUIRE(order == std::vector<std::string>{"parent", "low", "child", "parent"});
  REQUIRE(high->status() == TaskStatus::kFinished);
}

TEST_CASE("cancelling a parent cancels its children, listeners see every change", "[task][scheduler]") {
  Agent agent;
  std::vector<std::string> seen;
  agent.tasks().add_listener([&](AgentContext&, const task::Task& t) {
    seen.push_back(t.name() + ":" + task::to_string(t.status()));
  });
  auto parent = agent.tasks().add(agent.context(), task::make_task("p", [](AgentContext&) { return StepStatus::kRunning; }));
  auto child = agent.tasks().add(agent.context(), task::make_task("c", [](AgentContext&) { return StepStatus::kRunning; }), parent);
  agent.step();
  agent.tasks().cancel(agent.context(), parent);
  REQUIRE(agent.tasks().find(child)->status() == TaskStatus::kStopped);
  REQUIRE(agent.tasks().find(parent)->status() == TaskStatus::kStopped);
  REQUIRE(std::find(seen.begin(), seen.end(), "c:stopped") != seen.end());
  REQUIRE_THROWS_AS(agent.tasks().add(agent.context(), task::make_task("x", [](AgentContext&) { return StepStatus::kRunning; }), 999), LogicError);
}

TEST_CASE("a throwing condition fails only its task", "[task][scheduler]") {
  testing::CapturingLogSink quiet(LogLevel::kOff);
  Agent agent;
  auto t = task::make_task("t", [](AgentContext&) { return StepStatus::kRunning; });
  t->set_stop_condition(task::make_condition([](AgentContext&) -> bool { throw std::runtime_error("bad sensor"); }, "broken"));
  auto id = agent.tasks().add(agent.context(), std::move(t));
  int ok_steps = 0;
  agent.tasks().add(agent.context(), task::make_task("ok", [&](AgentContext&) { ++ok_steps; return StepStatus::kRunning; }));
  agent.run(2);
  REQUIRE(agent.tasks().find(id)->status() == TaskStatus::kFailed);
  REQUIRE_THAT(agent.tasks().find(id)->failure(), Catch::Contains("bad sensor"));
  REQUIRE(ok_steps == 2);
}

TEST_CASE("last_undoable and prune", "[task][scheduler]") {
  Agent agent;
  for (int i = 0; i < 5; ++i)
    agent.tasks().add(agent.context(), task::make_task("t", [](AgentContext&) { return StepStatus::kFinished; }));
  agent.step();
  REQUIRE(agent.tasks().last_undoable() == nullptr);
  agent.step();
  agent.tasks().prune(2);
  REQUIRE(agent.tasks().all().size() == 2);
}
