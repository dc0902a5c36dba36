#pragma once
/// @file Simple gestures read from COCO-17 keypoints (MoveNet's): a hand raised above its
/// shoulder is waving, a straight arm held away from the body is pointing (with the direction).
/// Pure functions of the keypoints, so they are tested on keypoint sets as well as on photos.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "droidlet/core/observation.hpp"

namespace droidlet::perception {

/// COCO-17 keypoint rows (MoveNet's order).
enum Keypoint : int {
  kNose = 0,
  kLeftEye,
  kRightEye,
  kLeftEar,
  kRightEar,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHip,
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle
};

/// Thresholds of the gesture reader (lengths in units of the shoulder width or torso height).
struct GestureConfig {
  double min_score = 0.3;           ///< keypoints below this score are unseen
  double raised_margin = 0.15;      ///< waving: wrist above the shoulder by this many torso heights
  double straight_elbow_deg = 150;  ///< pointing: the elbow angle of a straight arm
  double away_from_body_deg = 45;   ///< pointing: the arm's angle to the torso's downward axis
};

/// One arm's pointing, in the image (y down) and, when lifted, in the world.
struct Pointing {
  std::string arm;                  ///< "left" or "right" (the person's own side)
  Eigen::Vector2d image_direction;  ///< unit, shoulder -> wrist in pixels
  Eigen::Vector2d wrist;            ///< the wrist in pixels (where the ray starts in the image)
};

/// What the keypoints of one person show.
struct Gestures {
  bool waving = false;               ///< a wrist is raised above its shoulder
  std::string waving_arm;            ///< "left", "right" or "both" when waving
  std::optional<Pointing> pointing;  ///< a straight arm held away from the body (not raised)
};

/// Reads the gestures of `keypoints` (17 rows of x, y, score in pixels, y down). Unseen joints
/// give no gesture, never a guess.
Gestures read_gestures(const Eigen::Matrix<float, 17, 3>& keypoints,
                       const GestureConfig& config = {});

/// A pointing arm in the world: from the wrist, along shoulder -> wrist (unit).
struct PointingRay {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();        ///< the wrist
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit
};

/// An image pointing in the world: the shoulder and wrist pixels lifted with `frame`'s depth and
/// camera pose; nullopt when depth did not see both.
std::optional<PointingRay> pointing_ray(const Eigen::Matrix<float, 17, 3>& keypoints,
                                        const Pointing& pointing, const RgbdFrame& frame);

}  // namespace droidlet::perception
