#include <catch2/catch.hpp>

#include "droidlet/dialogue/safety.hpp"

using namespace droidlet::dialogue;

TEST_CASE("phrases match as runs of normalised tokens, including multi-word ones", "[dialogue][safety]") {
  SafetyFilter f({"son of a bitch", "darn"});
  REQUIRE(f.find("You SON of a... bitch!") == "son of a bitch");
  REQUIRE(f.find("you son of a bitch") == "son of a bitch");
  REQUIRE(f.find("Darn it") == "darn");
  REQUIRE(f.is_safe("darning socks"));  // whole tokens only
  REQUIRE(f.is_safe("a son of a farmer"));
  REQUIRE(f.is_safe(""));
  SafetyFilter d(SafetyFilter::default_phrases());
  REQUIRE_FALSE(d.is_safe("build a fucking house"));
  REQUIRE_FALSE(d.is_safe("shut up"));
  REQUIRE(d.is_safe("build a red cube"));
  REQUIRE(normalise_tokens("Don't STOP!") == std::vector<std::string>{"dont", "stop"});
}
