// Registration of the lowlevel module's movers: one line per body, so every branch adds its
// own call here.
#include "droidlet/lowlevel/robot_sim_mover.hpp"
#include "droidlet/lowlevel/voxel_sim_mover.hpp"

namespace droidlet::lowlevel {

void register_components(ComponentRegistry& registry) {
  register_voxel_sim_mover(registry);
  register_robot_sim_mover(registry);
}

}  // namespace droidlet::lowlevel
