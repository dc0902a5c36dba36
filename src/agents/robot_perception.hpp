#pragma once
// The robot agents' perception modules (private to src/agents): ground truth, the camera's
// segmentation detector on rendered frames, and the learned models on rendered frames.
#include <cstdint>
#include <memory>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/faces.hpp"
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

// Model perception (scenario "models"): only what learned detectors find in the RGB-D frame the
// body observes; nothing is read from the simulator, so the same module runs on a real robot's
// frames. CenterNet boxes are lifted to 3-D with depth and the camera pose (bottom centre,
// bounds, colour, size); a person's face (BlazeFace inside the person's box) gives the percept
// its faceres identity embedding; the writer de-duplicates them against memory.
class ModelPerception : public perception::PerceptionModule {
 public:
  // `every`: the detector runs on every N-th step (it is the slow part of the loop).
  explicit ModelPerception(int every = 1);
  ~ModelPerception() override;

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override;

 private:
  int every_ = 1;
  std::unique_ptr<perception::CenterNetDetector> detector_;
  std::unique_ptr<perception::FaceRecognizer> faces_;  // null when faceres or BlazeFace is not fetched
  std::vector<perception::FacePercept> frame_faces_;   // the faces of this frame, found once
  std::uint64_t frame_faces_id_ = 0, frame_id_ = 0;
  Logger log_{"perception.models"};

  void add_face_embedding(perception::ObjectPercept& person, const Image& rgb);
};

}  // namespace droidlet::agents
