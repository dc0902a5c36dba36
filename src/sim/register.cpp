// Registration of the sim module's bodies: one line per simulated body.
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"

namespace droidlet::sim {

void register_components(ComponentRegistry& registry) {
  register_voxel_sim_mover(registry);
  register_robot_sim_mover(registry);
}

}  // namespace droidlet::sim
