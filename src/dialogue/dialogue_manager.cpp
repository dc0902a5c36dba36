// The dialogue manager: chat intake, safety, greetings, parsing, dispatch, the dialogue queue.
#include "droidlet/dialogue/dialogue_manager.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/dialogue/word_lists.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::dialogue {

void DialogueManager::Config::load(ConfigReader& r) {
  r.get("safety_phrases", safety_phrases)
      .get("replace_safety", replace_safety)
      .get("safety_reply", safety_reply)
      .get("greetings", greetings)
      .get("noop_reply", noop_reply)
      .get("offer_readings", offer_readings)
      .get("teach_hint_after", teach_hint_after)
      .get("confirm_timeout_s", confirm_timeout_s)
      .get("max_queue", max_queue)
      .get("seed", seed);
  if (max_queue < 1) throw ConfigError(json_path(r.path(), "max_queue"), "must be at least 1");
  if (teach_hint_after < 1) throw ConfigError(json_path(r.path(), "teach_hint_after"), "must be at least 1");
  if (confirm_timeout_s <= 0) throw ConfigError(json_path(r.path(), "confirm_timeout_s"), "must be positive");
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
  std::string rejected;  // why the typed reader refused the parser's form
  std::vector<std::string> history_before;
  if (chat.logical_form) {
    lf = *chat.logical_form;
  } else if (parser_) {
    auto& hist = history_[chat.speaker];
    history_before = hist;
    try {
      lf = parser_(chat.text, hist);
    } catch (const std::exception& e) {
      ctx.report_error("parser", e.what());
      lf = {{"dialogue_type", "NOOP"}};
    }
    hist.push_back(chat.text);
    if (hist.size() > 8) hist.erase(hist.begin());
    // A parser's DSL form the typed reader refuses is a misparse, not something to act on. A
    // dialogue type of the user's own (with its own handler, tutorial 7) is not the DSL's to judge.
    static const std::set<std::string> kDslTypes = {"HUMAN_GIVE_COMMAND", "GET_MEMORY", "PUT_MEMORY",
                                                    "GET_CAPABILITIES"};
    if (lf.is_object() && lf.contains("dialogue_type") && lf["dialogue_type"].is_string() &&
        kDslTypes.count(lf["dialogue_type"].get<std::string>())) {
      try {
        (void)dsl::parse_logical_form(lf);
      } catch (const Error& e) {
        rejected = e.what();
      }
    }
  } else {
    lf = {{"dialogue_type", "NOOP"}};
  }
  if (!lf.is_object() || !lf.contains("dialogue_type") || !lf["dialogue_type"].is_string()) {
    ctx.report_error("dialogue", "logical form without a dialogue_type: " + lf.dump());
    if (!chat.logical_form) rejected = "logical form without a dialogue_type";
    lf = {{"dialogue_type", "NOOP"}};
  }
  parsed_.push_back({chat, lf});
  ctx.publish(EventKind::kLogicalForm, "dialogue",
              {{"speaker", chat.speaker}, {"chat", chat.text}, {"logical_form", lf}});
  const std::string type = lf["dialogue_type"].get<std::string>();
  if (!chat.logical_form && (type == "NOOP" || !rejected.empty())) {
    not_understood(ctx, chat, lf, rejected.empty() ? "noop" : "rejected: " + rejected, history_before);
    return;
  }
  miss_streak_[chat.speaker] = 0;
  dispatch(ctx, chat, lf);
}

void DialogueManager::dispatch(AgentContext& ctx, const Chat& chat, const nlohmann::json& lf) {
  if (auto obj = build(ctx, chat, lf)) push(std::move(obj));
}

std::shared_ptr<DialogueObject> DialogueManager::build(AgentContext& ctx, const Chat& chat, const nlohmann::json& lf) {
  const std::string type = lf["dialogue_type"].get<std::string>();
  auto h = handlers_.find(type);
  if (h == handlers_.end()) {
    if (type == "NOOP") return std::make_shared<Say>(chat.speaker, config_.noop_reply);
    return std::make_shared<Say>(chat.speaker, "I don't know how to do that yet.");
  }
  try {
    return h->second(ctx, chat, lf);
  } catch (const std::exception& e) {
    ctx.report_error("dialogue handler " + type, e.what());
    return std::make_shared<Say>(chat.speaker, "Sorry, I could not handle that: " + spoken_reason(e.what()));
  }
}

void DialogueManager::teach(const std::string& text, const nlohmann::json& logical_form) {
  if (!teacher_) throw LogicError("DialogueManager::teach: no teacher set (set_teacher)");
  teacher_(text, logical_form);
}

