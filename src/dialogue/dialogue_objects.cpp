// The agent-agnostic dialogue objects.
#include "droidlet/dialogue/dialogue_objects.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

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

ConfirmReading::ConfirmReading(std::string speaker, std::string question, Accept accept, Outcome outcome,
                               double timeout_s)
    : DialogueObject("confirm_reading", std::move(speaker)),
      question_(std::move(question)),
      accept_(std::move(accept)),
      outcome_(std::move(outcome)),
      timeout_s_(timeout_s) {}

DialogueStep ConfirmReading::on_step(AgentContext& ctx, const std::optional<Chat>&) {
  DialogueStep s;
  if (!asked_) {
    asked_ = true;
    s.say.push_back(question_);
    s.push.push_back(std::make_shared<AwaitResponse>(speaker(), timeout_s_, true));
    return s;
  }
  if (!answered_) return s;
  s.finished = true;
  const YesNo v = answer_.is_string() ? classify_yes_no(answer_.get<std::string>()) : YesNo::kUnknown;
  if (v == YesNo::kYes) {
    if (outcome_) outcome_(ctx, "confirmed");
    if (auto obj = accept_ ? accept_(ctx) : nullptr) s.push.push_back(std::move(obj));
  } else if (v == YesNo::kNo) {
    if (outcome_) outcome_(ctx, "declined");
    s.say.push_back(
        "Okay, I won't. What did you want me to do? You can say it another way, or label this chat in the "
        "dashboard's annotation tool (Misparses) and I will understand it next time.");
  } else if (outcome_) {
    outcome_(ctx, "unanswered");  // a new chat or a timeout ended the wait; the manager handles the chat
  }
  s.data = {{"confirmed", v == YesNo::kYes}};
  return s;
}

void ConfirmReading::on_child_finished(AgentContext&, const nlohmann::json& data) {
  answered_ = true;
  answer_ = data.value("response", nlohmann::json());
}

namespace {

bool is_span(const nlohmann::json& v) {
  return v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array() && v[1].size() == 2 &&
         v[1][0].is_number_integer() && v[1][1].is_number_integer();
}

// The first and last token of sentence 0 that the spans under `v` cover.
void span_bounds(const nlohmann::json& v, long& lo, long& hi) {
  if (is_span(v)) {
    if (v[0].get<long>() != 0) return;
    lo = std::min(lo, v[1][0].get<long>());
    hi = std::max(hi, v[1][1].get<long>());
    return;
  }
  if (v.is_object() || v.is_array())
    for (const auto& x : v) span_bounds(x, lo, hi);
}

bool has_fixed(const nlohmann::json& v, const std::string& value) {
  if (v.is_string()) return v.get<std::string>() == value;
  if (v.is_object() || v.is_array())
    for (const auto& x : v)
      if (has_fixed(x, value)) return true;
  return false;
}

// The chat's words a part of the form covers, with the determiners and prepositions right before
// them ("to the tower", not "tower").
std::string phrase(const nlohmann::json& part, const std::vector<std::string>& tokens, bool keep_preposition) {
  static const std::set<std::string> kDeterminers = {"the", "a", "an", "this", "that", "these", "those", "my",
                                                     "your", "his", "her", "their", "our", "some", "every", "all",
                                                     "each", "any", "one", "two", "three", "its"};
  static const std::set<std::string> kPrepositions = {"to", "at", "near", "behind", "beside", "next", "in", "on",
                                                      "into", "onto", "under", "over", "above", "below", "by",
                                                      "around", "from", "towards", "toward", "of", "between"};
  long lo = static_cast<long>(tokens.size()), hi = -1;
  span_bounds(part, lo, hi);
  const long n = static_cast<long>(tokens.size());
  if (hi < lo || lo < 0 || hi >= n) {
    if (has_fixed(part, "SPEAKER_LOOK")) return keep_preposition ? "there" : "that";
    if (has_fixed(part, "SPEAKER")) return keep_preposition ? "to you" : "you";
    if (has_fixed(part, "AGENT")) return keep_preposition ? "here" : "me";
    return "";
  }
  while (lo > 0) {
    const std::string& w = tokens[static_cast<std::size_t>(lo - 1)];
    if (kDeterminers.count(w) || (keep_preposition && kPrepositions.count(w)))
      --lo;
    else
      break;
  }
  std::string out;
  for (long i = lo; i <= hi; ++i) out += (out.empty() ? "" : " ") + tokens[static_cast<std::size_t>(i)];
  return out;
}

std::string describe_action(const nlohmann::json& a, const std::vector<std::string>& tokens) {
  static const std::map<std::string, std::string> kVerbs = {
      {"BUILD", "build"}, {"DESTROY", "destroy"}, {"MOVE", "go"},         {"DIG", "dig"},
      {"FILL", "fill"},   {"SPAWN", "spawn"},     {"DANCE", "dance"},     {"GET", "get"},
      {"SCOUT", "look for"}, {"DROP", "drop"},    {"STOP", "stop"},       {"RESUME", "carry on"},
      {"UNDO", "undo that"}, {"FREEBUILD", "finish"}, {"OTHERACTION", "do that"}};
  if (!a.is_object() || !a.contains("action_type")) return "";
  const nlohmann::json& t = a["action_type"];
  std::string type = t.is_string() ? t.get<std::string>() : t.is_object() ? t.value("fixed_value", "") : "";
  auto v = kVerbs.find(type);
  if (v == kVerbs.end()) return "";
  std::string out = v->second;
  for (const char* key : {"schematic", "reference_object"})
    if (a.contains(key))
      if (auto p = phrase(a[key], tokens, false); !p.empty()) out += " " + p;
  if (a.contains("location"))
    if (auto p = phrase(a["location"], tokens, true); !p.empty()) out += " " + p;
  if (a.contains("receiver"))
    if (auto p = phrase(a["receiver"], tokens, true); !p.empty()) out += " " + p;
  return out;
}

}  // namespace

std::string describe_reading(const nlohmann::json& lf, const std::vector<std::string>& tokens) {
  if (!lf.is_object() || !lf.contains("dialogue_type") || !lf["dialogue_type"].is_string()) return "";
  const std::string dt = lf["dialogue_type"].get<std::string>();
  if (dt == "HUMAN_GIVE_COMMAND" && lf.contains("action_sequence") && lf["action_sequence"].is_array()) {
    std::string out;
    for (const auto& a : lf["action_sequence"]) {
      std::string d = describe_action(a, tokens);
      if (d.empty()) return "";
      out += (out.empty() ? "" : " and then ") + d;
    }
    return out;
  }
  if (dt == "GET_MEMORY") {
    std::string p = phrase(lf.value("filters", nlohmann::json::object()), tokens, false);
    return p.empty() ? "answer your question" : "tell you about " + p;
  }
  if (dt == "PUT_MEMORY") {
    std::string p = phrase(lf.value("filters", nlohmann::json::object()), tokens, false);
    return p.empty() ? "remember what you told me" : "remember what you told me about " + p;
  }
  if (dt == "GET_CAPABILITIES") return "tell you what I can do";
  return "";
}

std::string reading_question(const nlohmann::json& lf, const std::vector<std::string>& tokens) {
  std::string d = describe_reading(lf, tokens);
  return d.empty() ? "I have a guess at what you meant, but cannot say it in words. Shall I try it?"
                   : "Do you want me to " + d + "?";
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
