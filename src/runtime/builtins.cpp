// The built-in components of the core library's modules: a core module adds one call here.
// ComponentRegistry::with_builtins() is declared in core (so a user has one name to call) and
// defined here, above every module it lists. Components (perception, sim, ...) are separate
// libraries: a program that links one adds its types with that module's register_components().
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/runtime/agent.hpp"

namespace droidlet {

ComponentRegistry ComponentRegistry::with_builtins() {
  ComponentRegistry r;
  runtime::register_components(r);
  dialogue::register_components(r);
  memory::register_components(r);
  nlu::register_components(r);
  return r;
}

}  // namespace droidlet
