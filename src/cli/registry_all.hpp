#pragma once
// The registry the command-line program uses: the core's built-ins, every component's types and
// the testing kit.
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/testing/scripted_perception.hpp"
#ifdef DROIDLET_WITH_TRANSPORT
#include "droidlet/transport/ros2_mover.hpp"
#endif
#ifdef DROIDLET_WITH_LLM
#include "droidlet/nlu/llm_parser.hpp"
#endif

namespace droidlet::cli {

/// Built-in components, the perception modules, the simulated bodies and the testing kit's fakes.
inline ComponentRegistry full_registry() {
  ComponentRegistry r = ComponentRegistry::with_builtins();
  perception::register_components(r);
  sim::register_components(r);
  testing::register_components(r);
#ifdef DROIDLET_WITH_TRANSPORT
  transport::register_components(r);  // ros2/mover
#endif
#ifdef DROIDLET_WITH_LLM
  nlu::register_llm_components(r);  // nlu/llm
#endif
  return r;
}

}  // namespace droidlet::cli
