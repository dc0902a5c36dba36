#pragma once
/// @file Agent events and their observers: the dashboard, recorders and reports hang off these,
/// not off log text.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace droidlet {

/// What happened.
enum class EventKind {
  kStep,            ///< a step finished (data: phase timings)
  kChatIn,          ///< a chat arrived (data: speaker, text)
  kChatOut,         ///< the agent said something (data: text)
  kLogicalForm,     ///< a chat was parsed (data: chat, logical_form)
  kTaskAdded,       ///< a task was scheduled (data: id, name)
  kTaskStatus,      ///< a task changed status (data: id, name, status)
  kDialogue,        ///< the dialogue queue changed (data: objects)
  kPerception,      ///< a perception module produced output (data: module, summary)
  kMemory,          ///< memory changed (data: op, node ids)
  kComponentError,  ///< a hook threw; the agent went on (data: component, message)
  kCustom,          ///< anything an extension wants to publish
};

/// Lower-case name of an event kind ("chat_in", ...).
const char* to_string(EventKind kind) noexcept;

/// One agent event.
struct AgentEvent {
  EventKind kind = EventKind::kCustom;  ///< what happened
  std::string source;                   ///< component that published it
  nlohmann::json data;                  ///< details, kind-specific
  double time = 0;                      ///< agent time
  std::uint64_t step = 0;               ///< agent step
};

/// Receives agent events on the agent thread; must return quickly (queue work elsewhere).
class AgentObserver {
 public:
  virtual ~AgentObserver() = default;
  /// Called for every published event.
  virtual void on_event(const AgentEvent& event) = 0;
};

/// Fan-out of events to observers; an observer that throws is logged and kept.
class EventBus {
 public:
  /// Adds an observer; the bus keeps it alive.
  void add(std::shared_ptr<AgentObserver> observer);
  /// Removes an observer previously added.
  void remove(const std::shared_ptr<AgentObserver>& observer);
  /// Delivers an event to every observer.
  void publish(const AgentEvent& event) const;
  /// Number of observers.
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<AgentObserver>> observers_;
};

}  // namespace droidlet
