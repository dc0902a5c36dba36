#pragma once
/// @file SORT 2-D tracking (Kalman filter + Hungarian assignment) and the assignment solver it
/// shares with de-duplication. Pure Eigen: no OpenCV.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Minimum-cost one-to-one assignment (Hungarian / Kuhn-Munkres) of a rows x cols cost matrix;
/// returns, per row, the assigned column or -1 (rows > cols leaves some rows unassigned).
std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost);

/// One SORT track.
struct Track {
  std::int64_t id = 0;      ///< stable id
  Box2 box;                 ///< current (filtered) box
  int hits = 0;             ///< updates with a detection
  int age = 0;              ///< frames since creation
  int time_since_update = 0;  ///< frames since the last detection
};

/// SORT: constant-velocity Kalman filter on (centre, area, aspect) per track, IoU costs,
/// Hungarian assignment.
class SortTracker {
 public:
  /// Options.
  struct Config {
    double iou_threshold = 0.2;  ///< below this a match is rejected
    int max_age = 3;             ///< frames a track survives without detections
    int min_hits = 1;            ///< updates before a track's id is reported
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// A tracker with default options.
  SortTracker();
  /// A tracker with `config`.
  explicit SortTracker(Config config);
  ~SortTracker();
  SortTracker(SortTracker&&) noexcept;
  SortTracker& operator=(SortTracker&&) noexcept;
  /// One frame: returns, per detection, its track id (-1 until the track is confirmed).
  std::vector<std::int64_t> update(const std::vector<Box2>& detections);
  /// The live tracks.
  std::vector<Track> tracks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs an inner detector and gives its objects SORT track ids.
class TrackedModule : public PerceptionModule {
 public:
  /// Options: `inner` is {"type": ..., "config": {...}} of a registered perception module.
  struct Config {
    int every = 1;                  ///< run every N agent steps
    nlohmann::json inner = nlohmann::json::object();  ///< the detector to track
    SortTracker::Config tracker;    ///< tracker options
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Builds the inner module from `args.registry` (substitutions applied).
  TrackedModule(const ComponentArgs& args, Config config);
  /// Tracks the objects of `inner`.
  TrackedModule(std::string name, std::unique_ptr<PerceptionModule> inner, SortTracker::Config tracker = {});

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  std::unique_ptr<PerceptionModule> inner_;
  SortTracker tracker_;
};

/// Builds {"type", "config"} at JSON path `path` from `args.registry`, after `args.substitutions`
/// (for wrappers); a ConfigError when the registry is not set.
std::unique_ptr<PerceptionModule> make_inner_module(const nlohmann::json& spec, const ComponentArgs& args,
                                                    const std::string& path);

}  // namespace droidlet::perception
