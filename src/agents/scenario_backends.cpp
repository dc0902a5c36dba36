// The example agents' scenario backends; each agent kind adds one line.
#include "droidlet/agents/scenario_backends.hpp"

#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/agents/voxel_agent.hpp"

namespace droidlet::agents {

void register_scenario_backends(scenario::BackendRegistry& registry) {
  register_voxel_backend(registry);
  register_robot_backends(registry);
}

scenario::BackendRegistry scenario_backends() {
  scenario::BackendRegistry r;
  register_scenario_backends(r);
  return r;
}

}  // namespace droidlet::agents
