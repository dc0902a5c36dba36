#pragma once
/// @file DialogueHarness: steps one DialogueObject alone with scripted chats, so a dialogue
/// object is unit-tested without a parser, a dialogue manager or a body.

#include <nlohmann/json.hpp>

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "droidlet/dialogue/dialogue_object.hpp"
#include "droidlet/runtime/agent.hpp"

namespace droidlet::testing {

/// Steps `object` as the DialogueManager would, but alone: a step that awaits a response gets
/// the next scripted reply (the speaker's chat); what is said and the tasks asked for are
/// recorded, not run. Objects it pushes (a confirmation's AwaitResponse) go on top of it and are
/// stepped first, handing their data down when they finish, as on the dialogue queue; with
/// hold_children(true) they are only recorded and the test answers for them with finish_child().
class DialogueHarness {
 public:
  /// Steps `object` in a context of its own (an agent with no parts: no memory, no body).
  explicit DialogueHarness(std::shared_ptr<dialogue::DialogueObject> object);
  /// Steps `object` in `agent`'s context (memory, tasks, clock of that agent).
  DialogueHarness(std::shared_ptr<dialogue::DialogueObject> object, runtime::Agent& agent);
  ~DialogueHarness();

  /// Queues the speaker's next chat, given when the object on top next awaits a response.
  DialogueHarness& reply(std::string text);
  /// Pushed objects are recorded and hold the object back instead of being stepped.
  DialogueHarness& hold_children(bool hold = true);
  /// True when step() can run: not finished, no held pushed object pending, and a reply
  /// scripted if the object on top awaits one.
  bool can_step() const;
  /// Steps the object on top (the object, or what it pushed); throws LogicError when nothing
  /// can be stepped (finished, held back, or awaiting a reply none was scripted for).
  const dialogue::DialogueStep& step();
  /// Steps while can_step(), at most `max_steps` times; true when the object finished.
  bool run(int max_steps = 100);
  /// Ends the oldest held pushed object, handing `data` to the object (child_finished).
  void finish_child(const nlohmann::json& data = nlohmann::json::object());
  /// The object stepped next: the newest pushed object still running, else the object.
  dialogue::DialogueObject& top() noexcept { return stack_.empty() ? *object_ : *stack_.back(); }

  /// The object.
  dialogue::DialogueObject& object() noexcept { return *object_; }
  /// Every line the object said, in order.
  const std::vector<std::string>& said() const noexcept { return said_; }
  /// Every task it asked for, in order (not scheduled).
  const std::vector<std::shared_ptr<task::Task>>& tasks() const noexcept { return tasks_; }
  /// Held pushed objects that finish_child() has not ended yet, oldest first.
  const std::deque<std::shared_ptr<dialogue::DialogueObject>>& pending_children() const noexcept { return pushed_; }
  /// Names of every object stepped, in step order (the object's and its children's).
  const std::vector<std::string>& stepped() const noexcept { return stepped_; }
  /// Steps taken through the harness.
  int steps() const noexcept { return steps_; }
  /// Scripted replies not yet given.
  std::size_t replies_left() const noexcept { return replies_.size(); }

 private:
  std::unique_ptr<runtime::Agent> own_;
  runtime::Agent* agent_;
  std::shared_ptr<dialogue::DialogueObject> object_;
  std::deque<std::string> replies_;
  std::deque<std::shared_ptr<dialogue::DialogueObject>> pushed_;  // held children
  std::vector<std::shared_ptr<dialogue::DialogueObject>> stack_;  // running children, newest last
  std::vector<std::string> stepped_;
  bool hold_ = false;
  std::vector<std::string> said_;
  std::vector<std::shared_ptr<task::Task>> tasks_;
  dialogue::DialogueStep last_;
  int steps_ = 0;
};

}  // namespace droidlet::testing
