// Registration of the built-in scenario backends; each agent kind adds one line.
#include "scenario/backends.hpp"

namespace droidlet::scenario {

void register_builtin_backends() {}

}  // namespace droidlet::scenario
