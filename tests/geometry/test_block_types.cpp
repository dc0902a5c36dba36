#include <catch2/catch.hpp>

#include <set>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/block_types.hpp"

using namespace droidlet;
using namespace droidlet::geometry;

TEST_CASE("every required material and the 16 wool colours are blocks", "[sim][blocks]") {
  for (const char* m : {"air", "dirt", "grass", "stone", "cobblestone", "sand", "gravel", "wood", "planks", "glass",
                        "wool", "concrete", "brick", "gold", "iron", "diamond", "bedrock"})
    CHECK(is_block(m));
  REQUIRE(colours().size() == 16);
  for (const auto& c : colours()) CHECK(is_block(c + " wool"));
  CHECK(is_block("light blue wool"));
  CHECK(is_block("light gray concrete"));
}

TEST_CASE("block names are canonicalised: case, spaces, grey", "[sim][blocks]") {
  REQUIRE(canonical_block("  Red   WOOL ") == "red wool");
  REQUIRE(canonical_block("Light_Grey wool") == "light gray wool");
  REQUIRE(canonical_block("GOLD") == "gold");
  REQUIRE(normalise_block_name("A  b\tc") == "a b c");
}

TEST_CASE("invalid block names fail with a message saying what is wrong", "[sim][blocks]") {
  auto a = parse_block("purple dirt");
  REQUIRE_FALSE(a.ok());
  REQUIRE_THAT(a.error().message, Catch::Contains("dirt has no colours"));
  auto b = parse_block("red unobtainium");
  REQUIRE_THAT(b.error().message, Catch::Contains("'unobtainium' is not a material"));
  auto c = parse_block("sparkly wool");
  REQUIRE_THAT(c.error().message, Catch::Contains("'sparkly' is not a colour"));
  REQUIRE_THAT(parse_block("  ").error().message, Catch::Contains("empty block name"));
  REQUIRE_THROWS_WITH(block_id("mud"), Catch::Contains("'mud' is not a material"));
}

TEST_CASE("block ids are compact, distinct and round-trip to names", "[sim][blocks]") {
  REQUIRE(block_id("air") == kAirId);
  std::set<BlockId> ids;
  for (const auto& m : materials()) {
    ids.insert(block_id(m));
    REQUIRE(block_name(block_id(m)) == m);
  }
  for (const auto& c : colours()) {
    const BlockId id = block_id(c + " wool");
    REQUIRE(ids.insert(id).second);
    REQUIRE(block_name(id) == c + " wool");
    REQUIRE(material_of(id) == "wool");
  }
  REQUIRE(block_id_count() < 65536);
  REQUIRE(block_id_count() > *ids.rbegin());
  REQUIRE_THROWS_AS(block_name(static_cast<BlockId>(block_id("dirt") + 1)), LogicError);
}

TEST_CASE("colour of a block: its own colour, else the material's", "[sim][blocks]") {
  REQUIRE(colour_of("red wool") == "red");
  REQUIRE(colour_of("light blue concrete") == "light blue");
  REQUIRE(colour_of("gold") == "yellow");
  REQUIRE(colour_of("grass") == "green");
  REQUIRE(colour_of("air").empty());
  REQUIRE(colour_of("not a block").empty());
}

TEST_CASE("blocks matching a colour start with its wool", "[sim][blocks]") {
  auto red = blocks_of_colour("Red");
  REQUIRE(red.front() == "red wool");
  REQUIRE(std::find(red.begin(), red.end(), "red concrete") != red.end());
  REQUIRE(std::find(red.begin(), red.end(), "brick") != red.end());
  auto yellow = blocks_of_colour("yellow");
  REQUIRE(std::find(yellow.begin(), yellow.end(), "gold") != yellow.end());
  REQUIRE(blocks_of_colour("plaid").empty());
  REQUIRE(is_colour("light grey"));
  REQUIRE_FALSE(is_colour("wool"));
}

TEST_CASE("bedrock is unbreakable, other blocks are not", "[sim][blocks]") {
  REQUIRE(is_unbreakable(block_id("bedrock")));
  REQUIRE_FALSE(is_unbreakable(block_id("stone")));
  REQUIRE_FALSE(is_unbreakable(block_id("black wool")));
}
