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

}  // namespace droidlet::lowlevel
