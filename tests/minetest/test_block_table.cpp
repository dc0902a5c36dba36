#include <catch2/catch.hpp>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/block_types.hpp"
#include "droidlet/minetest/block_table.hpp"
#include "droidlet/minetest/server.hpp"

using namespace droidlet;
using minetest::BlockTable;

namespace {
BlockTable mod_table() {
  auto file = minetest::default_mod_dir() / "blocks.json";
  INFO("the bridge mod's table is missing: " << file << " (set DROIDLET_MINETEST_MOD to the mod folder)");
  REQUIRE(std::filesystem::exists(file));
  return BlockTable::from_file(file);
}
}  // namespace

TEST_CASE("every block the agent can name has a node in the game, and back", "[minetest]") {
  BlockTable t = mod_table();
  std::vector<std::string> names;
  for (const auto& m : geometry::materials()) names.push_back(m);
  for (const auto& m : geometry::colourable_materials())
    for (const auto& c : geometry::colours()) names.push_back(c + " " + m);
  for (const auto& n : names) {
    if (!geometry::is_block(n)) continue;
    INFO(n);
    const std::string node = t.node_of(n);
    REQUIRE_FALSE(node.empty());
    REQUIRE(t.block_of(node) == n);
  }
  CHECK(t.node_of("red wool") == "wool:red");
  CHECK(t.node_of("grass") == "default:dirt_with_grass");
  CHECK(t.node_of("light blue wool") == "droidlet_bridge:light_blue_wool");  // minetest_game has no light blue wool
}

TEST_CASE("a node the table does not know keeps its game name", "[minetest]") {
  BlockTable t = mod_table();
  CHECK(t.block_of("default:apple") == "default:apple");
  CHECK(t.node_of("default:apple").empty());
  CHECK(t.block_of("air") == "air");
}

TEST_CASE("a table that maps a name twice or names no block is refused with the pair", "[minetest]") {
  CHECK_THROWS_WITH(BlockTable::from_pairs({{"red wool", "wool:red"}, {"blue wool", "wool:red"}}),
                    Catch::Contains("blocks[1]") && Catch::Contains("wool:red"));
  CHECK_THROWS_WITH(BlockTable::from_pairs({{"plaid wool", "wool:plaid"}}), Catch::Contains("blocks[0]") && Catch::Contains("plaid"));
  CHECK_THROWS_WITH(BlockTable::from_pairs({{"Red  Wool", "wool:red"}}), Catch::Contains("canonical"));
}
