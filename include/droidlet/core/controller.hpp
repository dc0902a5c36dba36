#pragma once
/// @file The controller phase of the loop: takes every incoming chat and steps dialogue. The
/// dialogue module's DialogueManager is the real one; tests can use their own.

#include <string>
#include <vector>

#include "droidlet/core/types.hpp"

namespace droidlet {

class AgentContext;

/// Turns chats into dialogue objects and tasks. Called on the agent thread only.
class Controller {
 public:
  virtual ~Controller() = default;
  Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// One controller step with every chat that arrived since the last one (none are dropped).
  void step(AgentContext& ctx, std::vector<Chat> incoming) { on_step(ctx, std::move(incoming)); }
  /// True when no dialogue object is queued (scenario `when: idle`).
  bool idle() const { return on_idle(); }
  /// True when the top dialogue object waits for an answer from `speaker`.
  bool awaiting_response_from(const std::string& speaker) const { return on_awaiting(speaker); }

 protected:
  /// The step itself.
  virtual void on_step(AgentContext& ctx, std::vector<Chat> incoming) = 0;
  /// Whether the dialogue queue is empty.
  virtual bool on_idle() const = 0;
  /// Whether an answer from `speaker` is awaited.
  virtual bool on_awaiting(const std::string& speaker) const { return false; }
};

}  // namespace droidlet
