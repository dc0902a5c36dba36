#pragma once
/// @file De-duplication as a pure matcher: is a detection a new object or a new view of a known
/// one? Horizontal distance is measured on x and z (y is height); droidlet used x and height.
/// The memory writer calls this; it owns no memory itself.

#include <cstdint>
#include <vector>

#include "droidlet/perception/perception_output.hpp"

namespace droidlet {
class ConfigReader;
}

namespace droidlet::perception {

/// Thresholds of the matcher (from config).
struct MatchConfig {
  double max_distance = 0.35;          ///< metres, horizontal (x, z), for objects up to about this size
  /// A larger object's views scatter more (each partial view's centroid is somewhere on it, and
  /// a flat object's depth-lifted centroid slides along it as the viewpoint changes): the
  /// radius grows to this fraction of the larger horizontal extent of the two bounds.
  double size_relative_distance = 0.5;
  double max_height_difference = 0.3;  ///< metres, on y
  double min_feature_similarity = 0.7;  ///< cosine, when both sides have features
  bool same_label = true;              ///< labels must agree
  bool same_colour = false;            ///< colours must agree when both are known
  /// Reads the fields above.
  void load(ConfigReader& r);
};

/// An object memory already holds, as the matcher sees it.
struct KnownObject {
  std::int64_t id = 0;     ///< memory id
  ObjectPercept percept;   ///< merged view (position, label, colour, feature)
  int views = 1;           ///< detections merged into it
};

/// The decision for one detection.
struct MatchDecision {
  bool is_new = true;       ///< no known object matched
  std::int64_t id = -1;     ///< the matched known object's id
  double distance = 0;      ///< horizontal distance to it
  double similarity = 1;    ///< feature cosine (1 when either has no feature)
};

/// Horizontal (x, z) distance between two positions.
double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// The horizontal match radius for a view `d` of a known object `k`: `max_distance`, grown with
/// the larger horizontal extent of their bounds (see MatchConfig::size_relative_distance).
double match_radius(const ObjectPercept& d, const ObjectPercept& k, const MatchConfig& config);

/// Pure matcher.
class ObjectMatcher {
 public:
  /// A matcher with `config`.
  explicit ObjectMatcher(MatchConfig config = {}) : config_(config) {}
  /// True when `d` may be a view of `k` (all gates pass).
  bool compatible(const ObjectPercept& d, const KnownObject& k, double* distance = nullptr, double* similarity = nullptr) const;
  /// Decides for one detection: the nearest compatible known object, or new.
  MatchDecision match(const ObjectPercept& detection, const std::vector<KnownObject>& known) const;
  /// Decides for all detections of one frame at once: one-to-one (two detections in one frame
  /// are never the same object), minimum total distance (Hungarian).
  std::vector<MatchDecision> match_frame(const std::vector<ObjectPercept>& detections, const std::vector<KnownObject>& known) const;
  /// The thresholds.
  const MatchConfig& config() const noexcept { return config_; }

 private:
  MatchConfig config_;
};

/// A small in-process object store built on the matcher (for replays, tests and writers that
/// mirror memory): merges views by running averages.
class ObjectStore {
 public:
  /// A store using `config`.
  explicit ObjectStore(MatchConfig config = {}) : matcher_(config) {}
  /// Adds the detections of one frame; returns the id each was merged into.
  std::vector<std::int64_t> add_frame(const std::vector<ObjectPercept>& detections);
  /// The objects so far.
  const std::vector<KnownObject>& objects() const noexcept { return objects_; }

 private:
  ObjectMatcher matcher_;
  std::vector<KnownObject> objects_;
  std::int64_t next_id_ = 1;
};

}  // namespace droidlet::perception
