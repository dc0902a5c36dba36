#pragma once
/// @file Pinhole camera model of the robots: intrinsics, the camera pose from the base pose and
/// pan/tilt, and projections between pixels (+ metric depth) and world points.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>

#include "droidlet/core/observation.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet::geometry {

/// Height of the robot camera above the floor (spec: 0.6 m at the base centre).
inline constexpr double kCameraHeight = 0.6;

/// A pixel position and the depth of the point along the optical axis.
struct PixelDepth {
  double u = 0;      ///< column, pixels (pixel centres at .5)
  double v = 0;      ///< row, pixels
  double depth = 0;  ///< metres along the optical axis
};

/// A calibrated camera at a pose; camera frame x right, y down, z forward (OpenCV).
class CameraModel {
 public:
  /// Intrinsics of a width x height image with horizontal field of view `hfov` (radians) and
  /// square pixels; the principal point at the image centre.
  static CameraIntrinsics make_intrinsics(int width = 640, int height = 480, double hfov = 1.2);
  /// The world pose of the robot camera: at the base centre `height` above the floor, looking
  /// along base yaw + pan, pitched up by tilt.
  static Eigen::Isometry3d pose_from_base(const Pose2& base, double pan, double tilt,
                                          double height = kCameraHeight);

  /// A camera with default 640x480 intrinsics at the identity pose.
  CameraModel();
  /// A camera with these intrinsics and pose.
  CameraModel(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_camera);
  /// The robot camera of a base pose and pan/tilt.
  static CameraModel for_robot(const Pose2& base, double pan, double tilt,
                               const CameraIntrinsics& intrinsics = make_intrinsics());

  /// Intrinsics.
  const CameraIntrinsics& intrinsics() const noexcept { return intrinsics_; }
  /// Camera pose in the world.
  const Eigen::Isometry3d& world_from_camera() const noexcept { return pose_; }
  /// Camera centre in the world.
  Eigen::Vector3d position() const { return pose_.translation(); }
  /// Unit optical axis in the world.
  Eigen::Vector3d forward() const { return pose_.linear().col(2); }

  /// The world point seen at pixel (u, v) with depth `depth` along the optical axis.
  Eigen::Vector3d pixel_to_world(double u, double v, double depth) const;
  /// The pixel and depth of a world point; nullopt when it is behind the camera.
  std::optional<PixelDepth> world_to_pixel(const Eigen::Vector3d& point) const;
  /// The world direction through pixel (u, v), scaled so that its optical-axis component is 1
  /// (so `position() + t * dir` has depth t).
  Eigen::Vector3d ray_direction(double u, double v) const;
  /// True when a pixel lies inside the image.
  bool in_image(const PixelDepth& p) const noexcept;

 private:
  CameraIntrinsics intrinsics_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
};

}  // namespace droidlet::geometry
