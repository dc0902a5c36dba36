// The dialogue manager: chat intake, safety, greetings, parsing, dispatch, the dialogue queue.
#include "droidlet/dialogue/dialogue_manager.hpp"

#include <algorithm>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/dialogue/word_lists.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::dialogue {

void DialogueManager::Config::load(ConfigReader& r) {
  r.get("safety_phrases", safety_phrases)
      .get("replace_safety", replace_safety)
      .get("safety_reply", safety_reply)
      .get("greetings", greetings)
      .get("noop_reply", noop_reply)
      .get("max_queue", max_queue)
      .get("seed", seed);
  if (max_queue < 1) throw ConfigError(json_path(r.path(), "max_queue"), "must be at least 1");
}

namespace {
SafetyFilter make_filter(const DialogueManager::Config& c) {
  std::vector<std::string> phrases = c.safety_phrases;
  if (!c.replace_safety) {
    const auto& d = SafetyFilter::default_phrases();
    phrases.insert(phrases.end(), d.begin(), d.end());
  }
  return SafetyFilter(phrases);
}
}  // namespace

DialogueManager::DialogueManager() : DialogueManager(Config{}) {}

DialogueManager::DialogueManager(Config config)
    : config_(std::move(config)), safety_(make_filter(config_)), rng_state_(config_.seed * 2654435761u + 1) {}

DialogueManager::DialogueManager(const ComponentArgs& args, Config config)
    : DialogueManager(std::move(config)) {
  if (config_.seed == 0) rng_state_ = args.seed * 2654435761u + 1;
}

DialogueManager::~DialogueManager() = default;

void DialogueManager::set_handler(const std::string& dialogue_type, DialogueHandler handler) {
  handlers_[dialogue_type] = std::move(handler);
}

void DialogueManager::push(std::shared_ptr<DialogueObject> object) {
  if (!object) throw LogicError("DialogueManager::push: null object");
  // Insert above every object of lower or equal priority: the newest of a priority is on top.
  auto it = std::find_if(queue_.begin(), queue_.end(),
                         [&](const auto& o) { return o->priority() > object->priority(); });
  queue_.insert(it, std::move(object));
}

std::vector<std::shared_ptr<DialogueObject>> DialogueManager::queue() const {
  return {queue_.rbegin(), queue_.rend()};
}

std::shared_ptr<DialogueObject> DialogueManager::top() const {
  return queue_.empty() ? nullptr : queue_.back();
}

void DialogueManager::clear() {
  queue_.clear();
  pending_response_.clear();
}

bool DialogueManager::on_awaiting(const std::string& speaker) const {
  auto t = top();
  return t && t->awaiting_response() && t->speaker() == speaker;
}

std::string DialogueManager::pick(const std::vector<std::string>& options) {
  rng_state_ = rng_state_ * 6364136223846793005ull + 1442695040888963407ull;
  return options[(rng_state_ >> 33) % options.size()];
}

