#pragma once
/// @file The Locobot and Habitat-like example agents, assembled from the library's parts:
/// SqliteMemory, the simulated robot body (base, camera, arm), ground-truth or camera perception,
/// the dialogue manager and the interpreter with the robot action handlers and tasks.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/agents/sim_agent_config.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/interpreter/interpreter.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::scenario {
class BackendRegistry;
struct Scenario;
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
  /// "models" mode runs its networks on a worker thread. Off (serve): the newest frame wins and
  /// the loop keeps its rate. On (scenario runs): every frame is computed and its result written
  /// one step later, so a run's report is the same however loaded the machine is.
  bool perception_lockstep = false;
};

/// A robot agent in a shared RobotWorld (floor world, optionally with a mesh scene).
class RobotAgent {
 public:
  /// Builds the agent; in ground-truth mode every object and human is in memory from the start.
  RobotAgent(std::shared_ptr<sim::RobotWorld> world, RobotAgentConfig config = {});
  /// Builds the agent on a body that is not a world of this process (a robot-server over DDS):
  /// ground-truth perception from its observations; whoever owns the body steps it
  /// (Agent::add_world_step). world() then throws.
  RobotAgent(std::shared_ptr<lowlevel::LowLevelMover> body, RobotAgentConfig config);
  ~RobotAgent();
  RobotAgent(const RobotAgent&) = delete;
  RobotAgent& operator=(const RobotAgent&) = delete;

  /// The agent.
  Agent& agent();
  /// The world; throws LogicError for an agent built on a remote body.
  sim::RobotWorld& world();
  /// The memory.
  memory::Memory& memory();
  /// The dialogue manager.
  dialogue::DialogueManager& dialogue();
  /// The action handlers.
  interpreter::ActionRegistry& actions();
  /// In "models" mode the next step's perception computes that step's own frame before the
  /// controller runs (the scenario runner calls it before firing an event, so a question is
  /// answered from the frame of its step); a no-op in the other modes.
  void settle_perception();
  /// Reference objects in memory, as the scenario report lists them.
  nlohmann::json memory_report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The robot body of a scenario run when it lives in another process: the backend steps it,
/// forwards the scenario's events to it and reports the world state it sends back, so nothing
/// of that world is read in the agent's process.
class RemoteRobotLink {
 public:
  virtual ~RemoteRobotLink() = default;
  /// The body the agent drives.
  virtual std::shared_ptr<lowlevel::LowLevelMover> body() = 0;
  /// Names of the world's humans (the scenario's speakers), in the world's order.
  virtual std::vector<std::string> humans() const = 0;
  /// One world step at agent time `now`, before the agent perceives (Agent::add_world_step).
  virtual void step(double now) = 0;
  /// A scenario event of `speaker`: stand at `move_to`, look at `look_at` (either may be absent).
  virtual void event(const std::string& speaker, const std::optional<Eigen::Vector3d>& move_to,
                     const std::optional<Eigen::Vector3d>& look_at) = 0;
  /// The world's report object as the body last sent it.
  virtual nlohmann::json world_report() const = 0;
};

/// Makes the link of one scenario run (`habitat`: the habitat agent's world, which may have a scene).
using RemoteRobotLinkFactory = std::function<std::unique_ptr<RemoteRobotLink>(const scenario::Scenario&, bool habitat)>;

/// Replaces the "locobot" and "habitat" scenario backends with ones whose body `make` links to.
void register_remote_robot_backends(scenario::BackendRegistry& registry, RemoteRobotLinkFactory make);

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
