// The built-in components of every module. A module adds one call here.
#include "droidlet/core/agent.hpp"
#include "core/builtins.hpp"
#include "droidlet/perception/perception.hpp"

namespace droidlet::detail {

void register_all_builtins(ComponentRegistry& registry) {
  droidlet::register_components(registry);
  perception::register_components(registry);
}

}  // namespace droidlet::detail
