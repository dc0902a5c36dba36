#pragma once
/// @file Human pose: MoveNet SinglePose Lightning (COCO-17 keypoints) from the model zoo.

#include <memory>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// MoveNet single-person pose estimator.
class MoveNetPose : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;                          ///< run every N agent steps
    std::string model = "movenet_lightning";  ///< zoo id
    std::string model_path;                 ///< explicit model file instead of the zoo
    double min_person_score = 0.2;          ///< mean keypoint score below which nobody is reported
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Loads the network; a missing zoo model throws NotFoundError naming the fetch command.
  MoveNetPose(const ComponentArgs& args, Config config);
  ~MoveNetPose() override;
  /// The pose of the most central person (keypoints in image pixels); kNotFound when the mean
  /// keypoint score is below min_person_score.
  Result<HumanPosePercept> estimate(const Image& rgb);

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::perception
