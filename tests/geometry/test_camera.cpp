#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/geometry/camera.hpp"

using droidlet::Pose2;
using droidlet::geometry::CameraModel;

TEST_CASE("camera: pixel + depth -> world -> pixel round trips for many poses") {
  for (double yaw : {0.0, 0.7, -2.3, 3.0})
    for (double pan : {0.0, 0.4, -1.1})
      for (double tilt : {0.0, -0.5, 0.3}) {
        const CameraModel cam = CameraModel::for_robot({1.5, -2.0, yaw}, pan, tilt);
        for (double u : {0.5, 100.25, 320.0, 639.5})
          for (double v : {0.5, 240.0, 479.5})
            for (double depth : {0.3, 2.0, 7.5}) {
              const Eigen::Vector3d p = cam.pixel_to_world(u, v, depth);
              auto px = cam.world_to_pixel(p);
              REQUIRE(px);
              CHECK(px->u == Approx(u).margin(1e-6));
              CHECK(px->v == Approx(v).margin(1e-6));
              CHECK(px->depth == Approx(depth).margin(1e-9));
              CHECK(cam.in_image(*px));
            }
      }
}

TEST_CASE("camera: the robot camera sits 0.6 m up and looks along yaw + pan, tilted by tilt") {
  const CameraModel cam = CameraModel::for_robot({2, 3, 0.5}, 0.25, 0.0);
  CHECK(cam.position().isApprox(Eigen::Vector3d(2, 0.6, 3)));
  CHECK(cam.forward().isApprox(droidlet::forward_of(0.75), 1e-12));
  // The principal point at depth d lies d metres ahead along the optical axis.
  const auto& k = cam.intrinsics();
  CHECK(cam.pixel_to_world(k.cx, k.cy, 2.0).isApprox(Eigen::Vector3d(2, 0.6, 3) + 2.0 * droidlet::forward_of(0.75)));
  // Image rows grow downwards, columns to the right of the view direction.
  const Eigen::Vector3d below = cam.pixel_to_world(k.cx, k.cy + 100, 1.0);
  CHECK(below.y() < 0.6);
  const CameraModel ahead = CameraModel::for_robot({0, 0, 0}, 0, 0);
  const Eigen::Vector3d right = ahead.pixel_to_world(k.cx + 100, k.cy, 1.0);
  CHECK(right.x() < 0);  // facing +z, the right is -x (left(0) = +x)
  // Positive tilt looks up.
  const CameraModel up = CameraModel::for_robot({0, 0, 0}, 0, 0.4);
  CHECK(up.forward().y() == Approx(std::sin(0.4)));
}

TEST_CASE("camera: points behind the camera do not project") {
  const CameraModel cam = CameraModel::for_robot({0, 0, 0}, 0, 0);
  CHECK_FALSE(cam.world_to_pixel({0, 0.6, -1}));
  auto px = cam.world_to_pixel({0, 0.6, 4});
  REQUIRE(px);
  CHECK(px->u == Approx(320));
  CHECK(px->v == Approx(240));
  CHECK(px->depth == Approx(4));
}
