// Camera model: the frame conventions of core/types.hpp turned into a pinhole projection.
#include "droidlet/geometry/camera.hpp"

#include <cmath>

namespace droidlet::geometry {

CameraIntrinsics CameraModel::make_intrinsics(int width, int height, double hfov) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * hfov);
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

Eigen::Isometry3d CameraModel::pose_from_base(const Pose2& base, double pan, double tilt,
                                              double height) {
  const double yaw = base.yaw + pan;
  // Forward tilts up with positive tilt; right stays horizontal; down completes x-y-z.
  const Eigen::Vector3d fwd(std::sin(yaw) * std::cos(tilt), std::sin(tilt),
                            std::cos(yaw) * std::cos(tilt));
  const Eigen::Vector3d right = -left_of(yaw);
  const Eigen::Vector3d down = fwd.cross(right);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = down;
  pose.linear().col(2) = fwd;
  pose.translation() = Eigen::Vector3d(base.x, height, base.z);
  return pose;
}

CameraModel::CameraModel() : intrinsics_(make_intrinsics()) {}

CameraModel::CameraModel(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& pose)
    : intrinsics_(intrinsics), pose_(pose) {}

CameraModel CameraModel::for_robot(const Pose2& base, double pan, double tilt,
                                   const CameraIntrinsics& intrinsics) {
  return CameraModel(intrinsics, pose_from_base(base, pan, tilt));
}

Eigen::Vector3d CameraModel::ray_direction(double u, double v) const {
  const Eigen::Vector3d c((u - intrinsics_.cx) / intrinsics_.fx, (v - intrinsics_.cy) / intrinsics_.fy, 1.0);
  return pose_.linear() * c;
}

Eigen::Vector3d CameraModel::pixel_to_world(double u, double v, double depth) const {
  return position() + depth * ray_direction(u, v);
}

std::optional<PixelDepth> CameraModel::world_to_pixel(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d c = pose_.inverse() * point;
  if (c.z() <= 1e-9) return std::nullopt;
  return PixelDepth{intrinsics_.fx * c.x() / c.z() + intrinsics_.cx,
                    intrinsics_.fy * c.y() / c.z() + intrinsics_.cy, c.z()};
}

bool CameraModel::in_image(const PixelDepth& p) const noexcept {
  return p.u >= 0 && p.v >= 0 && p.u < intrinsics_.width && p.v < intrinsics_.height;
}

}  // namespace droidlet::geometry
