#pragma once
// The robot agents' memory writer (private to src/agents): detected objects keyed by source id
// (or de-duplicated in camera mode), humans with their attention, the robot's own pose.
#include <Eigen/Core>

#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "droidlet/memory/memory.hpp"
#include "droidlet/perception/dedup.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::agents {

// Commits robot perception: detected objects keyed by source id, humans with attention, self.
class RobotMemoryWriter : public perception::OutputWriter {
 public:
  /// `dedup`: detections carry no identity (camera mode); the matcher decides new or known.
  explicit RobotMemoryWriter(bool dedup = false) : dedup_(dedup), matcher_(match_config()) {}

 protected:
  static perception::MatchConfig match_config() {
    perception::MatchConfig c;
    c.max_distance = 0.6;  // partial views shift an object's centroid by up to half its size
    c.max_height_difference = 0.5;
    return c;
  }

  void commit_deduplicated(memory::Memory& m, const perception::PerceptionOutput& out);

  void on_commit(AgentContext& ctx, const perception::PerceptionOutput& out) override;

 private:
  bool dedup_ = false;
  perception::ObjectMatcher matcher_;
  std::vector<perception::KnownObject> known_;
  std::unordered_map<std::int64_t, std::pair<memory::NodeId, Eigen::Vector3d>> objects_;
  std::unordered_map<std::string, std::pair<memory::NodeId, Eigen::Vector3d>> humans_;
  std::unordered_map<std::string, Eigen::Vector3d> looks_;
  Eigen::Vector3d self_ = Eigen::Vector3d::Constant(1e300);
  double self_yaw_ = 1e300;
};

}  // namespace droidlet::agents
