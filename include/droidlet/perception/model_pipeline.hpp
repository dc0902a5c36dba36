#pragma once
/// @file The learned-model pipeline of the robot agents' "models" mode, as a module any agent can
/// use on its own RGB-D frames: CenterNet boxes lifted to 3-D with depth and the camera pose,
/// a person's face (BlazeFace inside the person's box) giving the percept its faceres identity.
/// Nothing is read from a simulator. It is slow (a network per frame): agents run it inside
/// perception/async; the writer (perception/memory_writer with dedup) turns views into nodes.

#include <memory>
#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Detector -> 3-D lift -> per-frame duplicate removal -> face identity, one frame at a time.
class ModelPipeline : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;              ///< run every N agent steps
    double threshold = 0.35;    ///< CenterNet class score
    /// Classes dropped: a floor world shows tables and beds as its own structure.
    std::vector<std::string> ignore_labels = {"dining table", "bed"};
    /// Two peaks of one class whose 3-D centres are this close (metres) are one object
    /// (CenterNet has no NMS).
    double same_object_distance = 0.4;
    bool faces = true;          ///< identity embeddings when faceres and BlazeFace are fetched
    bool self = false;          ///< copy the body's pose into the output (off: perception/self does it on time)
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Loads CenterNet (a missing model throws NotFoundError naming `zoo fetch`) and, when
  /// fetched, BlazeFace + faceres.
  ModelPipeline(const ComponentArgs& args, Config config);
  ~ModelPipeline() override;
  /// True when people get identity embeddings (the face models were found).
  bool has_faces() const noexcept;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::perception
