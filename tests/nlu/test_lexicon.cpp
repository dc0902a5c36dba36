// WordNet as the rule parser reads it (src/nlu/lexicon.hpp): verb classes through hypernym chains,
// base forms, noun classes, and a clear error when the dictionary is missing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "droidlet/core/error.hpp"
#include "nlu/lexicon.hpp"

using droidlet::nlu::detail::Lexicon;
using droidlet::nlu::detail::NounClass;

TEST_CASE("lexicon: verbs reach their action class through WordNet's hypernyms", "[nlu][lexicon]") {
  Lexicon lex;
  CHECK(lex.verb_action("wander").value_or("") == "MOVE");      // wander → travel
  CHECK(lex.verb_action("stroll").value_or("") == "MOVE");      // stroll → walk → travel
  CHECK(lex.verb_action("raze").value_or("") == "DESTROY");     // raze → destroy
  CHECK(lex.verb_action("pull_down").value_or("") == "DESTROY");
  CHECK(lex.verb_action("erect").value_or("") == "");           // used as an adjective as much as a verb
  CHECK(lex.verb_action("assemble").value_or("") == "BUILD");   // assemble → construct, build
  CHECK(lex.verb_action("burrow").value_or("") == "DIG");
  CHECK(lex.verb_action("glance").value_or("") == "LOOK");
  CHECK(lex.verb_action("seek").value_or("") == "SCOUT");
  CHECK(lex.verb_action("retrieve").value_or("") == "GET");
  CHECK(lex.verb_action("cease").value_or("") == "STOP");
  // the nearest anchor wins: following is a kind of travelling, but FOLLOW
  CHECK(lex.verb_action("follow").value_or("") == "FOLLOW");
  // words used more as another part of speech start no command
  CHECK_FALSE(lex.verb_action("well"));
  CHECK_FALSE(lex.verb_action("course"));
  CHECK_FALSE(lex.verb_action("tell"));
  CHECK_FALSE(lex.verb_action("xyzzy"));
}

TEST_CASE("lexicon: base forms and noun classes", "[nlu][lexicon]") {
  Lexicon lex;
  CHECK(lex.verb_base("built") == "build");
  CHECK(lex.verb_base("coming") == "come");
  CHECK(lex.verb_base("stopped") == "stop");
  CHECK(lex.verb_base("xyzzy") == "xyzzy");
  CHECK(lex.noun_is("crimson", NounClass::kColour));
  CHECK(lex.noun_is("wolf", NounClass::kAnimal));
  CHECK(lex.noun_is("house", NounClass::kStructure));
  CHECK_FALSE(lex.noun_is("wolf", NounClass::kColour));
  CHECK(lex.is_noun("remote"));
  CHECK_FALSE(lex.is_noun("clifford"));
}

TEST_CASE("lexicon: a verb before its object, and what can be seen", "[nlu][lexicon]") {
  Lexicon lex;
  // "shadow" is used more as a noun: no command on its own, a verb right before its object
  CHECK_FALSE(lex.verb_action("shadow"));
  CHECK(lex.verb_action_before_object("shadow").value_or("") == "FOLLOW");
  // the guard against adjectives holds there too ("level", "clean" are adjectives first)
  CHECK_FALSE(lex.verb_action_before_object("clean"));
  CHECK_FALSE(lex.verb_action_before_object("level"));
  // physical entities that are no process
  CHECK(lex.can_be_object("cube"));
  CHECK(lex.can_be_object("cows"));
  CHECK(lex.can_be_object("pond"));
  CHECK_FALSE(lex.can_be_object("weather"));
  CHECK_FALSE(lex.can_be_object("problem"));
  CHECK_FALSE(lex.can_be_object("xyzzy"));
}

TEST_CASE("lexicon: a missing dictionary is an error naming the package", "[nlu][lexicon]") {
  try {
    Lexicon lex("/nonexistent-wordnet-dir");
    FAIL("no error");
  } catch (const droidlet::NotFoundError& e) {
    CHECK_THAT(e.what(), Catch::Contains("wordnet-base"));
  }
}

TEST_CASE("lexicon: the words of a class, read down WordNet's hyponyms", "[nlu][lexicon]") {
  Lexicon lex;
  auto destroy = lex.verbs_for("DESTROY");
  auto move = lex.verbs_for("MOVE");
  REQUIRE(destroy.size() > 20);
  REQUIRE(move.size() > 100);
  CHECK(std::is_sorted(move.begin(), move.end()));
  CHECK(std::count(destroy.begin(), destroy.end(), "raze"));
  CHECK(std::count(move.begin(), move.end(), "stroll"));
  CHECK(std::count(move.begin(), move.end(), "follow") == 0);  // FOLLOW, the nearer anchor
  for (const auto& v : destroy) {  // each one reads back as the class it was listed under
    std::string key = v;
    std::replace(key.begin(), key.end(), ' ', '_');
    CHECK(lex.verb_action(key).value_or("") == "DESTROY");
  }
  CHECK(lex.verbs_for("NO_SUCH_ACTION").empty());
  auto colours = lex.nouns_of(NounClass::kColour, 2, 400);
  REQUIRE(colours.size() > 20);
  CHECK(std::count(colours.begin(), colours.end(), "crimson"));
  for (const auto& c : colours) CHECK(lex.noun_is(c, NounClass::kColour));
  CHECK(lex.nouns_of(NounClass::kFurniture, 2, 5).size() == 5);
}
