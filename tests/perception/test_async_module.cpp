#include <catch2/catch.hpp>

#include <chrono>
#include <future>
#include <thread>

#include <cmath>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/perception/async_module.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "frames.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using namespace test_support;

namespace {
// Burns a fixed amount of arithmetic per frame, so each computation has CPU time to measure.
class Busy : public PerceptionModule {
 public:
  Busy() : PerceptionModule("busy") {}
  double sink = 0;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext&) override {
    double s = 0;
    for (int i = 1; i < 2'000'000; ++i) s += std::sqrt(static_cast<double>(i));
    sink += s;
    return {};
  }
};
}  // namespace

TEST_CASE("the async wrapper reports wall and worker CPU time per computation") {
  AsyncModule async("async busy", std::make_unique<Busy>(), 1, 0);
  CHECK(async.stats().completed == 0);
  Observation o;
  for (int i = 0; i < 3; ++i) {
    o.frame_id = i + 1;
    REQUIRE(async.submit(o));
    async.wait_idle();
    auto r = async.poll();
    REQUIRE(r);
    CHECK(r->cpu_seconds > 0);
    CHECK(r->cpu_seconds <= r->seconds + 1e-3);  // one thread cannot use more CPU than wall time
  }
  AsyncStats s = async.stats();
  CHECK(s.completed == 3);
  CHECK(s.cpu_seconds > 0);
  CHECK(s.cpu_seconds <= s.wall_seconds + 3e-3);
}

TEST_CASE("the async wrapper submits only on its due steps") {
  auto async = std::make_shared<AsyncModule>("async every 3", std::make_unique<Busy>(), 3);
  Agent agent;
  agent.set_mover(std::make_shared<testing::FakeMover>(test_support::no_args(), testing::FakeMover::Config{}));
  agent.add_perception(async);
  for (int i = 0; i < 9; ++i) {
    agent.step();
    async->wait_idle();  // every submitted frame finishes before the next step
  }
  CHECK(async->runs() == 3);       // steps 0, 3 and 6
  CHECK(async->completed() == 3);
  CHECK_THROWS_WITH(AsyncModule("bad", std::make_unique<Busy>(), 0), Catch::Contains("every"));
  CHECK_THROWS_WITH(AsyncModule("bad", std::make_unique<Busy>(), 1, 20), Catch::Contains("nice"));
}

namespace {
// Blocks until released, then labels its one object with the frame id it saw.
class GatedModule : public PerceptionModule {
 public:
  explicit GatedModule(std::shared_future<void> gate) : PerceptionModule("gated"), gate_(std::move(gate)) {}

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override {
    gate_.wait();
    PerceptionOutput out;
    ObjectPercept o;
    o.label = "frame " + std::to_string(ctx.observation.frame_id);
    out.objects.push_back(o);
    return out;
  }

 private:
  std::shared_future<void> gate_;
};
}  // namespace

TEST_CASE("the async wrapper computes on a worker and hands results back by frame id") {
  std::promise<void> release;
  AsyncModule async("async", std::make_unique<GatedModule>(release.get_future().share()));
  Observation a, b;
  a.frame_id = 10;
  b.frame_id = 11;
  auto first = async.perceive({a});  // submits frame 10, nothing ready yet
  REQUIRE(first.ok());
  CHECK(first.value().objects.empty());
  CHECK(async.busy());
  CHECK_FALSE(async.submit(b));  // one frame in flight at a time
  release.set_value();
  async.wait_idle();
  CHECK(async.completed() == 1);
  auto second = async.perceive({b});
  REQUIRE(second.ok());
  REQUIRE(second.value().objects.size() == 1);
  CHECK(second.value().objects[0].label == "frame 10");
  CHECK(second.value().frame_id == 10);
  async.wait_idle();
  auto r = async.poll();
  REQUIRE(r);
  CHECK(r->frame_id == 11);
}

namespace {
// A user's module, unknown to the library: it labels one object with its own instance name.
class Tagger : public PerceptionModule {
 public:
  struct Config {
    std::string label = "tagged";
    void load(ConfigReader& r) { r.get("label", label); }
  };
  Tagger(const ComponentArgs& args, Config config) : PerceptionModule(args.name), label_(std::move(config.label)) {}

 protected:
  PerceptionOutput on_perceive(const PerceptionContext&) override {
    PerceptionOutput out;
    ObjectPercept o;
    o.label = label_;
    out.objects.push_back(o);
    return out;
  }

 private:
  std::string label_;
};

// The label the async module's inner module gives the first frame.
std::string first_label(Agent& agent) {
  auto* async = dynamic_cast<AsyncModule*>(agent.perception().at(0).get());
  REQUIRE(async);
  Observation o;
  o.frame_id = 1;
  REQUIRE(async->submit(o));
  async->wait_idle();
  auto r = async->poll();
  REQUIRE(r);
  REQUIRE(r->output.ok());
  REQUIRE(r->output.value().objects.size() == 1);
  return r->output.value().objects[0].label;
}
}  // namespace

