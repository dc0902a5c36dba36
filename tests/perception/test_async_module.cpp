#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/core/agent.hpp"
#include "droidlet/perception/async_module.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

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
