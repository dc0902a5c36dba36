#pragma once
/// @file A perception module that returns canned outputs at given steps.

#include <map>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::testing {

/// Returns the output scripted for the current agent step (empty otherwise), and records the
/// steps it ran at.
class ScriptedPerception : public perception::PerceptionModule {
 public:
  /// Options: `script` is a list of {"step": N, "objects": [{"label", "position", "colour",
  /// "tags"}], "entities": [{"kind", "name", "position"}]}.
  struct Config {
    int every = 1;                 ///< run every N steps
    nlohmann::json script = nlohmann::json::array();  ///< canned outputs
    /// Reads `every`, `script`.
    void load(ConfigReader& r);
  };

  /// A module called `name` with outputs by step.
  ScriptedPerception(std::string name, std::map<std::uint64_t, perception::PerceptionOutput> script);
  /// Registry constructor.
  ScriptedPerception(const ComponentArgs& args, Config config);

  /// Sets the output for `step`.
  void set(std::uint64_t step, perception::PerceptionOutput output) { script_[step] = std::move(output); }
  /// Agent steps at which the module ran.
  const std::vector<std::uint64_t>& ran_at() const noexcept { return ran_at_; }

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override;

 private:
  std::map<std::uint64_t, perception::PerceptionOutput> script_;
  std::vector<std::uint64_t> ran_at_;
};

/// Registers the testing kit's components ("testing/fake_mover", "testing/scripted_perception").
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::testing
