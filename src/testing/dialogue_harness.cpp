// DialogueHarness: one dialogue object stepped alone, replies from a script.
#include "droidlet/testing/dialogue_harness.hpp"

#include "droidlet/core/error.hpp"

namespace droidlet::testing {

DialogueHarness::DialogueHarness(std::shared_ptr<dialogue::DialogueObject> object)
    : own_(std::make_unique<runtime::Agent>()), agent_(own_.get()), object_(std::move(object)) {
  if (!object_) throw LogicError("DialogueHarness: null dialogue object");
}

DialogueHarness::DialogueHarness(std::shared_ptr<dialogue::DialogueObject> object, runtime::Agent& agent)
    : agent_(&agent), object_(std::move(object)) {
  if (!object_) throw LogicError("DialogueHarness: null dialogue object");
}

DialogueHarness::~DialogueHarness() = default;

DialogueHarness& DialogueHarness::reply(std::string text) {
  replies_.push_back(std::move(text));
  return *this;
}

DialogueHarness& DialogueHarness::hold_children(bool hold) {
  hold_ = hold;
  return *this;
}

bool DialogueHarness::can_step() const {
  if (object_->finished() || !pushed_.empty()) return false;
  const dialogue::DialogueObject& t = stack_.empty() ? *object_ : *stack_.back();
  return !t.awaiting_response() || !replies_.empty();
}

const dialogue::DialogueStep& DialogueHarness::step() {
  if (object_->finished()) throw LogicError("DialogueHarness: '" + object_->name() + "' has finished");
  if (!pushed_.empty())
    throw LogicError("DialogueHarness: '" + object_->name() + "' waits for the object it pushed ('" +
                     pushed_.front()->name() + "'); answer for it with finish_child()");
  AgentContext& ctx = agent_->context();
  std::shared_ptr<dialogue::DialogueObject> top = stack_.empty() ? object_ : stack_.back();
  std::optional<Chat> incoming;
  if (top->awaiting_response()) {
    if (replies_.empty())
      throw LogicError("DialogueHarness: '" + top->name() + "' awaits a reply and none is scripted");
    incoming = Chat{top->speaker(), replies_.front(), ctx.now(), ctx.step(), std::nullopt};
    replies_.pop_front();
  }
  last_ = top->step(ctx, incoming);
  ++steps_;
  stepped_.push_back(top->name());
  for (const auto& line : last_.say) said_.push_back(line);
  for (const auto& t : last_.tasks) tasks_.push_back(t);
  if (last_.finished && top != object_) {
    // The one below (the one that pushed it) receives its data, as on the dialogue queue.
    stack_.pop_back();
    (stack_.empty() ? *object_ : *stack_.back()).child_finished(ctx, last_.data);
  }
  for (const auto& p : last_.push) {
    if (!p) continue;
    if (hold_) pushed_.push_back(p);
    else stack_.push_back(p);
  }
  return last_;
}

bool DialogueHarness::run(int max_steps) {
  for (int i = 0; i < max_steps && can_step(); ++i) step();
  return object_->finished();
}

void DialogueHarness::finish_child(const nlohmann::json& data) {
  if (pushed_.empty()) throw LogicError("DialogueHarness: '" + object_->name() + "' pushed no object to finish");
  pushed_.pop_front();
  object_->child_finished(agent_->context(), data);
}

}  // namespace droidlet::testing
