#pragma once
/// @file The agent: memory, perception, controller, tasks and a body, stepped in one loop:
/// perceive → controller → tasks → clock. Its header only forward-declares the parts, so
/// including it does not pull every module in.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/clock.hpp"
#include "droidlet/core/controller.hpp"
#include "droidlet/core/observer.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet {
namespace perception {
class PerceptionModule;
class OutputWriter;
}  // namespace perception
}  // namespace droidlet

namespace droidlet::runtime {

/// Agent-wide settings.
struct AgentConfig {
  std::string name = "agent";  ///< used for the logger and reports
  std::uint64_t seed = 0;      ///< seeds the agent's random generator
  /// Exceptions from hooks are rethrown instead of recorded (for debugging tests only).
  bool rethrow_errors = false;
  /// Reads `name`, `seed`, `rethrow_errors`.
  void load(ConfigReader& r);
};

/// A failure that the agent caught and recorded instead of dying.
struct AgentError {
  std::uint64_t step = 0;  ///< agent step of the first occurrence
  std::string component;   ///< instance name of the failing component
  std::string message;     ///< what it threw (cut at Agent::kMaxErrorMessage bytes)
  std::uint64_t count = 1;      ///< occurrences folded into this entry (same component and message)
  std::uint64_t last_step = 0;  ///< agent step of the latest occurrence
};

/// Wall time spent per loop phase, accumulated over all steps (seconds).
struct PhaseTimes {
  double perceive = 0;    ///< observation + perception modules + memory commit
  double controller = 0;  ///< chats and dialogue
  double tasks = 0;       ///< task scheduler
  std::uint64_t steps = 0;  ///< steps measured
};

/// The agent. Owns its parts through their interfaces (shared_ptr, because Python may hold them
/// too); parts never own each other and reach one another through AgentContext. Single-threaded:
/// call every method from one thread.
class Agent {
 public:
  /// An agent with no parts but a task scheduler, a simulated clock (dt 0.1) and `config`.
  explicit Agent(AgentConfig config = {});
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// Builds an agent from one JSON config (see docs/architecture.md): every part named by type
  /// id; unknown ids and keys throw ConfigError naming the JSON path.
  static std::unique_ptr<Agent> from_json(const ComponentRegistry& registry,
                                          const nlohmann::json& config,
                                          const std::string& base_dir = "");

  /// Replaces the clock (default: SimulatedClock with dt 0.1).
  void set_clock(std::shared_ptr<Clock> clock);
  /// Sets the memory.
  void set_memory(std::shared_ptr<memory::Memory> memory);
  /// Sets the body: the old one (if any) is deactivated, the new one activated.
  void set_mover(std::shared_ptr<lowlevel::LowLevelMover> mover);
  /// Adds a function that steps a world this process simulates. Every step runs them first, in
  /// the order added and before observing: the world moves on its own clock (and carries out the
  /// commands its bodies queued), so bodies only command and observe. A throw is recorded
  /// against `name`, like any hook's.
  void add_world_step(std::string name, std::function<void()> step);
  /// Sets the controller.
  void set_controller(std::shared_ptr<Controller> controller);
  /// Adds a perception module; it runs when `module.due(step)`.
  void add_perception(std::shared_ptr<perception::PerceptionModule> module);
  /// Sets the writer that commits perception outputs to memory (with de-duplication).
  void set_perception_writer(std::shared_ptr<perception::OutputWriter> writer);
  /// Adds an observer of agent events.
  void add_observer(std::shared_ptr<AgentObserver> observer);
  /// Registers an agent-specific service that hooks find with `ctx.service<T>()`.
  template <class T>
  void provide(std::shared_ptr<T> service) {
    provide_raw(std::type_index(typeid(T)), std::static_pointer_cast<void>(std::move(service)));
  }

  /// The memory, or nullptr.
  memory::Memory* memory() const noexcept;
  /// The body, or nullptr.
  lowlevel::LowLevelMover* mover() const noexcept;
  /// The controller, or nullptr.
  Controller* controller() const noexcept;
  /// The task scheduler.
  task::TaskScheduler& tasks();
  /// The task scheduler.
  const task::TaskScheduler& tasks() const;
  /// The perception modules in the order they run.
  std::vector<std::shared_ptr<perception::PerceptionModule>> perception() const;
  /// The clock.
  const Clock& clock() const;
  /// The event bus.
  const EventBus& events() const;
  /// Configuration given at construction.
  const AgentConfig& config() const;

  /// Queues an incoming chat; the next controller phase takes every queued chat in order.
  void push_chat(Chat chat);
  /// The agent says `text` (to the body, observers, and the list returned by said()).
  void say(const std::string& text);
  /// Everything the agent said, in order.
  const std::vector<Chat>& said() const;

  /// Runs the loop once: perceive, controller, tasks, clock.
  void step();
  /// Runs `steps` steps.
  void run(std::uint64_t steps);
  /// Steps until `done(*this)` is true or `max_steps` ran; returns whether `done` became true.
  bool run_until(const std::function<bool(const Agent&)>& done, std::uint64_t max_steps);

  /// Steps completed.
  std::uint64_t step_count() const noexcept;
  /// Agent time in seconds.
  double now() const;
  /// True when no task is running or waiting, no chat is queued and the controller is idle.
  bool idle() const;
  /// Failures caught so far, oldest first: a bounded ring of kMaxErrors distinct failures, a
  /// failure that repeats the latest one of its component counted there instead of stored again.
  const std::vector<AgentError>& errors() const;
  /// Distinct failures kept by errors(); older ones are dropped (and counted in errors_dropped()).
  static constexpr std::size_t kMaxErrors = 256;
  /// Longest message kept per failure; the full text still goes to the log.
  static constexpr std::size_t kMaxErrorMessage = 4096;
  /// Failures dropped from the ring because it was full.
  std::uint64_t errors_dropped() const;
  /// Wall time per loop phase.
  const PhaseTimes& phase_times() const;
  /// A context for calling hooks from outside the loop (tests, tools).
  AgentContext& context();

  /// Records a failure (used by AgentContext::report_error).
  void record_error(const std::string& component, const std::string& message);

 private:
  void provide_raw(std::type_index type, std::shared_ptr<void> service);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Names the registries of the interfaces an agent is assembled from (memory, mover, perception
/// module and writer, controller), so that error messages read well.
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::runtime

namespace droidlet {
// The agent is the SDK's front door: users write droidlet::Agent.
using runtime::Agent;
using runtime::AgentConfig;
using runtime::AgentError;
using runtime::PhaseTimes;
}  // namespace droidlet
