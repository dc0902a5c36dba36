// Defaults of the LowLevelMover interface.
#include "droidlet/lowlevel/low_level_mover.hpp"

#include "droidlet/core/agent_context.hpp"

namespace droidlet::lowlevel {

const char* to_string(CommandStatus s) noexcept {
  switch (s) {
    case CommandStatus::kRunning: return "running";
    case CommandStatus::kSucceeded: return "succeeded";
    case CommandStatus::kFailed: return "failed";
    case CommandStatus::kCancelled: return "cancelled";
  }
  return "failed";
}

Observation LowLevelMover::on_observe(AgentContext& ctx) {
  Observation obs;
  obs.frame_id = ctx.step();
  obs.time = ctx.now();
  return obs;
}

std::vector<std::pair<Eigen::Vector3i, std::string>> VoxelActuator::read_box(const Eigen::Vector3i& lo,
                                                                         const Eigen::Vector3i& hi) const {
  std::vector<std::pair<Eigen::Vector3i, std::string>> out;
  auto view = voxel_view();
  if (!view) return out;
  const Eigen::Vector3i a = lo.cwiseMin(hi).cwiseMax(view->bounds_min());
  const Eigen::Vector3i b = lo.cwiseMax(hi).cwiseMin(view->bounds_max());
  for (int x = a.x(); x <= b.x(); ++x)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int z = a.z(); z <= b.z(); ++z) {
        const Eigen::Vector3i c(x, y, z);
        if (view->solid(c)) out.emplace_back(c, view->block_at(c));
      }
  return out;
}

}  // namespace droidlet::lowlevel
