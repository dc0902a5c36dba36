#pragma once
/// @file Instances in an RGB-D frame with a segmentation channel (Habitat's semantic sensor):
/// per id, the pixels, the 3-D points from depth and the camera pose, their extent and mean
/// colour — what camera-mode perception turns into detections.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "droidlet/core/observation.hpp"

namespace droidlet::geometry {

/// One instance seen in a frame.
struct SeenInstance {
  std::int32_t id = 0;          ///< segmentation id
  std::size_t pixels = 0;       ///< pixels with a depth reading
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mean of its 3-D points (world)
  Eigen::Vector3d min = Eigen::Vector3d::Zero();       ///< lower corner of its points
  Eigen::Vector3d max = Eigen::Vector3d::Zero();       ///< upper corner of its points
  Eigen::Vector3d mean_rgb = Eigen::Vector3d::Zero();  ///< mean colour, 0..255
  Eigen::Vector4i bbox = Eigen::Vector4i::Zero();      ///< pixel box: u0, v0, u1, v1 (inclusive)
  /// The centre of the bottom face of the seen points (x, z of the centroid, lowest y).
  Eigen::Vector3d bottom_centre() const { return {0.5 * (min.x() + max.x()), min.y(), 0.5 * (min.z() + max.z())}; }
};

/// Every non-zero id in `frame.segmentation` with at least `min_pixels` pixels that have depth,
/// sorted by id. Throws ParseError when the frame has no segmentation or depth, or their sizes
/// or types differ from the spec (I32 x 1, F32 x 1).
std::vector<SeenInstance> seen_instances(const RgbdFrame& frame, std::size_t min_pixels = 20, int stride = 1);

}  // namespace droidlet::geometry
