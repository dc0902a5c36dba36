// The built-in components of every module: the one place that knows them all. A module adds
// one call here. ComponentRegistry::with_builtins() is declared in core (so a user has one name
// to call) and defined here, above every module it lists.
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/perception/voxel_perception.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"

namespace droidlet {

ComponentRegistry ComponentRegistry::with_builtins() {
  ComponentRegistry r;
  runtime::register_components(r);
  dialogue::register_components(r);
  sim::register_components(r);
  perception::register_components(r);
  memory::register_components(r);
  nlu::register_components(r);
  return r;
}

}  // namespace droidlet
