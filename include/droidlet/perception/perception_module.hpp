#pragma once
/// @file PerceptionModule: a function from an observation (plus a read-only memory view) to
/// outputs. Users subclass it and write on_perceive(); the agent commits outputs to memory.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "droidlet/core/logging.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/core/result.hpp"
#include "droidlet/perception/perception_output.hpp"

namespace droidlet {
class AgentContext;
class ConfigReader;
namespace memory {
class Memory;
}
}  // namespace droidlet

namespace droidlet::perception {

/// What a module sees when it runs.
struct PerceptionContext {
  const Observation& observation;  ///< this step's observation
  const memory::Memory* memory = nullptr;  ///< read-only memory (may be null in unit tests)
  double time = 0;          ///< agent time
  std::uint64_t step = 0;   ///< agent step
};

/// A perception module. Called on the agent thread (slow modules wrap their work in an
/// asynchronous submit/poll inside on_perceive and return empty outputs while busy).
class PerceptionModule {
 public:
  /// Options common to every module.
  struct Config {
    int every = 1;  ///< run every N agent steps
    /// Reads `every`.
    void load(ConfigReader& r);
  };

  /// A module called `name`.
  explicit PerceptionModule(std::string name);
  /// A module called `name` with options.
  PerceptionModule(std::string name, Config config);
  virtual ~PerceptionModule();
  PerceptionModule(const PerceptionModule&) = delete;
  PerceptionModule& operator=(const PerceptionModule&) = delete;

  /// Runs the module; an exception from the hook becomes a failed Result naming the module.
  Result<PerceptionOutput> perceive(const PerceptionContext& ctx);
  /// True when the module should run at agent step `step`.
  bool due(std::uint64_t step) const noexcept {
    return config_.every <= 1 || step % static_cast<std::uint64_t>(config_.every) == 0;
  }
  /// Instance name.
  const std::string& name() const noexcept { return name_; }
  /// Times perceive() ran.
  std::uint64_t runs() const noexcept { return runs_; }

 protected:
  /// The module's work.
  virtual PerceptionOutput on_perceive(const PerceptionContext& ctx) = 0;

 private:
  std::string name_;
  Config config_;
  std::uint64_t runs_ = 0;
};

/// A module from a function, for small ones that need no class:
/// `make_perception("red", [](const PerceptionContext& c) { PerceptionOutput o; ...; return o; })`.
/// It runs every `every` agent steps; a throw becomes a failed Result, as for any module.
std::unique_ptr<PerceptionModule> make_perception(std::string name,
                                                  std::function<PerceptionOutput(const PerceptionContext&)> fn,
                                                  int every = 1);

/// Commits perception outputs to memory on the agent thread; the one place perception writes.
class OutputWriter {
 public:
  virtual ~OutputWriter() = default;
  /// Writes `output` (de-duplicating against what memory holds).
  void commit(AgentContext& ctx, const PerceptionOutput& output) { on_commit(ctx, output); }

 protected:
  /// The writing itself.
  virtual void on_commit(AgentContext& ctx, const PerceptionOutput& output) = 0;
};

}  // namespace droidlet::perception
