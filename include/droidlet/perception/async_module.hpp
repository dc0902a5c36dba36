#pragma once
/// @file Runs a slow perception module on a worker thread: the agent thread submits frames and
/// polls results by frame id, and keeps its own rate while the network computes.

#include <cstdint>
#include <memory>
#include <optional>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// A finished asynchronous computation.
struct AsyncResult {
  std::uint64_t frame_id = 0;       ///< the frame it was computed from
  Result<PerceptionOutput> output;  ///< what the inner module returned
  double seconds = 0;               ///< wall time the inner module took
  double cpu_seconds = 0;           ///< CPU time of the worker thread in it (less than `seconds` when cores are short)
};

/// Totals over the computations an AsyncModule finished.
struct AsyncStats {
  std::uint64_t completed = 0;  ///< frames computed
  double wall_seconds = 0;      ///< summed wall time of the computations
  double cpu_seconds = 0;       ///< summed worker-thread CPU time of the computations
};

/// Wraps a module so that perceive() never blocks: each call hands back the newest finished
/// result (or nothing) and, when the worker is idle, submits the current frame. The inner
/// module sees no memory (memory is not thread-safe); it gets the observation it was given.
class AsyncModule : public PerceptionModule {
 public:
  /// Options: `inner` is {"type": ..., "config": {...}} of a registered perception module.
  struct Config {
    int every = 1;  ///< submit at most every N agent steps
    nlohmann::json inner = nlohmann::json::object();  ///< the slow module
    int nice = 5;   ///< worker thread niceness (0..19) so the agent thread wins the cores
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Builds the inner module from `args.registry` (substitutions applied) and starts the worker.
  AsyncModule(const ComponentArgs& args, Config config);
  /// Runs `inner` on a worker thread, submitting at most every `every` agent steps.
  AsyncModule(std::string name, std::unique_ptr<PerceptionModule> inner, int every = 1, int nice = 5);
  /// Stops the worker (waits for a running computation).
  ~AsyncModule() override;

  /// Hands `observation` to the worker; false (and nothing queued) when it is busy.
  bool submit(const Observation& observation, double time = 0, std::uint64_t step = 0);
  /// The finished result, if any (each result is returned once).
  std::optional<AsyncResult> poll();
  /// Blocks until the worker is idle (tests and shutdown; never needed in the agent loop).
  void wait_idle();
  /// True while a frame is being computed.
  bool busy() const;
  /// Frames computed so far.
  std::uint64_t completed() const;
  /// Frames computed so far with their summed wall and CPU time.
  AsyncStats stats() const;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::perception
