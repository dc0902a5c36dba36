#pragma once
/// @file Our block names ("red wool") and the game's node names ("wool:red"), both ways, read
/// from the bridge mod's table (minetest/mods/droidlet_bridge/blocks.json) or from the mapping the
/// running mod reports. A node in neither column keeps its game name: an unknown block type that
/// the agent still sees, never a dropped one.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace droidlet::minetest {

/// The two-way name table.
class BlockTable {
 public:
  /// An empty table (only air maps).
  BlockTable();
  /// From pairs of (our block name, node name); throws ConfigError naming the pair that is not a
  /// valid block or maps a name twice.
  static BlockTable from_pairs(const std::vector<std::pair<std::string, std::string>>& pairs,
                               const std::string& path = "blocks");
  /// From blocks.json as the mod reads it: each block's `game` node, else the mod's own node.
  /// Used when no game is running (tests, tools); the running mod's own report is authoritative.
  static BlockTable from_file(const std::filesystem::path& file);
  /// The node for one of our block names, or "" when the table has none.
  std::string node_of(const std::string& block) const;
  /// Our block name for a node; the node's own name when the table does not know it.
  std::string block_of(const std::string& node) const;
  /// True when our name is in the table.
  bool has_block(const std::string& block) const { return to_node_.count(block) > 0; }
  /// Number of mapped blocks (air included).
  std::size_t size() const noexcept { return to_node_.size(); }

 private:
  std::map<std::string, std::string> to_node_, to_block_;
};

/// The bridge mod's node name for a block it registers itself ("droidlet_bridge:light_blue_wool").
std::string own_node_name(const std::string& block);

}  // namespace droidlet::minetest
