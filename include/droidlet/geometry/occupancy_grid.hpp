#pragma once
/// @file A 2-D occupancy map of the floor, built like droidlet's SLAM map builder from depth
/// images and camera poses (an obstacle is a point between 5 and 70 cm above the floor), dilated
/// by the robot radius for planning; A* paths and frontier targets for exploration.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/core/result.hpp"

namespace droidlet::geometry {

/// Options of an occupancy grid.
struct OccupancyGridConfig {
  Eigen::Vector2d min{-10, -10};  ///< (x, z) of the lower corner, metres
  Eigen::Vector2d max{10, 10};    ///< (x, z) of the upper corner, metres
  double resolution = 0.05;       ///< cell size, metres
  double obstacle_min_height = 0.05;  ///< points below are floor
  double obstacle_max_height = 0.7;   ///< points above are ignored (overhangs the base fits under)
  double robot_radius = 0.2;      ///< dilation of obstacles for planning
  double max_depth = 6.0;         ///< depth readings beyond this are ignored
  int pixel_stride = 4;           ///< integrate every n-th pixel of a row and column (640x480)
  bool unknown_is_free = true;    ///< plan through unexplored cells (optimistic)
};

/// State of one cell.
enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kObstacle = 2 };

/// The occupancy map.
class OccupancyGrid {
 public:
  /// An all-unknown grid; throws ConfigError for a non-positive resolution or empty bounds.
  explicit OccupancyGrid(OccupancyGridConfig config = {});

  /// Options.
  const OccupancyGridConfig& config() const noexcept { return config_; }
  /// Columns (along x).
  int width() const noexcept { return width_; }
  /// Rows (along z).
  int height() const noexcept { return height_; }

  /// Adds the points of a depth image seen from the frame's camera pose: floor points mark
  /// cells free, points in the obstacle band mark them obstacles. Returns points used.
  std::size_t integrate(const RgbdFrame& frame);
  /// Adds one world point (same rule as integrate()).
  void add_point(const Eigen::Vector3d& point);
  /// Marks every cell whose centre lies in the (x, z) rectangle.
  void mark_rect(const Eigen::Vector2d& from, const Eigen::Vector2d& to, CellState state);
  /// Marks the cells a disc covers (what the base has driven over is free).
  void mark_disc(const Eigen::Vector2d& centre, double radius, CellState state);

  /// State of the cell containing (x, z); obstacle outside the bounds.
  CellState state_at(double x, double z) const;
  /// True when a disc of the robot radius at (x, z) fits (no obstacle within the radius and
  /// inside the bounds; unknown counts as the config says).
  bool traversable(double x, double z) const;
  /// Fraction of cells that are not unknown.
  double explored_fraction() const;

  /// A* path (x, z waypoints, start excluded, goal included) on the dilated map. When the goal
  /// itself is blocked or cut off, the path ends within `goal_tolerance` metres of it: at the
  /// nearest point on the line back towards the start where the robot fits and that it can
  /// reach, else at the nearest reachable cell. kOutOfReach when no path exists.
  Result<std::vector<Eigen::Vector2d>> plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                            double goal_tolerance = 0.0) const;
  /// The nearest reachable free cell next to an unknown cell (a frontier), or nullopt when
  /// nothing reachable is left unexplored.
  std::optional<Eigen::Vector2d> nearest_frontier(const Eigen::Vector2d& from) const;

 private:
  int index(int cx, int cz) const noexcept { return cz * width_ + cx; }
  bool cell_of(double x, double z, int& cx, int& cz) const noexcept;
  Eigen::Vector2d centre_of(int cx, int cz) const noexcept;
  std::vector<std::uint8_t> blocked_cells() const;  // dilated obstacles (and bounds)

  OccupancyGridConfig config_;
  int width_ = 0, height_ = 0;
  std::vector<CellState> cells_;
};

}  // namespace droidlet::geometry
