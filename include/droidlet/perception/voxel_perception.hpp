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

/// Where a player looks: its look target when it has one, else the first non-air block on its
/// line of sight (from its eye along yaw and pitch), else nothing.
std::optional<Eigen::Vector3d> player_attention(const VoxelView& view, const EntityState& player,
                                                double max_distance = 64);

/// "voxel/heuristic_perception": passes the step's block changes, entities and own pose on to
/// memory, adds each player's attention, and (when `hole_radius` > 0) the holes around the
/// agent as objects tagged "hole".
class VoxelHeuristicPerception : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    PerceptionModule::Config base;  ///< `every`
    int hole_radius = 0;            ///< look for holes this far around the agent (0 = off)
    double sight_distance = 64;     ///< how far a line of sight reaches, in cells
    /// Reads `every`, `hole_radius`, `sight_distance`.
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

/// Registers this module's perception components ("voxel/heuristic_perception").
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::perception
