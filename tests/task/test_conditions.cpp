#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/task/conditions.hpp"
#include "droidlet/task/task.hpp"

using namespace droidlet;
using namespace droidlet::task;

TEST_CASE("condition combinators and comparisons", "[task][conditions]") {
  Agent agent;
  auto& ctx = agent.context();
  auto yes = always(), no = never();
  REQUIRE(all_of({yes, yes})->check(ctx));
  REQUIRE_FALSE(all_of({yes, no})->check(ctx));
  REQUIRE(any_of({no, yes})->check(ctx));
  REQUIRE_FALSE(any_of({})->check(ctx));
  REQUIRE(negate(no)->check(ctx));
  REQUIRE(parse_comparison("LESS_THAN_EQUAL") == Comparison::kLessEqual);
  REQUIRE_THROWS_WITH(parse_comparison("BIGGER"), Catch::Contains("unknown comparison_type \"BIGGER\""));
  REQUIRE(compare(2, Comparison::kGreater, 1));
  REQUIRE(compare(1.0, Comparison::kEqual, 1.05, 0.1));
  auto t = make_task("x", [](AgentContext&) { return StepStatus::kFinished; });
  auto rc = run_count_condition(*t, Comparison::kEqual, 1);
  REQUIRE_FALSE(rc->check(ctx));
  t->step(ctx);
  REQUIRE(rc->check(ctx));
  REQUIRE(time_condition(5)->describe() == "time >= 5 s");
  REQUIRE_THROWS(time_condition(-1));
}
