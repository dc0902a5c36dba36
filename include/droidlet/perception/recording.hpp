#pragma once
/// @file Record and replay of observations (RGB, depth, segmentation, camera pose, entities,
/// self, chats in `extra`), so a module can be developed and tested on a recording.
/// Layout: DIR/index.jsonl (one JSON line per frame) + DIR/frames/<frame_id>.{rgb.png,depth.f32,seg.i32}.

#include <filesystem>
#include <functional>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Observation <-> JSON without the images (what index.jsonl holds per frame).
nlohmann::json observation_to_json(const Observation& obs);

/// Writes observations to a directory (created; an existing recording is appended to).
class Recorder {
 public:
  /// Records into `dir`.
  explicit Recorder(std::filesystem::path dir);
  /// Appends one observation; RGB as lossless PNG, depth and segmentation as raw little-endian.
  void write(const Observation& obs);
  /// Frames written by this recorder.
  std::size_t written() const noexcept { return written_; }

 private:
  std::filesystem::path dir_;
  std::size_t written_ = 0;
};

/// Reads a recording back.
class Replayer {
 public:
  /// Opens `dir`; NotFoundError when it holds no index, ParseError naming the bad line.
  explicit Replayer(std::filesystem::path dir);
  /// Number of frames.
  std::size_t size() const noexcept { return index_.size(); }
  /// Frame `i` (0-based), images loaded from disk.
  Observation read(std::size_t i) const;
  /// Runs `modules` over every frame in order, calling `on_output` for each successful output.
  void run(const std::vector<PerceptionModule*>& modules,
           const std::function<void(const Observation&, const PerceptionOutput&)>& on_output) const;

 private:
  std::filesystem::path dir_;
  std::vector<nlohmann::json> index_;
};

}  // namespace droidlet::perception
