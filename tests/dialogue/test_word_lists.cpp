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

TEST_CASE("instructions are told from questions and statements by their form",
          "[dialogue][words]") {
  for (const char* s :
       {"destroy the wall", "Raze the tower", "please build a house", "bot, pull down that fence",
        "hey robot, wander over to the door", "could you dig a hole?", "I'd love a bridge here",
        "I want you to fill the pit", "let's dance", "do a dance", "go and fetch the ball"}) {
    INFO(s);
    REQUIRE(looks_like_instruction(s));
  }
  for (const char* s :
       {"the weather is good", "is it red?", "what is that", "thanks", "lol", "that is a tree",
        "I like it", "do you see the cube?", "", "42", "where are you going"}) {
    INFO(s);
    REQUIRE_FALSE(looks_like_instruction(s));
  }
}
