#pragma once
/// @file What perception modules produce. Modules never write memory; the agent commits these
/// through one OutputWriter that de-duplicates.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/observation.hpp"

namespace droidlet::perception {

/// An axis-aligned box in image pixels.
struct Box2 {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< corners, x0 <= x1, y0 <= y1
  /// Width in pixels.
  double width() const noexcept { return x1 - x0; }
  /// Height in pixels.
  double height() const noexcept { return y1 - y0; }
};

/// A detected object, in 3-D when depth was available.
struct ObjectPercept {
  std::string label;       ///< class name ("chair", "dog")
  double confidence = 1;   ///< 0..1
  std::optional<Box2> box;  ///< image box, when from a camera
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world position (bottom centre)
  std::optional<Eigen::AlignedBox3d> bounds;  ///< world bounds
  std::string colour;      ///< colour name ("red")
  std::vector<std::string> properties;  ///< other properties ("small", "wooden")
  std::vector<std::string> tags;        ///< extra tags to write
  std::vector<float> feature;           ///< appearance feature for de-duplication
  std::int64_t track_id = -1;           ///< tracker id, -1 when untracked
  std::int64_t source_id = -1;          ///< id in the source (segmentation id, world eid)
};

/// Keypoints of one person (COCO-17: nose, eyes, ears, shoulders, elbows, wrists, hips, knees,
/// ankles), image x, y and score per row.
struct HumanPosePercept {
  Eigen::Matrix<float, 17, 3> keypoints = Eigen::Matrix<float, 17, 3>::Zero();  ///< x, y, score
  std::optional<Box2> box;    ///< person box in the image
  std::optional<Eigen::Vector3d> position;  ///< world position when depth allows
  std::int64_t track_id = -1;  ///< tracker id
};

/// Where someone looks or points.
struct AttentionPercept {
  std::string who;   ///< player/human name
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< the point attended to
  std::string how = "look";  ///< "look", "point", "laser"
};

/// A face, with a name when recognised.
struct FacePercept {
  Box2 box;            ///< in the image
  std::string name;    ///< recognised person, "" when unknown
  double confidence = 0;  ///< detection score
  std::vector<float> embedding;  ///< identity embedding
};

/// Everything one module produced from one observation.
struct PerceptionOutput {
  std::uint64_t frame_id = 0;  ///< the observation it was computed from
  std::string source;          ///< module instance name
  std::vector<ObjectPercept> objects;      ///< detected objects
  std::vector<EntityState> entities;       ///< players, humans, mobs
  std::optional<SelfState> self;           ///< own pose
  std::vector<HumanPosePercept> poses;     ///< human poses
  std::vector<AttentionPercept> attention;  ///< looks and points
  std::vector<FacePercept> faces;          ///< faces
  std::vector<VoxelChange> voxel_changes;  ///< block changes to commit
  nlohmann::json extra = nlohmann::json::object();  ///< module-specific results
  /// True when the output holds nothing.
  bool empty() const noexcept {
    return objects.empty() && entities.empty() && !self && poses.empty() && attention.empty() &&
           faces.empty() && voxel_changes.empty() && extra.empty();
  }
};

}  // namespace droidlet::perception
