#pragma once
/// @file The generic perception -> memory writer: objects (de-duplicated against what memory
/// holds, or keyed by their source id), people with where they look, the agent's own pose.
/// Registered as "perception/memory_writer" (`"perception_writer"` of an agent config); the robot
/// agents commit through it, so a user's module reaches memory the same way theirs do.

#include <memory>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// The writer.
class MemoryWriter : public OutputWriter {
 public:
  /// Options.
  struct Config {
    /// Objects carry no identity (camera, models): each view is matched against memory (same
    /// label, near enough) and becomes a new node only when nothing matches. Without it,
    /// `source_id` (or the label) keys the node.
    bool dedup = false;
    double max_distance = 0.6;  ///< dedup: horizontal metres between a view and its object (partial
                                ///< views shift centroids)
    double max_height_difference = 0.5;   ///< dedup: metres on y
    double size_relative_distance = 0.5;  ///< dedup: the radius grows with the object (MatchConfig)
    /// A percept with this tag is the object the agent carries: it moves the known object of its
    /// label nearest to it and never creates one (proprioception, not sight).
    std::string carried_tag = "_held";
    /// dedup: a new object whose feature (a face's identity embedding) has at least this cosine
    /// with a known object's inherits the tags others gave that one ("the person is mary"), so
    /// a person is known again wherever they are seen next.
    double identity_similarity = 0.75;
    /// dedup: a pose's pointing ray (output.extra["pointing"]) becomes the person's "point"
    /// attention at this many metres from the wrist.
    double pointing_reach = 2.0;
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// A writer with `config`.
  explicit MemoryWriter(Config config);
  /// The registry's constructor.
  MemoryWriter(const ComponentArgs& args, Config config);
  ~MemoryWriter() override;
  /// Objects written so far (new nodes), for tests and benchmarks.
  std::size_t objects_created() const noexcept;

 protected:
  void on_commit(AgentContext& ctx, const PerceptionOutput& out) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Registers "perception/memory_writer" under the agent's "perception writer" interface.
void register_memory_writer(ComponentRegistry& registry);

}  // namespace droidlet::perception