void DialogueManager::record(AgentContext& ctx, const Misparse& m) {
  auto it = std::find_if(misparses_.begin(), misparses_.end(), [&](const Misparse& x) { return x.id == m.id; });
  if (it == misparses_.end())
    misparses_.push_back(m);
  else
    *it = m;
  for (const auto& sink : sinks_) {
    try {
      sink(ctx, m);
    } catch (const std::exception& e) {
      ctx.report_error("dialogue misparse sink", e.what());
    }
  }
}

std::string DialogueManager::miss_reply(const std::string& speaker, bool instruction) {
  const int streak = miss_streak_[speaker];
  std::vector<std::string> options;
  if (streak >= config_.teach_hint_after) {
    options = {"I still don't understand. You can teach me: label this chat in the dashboard's annotation tool "
               "(Misparses) and I'll know it next time, or say it in other words.",
               "Sorry, I still can't read that. To teach me, label it in the dashboard's annotation tool under "
               "Misparses; or try simpler words."};
  } else if (instruction) {
    options = {"I think you want me to do something, but I don't know how to do that yet.",
               "That sounds like a request, but I couldn't work out what to do."};
  } else {
    options = {config_.noop_reply, "Sorry, I didn't follow that.", "I'm not sure what you mean."};
  }
  // Never the same line twice in a row to one person.
  std::string& last = last_reply_[speaker];
  std::vector<std::string> fresh;
  for (auto& o : options)
    if (o != last) fresh.push_back(o);
  std::string reply = streak <= 1 && !instruction && config_.noop_reply != last ? config_.noop_reply : pick(fresh);
  last = reply;
  return reply;
}

void DialogueManager::not_understood(AgentContext& ctx, const Chat& chat, const nlohmann::json& lf,
                                     const std::string& reason, const std::vector<std::string>& history) {
  Misparse m;
  m.id = misparses_.empty() ? 1 : misparses_.back().id + 1;
  m.speaker = chat.speaker;
  m.text = chat.text;
  m.logical_form = lf;
  m.reason = reason;
  m.reading = nullptr;
  m.outcome = "no reading";
  m.instruction = looks_like_instruction(chat.text);
  m.time = chat.time;
  m.step = chat.step;
  ++miss_streak_[chat.speaker];
  std::optional<OfferedReading> reading;
  if (m.instruction && config_.offer_readings && reading_fn_) {
    try {
      reading = reading_fn_(chat.text, history);
    } catch (const std::exception& e) {
      ctx.report_error("dialogue reading", e.what());
    }
  }
  // Only a reading the agent could carry out is offered.
  if (reading) {
    const auto& r = reading->logical_form;
    bool ok = r.is_object() && r.contains("dialogue_type") && r["dialogue_type"].is_string() &&
              r["dialogue_type"] != "NOOP" && handlers_.count(r["dialogue_type"].get<std::string>());
    if (ok) {
      try {
        (void)dsl::parse_logical_form(r);
      } catch (const Error&) {
        ok = false;
      }
    }
    if (!ok) reading.reset();
  }
  if (!reading) {
    record(ctx, m);
    push(std::make_shared<Say>(chat.speaker, miss_reply(chat.speaker, m.instruction)));
    return;
  }
  m.reading = reading->logical_form;
  m.reading_source = reading->source;
  m.outcome = "offered";
  record(ctx, m);
  std::string lower;
  for (char c : chat.text) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  const auto tokens = dsl::tokenize(lower);
  static const std::vector<std::string> kLead = {"I'm not sure I understood.", "I didn't quite get that.",
                                                 "I may have misread that."};
  std::string lead = kLead[static_cast<std::size_t>(m.id - 1) % kLead.size()];
  const std::size_t parsed_index = parsed_.size() - 1;
  const std::uint64_t id = m.id;
  Chat as_read = chat;
  as_read.logical_form = reading->logical_form;
  auto accept = [this, as_read, parsed_index](AgentContext& c) -> std::shared_ptr<DialogueObject> {
    // What was executed for this chat is now the reading (the scenario report, the dashboard).
    if (parsed_index < parsed_.size()) parsed_[parsed_index].logical_form = *as_read.logical_form;
    c.publish(EventKind::kLogicalForm, "dialogue",
              {{"speaker", as_read.speaker}, {"chat", as_read.text}, {"logical_form", *as_read.logical_form}});
    return build(c, as_read, *as_read.logical_form);
  };
  auto outcome = [this, id](AgentContext& c, const std::string& o) {
    auto it = std::find_if(misparses_.begin(), misparses_.end(), [&](const Misparse& x) { return x.id == id; });
    if (it == misparses_.end()) return;
    Misparse updated = *it;
    updated.outcome = o;
    if (o == "confirmed") miss_streak_[updated.speaker] = 0;
    record(c, updated);
  };
  push(std::make_shared<ConfirmReading>(chat.speaker, lead + " " + reading_question(reading->logical_form, tokens),
                                        std::move(accept), std::move(outcome), config_.confirm_timeout_s));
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
