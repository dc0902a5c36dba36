#pragma once
/// @file The example agents as scenario backends: what `droidlet run` and the Python
/// run_scenario() choose from by a scenario's "agent".

#include "droidlet/scenario/scenario.hpp"

namespace droidlet::agents {

/// Adds "voxel", "locobot" and "habitat" to `registry`.
void register_scenario_backends(scenario::BackendRegistry& registry);
/// A registry holding every example agent's backend.
scenario::BackendRegistry scenario_backends();

}  // namespace droidlet::agents
