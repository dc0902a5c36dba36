#pragma once
/// @file DialogueObject: one conversational thing the agent is doing (answer a question, ask for
/// confirmation, interpret a command). Users subclass it and write on_step().

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/types.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet {
class AgentContext;
class ConfigReader;
}  // namespace droidlet

namespace droidlet::dialogue {

class DialogueObject;

/// What one step of a dialogue object produced.
struct DialogueStep {
  std::vector<std::string> say;  ///< lines the agent says, in order
  bool finished = false;         ///< the object is done and leaves the queue
  bool awaiting_response = false;  ///< wait for the speaker's next chat before stepping again
  std::vector<std::shared_ptr<task::Task>> tasks;  ///< tasks to schedule
  /// Objects pushed on top of this one (it waits until they finish), e.g. a clarification.
  std::vector<std::shared_ptr<DialogueObject>> push;
  /// Handed to the object below when this one finishes (the answer to a clarification).
  nlohmann::json data;
};

/// One entry of the dialogue queue. Stepped on the agent thread by the DialogueManager; the
/// driver counts steps, ends an object that runs longer than max_steps, and turns an exception
/// from on_step() into a finished step that apologises.
class DialogueObject {
 public:
  /// Options common to every dialogue object.
  struct Config {
    int priority = 0;     ///< higher is stepped first
    int max_steps = 500;  ///< ended with a message after this many steps (steps spent awaiting an answer do not count)
    /// Reads `priority` and `max_steps`.
    void load(ConfigReader& r);
  };

  /// An object called `name`, talking with `speaker`.
  DialogueObject(std::string name, std::string speaker);
  /// An object with options.
  DialogueObject(std::string name, std::string speaker, Config config);
  virtual ~DialogueObject();
  DialogueObject(const DialogueObject&) = delete;
  DialogueObject& operator=(const DialogueObject&) = delete;

  /// One step. `incoming` is the speaker's chat when the object awaited one and it arrived.
  DialogueStep step(AgentContext& ctx, const std::optional<Chat>& incoming);
  /// Passes the data of a finished child (pushed object) to this one.
  void child_finished(AgentContext& ctx, const nlohmann::json& data);

  /// The object's name ("interpreter", "confirm_task", ...).
  const std::string& name() const noexcept { return name_; }
  /// The person this dialogue is with.
  const std::string& speaker() const noexcept { return speaker_; }
  /// Priority in the queue.
  int priority() const noexcept { return config_.priority; }
  /// True once a step returned finished.
  bool finished() const noexcept { return finished_; }
  /// True while it waits for the speaker's next chat.
  bool awaiting_response() const noexcept { return awaiting_; }
  /// Steps taken so far (not counting those spent awaiting a response).
  int steps_taken() const noexcept { return steps_; }
  /// Agent time at which it started awaiting a response (for timeouts).
  double awaiting_since() const noexcept { return awaiting_since_; }
  /// Whether `chat` answers what this object awaits. When false the manager still hands it the
  /// chat (so a question can end) but also handles it as a new chat: "how many cubes are
  /// there" after "undo that?" is a question, not a no. Default: every chat is an answer.
  virtual bool takes_answer(const Chat& chat) const { return true; }

 protected:
  /// The object's work for one step.
  virtual DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) = 0;
  /// Receives the data of a child that finished; default ignores it.
  virtual void on_child_finished(AgentContext& ctx, const nlohmann::json& data) {}
  /// What to say when max_steps is exceeded.
  virtual std::string on_timeout_message() const { return "I'm giving up on that, sorry."; }

 private:
  std::string name_;
  std::string speaker_;
  Config config_;
  bool finished_ = false;
  bool awaiting_ = false;
  double awaiting_since_ = 0;
  int steps_ = 0;
};

}  // namespace droidlet::dialogue
