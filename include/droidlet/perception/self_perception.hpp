#pragma once
/// @file Self-perception: the agent's pose and camera state become the self node's data.

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Copies the body's own state into output.self and the camera pose into
/// output.extra["camera"] ({"position": [x, y, z], "forward": [x, y, z]}).
class SelfPerception : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;  ///< run every N agent steps
    /// Reads `every`.
    void load(ConfigReader& r);
  };
  /// A module with `config`.
  SelfPerception(const ComponentArgs& args, Config config);

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;
};

}  // namespace droidlet::perception
