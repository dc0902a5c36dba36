#pragma once
// The registry the command-line program uses: the library's built-ins plus the testing kit.
#include "droidlet/core/registry.hpp"
#include "droidlet/testing/scripted_perception.hpp"
#ifdef DROIDLET_WITH_TRANSPORT
#include "droidlet/transport/ros2_mover.hpp"
#endif

namespace droidlet::cli {

/// Built-in components and the testing kit's fakes.
inline ComponentRegistry full_registry() {
  ComponentRegistry r = ComponentRegistry::with_builtins();
  testing::register_components(r);
#ifdef DROIDLET_WITH_TRANSPORT
  transport::register_components(r);  // ros2/mover
#endif
  return r;
}

}  // namespace droidlet::cli
