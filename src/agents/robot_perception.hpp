#pragma once
// The robot agents' perception modules (private to src/agents): ground truth and the camera's
// segmentation detector on rendered frames. The learned models ("models" mode) are the public
// perception::ModelPipeline, run asynchronously (see robot_agent.cpp).
#include <cstdint>
#include <memory>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::sim {
class RobotWorld;
}

namespace droidlet::agents {

// Marks the percept of the object in the gripper (camera mode): it updates, never creates.
inline constexpr const char* kHeldTag = "_held";

// Ground-truth perception: every object and human as if perceived (scenario "ground_truth"),
// from the body's observation (extra.objects and the human entities).
class GroundTruthPerception : public perception::PerceptionModule {
 public:
  GroundTruthPerception() : PerceptionModule("ground_truth_perception") {}

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override;
};

// Camera perception (scenario "camera"): only what the segmentation-channel detector finds in
// the rendered frame. The world supplies what Habitat's semantic annotations would (instance id
// -> name and tags, a person's gaze); positions come from depth and colours from the RGB.
class CameraPerception : public perception::PerceptionModule {
 public:
  explicit CameraPerception(std::shared_ptr<const sim::RobotWorld> world)
      : PerceptionModule("camera_perception"), world_(std::move(world)), detector_(detector_args(), {}) {}

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override;

 private:
  static ComponentArgs detector_args() {
    ComponentArgs a;
    a.type = "perception/segmentation";
    a.name = "segmentation";
    a.logger = Logger("perception.segmentation");
    return a;
  }

  std::shared_ptr<const sim::RobotWorld> world_;
  perception::SegmentationDetector detector_;
};

}  // namespace droidlet::agents
