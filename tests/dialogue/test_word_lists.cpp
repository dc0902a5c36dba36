#include <catch2/catch.hpp>

#include "droidlet/dialogue/word_lists.hpp"

using namespace droidlet::dialogue;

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
