// BlockTable: our block names against the game's node names.
#include "droidlet/minetest/block_table.hpp"

#include <fstream>
#include <sstream>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/geometry/block_types.hpp"

namespace droidlet::minetest {

std::string own_node_name(const std::string& block) {
  std::string out = "droidlet_bridge:";
  for (char c : block) out += c == ' ' ? '_' : c;
  return out;
}

BlockTable::BlockTable() {
  to_node_["air"] = "air";
  to_block_["air"] = "air";
}

BlockTable BlockTable::from_pairs(const std::vector<std::pair<std::string, std::string>>& pairs, const std::string& path) {
  BlockTable t;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& [block, node] = pairs[i];
    const std::string at = path + "[" + std::to_string(i) + "]";
    auto b = geometry::parse_block(block);
    if (!b) throw ConfigError(at, b.error().message);
    if (b->name() != block) throw ConfigError(at, "'" + block + "' is not spelt canonically ('" + b->name() + "')");
    if (node.empty()) throw ConfigError(at, "empty node name for '" + block + "'");
    if (block == "air") continue;
    if (t.to_node_.count(block)) throw ConfigError(at, "'" + block + "' is mapped twice");
    if (t.to_block_.count(node))
      throw ConfigError(at, "node '" + node + "' is mapped from both '" + t.to_block_[node] + "' and '" + block + "'");
    t.to_node_[block] = node;
    t.to_block_[node] = block;
  }
  return t;
}

BlockTable BlockTable::from_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), "cannot read the block table");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file.string(), std::string("not JSON: ") + e.what());
  }
  const auto* blocks = doc.is_object() ? &doc["blocks"] : nullptr;
  if (!blocks || !blocks->is_array()) throw ConfigError(file.string() + ": blocks", "expected an array");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 0; i < blocks->size(); ++i) {
    const auto& b = (*blocks)[i];
    const std::string at = "blocks[" + std::to_string(i) + "]";
    if (!b.is_object() || !b.contains("block") || !b["block"].is_string())
      throw ConfigError(at + ".block", "expected a string");
    const std::string name = b["block"];
    pairs.push_back({name, b.contains("game") && b["game"].is_string() ? b["game"].get<std::string>() : own_node_name(name)});
  }
  return from_pairs(pairs, "blocks");
}

std::string BlockTable::node_of(const std::string& block) const {
  auto it = to_node_.find(block);
  return it == to_node_.end() ? std::string() : it->second;
}

std::string BlockTable::block_of(const std::string& node) const {
  auto it = to_block_.find(node);
  return it == to_block_.end() ? node : it->second;
}

}  // namespace droidlet::minetest