void DialogueManager::handle_chat(AgentContext& ctx, const Chat& chat) {
  // A chat no person types (a megabyte of text) is answered politely, not parsed or stored.
  if (chat.text.size() > kMaxChatBytes && !chat.logical_form) {
    ctx.logger().info("refused a chat of {} bytes from {}", chat.text.size(), chat.speaker);
    push(std::make_shared<Say>(chat.speaker, "That message is too long for me (" + std::to_string(chat.text.size()) +
                                                 " characters); please say it in at most " +
                                                 std::to_string(kMaxChatBytes) + "."));
    return;
  }
  if (recorder_) recorder_(ctx, chat);
  // An answer to a waiting question goes to the question. A chat that is no answer to it (a
  // new command or question after "undo that?") ends the question and is handled as new.
  auto t = top();
  if (t && t->awaiting_response() && t->speaker() == chat.speaker && !pending_response_.count(t.get())) {
    pending_response_[t.get()] = chat;
    if (t->takes_answer(chat)) return;
    ctx.logger().info("'{}' is not an answer to {}; handling it as a new chat", chat.text, t->name());
  }
  if (static_cast<int>(queue_.size()) >= config_.max_queue) {
    push(std::make_shared<Say>(chat.speaker, "I'm busy with too many things; please ask again later."));
    return;
  }
  if (std::string bad = safety_.find(chat.text); !bad.empty()) {
    ctx.logger().info("refused an unsafe chat from {}", chat.speaker);
    push(std::make_shared<Say>(chat.speaker, config_.safety_reply));
    return;
  }
  if (config_.greetings && !chat.logical_form) {
    Greeting g = classify_greeting(chat.text);
    if (g != Greeting::kNone) {
      push(std::make_shared<Greet>(chat.speaker, g == Greeting::kGoodbye, rng_state_++));
      return;
    }
  }
  nlohmann::json lf;
  if (chat.logical_form) {
    lf = *chat.logical_form;
  } else if (parser_) {
    auto& hist = history_[chat.speaker];
    try {
      lf = parser_(chat.text, hist);
    } catch (const std::exception& e) {
      ctx.report_error("parser", e.what());
      lf = {{"dialogue_type", "NOOP"}};
    }
    hist.push_back(chat.text);
    if (hist.size() > 8) hist.erase(hist.begin());
  } else {
    lf = {{"dialogue_type", "NOOP"}};
  }
  if (!lf.is_object() || !lf.contains("dialogue_type") || !lf["dialogue_type"].is_string()) {
    ctx.report_error("dialogue", "logical form without a dialogue_type: " + lf.dump());
    lf = {{"dialogue_type", "NOOP"}};
  }
  parsed_.push_back({chat, lf});
  ctx.publish(EventKind::kLogicalForm, "dialogue",
              {{"speaker", chat.speaker}, {"chat", chat.text}, {"logical_form", lf}});
  const std::string type = lf["dialogue_type"].get<std::string>();
  auto h = handlers_.find(type);
  if (h == handlers_.end()) {
    if (type == "NOOP")
      push(std::make_shared<Say>(chat.speaker, config_.noop_reply));
    else
      push(std::make_shared<Say>(chat.speaker, "I don't know how to do that yet."));
    return;
  }
  std::shared_ptr<DialogueObject> obj;
  try {
    obj = h->second(ctx, chat, lf);
  } catch (const std::exception& e) {
    ctx.report_error("dialogue handler " + type, e.what());
    obj = std::make_shared<Say>(chat.speaker, "Sorry, I could not handle that: " + spoken_reason(e.what()));
  }
  if (obj) push(std::move(obj));
}

void DialogueManager::apply(AgentContext& ctx, const std::shared_ptr<DialogueObject>& obj,
                            DialogueStep step) {
  for (const auto& line : step.say) {
    ctx.say(line);
    if (recorder_) recorder_(ctx, Chat{kAgentSpeaker, line, ctx.now(), ctx.step(), std::nullopt});
  }
  for (auto& t : step.tasks) {
    try {
      ctx.tasks().add(ctx, std::move(t));
    } catch (const std::exception& e) {
      ctx.report_error("dialogue " + obj->name(), e.what());
    }
  }
  if (step.finished) {
    auto it = std::find(queue_.begin(), queue_.end(), obj);
    if (it != queue_.end()) {
      std::size_t idx = static_cast<std::size_t>(it - queue_.begin());
      queue_.erase(it);
      pending_response_.erase(obj.get());
      // The object below (the one that pushed this) receives the data.
      if (idx > 0 && idx <= queue_.size()) queue_[idx - 1]->child_finished(ctx, step.data);
    }
  }
  for (auto& child : step.push) {
    if (child) push(std::move(child));
  }
  ctx.publish(EventKind::kDialogue, "dialogue", [&] {
    nlohmann::json q = nlohmann::json::array();
    for (auto it = queue_.rbegin(); it != queue_.rend(); ++it)
      q.push_back({{"name", (*it)->name()}, {"speaker", (*it)->speaker()},
                   {"awaiting", (*it)->awaiting_response()}});
    return nlohmann::json{{"queue", q}};
  }());
}

void DialogueManager::on_step(AgentContext& ctx, std::vector<Chat> incoming) {
  for (const auto& chat : incoming) handle_chat(ctx, chat);
  // Finished objects leave; then the top one steps (with its answer, if one arrived).
  while (!queue_.empty() && queue_.back()->finished()) {
    pending_response_.erase(queue_.back().get());
    queue_.pop_back();
  }
  auto t = top();
  if (!t) return;
  std::optional<Chat> answer;
  if (auto it = pending_response_.find(t.get()); it != pending_response_.end()) {
    answer = it->second;
    pending_response_.erase(it);
  }
  DialogueStep step = t->step(ctx, answer);
  apply(ctx, t, std::move(step));
}

void register_components(ComponentRegistry& registry) {
  registry.of<Controller>("controller")
      .add<DialogueManager>("dialogue/manager",
                            "Chat queue, safety filter, greetings, parser dispatch, dialogue queue");
}

}  // namespace droidlet::dialogue
