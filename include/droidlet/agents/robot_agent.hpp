#pragma once
/// @file The Locobot and Habitat-like example agents, assembled from the library's parts:
/// SqliteMemory, the simulated robot body (base, camera, arm), ground-truth or camera perception,
/// the dialogue manager and the interpreter with the robot action handlers and tasks.

#include <memory>
#include <string>

#include "droidlet/agents/sim_agent_config.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/interpreter/interpreter.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::scenario {
class BackendRegistry;
}

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
namespace sim {
class RobotWorld;
}
namespace memory {
class Memory;
}
}  // namespace droidlet

namespace droidlet::agents {

/// Options of the robot agents (the shared ones; the name defaults to "locobot").
struct RobotAgentConfig : SimAgentConfig {
  RobotAgentConfig() { name = "locobot"; }
};

/// A robot agent in a shared RobotWorld (floor world, optionally with a mesh scene).
class RobotAgent {
 public:
  /// Builds the agent; in ground-truth mode every object and human is in memory from the start.
  RobotAgent(std::shared_ptr<sim::RobotWorld> world, RobotAgentConfig config = {});
  ~RobotAgent();
  RobotAgent(const RobotAgent&) = delete;
  RobotAgent& operator=(const RobotAgent&) = delete;

  /// The agent.
  Agent& agent();
  /// The world.
  sim::RobotWorld& world();
  /// The memory.
  memory::Memory& memory();
  /// The dialogue manager.
  dialogue::DialogueManager& dialogue();
  /// The action handlers.
  interpreter::ActionRegistry& actions();
  /// Reference objects in memory, as the scenario report lists them.
  nlohmann::json memory_report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Adds MOVE, GET (and bring), DROP, SCOUT and the robot hooks (turn, look, point, dances).
void add_robot_handlers(interpreter::ActionRegistry& registry);

/// A task that issues one body command once and polls its handle until it is done.
class BodyCommandTask : public task::Task {
 public:
  /// A task called `name` issuing `command`.
  BodyCommandTask(std::string name, std::function<lowlevel::MoveHandle(lowlevel::LowLevelMover&)> command);

 protected:
  task::StepStatus on_step(AgentContext& ctx) override;
  void on_pause(AgentContext& ctx) override;
  void on_resume(AgentContext& ctx) override;
  void on_cancel(AgentContext& ctx) override;

 private:
  std::function<lowlevel::MoveHandle(lowlevel::LowLevelMover&)> command_;
  lowlevel::MoveHandle pending_;
};

/// Registers the "locobot" and "habitat" scenario backends.
void register_robot_backends(scenario::BackendRegistry& registry);

}  // namespace droidlet::agents
