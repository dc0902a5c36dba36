#pragma once
/// @file Our canonical frame (y up, right-handed, yaw counter-clockwise from above, 0 facing +z)
/// against the game's (x east, y up, z north, a left-handed frame on screen). The game's x is our
/// -x; yaw and pitch keep their values (the mod reports pitch positive up). Nodes are centred on
/// integers in the game, cells span [c, c+1) here: a cell maps to the node of the same numbers
/// (x negated), and a body standing in cell c has its feet at the game's c.y - 0.5.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace droidlet::minetest {

/// The game node of one of our cells.
inline Eigen::Vector3i to_game_node(const Eigen::Vector3i& cell) { return {-cell.x(), cell.y(), cell.z()}; }
/// Our cell of a game node.
inline Eigen::Vector3i from_game_node(const Eigen::Vector3i& node) { return {-node.x(), node.y(), node.z()}; }
/// The game position of the feet of a body standing in `cell`.
inline Eigen::Vector3d game_feet_of(const Eigen::Vector3i& cell) {
  return {-static_cast<double>(cell.x()), cell.y() - 0.5, static_cast<double>(cell.z())};
}
/// Our position (feet, cells as integers) of a game entity position.
inline Eigen::Vector3d from_game_position(const Eigen::Vector3d& p) { return {-p.x(), p.y() + 0.5, p.z()}; }
/// A game point as the JSON array the mod reads.
nlohmann::json game_point(const Eigen::Vector3d& p);
/// A game node as the JSON array the mod reads.
nlohmann::json game_point(const Eigen::Vector3i& p);
/// Reads the mod's [x, y, z] (numbers); throws ConfigError at `path` for anything else.
Eigen::Vector3d read_game_point(const nlohmann::json& j, const char* path);

}  // namespace droidlet::minetest
