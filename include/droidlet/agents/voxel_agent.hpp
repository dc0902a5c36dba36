#pragma once
/// @file The voxel-world (CraftAssist-like) example agent, assembled from the library's parts:
/// SqliteMemory, the voxel body and heuristic perception, a memory writer that keeps block
/// objects as connected components, the dialogue manager, the interpreter with the voxel action
/// handlers, and the voxel tasks.

#include <memory>
#include <string>
#include <vector>

#include "droidlet/agents/sim_agent_config.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/interpreter/interpreter.hpp"

namespace droidlet::scenario {
class BackendRegistry;
}

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
namespace sim {
class VoxelWorld;
}
namespace memory {
class Memory;
}
namespace lowlevel {
class LowLevelMover;
}
}  // namespace droidlet

namespace droidlet::agents {

/// What the agent does on its own after idling a while (droidlet's maybe_run_slow_defaults).
/// Off by default, so scenarios and tests stay deterministic; a served agent may turn it on.
struct IdleBehaviourConfig {
  bool enabled = false;       ///< run idle behaviours at all
  double after_seconds = 30;  ///< idle (no task, chat or dialogue) this long before one starts
  /// Chosen from at random (seeded): "come_to_player" (walk to the nearest player) and
  /// "build_random_shape" (a small shape of a random colour in front of the agent), droidlet's
  /// two voxel defaults.
  std::vector<std::string> behaviours = {"come_to_player", "build_random_shape"};
  /// Reads `enabled`, `after_seconds`, `behaviours`; an unknown behaviour is a ConfigError.
  void load(ConfigReader& r);
};

/// Options of the voxel agent (the shared ones; the name defaults to "voxel").
struct VoxelAgentConfig : SimAgentConfig {
  VoxelAgentConfig() { name = "voxel"; }
  IdleBehaviourConfig idle;  ///< idle behaviours (off by default)
  /// Reads the shared keys and `idle`.
  void load(ConfigReader& r);
};

/// A voxel agent living in a shared VoxelWorld.
class VoxelAgent {
 public:
  /// Builds the agent in `world` (the world's known objects go into memory as block objects).
  VoxelAgent(std::shared_ptr<sim::VoxelWorld> world, VoxelAgentConfig config = {});
  /// Builds the agent with another body (a game server's): `world` describes the start (objects
  /// and blocks for memory), `body` acts and sees through its voxel facet (voxel_view, spawn_mob).
  VoxelAgent(std::shared_ptr<sim::VoxelWorld> world, VoxelAgentConfig config,
             std::unique_ptr<lowlevel::LowLevelMover> body);
  ~VoxelAgent();
  VoxelAgent(const VoxelAgent&) = delete;
  VoxelAgent& operator=(const VoxelAgent&) = delete;

  /// The agent.
  Agent& agent();
  /// The world.
  sim::VoxelWorld& world();
  /// The memory.
  memory::Memory& memory();
  /// The dialogue manager.
  dialogue::DialogueManager& dialogue();
  /// The action handlers (add your own here).
  interpreter::ActionRegistry& actions();
  /// Sets the parser for chats without a logical form.
  void set_parser(dialogue::ParseFn parser);
  /// Reference objects in memory, as the scenario report lists them.
  nlohmann::json memory_report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Adds BUILD (incl. copy), DESTROY, DIG, FILL, SPAWN and the voxel hooks (move, turn, look,
/// point, dances) to `registry`.
void add_voxel_handlers(interpreter::ActionRegistry& registry);

/// Registers the "voxel" scenario backend.
void register_voxel_backend(scenario::BackendRegistry& registry);

}  // namespace droidlet::agents
