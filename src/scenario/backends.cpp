// Registration of the built-in scenario backends; each agent kind adds one line.
#include "scenario/backends.hpp"

#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/agents/voxel_agent.hpp"

namespace droidlet::scenario {

void register_builtin_backends() {
  agents::register_voxel_backend();
  agents::register_robot_backends();
}

}  // namespace droidlet::scenario
