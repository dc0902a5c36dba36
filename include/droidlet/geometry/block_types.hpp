#pragma once
/// @file Block names of the voxel world: materials, the 16 Minecraft wool colours, validation,
/// canonical spelling and a compact id for dense storage.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/result.hpp"

namespace droidlet::geometry {

/// A compact block id: 0 is air; `material * kColourSlots + colour` otherwise (colour 0 = none).
using BlockId = std::uint16_t;

/// The id of air.
inline constexpr BlockId kAirId = 0;
/// Colour slots per material (none + 16 colours).
inline constexpr int kColourSlots = 17;

/// Every material name, air first.
const std::vector<std::string>& materials();
/// The 16 Minecraft wool colours, in Minecraft's order.
const std::vector<std::string>& colours();
/// Materials that come in colours ("red wool"); the others only plain.
const std::vector<std::string>& colourable_materials();

/// A validated block: material and optional colour, with its id.
struct BlockType {
  std::string material;  ///< "wool"
  std::string colour;    ///< "red", or "" for a plain block
  BlockId id = kAirId;   ///< compact id
  /// The canonical name: "red wool", "gold", "air".
  std::string name() const { return colour.empty() ? material : colour + " " + material; }
};

/// `name` in lower case with runs of whitespace collapsed to one space and trimmed; "grey" is
/// spelt "gray". Does not validate.
std::string normalise_block_name(const std::string& name);
/// Parses "<material>" or "<colour> <material>"; a failed Result says what is wrong.
Result<BlockType> parse_block(const std::string& name);
/// True when `name` is a valid block name.
bool is_block(const std::string& name);
/// The canonical name of a valid block; throws ConfigError (path "") naming the problem.
std::string canonical_block(const std::string& name);
/// The id of a valid block; throws ConfigError naming the problem.
BlockId block_id(const std::string& name);
/// The canonical name of an id; throws LogicError for an id no block has.
const std::string& block_name(BlockId id);
/// The material of a block id.
const std::string& material_of(BlockId id);
/// The colour of a block: its own colour, else the material's natural colour (gold → yellow,
/// grass → green), "" when it has none (air, glass).
std::string colour_of(BlockId id);
/// colour_of() for a name; "" for invalid names.
std::string colour_of(const std::string& name);
/// True when `colour` is one of the 16 colours (after normalisation).
bool is_colour(const std::string& colour);
/// Blocks of a colour, best first: "<colour> wool", the other coloured materials, then plain
/// materials of that natural colour. Empty for a word that is not a colour.
std::vector<std::string> blocks_of_colour(const std::string& colour);
/// True for blocks the agent cannot remove (bedrock).
bool is_unbreakable(BlockId id);
/// Number of ids in use (for dense tables indexed by id).
std::size_t block_id_count();

}  // namespace droidlet::geometry
