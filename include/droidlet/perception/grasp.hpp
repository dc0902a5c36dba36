#pragma once
/// @file Analytic grasp prediction from RGB-D: remove the support plane, segment the object,
/// choose a grasp (pixel + gripper angle) and lift it to 3-D with the intrinsics and depth.

#include <Eigen/Core>

#include <cstdint>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// A top-down parallel-jaw grasp.
struct Grasp {
  double u = 0, v = 0;   ///< grasp pixel
  double angle = 0;      ///< image angle of the closing direction, radians in [0, pi)
  double width = 0;      ///< object width across the jaws, metres
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world point to grasp
  Eigen::Vector3d camera_point = Eigen::Vector3d::Zero();  ///< same point, camera frame
  double height = 0;     ///< object height above the support plane at the grasp, metres
  int object_pixels = 0;  ///< size of the segmented object
};

/// Options of grasp prediction.
struct GraspConfig {
  double plane_tolerance = 0.01;   ///< metres: points this close to the plane belong to it
  double min_height = 0.015;       ///< metres above the plane that count as object
  int ransac_iterations = 200;     ///< plane fit attempts
  int sample_step = 4;             ///< pixel stride of the plane fit
  int min_object_pixels = 50;      ///< smaller objects are ignored
  std::uint64_t seed = 7;          ///< RANSAC seed
  /// Reads the fields above.
  void load(ConfigReader& r);
};

/// Predicts a grasp on the largest object standing on the dominant plane; kNotFound when there
/// is no plane or no object.
Result<Grasp> predict_grasp(const RgbdFrame& frame, const GraspConfig& config = {});

/// Perception module around predict_grasp (results in output.extra["grasp"]).
class GraspModule : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;      ///< run every N agent steps
    GraspConfig grasp;  ///< grasp options (flattened into this object)
    /// Reads `every` and the GraspConfig fields.
    void load(ConfigReader& r);
  };
  /// A module with `config`.
  GraspModule(const ComponentArgs& args, Config config);

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  Config config_;
};

}  // namespace droidlet::perception
