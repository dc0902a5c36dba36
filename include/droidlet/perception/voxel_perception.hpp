#pragma once
/// @file Heuristic perception of the voxel agent, as droidlet's Minecraft agent does it without
/// learned models: block-change events, mobs and players every step, the agent's own pose,
/// where each player looks, and holes in the ground.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet {
class ComponentRegistry;
}

namespace droidlet::perception {

/// A hole: connected air cells below the ground surface around them.
struct Hole {
  std::vector<Eigen::Vector3i> cells;  ///< the air cells, sorted by (x, y, z)
  std::string fill_block;              ///< the most common block around it (what fills it)
  Eigen::Vector3i min = Eigen::Vector3i::Zero();  ///< lowest corner of its cells
  Eigen::Vector3i max = Eigen::Vector3i::Zero();  ///< highest corner of its cells
  /// Mean of its cells.
  Eigen::Vector3d centroid() const;
};

/// Holes with a cell within `radius` (Chebyshev) of `near`: 6-connected components of air
/// cells at or below the ground top (an open pit dug into the ground), nearest first. A
/// component is followed beyond the radius so a hole is always reported whole.
std::vector<Hole> find_holes(const VoxelView& view, const Eigen::Vector3i& near, int radius);

/// A hole as a perceived object: label and tag "hole", position its centroid, bounds its cells,
/// property "fill:<block>".
ObjectPercept hole_percept(const Hole& hole);

/// A block object: a connected set of non-air blocks above the ground top.
struct BlockObject {
  std::vector<Eigen::Vector3i> cells;  ///< its cells, sorted by (x, y, z)
  std::vector<std::string> blocks;     ///< the block of each cell
  Eigen::Vector3i min = Eigen::Vector3i::Zero();  ///< lowest corner
  Eigen::Vector3i max = Eigen::Vector3i::Zero();  ///< highest corner
  /// Mean of its cells.
  Eigen::Vector3d centroid() const;
};

/// The block objects that contain any of `seeds` (cells above the ground top; air seeds are
/// skipped): 26-connected components of non-air blocks above the ground, each found once,
/// at most `max_cells` cells each (a larger component is cut there).
std::vector<BlockObject> block_objects_at(const VoxelView& view, const std::vector<Eigen::Vector3i>& seeds,
                                          std::size_t max_cells = 4096);

/// A block object as a perceived object: label "block_object", position its centroid, bounds
/// its cells, colour the most common colour of its blocks.
ObjectPercept block_object_percept(const BlockObject& object);

/// Where a player looks: its look target when it has one, else the first non-air block on its
/// line of sight (from its eye along yaw and pitch), else nothing.
std::optional<Eigen::Vector3d> player_attention(const VoxelView& view, const EntityState& player,
                                                double max_distance = 64);

/// "voxel/heuristic_perception": passes the step's block changes, entities and own pose on to
/// memory, adds each player's attention, (when `block_objects` is on) the block objects that
/// this step's changes touch (objects labelled "block_object", with their cells and blocks in
/// `extra["block_objects"][i]`, index i of those objects), and (when `hole_radius` > 0) the
/// holes around the agent as objects tagged "hole".
class VoxelHeuristicPerception : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    PerceptionModule::Config base;  ///< `every`
    int hole_radius = 0;            ///< look for holes this far around the agent (0 = off)
    double sight_distance = 64;     ///< how far a line of sight reaches, in cells
    bool block_objects = false;     ///< report block objects touched by changes (costs a flood fill)
    /// Reads `every`, `hole_radius`, `sight_distance`, `block_objects`.
    void load(ConfigReader& r);
  };

  /// A module with default options.
  VoxelHeuristicPerception();
  /// Registry constructor.
  VoxelHeuristicPerception(const ComponentArgs& args, Config config);

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  Config config_;
};

/// Registers "voxel/heuristic_perception" (called by register_components).
void register_voxel_perception(ComponentRegistry& registry);

/// Registers this module's perception components; defined in src/perception/register.cpp.
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::perception
