#pragma once
/// @file 3-D A* over a VoxelView: 26 neighbours, never through blocks, bounded expansion, the
/// same moves VoxelSimMover accepts (one neighbouring free cell per step).

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/core/result.hpp"

namespace droidlet::geometry {

/// Options of a path search.
struct VoxelPathOptions {
  std::size_t max_expansions = 200000;  ///< cells expanded before giving up (kTimeout)
  /// Accept any free cell within this Euclidean distance of the goal (0 = the goal itself);
  /// lets a path end next to a block or a person.
  double goal_tolerance = 0;
};

/// A found path: cells from the start (included) to the end (included).
struct VoxelPath {
  std::vector<Eigen::Vector3i> cells;  ///< start first
  double cost = 0;                     ///< length in cells (diagonals count sqrt 2 / sqrt 3)
  std::size_t expanded = 0;            ///< cells expanded by the search
};

/// Shortest path from `start` to `goal` through free cells. Fails with kNotFound when the goal
/// cannot be reached, kInvalidArgument for a start or goal outside the world, kTimeout when the
/// expansion bound is hit.
Result<VoxelPath> find_voxel_path(const VoxelView& view, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                                  const VoxelPathOptions& options = {});

/// Shortest path to any free cell for which `is_goal` holds, guided towards `hint` (use the
/// nearest goal cell, or the target itself).
Result<VoxelPath> find_voxel_path_to(const VoxelView& view, const Eigen::Vector3i& start,
                                     const std::function<bool(const Eigen::Vector3i&)>& is_goal,
                                     const Eigen::Vector3i& hint, const VoxelPathOptions& options = {});

}  // namespace droidlet::geometry