TEST_CASE("perception/async wraps a user's module from the agent's own registry") {
  auto registry = ComponentRegistry::with_builtins();
  perception::register_components(registry);  // the perception component's types
  registry.of<PerceptionModule>().add<Tagger>("user/tagger", "labels everything");
  auto agent = Agent::from_json(registry, nlohmann::json::parse(R"({
    "perception": [{"type": "perception/async", "name": "slow",
                    "config": {"inner": {"type": "user/tagger", "config": {"label": "mine"}}}}]})"));
  CHECK(first_label(*agent) == "mine");
  // Without the user's type the same config names what is missing, with the JSON path.
  auto plain = ComponentRegistry::with_builtins();
  perception::register_components(plain);
  CHECK_THROWS_WITH(Agent::from_json(plain, nlohmann::json::parse(R"({
    "perception": [{"type": "perception/async", "config": {"inner": {"type": "user/tagger"}}}]})")),
                    Catch::Contains("perception[0].config.inner.type") && Catch::Contains("user/tagger"));
}

TEST_CASE("substitutions reach the module a wrapper builds inside") {
  auto registry = ComponentRegistry::with_builtins();
  perception::register_components(registry);  // the perception component's types
  registry.of<PerceptionModule>().add<Tagger>("user/tagger", "labels everything");
  // The inner type has no model on this machine: the substitution swaps it, as for a top-level part.
  auto agent = Agent::from_json(registry, nlohmann::json::parse(R"({
    "perception": [{"type": "perception/async", "config": {"inner": {"type": "locobot/learned_detector"}}}],
    "substitutions": {"locobot/learned_*": "user/tagger"}})"));
  CHECK(first_label(*agent) == "tagged");
  // Built by hand without a registry, a wrapper says what it needs instead of using a global one.
  ComponentArgs bare;
  bare.type = "perception/async";
  CHECK_THROWS_WITH(registry.of<PerceptionModule>().create("perception/async", bare,
                                                           {{"inner", {{"type", "user/tagger"}}}}, "perception[0]"),
                    Catch::Contains("ComponentArgs::registry is not set"));
}

namespace {
// Reports the frame it saw as an object label, after a delay that varies frame to frame (so
// that without lockstep the results would depend on timing).
class Slow : public PerceptionModule {
 public:
  Slow() : PerceptionModule("slow") {}

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(2 + 7 * (ctx.observation.frame_id % 3)));
    PerceptionOutput out;
    ObjectPercept o;
    o.label = std::to_string(ctx.observation.frame_id);
    out.objects.push_back(o);
    return out;
  }
};

PerceptionOutput perceive_frame(AsyncModule& m, std::uint64_t frame) {
  Observation o;
  o.frame_id = frame;
  auto r = m.perceive(PerceptionContext{o, nullptr, 0, frame});
  REQUIRE(r.ok());
  return r.value();
}
}  // namespace

TEST_CASE("lockstep: every frame's result arrives exactly one step later, settle_next answers a step from its own frame") {
  AsyncModule m("async slow", std::make_unique<Slow>(), 1, 0);
  m.set_lockstep(true);
  CHECK(m.lockstep());
  CHECK(perceive_frame(m, 1).objects.empty());  // nothing computed before the first frame
  for (std::uint64_t f = 2; f <= 8; ++f) {
    const auto out = perceive_frame(m, f);
    REQUIRE(out.objects.size() == 1);
    CHECK(out.frame_id == f - 1);
    CHECK(out.objects[0].label == std::to_string(f - 1));
  }
  // An event is about to fire: this step computes frame 9 itself (frame 8's result is superseded).
  m.settle_next();
  auto settled = perceive_frame(m, 9);
  REQUIRE(settled.objects.size() == 1);
  CHECK(settled.frame_id == 9);
  CHECK(perceive_frame(m, 10).objects.empty());  // nothing was in flight after the settled step
  CHECK(perceive_frame(m, 11).frame_id == 10);
  const auto s = m.stats();
  CHECK(s.delivered == 10);  // frames 1..10 (frame 8 computed, then dropped when frame 9 settled)
  CHECK(s.max_latency_seconds >= 0.002);
}

TEST_CASE("without lockstep the newest frame wins: frames arriving while the worker computes are not queued") {
  AsyncModule m("async slow", std::make_unique<Slow>(), 1, 0);
  std::uint64_t results = 0;
  for (std::uint64_t f = 1; f <= 40; ++f) {
    if (!perceive_frame(m, f).objects.empty()) ++results;
  }
  m.wait_idle();
  // 40 steps without waiting: the worker computed fewer frames than it was offered.
  CHECK(m.completed() < 40);
  CHECK(results <= m.completed());
}
