#pragma once
/// @file The learned-model pipeline of the robot agents' "models" mode, as a module any agent can
/// use on its own RGB-D frames: CenterNet boxes lifted to 3-D with depth and the camera pose,
/// a person's face (BlazeFace inside the person's box) giving the percept its faceres identity.
/// Nothing is read from a simulator. It is slow (a network per frame): agents run it inside
/// perception/async; the writer (perception/memory_writer with dedup) turns views into nodes.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Detector -> 3-D lift -> per-frame duplicate removal -> face identity and keypoints, one
/// frame at a time.
class ModelPipeline : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;            ///< run every N agent steps
    double threshold = 0.35;  ///< CenterNet class score
    /// Classes dropped: a floor world shows tables and beds as its own structure.
    std::vector<std::string> ignore_labels = {"dining table", "bed"};
    /// Two peaks of one class whose 3-D centres are this close (metres) are one object
    /// (CenterNet has no NMS).
    double same_object_distance = 0.4;
    /// Smallest plausible height (metres, of the depth-lifted bounds) per class: a "person" 15 cm
    /// tall is a confusion or a picture of a far-away person, not someone the agent can go to, and
    /// would become a node of its own wherever it recurs. Classes not listed have no floor.
    std::map<std::string, double> min_height = {
        {"person", 0.3},  {"horse", 0.3},      {"cow", 0.3},     {"elephant", 0.5},
        {"giraffe", 0.5}, {"bear", 0.3},       {"car", 0.3},     {"truck", 0.5},
        {"bus", 0.8},     {"motorcycle", 0.3}, {"bicycle", 0.25}};
    bool faces = true;  ///< identity embeddings when faceres and BlazeFace are fetched
    /// MoveNet keypoints of each person (on the person's box) when movenet_lightning is fetched:
    /// output.poses, one per person, box and position the person's; the direction of a pointing
    /// arm, lifted by depth, in output.extra["pointing"] (pose index -> {"from": wrist,
    /// "direction"}).
    bool poses = true;
    bool self =
        false;  ///< copy the body's pose into the output (off: perception/self does it on time)
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Loads CenterNet (a missing model throws NotFoundError naming `zoo fetch`) and, when
  /// fetched, BlazeFace + faceres.
  ModelPipeline(const ComponentArgs& args, Config config);
  ~ModelPipeline() override;
  /// True when people get identity embeddings (the face models were found).
  bool has_faces() const noexcept;
  /// True when people get keypoints (MoveNet was found).
  bool has_poses() const noexcept;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::perception
