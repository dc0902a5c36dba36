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
  double latency_seconds = 0;       ///< from submit to poll: what the frame waited before the agent could use it
};

/// Totals over the computations an AsyncModule finished.
struct AsyncStats {
  std::uint64_t completed = 0;  ///< frames computed
  double wall_seconds = 0;      ///< summed wall time of the computations
  double cpu_seconds = 0;       ///< summed worker-thread CPU time of the computations
  std::uint64_t delivered = 0;  ///< results handed to the agent thread by poll()
  double latency_seconds = 0;   ///< summed submit -> poll time of the delivered results
  double max_latency_seconds = 0;  ///< the longest of them
};

/// Wraps a module so that perceive() never blocks: each call hands back the newest finished
/// result (or nothing) and, when the worker is idle, submits the current frame (newest frame
/// wins: frames arriving while it computes are not queued). The inner module sees no memory
/// (memory is not thread-safe); it gets the observation it was given. Results carry the frame
/// id they were computed from and reach memory on the agent thread, at the step that polls them.
///
/// Lockstep (scenario runs, tests): perceive() first waits for the frame submitted at the
/// previous step, hands back its result and submits the current frame, so every frame is
/// computed and each result arrives exactly one step after its frame, however loaded the
/// machine is. The inference still overlaps the rest of the agent's step (controller, tasks,
/// world step, rendering); only the order of results becomes independent of timing.
/// settle_next() makes one step synchronous: its perceive() computes that step's own frame
/// before returning (the previous frame's result, superseded, is dropped), so what the
/// controller does at that step sees the frame of that step (scenario runs call it before an
/// event fires).
class AsyncModule : public PerceptionModule {
 public:
  /// Options: `inner` is {"type": ..., "config": {...}} of a registered perception module.
  struct Config {
    int every = 1;  ///< submit at most every N agent steps
    nlohmann::json inner = nlohmann::json::object();  ///< the slow module
    int nice = 5;   ///< worker thread niceness (0..19) so the agent thread wins the cores
    bool lockstep = false;  ///< deterministic: each frame's result one step later (see the class)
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
  /// Switches lockstep on or off (see the class); takes effect at the next perceive().
  void set_lockstep(bool on);
  /// True in lockstep.
  bool lockstep() const;
  /// The next perceive() waits for the result of its own frame (see the class).
  void settle_next();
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
