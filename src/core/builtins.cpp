// The built-in components of every module. A module adds one call here.
#include "droidlet/core/agent.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "core/builtins.hpp"
#include "droidlet/lowlevel/voxel_sim_mover.hpp"
#include "droidlet/perception/voxel_perception.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/lowlevel/robot_sim_mover.hpp"
#include "droidlet/perception/perception.hpp"

namespace droidlet::detail {

void register_all_builtins(ComponentRegistry& registry) {
  droidlet::register_components(registry);
  dialogue::register_components(registry);
  lowlevel::register_components(registry);
  perception::register_components(registry);
  droidlet::memory::register_components(registry);
  droidlet::nlu::register_components(registry);
}

}  // namespace droidlet::detail
