#pragma once
/// @file The agent-agnostic dialogue objects: Say, AwaitResponse, ConfirmTask,
/// ClarifyReferenceObject, ConfirmReading, Greet, Capabilities.

#include <functional>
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

/// Offers a reading of a chat the agent did not understand: asks `question` ("Do you want me to
/// destroy the garden wall?"), waits for yes/no; on yes pushes what `accept` builds (the handler
/// of the reading), on no says so and asks how to teach it. `outcome` hears "confirmed",
/// "declined" or "unanswered". Data to the parent: {"confirmed": bool}.
class ConfirmReading : public DialogueObject {
 public:
  /// Builds the object that carries the reading out; may return nullptr.
  using Accept = std::function<std::shared_ptr<DialogueObject>(AgentContext& ctx)>;
  /// Told how the offer ended.
  using Outcome = std::function<void(AgentContext& ctx, const std::string& outcome)>;
  /// Asks `question` of `speaker`.
  ConfirmReading(std::string speaker, std::string question, Accept accept, Outcome outcome,
                 double timeout_s = 60.0);

 protected:
  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;
  void on_child_finished(AgentContext& ctx, const nlohmann::json& data) override;

 private:
  std::string question_;
  Accept accept_;
  Outcome outcome_;
  double timeout_s_;
  bool asked_ = false;
  bool answered_ = false;
  nlohmann::json answer_;
};

/// The words of a span-form logical form read back as a request ("destroy the garden wall",
/// "build a red cube", "move to the tower"), from the chat's pre-processed `tokens`; "" when it
/// cannot be said in words.
std::string describe_reading(const nlohmann::json& logical_form,
                             const std::vector<std::string>& tokens);

/// The yes/no question that offers a reading ("Do you want me to destroy the garden wall?").
std::string reading_question(const nlohmann::json& logical_form,
                             const std::vector<std::string>& tokens);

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
