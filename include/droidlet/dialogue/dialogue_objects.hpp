#pragma once
/// @file The agent-agnostic dialogue objects: Say, AwaitResponse, ConfirmTask,
/// ClarifyReferenceObject, Greet, Capabilities.

#include <memory>
#include <string>
#include <vector>

#include "droidlet/dialogue/dialogue_object.hpp"

namespace droidlet::dialogue {

/// Says one line and finishes.
class Say : public DialogueObject {
 public:
  /// Says `text` to `speaker`.
  Say(std::string speaker, std::string text);

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;

 private:
  std::string text_;
};

/// Waits for the speaker's next chat; finishes with data {"response": text} or, after
/// `timeout_s` of agent time, says so and finishes with {"response": null, "timeout": true}.
class AwaitResponse : public DialogueObject {
 public:
  /// Waits at most `timeout_s` seconds of agent time. With `yes_no`, only a yes/no chat is an
  /// answer; any other chat ends the wait with {"response": null, "not_an_answer": true} and is
  /// handled as a new chat.
  AwaitResponse(std::string speaker, double timeout_s = 60.0, bool yes_no = false);

  bool takes_answer(const Chat& chat) const override;

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;

 private:
  double timeout_s_;
  bool yes_no_;
  double started_ = -1;
};

/// The confirmation gate: asks `question`, waits for yes/no, and only on yes schedules `tasks`.
/// On no (or no answer) the tasks are never run. Data to the parent: {"confirmed": bool}.
class ConfirmTask : public DialogueObject {
 public:
  /// Asks `question` before scheduling `tasks`.
  ConfirmTask(std::string speaker, std::string question,
              std::vector<std::shared_ptr<task::Task>> tasks, double timeout_s = 60.0);

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;
  void on_child_finished(AgentContext& ctx, const nlohmann::json& data) override;

 private:
  std::string question_;
  std::vector<std::shared_ptr<task::Task>> tasks_;
  double timeout_s_;
  bool asked_ = false;
  bool answered_ = false;
  nlohmann::json answer_;
};

/// Points at a candidate (through an optional pointing task), asks "do you mean this?" and
/// passes {"response": "yes"|"no"|"unknown", "candidate": ...} to the object below.
class ClarifyReferenceObject : public DialogueObject {
 public:
  /// `candidate` is whatever the asking object needs back (a memory id, a point).
  ClarifyReferenceObject(std::string speaker, nlohmann::json candidate,
                         std::shared_ptr<task::Task> point_task = nullptr,
                         std::string question = "do you mean this?", double timeout_s = 60.0);

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;
  void on_child_finished(AgentContext& ctx, const nlohmann::json& data) override;

 private:
  nlohmann::json candidate_;
  std::shared_ptr<task::Task> point_task_;
  std::string question_;
  double timeout_s_;
  bool asked_ = false;
  bool answered_ = false;
  nlohmann::json answer_;
};

/// Answers a greeting.
class Greet : public DialogueObject {
 public:
  /// `goodbye` picks farewell replies instead of hellos; `seed` picks among them.
  Greet(std::string speaker, bool goodbye, std::uint64_t seed = 0);

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;

 private:
  bool goodbye_;
  std::uint64_t seed_;
};

/// Tells what the agent can do, from the actions its interpreter has handlers for.
class Capabilities : public DialogueObject {
 public:
  /// `actions` are lower-case action names ("move", "build", ...).
  Capabilities(std::string speaker, std::vector<std::string> actions);

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;

 private:
  std::vector<std::string> actions_;
};

}  // namespace droidlet::dialogue
