#pragma once
/// @file Collision checks of the robot's disc footprint against static and movable geometry
/// (boxes, triangle meshes). FCL does the narrow phase behind a pimpl.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>

#include "droidlet/geometry/mesh.hpp"

namespace droidlet::geometry {

/// An axis-aligned box.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< lower corner
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< upper corner
};

/// Bodies keyed by caller-chosen ids; queries answer which body is hit.
class CollisionWorld {
 public:
  /// Lowest point of the footprint cylinder: above the floor, so floor triangles never count.
  static constexpr double kFootprintBottom = 0.02;
  /// Top of the footprint cylinder (the robot's height).
  static constexpr double kFootprintTop = 1.2;

  /// An empty world.
  CollisionWorld();
  ~CollisionWorld();
  /// Moves the bodies.
  CollisionWorld(CollisionWorld&&) noexcept;
  /// Moves the bodies.
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Adds (or replaces) an axis-aligned box body; throws LogicError for an empty box.
  void set_box(std::int64_t id, const Aabb& box);
  /// Adds (or replaces) a static mesh body; throws LogicError for an empty mesh.
  void set_mesh(std::int64_t id, const TriangleMesh& mesh);
  /// Removes a body (nothing happens for an unknown id).
  void remove(std::int64_t id);
  /// Enables or disables a body (a held object does not block).
  void set_enabled(std::int64_t id, bool enabled);
  /// Number of bodies.
  std::size_t size() const noexcept;

  /// The id of an enabled body that a vertical disc of `radius` centred at (x, z) (between
  /// kFootprintBottom and kFootprintTop) touches, or nullopt when the disc is free.
  std::optional<std::int64_t> disc_collision(double x, double z, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::geometry
