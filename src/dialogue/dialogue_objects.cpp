// The agent-agnostic dialogue objects.
#include "droidlet/dialogue/dialogue_objects.hpp"

#include <fmt/format.h>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/dialogue/word_lists.hpp"

namespace droidlet::dialogue {

namespace {
const char* yes_no_text(YesNo v) {
  return v == YesNo::kYes ? "yes" : v == YesNo::kNo ? "no" : "unknown";
}
}  // namespace

Say::Say(std::string speaker, std::string text)
    : DialogueObject("say", std::move(speaker)), text_(std::move(text)) {}

DialogueStep Say::on_step(AgentContext&, const std::optional<Chat>&) {
  DialogueStep s;
  s.say.push_back(text_);
  s.finished = true;
  return s;
}

AwaitResponse::AwaitResponse(std::string speaker, double timeout_s, bool yes_no)
    : DialogueObject("await_response", std::move(speaker)), timeout_s_(timeout_s), yes_no_(yes_no) {}

bool AwaitResponse::takes_answer(const Chat& chat) const {
  return !yes_no_ || classify_yes_no(chat.text) != YesNo::kUnknown;
}

DialogueStep AwaitResponse::on_step(AgentContext& ctx, const std::optional<Chat>& incoming) {
  DialogueStep s;
  if (started_ < 0) started_ = ctx.now();
  if (incoming) {
    s.finished = true;
    // The chat was something else; the manager handles it as a new chat, so say nothing here.
    if (!takes_answer(*incoming))
      s.data = {{"response", nullptr}, {"not_an_answer", true}};
    else
      s.data = {{"response", incoming->text}};
    return s;
  }
  if (ctx.now() - started_ >= timeout_s_) {
    s.finished = true;
    s.say.push_back("Okay! I'll stop waiting for you to answer that.");
    s.data = {{"response", nullptr}, {"timeout", true}};
    return s;
  }
  s.awaiting_response = true;
  return s;
}

ConfirmTask::ConfirmTask(std::string speaker, std::string question,
                         std::vector<std::shared_ptr<task::Task>> tasks, double timeout_s)
    : DialogueObject("confirm_task", std::move(speaker)),
      question_(std::move(question)),
      tasks_(std::move(tasks)),
      timeout_s_(timeout_s) {}

DialogueStep ConfirmTask::on_step(AgentContext&, const std::optional<Chat>&) {
  DialogueStep s;
  if (!asked_) {
    asked_ = true;
    s.say.push_back(question_);
    s.push.push_back(std::make_shared<AwaitResponse>(speaker(), timeout_s_, true));
    return s;
  }
  if (!answered_) return s;  // the AwaitResponse above us has not finished yet
  s.finished = true;
  bool yes = answer_.is_string() && classify_yes_no(answer_.get<std::string>()) == YesNo::kYes;
  if (yes) {
    s.tasks = std::move(tasks_);
    s.say.push_back("ok");
  } else if (!answer_.is_null()) {
    s.say.push_back("ok, I won't do it.");
  }
  s.data = {{"confirmed", yes}};
  return s;
}

void ConfirmTask::on_child_finished(AgentContext&, const nlohmann::json& data) {
  answered_ = true;
  answer_ = data.value("response", nlohmann::json());
}

ClarifyReferenceObject::ClarifyReferenceObject(std::string speaker, nlohmann::json candidate,
                                               std::shared_ptr<task::Task> point_task,
                                               std::string question, double timeout_s)
    : DialogueObject("clarify_reference_object", std::move(speaker)),
      candidate_(std::move(candidate)),
      point_task_(std::move(point_task)),
      question_(std::move(question)),
      timeout_s_(timeout_s) {}

DialogueStep ClarifyReferenceObject::on_step(AgentContext&, const std::optional<Chat>&) {
  DialogueStep s;
  if (!asked_) {
    asked_ = true;
    if (point_task_) s.tasks.push_back(point_task_);
    s.say.push_back(question_);
    s.push.push_back(std::make_shared<AwaitResponse>(speaker(), timeout_s_, true));
    return s;
  }
  if (!answered_) return s;
  s.finished = true;
  YesNo v = answer_.is_string() ? classify_yes_no(answer_.get<std::string>()) : YesNo::kUnknown;
  s.data = {{"response", yes_no_text(v)}, {"candidate", candidate_}};
  return s;
}

void ClarifyReferenceObject::on_child_finished(AgentContext&, const nlohmann::json& data) {
  answered_ = true;
  answer_ = data.value("response", nlohmann::json());
}

Greet::Greet(std::string speaker, bool goodbye, std::uint64_t seed)
    : DialogueObject("greet", std::move(speaker)), goodbye_(goodbye), seed_(seed) {}

DialogueStep Greet::on_step(AgentContext&, const std::optional<Chat>&) {
  static const std::vector<std::string> kHello = {"hi there!", "hello", "hey", "hi"};
  static const std::vector<std::string> kBye = {"goodbye", "bye", "see you next time!"};
  const auto& options = goodbye_ ? kBye : kHello;
  DialogueStep s;
  s.say.push_back(options[seed_ % options.size()]);
  s.finished = true;
  return s;
}

Capabilities::Capabilities(std::string speaker, std::vector<std::string> actions)
    : DialogueObject("capabilities", std::move(speaker)), actions_(std::move(actions)) {}

DialogueStep Capabilities::on_step(AgentContext&, const std::optional<Chat>&) {
  DialogueStep s;
  s.finished = true;
  if (actions_.empty()) {
    s.say.push_back("I can chat, but I have no actions I can take yet.");
    return s;
  }
  std::string list;
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    if (i > 0) list += i + 1 == actions_.size() ? " and " : ", ";
    list += actions_[i];
  }
  s.say.push_back("I can " + list + ". You can also ask me questions about what I see, or tell me "
                  "what things are called.");
  return s;
}

}  // namespace droidlet::dialogue
