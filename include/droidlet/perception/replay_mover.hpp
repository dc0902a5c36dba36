#pragma once
/// @file A body that plays a recorded RGB-D sequence (perception/recording's format) as its
/// camera, so a pipeline can be run, tested and measured on data from a user's own robot. It has
/// no base, camera head or arm: it only observes; every step shows the next recorded frame.

#include <filesystem>
#include <memory>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet::perception {

/// The replay body ("perception/replay_mover").
class ReplayMover : public lowlevel::LowLevelMover {
 public:
  /// Options.
  struct Config {
    std::string recording;  ///< the recording's folder (relative to the config's folder)
    bool loop = false;      ///< start again after the last frame (else keep showing the last one)
    /// Reads the fields above; the constructor requires `recording`.
    void load(ConfigReader& r);
  };
  /// Opens the recording; ConfigError without `recording`, NotFoundError when it holds no index,
  /// ParseError for a bad line.
  ReplayMover(const ComponentArgs& args, Config config);
  /// The same without registry arguments (relative paths from the working directory).
  explicit ReplayMover(Config config);
  ~ReplayMover() override;
  /// Frames in the recording.
  std::size_t frames() const noexcept;
  /// Index of the frame the next observe() shows.
  std::size_t position() const noexcept;
  /// True once every frame was shown once (and `loop` is off).
  bool finished() const noexcept;

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override {}
  Observation on_observe(AgentContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Registers "perception/replay_mover" under the agent's "mover" interface.
void register_replay_mover(ComponentRegistry& registry);

}  // namespace droidlet::perception
