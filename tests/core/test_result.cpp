#include <catch2/catch.hpp>

#include "droidlet/core/result.hpp"

using namespace droidlet;

TEST_CASE("Result holds a value or an expected failure", "[core][result]") {
  Result<int> good = 3;
  REQUIRE(good.ok());
  REQUIRE(*good == 3);
  Result<int> bad = fail(ErrorCode::kNotFound, "no chair");
  REQUIRE_FALSE(bad);
  REQUIRE(bad.error().code == ErrorCode::kNotFound);
  REQUIRE(bad.value_or(7) == 7);
  REQUIRE_THROWS_WITH(bad.value(), Catch::Contains("no chair"));
  REQUIRE_THROWS_AS(good.error(), LogicError);
  Result<void> v = ok();
  REQUIRE(v.ok());
  Result<void> w = fail(ErrorCode::kOutOfReach, "too far");
  REQUIRE(w.error().message == "too far");
  REQUIRE(std::string(to_string(ErrorCode::kAmbiguous)) == "ambiguous");
}
