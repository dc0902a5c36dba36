#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "droidlet/testing/manual_clock.hpp"

using namespace droidlet;

namespace {
// Every fake appends its phase to one shared log, so the loop order is observable.
struct Log {
  std::vector<std::string> lines;
};

class RecordingPerception : public perception::PerceptionModule {
 public:
  explicit RecordingPerception(Log& log) : PerceptionModule("rec"), log_(log) {}

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override {
    log_.lines.push_back("perceive " + std::to_string(ctx.step));
    perception::PerceptionOutput out;
    perception::ObjectPercept o;
    o.label = "x";
    out.objects.push_back(o);
    return out;
  }

 private:
  Log& log_;
};

class RecordingWriter : public perception::OutputWriter {
 public:
  explicit RecordingWriter(Log& log) : log_(log) {}

 protected:
  void on_commit(AgentContext& ctx, const perception::PerceptionOutput&) override {
    log_.lines.push_back("commit " + std::to_string(ctx.step()));
  }

 private:
  Log& log_;
};

class RecordingController : public Controller {
 public:
  explicit RecordingController(Log& log) : log_(log) {}
  std::vector<Chat> chats;

 protected:
  void on_step(AgentContext& ctx, std::vector<Chat> incoming) override {
    log_.lines.push_back("controller " + std::to_string(ctx.step()));
    for (auto& c : incoming) chats.push_back(c);
  }
  bool on_idle() const override { return true; }

 private:
  Log& log_;
};

class ThrowingPerception : public perception::PerceptionModule {
 public:
  ThrowingPerception() : PerceptionModule("bad_eyes") {}

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext&) override {
    throw std::runtime_error("lens cracked");
  }
};
}  // namespace

TEST_CASE("one step runs perceive, commit, controller, tasks in that order", "[core][agent]") {
  Log log;
  Agent agent;
  agent.add_perception(std::make_shared<RecordingPerception>(log));
  agent.set_perception_writer(std::make_shared<RecordingWriter>(log));
  agent.set_controller(std::make_shared<RecordingController>(log));
  agent.tasks().add(agent.context(), task::make_task("t", [&log](AgentContext& c) {
    log.lines.push_back("task " + std::to_string(c.step()));
    return task::StepStatus::kRunning;
  }));
  agent.run(2);
  REQUIRE(log.lines == std::vector<std::string>{"perceive 0", "commit 0", "controller 0", "task 0",
                                                "perceive 1", "commit 1", "controller 1", "task 1"});
  REQUIRE(agent.step_count() == 2);
  REQUIRE(agent.now() == Approx(0.2));
}

TEST_CASE("every queued chat reaches the controller in order, none dropped", "[core][agent]") {
  Log log;
  Agent agent;
  auto ctl = std::make_shared<RecordingController>(log);
  agent.set_controller(ctl);
  agent.push_chat(Chat{"alice", "one", 0, 0, std::nullopt});
  agent.push_chat(Chat{"bob", "two", 0, 0, std::nullopt});
  agent.push_chat(Chat{"alice", "three", 0, 0, std::nullopt});
  REQUIRE_FALSE(agent.idle());
  agent.step();
  REQUIRE(ctl->chats.size() == 3);
  REQUIRE(ctl->chats[0].text == "one");
  REQUIRE(ctl->chats[1].speaker == "bob");
  REQUIRE(ctl->chats[2].text == "three");
  agent.step();
  REQUIRE(ctl->chats.size() == 3);
}

TEST_CASE("a throwing task is marked failed and the next step still runs", "[core][agent]") {
  testing::CapturingLogSink sink(LogLevel::kError);
  Agent agent;
  int good_steps = 0;
  auto bad = agent.tasks().add(agent.context(), task::make_task("bad", [](AgentContext&) -> task::StepStatus {
    throw std::runtime_error("kaboom");
  }));
  agent.tasks().add(agent.context(), task::make_task("good", [&](AgentContext&) {
    return ++good_steps == 3 ? task::StepStatus::kFinished : task::StepStatus::kRunning;
  }));
  agent.run(4);
  REQUIRE(agent.tasks().find(bad)->status() == task::TaskStatus::kFailed);
  REQUIRE(agent.tasks().find(bad)->failure() == "kaboom");
  REQUIRE(good_steps == 3);
  REQUIRE(agent.errors().size() == 1);
  REQUIRE(agent.errors()[0].message == "kaboom");
  REQUIRE(sink.contains("kaboom"));
}

TEST_CASE("a throwing perception module is recorded and the loop goes on", "[core][agent]") {
  testing::CapturingLogSink sink(LogLevel::kOff);
  Log log;
  Agent agent;
  agent.add_perception(std::make_shared<ThrowingPerception>());
  agent.set_controller(std::make_shared<RecordingController>(log));
  agent.run(3);
  REQUIRE(agent.errors().size() == 1);  // the same failure again is counted, not stored again
  REQUIRE(agent.errors()[0].component == "bad_eyes");
  REQUIRE(agent.errors()[0].message == "lens cracked");
  REQUIRE(agent.errors()[0].count == 3);
  REQUIRE(agent.errors()[0].last_step == 2);
  REQUIRE(log.lines.size() == 3);  // the controller ran every step
}

TEST_CASE("a module failing every step is backed off and its errors stay bounded", "[core][agent]") {
  testing::CapturingLogSink sink(LogLevel::kOff);
  Agent agent;
  auto eyes = std::make_shared<ThrowingPerception>();
  agent.add_perception(eyes);
  agent.run(2000);
  REQUIRE(agent.errors().size() == 1);
  // 3 failures in a row, then skipped for 1, 2, 4 ... 256 steps: far fewer than 2000 calls.
  REQUIRE(agent.errors()[0].count < 30);
  REQUIRE(agent.errors()[0].count > 5);
}

