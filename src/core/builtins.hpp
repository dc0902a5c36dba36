#pragma once
// One list of every module's register_components(), so ComponentRegistry::with_builtins()
// stays the single place that knows them all. Each module adds its line here.
#include "droidlet/core/registry.hpp"

namespace droidlet::detail {
/// Calls register_components() of every module built into the library.
void register_all_builtins(ComponentRegistry& registry);
}  // namespace droidlet::detail
