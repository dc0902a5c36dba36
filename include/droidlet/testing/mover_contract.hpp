#pragma once
/// @file check_mover_contract: behaviour every LowLevelMover must show, for body authors' own
/// tests (see docs/writing_a_mover.md).

#include <string>
#include <vector>

#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/runtime/agent.hpp"

namespace droidlet::testing {

/// How far check_mover_contract() may drive a body.
struct MoverContractOptions {
  /// Agent steps a short command (a small turn, a look, one cell) may take before it counts as
  /// never finishing.
  int max_steps = 200;
  /// Issue motion commands (a small turn, one cell, a look). Off for a body that must not move
  /// where it stands; then only handles, polling, stop() and observe() are checked.
  bool move = true;
};

/// Exercises `mover`, which must be `agent`'s body (with the agent stepping its world, if it is
/// simulated), through the LowLevelMover interface as tasks use it: commands return at once
/// with valid, distinct handles; poll() of a handle it never gave, or of an invalid one, reads
/// failed with a message; finished states stay put; stop() leaves nothing running after one
/// step and the body still after it; capabilities() agree with the facets, and the facets'
/// queries answer; observe() gives an observation stamped with the agent's time. Each short
/// command must finish within `options.max_steps` agent steps. Returns one line per failed
/// expectation (empty when all hold); an exception the body throws propagates.
std::vector<std::string> check_mover_contract(lowlevel::LowLevelMover& mover, runtime::Agent& agent,
                                              const MoverContractOptions& options = {});

}  // namespace droidlet::testing
