#pragma once
/// @file The one context struct every hook receives. New services become new members, so a
/// user's override never breaks.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <typeindex>
#include <unordered_map>

#include "droidlet/core/clock.hpp"
#include "droidlet/core/logging.hpp"
#include "droidlet/core/observer.hpp"

namespace droidlet {

namespace runtime {
class Agent;
}
using runtime::Agent;
class Controller;
namespace memory {
class Memory;
}
namespace lowlevel {
class LowLevelMover;
}
namespace task {
class TaskScheduler;
}

/// Access to the agent's parts from inside a hook. Valid only during the call; hooks run on the
/// agent thread. Accessors for absent parts throw LogicError naming the part.
class AgentContext {
 public:
  /// The agent itself.
  Agent& agent() const { return *agent_; }
  /// The memory; throws LogicError when the agent has none.
  memory::Memory& memory() const;
  /// True when the agent has a memory.
  bool has_memory() const noexcept { return memory_ != nullptr; }
  /// The body; throws LogicError when the agent has none.
  lowlevel::LowLevelMover& mover() const;
  /// True when the agent has a mover.
  bool has_mover() const noexcept { return mover_ != nullptr; }
  /// The task scheduler (always present).
  task::TaskScheduler& tasks() const { return *tasks_; }
  /// The controller, or nullptr.
  Controller* controller() const noexcept { return controller_; }
  /// The agent clock.
  const Clock& clock() const { return *clock_; }
  /// Agent time in seconds.
  double now() const { return clock_->now(); }
  /// Steps completed before this one.
  std::uint64_t step() const noexcept { return step_; }
  /// Observers' event bus.
  const EventBus& events() const { return *events_; }
  /// The agent's logger (components have their own in ComponentArgs).
  const Logger& logger() const { return *logger_; }
  /// The agent's seeded random generator.
  std::mt19937_64& rng() const { return *rng_; }

  /// Publishes an event stamped with the current time and step.
  void publish(EventKind kind, const std::string& source, nlohmann::json data) const;
  /// The agent says `text`: to the body, to memory (once the controller records it) and to
  /// observers.
  void say(const std::string& text) const;
  /// Records a failure of `component` (log, observer event, the agent's error list).
  void report_error(const std::string& component, const std::string& message) const;

  /// An agent-specific service registered with Agent::provide<T>(), or nullptr.
  template <class T>
  T* service() const {
    auto it = services_->find(std::type_index(typeid(T)));
    return it == services_->end() ? nullptr : static_cast<T*>(it->second.get());
  }

 private:
  friend class runtime::Agent;
  Agent* agent_ = nullptr;
  memory::Memory* memory_ = nullptr;
  lowlevel::LowLevelMover* mover_ = nullptr;
  task::TaskScheduler* tasks_ = nullptr;
  Controller* controller_ = nullptr;
  const Clock* clock_ = nullptr;
  const EventBus* events_ = nullptr;
  const Logger* logger_ = nullptr;
  std::mt19937_64* rng_ = nullptr;
  const std::unordered_map<std::type_index, std::shared_ptr<void>>* services_ = nullptr;
  std::uint64_t step_ = 0;
};

}  // namespace droidlet
