#pragma once
/// @file Options every example agent shares, in one struct so that a field added reaches all.

#include <cstdint>
#include <string>

#include "droidlet/dialogue/dialogue_manager.hpp"

namespace droidlet {
class ConfigReader;
}

namespace droidlet::agents {

/// Options of an example agent living in a simulated world (voxel, Locobot, Habitat-like).
struct SimAgentConfig {
  std::string name;            ///< agent name; each agent's config sets its own default
  std::uint64_t seed = 0;      ///< seeds the agent's random choices
  double dt = 0.1;             ///< simulated seconds per step
  std::string memory_path = ":memory:";  ///< SqliteMemory file
  dialogue::DialogueManager::Config dialogue;  ///< safety list, greetings, ...
  /// Reads `name`, `seed`, `dt`, `memory_path`, `dialogue`.
  void load(ConfigReader& r);
};

}  // namespace droidlet::agents
