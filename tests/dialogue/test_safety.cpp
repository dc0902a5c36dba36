#include <catch2/catch.hpp>

#include "droidlet/dialogue/safety.hpp"
#include "droidlet/dialogue/word_lists.hpp"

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

TEST_CASE("yes/no and greetings", "[dialogue][words]") {
  REQUIRE(classify_yes_no("yes") == YesNo::kYes);
  REQUIRE(classify_yes_no("Yep, go ahead") == YesNo::kYes);
  REQUIRE(classify_yes_no("go ahead") == YesNo::kYes);
  REQUIRE(classify_yes_no("no thanks") == YesNo::kNo);
  REQUIRE(classify_yes_no("don't") == YesNo::kNo);
  REQUIRE(classify_yes_no("the red one") == YesNo::kUnknown);
  REQUIRE(classify_yes_no("") == YesNo::kUnknown);
  REQUIRE(classify_greeting("hello") == Greeting::kHello);
  REQUIRE(classify_greeting("Hi there!") == Greeting::kHello);
  REQUIRE(classify_greeting("bye") == Greeting::kGoodbye);
  REQUIRE(classify_greeting("hello build a house") == Greeting::kNone);
}
