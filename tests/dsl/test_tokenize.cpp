#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "droidlet/dsl/tokenize.hpp"

using droidlet::dsl::lemmatize;
using droidlet::dsl::preprocess;
using droidlet::dsl::tokenize;

using Tokens = std::vector<std::string>;

TEST_CASE("digits are split from brackets, commas, colons and x") {
  CHECK(droidlet::dsl::insert_spaces("4x4") == "4 x 4");
  CHECK(preprocess("build a 4x4x4 cube") == "build a 4 x 4 x 4 cube");
  CHECK(preprocess("go to (1,2)") == "go to ( 1 , 2 )");
  CHECK(preprocess("move to [3,-4, 5]") == "move to [ 3 , -4 , 5 ]");
  CHECK(preprocess("at 10:30") == "at 10 : 30");
  CHECK(preprocess("the box2") == "the box 2");
}

TEST_CASE("contractions split the way spaCy splits them") {
  CHECK(tokenize("let's go") == Tokens{"let", "'s", "go"});
  CHECK(tokenize("don't move") == Tokens{"do", "n't", "move"});
  CHECK(tokenize("I can't see") == Tokens{"I", "ca", "n't", "see"});
  CHECK(tokenize("I'm here") == Tokens{"I", "'m", "here"});
  CHECK(tokenize("won't you") == Tokens{"wo", "n't", "you"});
  CHECK(tokenize("you're great, we'll see") == Tokens{"you", "'re", "great", ",", "we", "'ll", "see"});
  CHECK(tokenize("Don't") == Tokens{"Do", "n't"});
  CHECK(tokenize("dont") == Tokens{"do", "nt"});
  CHECK(tokenize("cannot") == Tokens{"can", "not"});
  CHECK(tokenize("the cow's head") == Tokens{"the", "cow", "'s", "head"});
  CHECK(tokenize("don\xE2\x80\x99t") == Tokens{"do", "n\xE2\x80\x99t"});
}

TEST_CASE("punctuation is split off but kept inside abbreviations and numbers") {
  CHECK(tokenize("go to the chair.") == Tokens{"go", "to", "the", "chair", "."});
  CHECK(tokenize("hello!!") == Tokens{"hello", "!", "!"});
  CHECK(tokenize("what?") == Tokens{"what", "?"});
  CHECK(tokenize("wait...") == Tokens{"wait", "..."});
  CHECK(tokenize("\"build\" it") == Tokens{"\"", "build", "\"", "it"});
  CHECK(tokenize("e.g. a cube") == Tokens{"e.g.", "a", "cube"});
  CHECK(tokenize("3.5 blocks") == Tokens{"3.5", "blocks"});
  CHECK(tokenize("a well-known house") == Tokens{"a", "well", "-", "known", "house"});
  CHECK(tokenize("and/or") == Tokens{"and", "/", "or"});
  CHECK(tokenize("5m away") == Tokens{"5", "m", "away"});
  CHECK(tokenize("50%") == Tokens{"50", "%"});
  CHECK(tokenize("$5") == Tokens{"$", "5"});
  CHECK(tokenize("go 3-4 steps") == Tokens{"go", "3", "-", "4", "steps"});
  CHECK(tokenize("move -5") == Tokens{"move", "-5"});
}

TEST_CASE("case is kept and whitespace collapses") {
  CHECK(preprocess("  Build   a\tRED\ncube  ") == "Build a RED cube");
  CHECK(tokenize("").empty());
  CHECK(tokenize("   \t\n").empty());
}

TEST_CASE("odd input never crashes and keeps every byte") {
  // emoji split off as their own tokens
  CHECK(tokenize("jump \xF0\x9F\x98\x80!") == Tokens{"jump", "\xF0\x9F\x98\x80", "!"});
  CHECK(tokenize("hi\xF0\x9F\x98\x80") == Tokens{"hi", "\xF0\x9F\x98\x80"});
  // invalid UTF-8 bytes behave like letters
  const std::string bad = "go \xFF\xFE to \xC3 the \x80x";
  const auto tokens = tokenize(bad);
  CHECK(tokens == Tokens{"go", "\xFF\xFE", "to", "\xC3", "the", "\x80x"});
  CHECK(tokenize("?!.,;") == Tokens{"?", "!", ".", ",", ";"});
  CHECK(tokenize("...") == Tokens{"..."});
  std::string big;
  for (int i = 0; i < 1000; ++i) big += "go left.. ";
  CHECK(big.size() == 10000);
  const auto many = tokenize(big);
  CHECK(many.size() == 3000);
  CHECK(many[2] == "..");
  // non-space characters all survive tokenisation
  std::string joined;
  for (const auto& t : tokenize("(a)[b]{c}\"d\"'e'")) joined += t;
  CHECK(joined == "(a)[b]{c}\"d\"'e'");
}

TEST_CASE("lemmatize turns plurals and known verb forms into base forms") {
  CHECK(lemmatize("cubes") == "cube");
  CHECK(lemmatize("Houses") == "house");
  CHECK(lemmatize("boxes") == "box");
  CHECK(lemmatize("bushes") == "bush");
  CHECK(lemmatize("bunnies") == "bunny");
  CHECK(lemmatize("wolves") == "wolf");
  CHECK(lemmatize("built") == "build");
  CHECK(lemmatize("building") == "building");
  CHECK(lemmatize("dancing") == "dance");
  CHECK(lemmatize("stopped") == "stop");
  CHECK(lemmatize("copied") == "copy");
  CHECK(lemmatize("is") == "be");
  CHECK(lemmatize("it") == "it");
  CHECK(lemmatize("this") == "this");
  CHECK(lemmatize("glass") == "glass");
  CHECK(lemmatize("red") == "red");
  CHECK(lemmatize("3") == "3");
  CHECK(lemmatize("") == "");
  CHECK(lemmatize("\xFF\xFEs") == "\xFF\xFEs");
}