TEST_CASE("errors are a bounded ring of distinct failures with long messages cut", "[core][agent]") {
  testing::CapturingLogSink sink(LogLevel::kOff);
  Agent agent;
  for (std::size_t i = 0; i < Agent::kMaxErrors + 10; ++i) agent.record_error("c" + std::to_string(i), "boom");
  REQUIRE(agent.errors().size() == Agent::kMaxErrors);
  REQUIRE(agent.errors_dropped() == 10);
  REQUIRE(agent.errors().front().component == "c10");
  agent.record_error("big", std::string(1 << 20, 'x'));
  REQUIRE(agent.errors().back().message.size() < Agent::kMaxErrorMessage + 16);
  // A different message from the same component is a new entry; the same one again is counted.
  agent.record_error("big", "other");
  agent.record_error("big", "other");
  REQUIRE(agent.errors().back().message == "other");
  REQUIRE(agent.errors().back().count == 2);
}

TEST_CASE("rethrow_errors turns recorded failures into exceptions for debugging", "[core][agent]") {
  Agent agent(AgentConfig{"dbg", 0, true});
  agent.add_perception(std::make_shared<ThrowingPerception>());
  REQUIRE_THROWS_WITH(agent.step(), Catch::Contains("lens cracked"));
}

TEST_CASE("observers see chats out and task status changes", "[core][agent]") {
  struct Collect : AgentObserver {
    std::vector<AgentEvent> events;
    void on_event(const AgentEvent& e) override { events.push_back(e); }
  };
  auto obs = std::make_shared<Collect>();
  Agent agent;
  auto mover = std::make_shared<testing::FakeMover>();
  agent.set_mover(mover);
  agent.add_observer(obs);
  agent.tasks().add(agent.context(), task::make_task("hi", [](AgentContext& c) {
    c.say("hello");
    return task::StepStatus::kFinished;
  }));
  agent.step();
  bool saw_chat = false, saw_finished = false;
  for (const auto& e : obs->events) {
    if (e.kind == EventKind::kChatOut && e.data["text"] == "hello") saw_chat = true;
    if (e.kind == EventKind::kTaskStatus && e.data["status"] == "finished") saw_finished = true;
  }
  REQUIRE(saw_chat);
  REQUIRE(saw_finished);
  REQUIRE(mover->said() == std::vector<std::string>{"hello"});
  REQUIRE(agent.said().at(0).speaker == "agent");
}

TEST_CASE("the injected clock drives agent time", "[core][agent][clock]") {
  Agent agent;
  auto clock = std::make_shared<testing::ManualClock>(10.0, 0.25);
  agent.set_clock(clock);
  agent.run(4);
  REQUIRE(agent.now() == Approx(11.0));
  clock->advance(5);
  REQUIRE(agent.now() == Approx(16.0));
}

TEST_CASE("missing parts are reported by name when a hook asks for them", "[core][agent]") {
  Agent agent;
  REQUIRE_THROWS_WITH(agent.context().memory(), Catch::Contains("no memory"));
  REQUIRE_THROWS_WITH(agent.context().mover(), Catch::Contains("no mover"));
}

TEST_CASE("services registered with provide() are found by type", "[core][agent]") {
  struct Weather {
    std::string today = "sunny";
  };
  Agent agent;
  REQUIRE(agent.context().service<Weather>() == nullptr);
  agent.provide(std::make_shared<Weather>());
  REQUIRE(agent.context().service<Weather>()->today == "sunny");
}

namespace {
// A body that logs its lifecycle and its observations into the shared log.
class LifecycleMover : public testing::FakeMover {
 public:
  LifecycleMover(std::string name, Log& log) : name_(std::move(name)), log_(log) {}

 protected:
  void on_activate(AgentContext&) override { log_.lines.push_back(name_ + " activate"); }
  void on_deactivate(AgentContext&) override { log_.lines.push_back(name_ + " deactivate"); }
  void on_shutdown() override { log_.lines.push_back(name_ + " shutdown"); }
  Observation on_observe(AgentContext& ctx) override {
    log_.lines.push_back(name_ + " observe " + std::to_string(ctx.step()));
    return FakeMover::on_observe(ctx);
  }

 private:
  std::string name_;
  Log& log_;
};
}  // namespace

TEST_CASE("the world steps at the start of every step, before the body observes", "[core][agent]") {
  Log log;
  Agent agent;
  agent.set_mover(std::make_shared<LifecycleMover>("body", log));
  agent.add_world_step("world", [&log] { log.lines.push_back("world"); });
  agent.add_world_step("weather", [] { throw std::runtime_error("storm"); });
  agent.run(2);
  CHECK(log.lines == std::vector<std::string>{"body activate", "world", "body observe 0", "world", "body observe 1"});
  // A failing world step is recorded like any hook, and the loop goes on.
  // The same failure twice is one entry, counted (the bounded error ring).
  REQUIRE(agent.errors().size() == 1);
  CHECK(agent.errors()[0].component == "weather");
  CHECK(agent.errors()[0].message == "storm");
  CHECK(agent.errors()[0].count == 2);
  CHECK_THROWS_AS(agent.add_world_step("none", {}), LogicError);
}

TEST_CASE("the agent activates a new body, deactivates the one it replaces, shuts down the last", "[core][agent]") {
  Log log;
  {
    Agent agent;
    auto first = std::make_shared<LifecycleMover>("first", log);
    agent.set_mover(first);
    agent.set_mover(first);  // the same body again: no churn
    agent.set_mover(std::make_shared<LifecycleMover>("second", log));
    agent.step();
  }
  CHECK(log.lines == std::vector<std::string>{"first activate", "first deactivate", "second activate",
                                              "second observe 0", "second shutdown"});
}
