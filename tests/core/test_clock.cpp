#include <catch2/catch.hpp>

#include "droidlet/core/clock.hpp"
#include "droidlet/testing/manual_clock.hpp"

using namespace droidlet;

TEST_CASE("the simulated clock advances dt per step", "[core][clock]") {
  SimulatedClock c(0.1);
  REQUIRE(c.now() == 0.0);
  for (int i = 0; i < 10; ++i) c.on_step();
  REQUIRE(c.now() == Approx(1.0));
  REQUIRE(c.dt() == 0.1);
}

TEST_CASE("the manual clock moves only when told", "[core][clock]") {
  testing::ManualClock c(5.0);
  c.on_step();
  REQUIRE(c.now() == 5.0);
  c.advance(1.5);
  REQUIRE(c.now() == 6.5);
  c.set(0);
  REQUIRE(c.now() == 0.0);
}

TEST_CASE("the steady clock never goes backwards", "[core][clock]") {
  SteadyClock c;
  double a = c.now();
  double b = c.now();
  REQUIRE(b >= a);
  REQUIRE(a >= 0.0);
}
