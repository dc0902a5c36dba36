// Scenario parsing and the runner: events fire in order, the report is built from the world and
// memory (never from the expectations).
#include "droidlet/scenario/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <mutex>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::scenario {

namespace {

Eigen::Vector3d read_point(const nlohmann::json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3 || !std::all_of(j.begin(), j.end(), [](const auto& v) { return v.is_number(); }))
    throw ConfigError(path, "expected 3 numbers, got " + j.dump());
  // Far beyond any world (the worlds bound themselves more tightly), near enough that no
  // arithmetic on it overflows an int cell index.
  constexpr double kFar = 1e6;
  return {json_number_in(j[0], json_path(path, 0), -kFar, kFar), json_number_in(j[1], json_path(path, 1), -kFar, kFar),
          json_number_in(j[2], json_path(path, 2), -kFar, kFar)};
}

Event read_event(const nlohmann::json& j, const std::string& path) {
  Event e;
  ConfigReader r(j, path);
  if (j.is_null()) throw ConfigError(path, "expected object, got null");
  if (const auto* c = r.raw("chat")) e.chat = ConfigReader::convert<std::string>(*c, json_path(path, "chat"));
  r.get("speaker", e.speaker);
  if (const auto* lf = r.raw("logical_form")) {
    if (!lf->is_object()) throw ConfigError(json_path(path, "logical_form"), "expected object, got " + json_type_name(*lf));
    e.logical_form = *lf;
  }
  if (const auto* p = r.raw("look_at")) e.look_at = read_point(*p, json_path(path, "look_at"));
  if (const auto* p = r.raw("move_to")) e.move_to = read_point(*p, json_path(path, "move_to"));
  if (const auto* w = r.raw("when")) {
    const std::string wp = json_path(path, "when");
    if (w->is_string()) {
      if (w->get<std::string>() != "idle")
        throw ConfigError(wp, "unknown value \"" + w->get<std::string>() + "\"; expected \"idle\", {\"after_steps\": N} or {\"step\": N}");
    } else if (w->is_object()) {
      ConfigReader wr(*w, wp);
      if (wr.has("after_steps") && wr.has("step")) throw ConfigError(wp, "give after_steps or step, not both");
      if (wr.has("after_steps")) {
        e.when = When::kAfterSteps;
        wr.require("after_steps", e.n);
      } else if (wr.has("step")) {
        e.when = When::kAtStep;
        wr.require("step", e.n);
      } else {
        wr.finish();
        throw ConfigError(wp, "expected {\"after_steps\": N} or {\"step\": N}");
      }
      wr.finish();
    } else {
      throw ConfigError(wp, "expected \"idle\" or an object, got " + json_type_name(*w));
    }
  }
  r.finish();
  if (!e.chat && !e.look_at && !e.move_to) throw ConfigError(path, "an event needs at least one of chat, look_at, move_to");
  if (e.logical_form && !e.chat) throw ConfigError(json_path(path, "logical_form"), "a logical form needs a chat");
  return e;
}

// The chat's words as spans of an attached logical form count them: split on white space (what
// the interpreter resolves such spans against).
std::vector<std::string> chat_words(const std::string& text) {
  std::vector<std::string> words;
  std::string w;
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!w.empty()) words.push_back(std::move(w));
      w.clear();
    } else {
      w.push_back(c);
    }
  }
  if (!w.empty()) words.push_back(std::move(w));
  return words;
}

bool small_int(const nlohmann::json& v) { return v.is_number_integer(); }

// Every span [sentence, [start, end]] of `lf` must lie inside the chat: a span past its end would
// otherwise be clamped onto other words and the scenario would run a command nobody gave.
void check_spans(const nlohmann::json& lf, const std::vector<std::string>& words, const std::string& path) {
  std::vector<std::pair<const nlohmann::json*, std::string>> todo{{&lf, path}};  // iterative walk
  while (!todo.empty()) {
    auto [j, p] = todo.back();
    todo.pop_back();
    if (j->is_array() && j->size() == 2 && small_int((*j)[0]) && (*j)[1].is_array() && (*j)[1].size() == 2 &&
        small_int((*j)[1][0]) && small_int((*j)[1][1])) {
      const auto sentence = (*j)[0].get<std::int64_t>(), a = (*j)[1][0].get<std::int64_t>(),
                 b = (*j)[1][1].get<std::int64_t>();
      const auto n = static_cast<std::int64_t>(words.size());
      if (sentence != 0)
        throw ConfigError(p, "span " + j->dump() + " refers to sentence " + std::to_string(sentence) +
                                 "; an event's logical form has only its own chat (sentence 0)");
      if (a < 0 || b < a || b >= n)
        throw ConfigError(p, "span " + j->dump() + " is outside the chat's " + std::to_string(n) +
                                 " words (indices 0 ... " + std::to_string(n - 1) + ")");
      continue;
    }
    if (j->is_object()) {
      for (auto it = j->begin(); it != j->end(); ++it) todo.emplace_back(&it.value(), json_path(p, it.key()));
    } else if (j->is_array()) {
      for (std::size_t i = 0; i < j->size(); ++i) todo.emplace_back(&(*j)[i], json_path(p, i));
    }
  }
}

}  // namespace

Scenario parse_scenario(const nlohmann::json& doc, const std::filesystem::path& dir) {
  if (!doc.is_object()) throw ConfigError("", "a scenario must be a JSON object, got " + json_type_name(doc));
  Scenario s;
  s.dir = dir;
  ConfigReader r(doc, "");
  r.get("name", s.name).get("agent", s.agent).get("seed", s.seed).get("dt", s.dt).get("max_steps", s.max_steps);
  if (const auto* w = r.raw("world")) {
    if (!w->is_object()) throw ConfigError("world", "expected object, got " + json_type_name(*w));
    s.world = *w;
  }
  if (const auto* ev = r.raw("events")) {
    if (!ev->is_array()) throw ConfigError("events", "expected array, got " + json_type_name(*ev));
    for (std::size_t i = 0; i < ev->size(); ++i) s.events.push_back(read_event((*ev)[i], json_path("events", i)));
  }
  r.finish();
  if (!(s.dt > 0)) throw ConfigError("dt", "must be positive");
  if (s.max_steps == 0) throw ConfigError("max_steps", "must be at least 1");
  return s;
}

Scenario load_scenario(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw ConfigError("", "cannot read scenario file " + file.string());
  // Bounded nesting and numbers: a mutated file gets exit 2 and a path, never a crash.
  nlohmann::json doc = read_json_file(file);
  Scenario s = parse_scenario(doc, file.parent_path());
  if (s.name.empty()) s.name = file.stem().string();
  return s;
}

ConfigError nested_config_error(const std::string& path, const std::string& message) {
  auto colon = message.find(": ");
  if (colon != std::string::npos && colon > 0 && message.find(' ') > colon) {
    std::string inner = message.substr(0, colon);
    return ConfigError(inner[0] == '[' ? path + inner : json_path(path, inner), message.substr(colon + 2));
  }
  return ConfigError(path, message);
}

nlohmann::json run_scenario(const Scenario& scn_in, const BackendRegistry& backends, const RunOptions& opt) {
  Scenario scn = scn_in;
  if (opt.seed) scn.seed = *opt.seed;
  if (opt.max_steps) scn.max_steps = *opt.max_steps;
  const BackendFactory* factory = backends.find(scn.agent);
  if (!factory) {
    std::string known;
    for (const auto& k : backends.names()) known += (known.empty() ? "" : ", ") + k;
    throw ConfigError("agent", "unknown agent \"" + scn.agent + "\"; known: " + (known.empty() ? "(none)" : known));
  }
  std::unique_ptr<Backend> be = (*factory)(scn);
  Agent& agent = be->agent();

  // Validate everything before anything runs.
  const auto speakers = be->speakers();
  std::vector<std::string> speaker_of(scn.events.size());
  for (std::size_t i = 0; i < scn.events.size(); ++i) {
    const auto& e = scn.events[i];
    const std::string path = json_path("events", i);
    if (e.speaker.empty()) {
      if (speakers.empty()) {
        if (e.chat) throw ConfigError(path, "there must be at least one player or human in the world when an event has a chat");
        throw ConfigError(path, "the world has nobody to move or turn");
      }
      speaker_of[i] = speakers.front();
    } else {
      if (std::find(speakers.begin(), speakers.end(), e.speaker) == speakers.end()) {
        std::string known;
        for (const auto& s : speakers) known += (known.empty() ? "" : ", ") + s;
        throw ConfigError(json_path(path, "speaker"), "unknown speaker \"" + e.speaker + "\"; known: " + known);
      }
      speaker_of[i] = e.speaker;
    }
    if (e.logical_form) {
      be->validate_logical_form(*e.logical_form, json_path(path, "logical_form"));
      check_spans(*e.logical_form, chat_words(*e.chat), json_path(path, "logical_form"));
    }
  }

  nlohmann::json chats = nlohmann::json::array();
  std::vector<std::size_t> agent_chats_seen{0};
  std::size_t said_seen = 0;
  auto collect_agent_chats = [&] {
    const auto& said = agent.said();
    for (; said_seen < said.size(); ++said_seen)
      chats.push_back({{"step", said[said_seen].step}, {"speaker", kAgentSpeaker}, {"text", said[said_seen].text}});
  };

  std::size_t next = 0;
  std::uint64_t step = 0, last_fire = 0;
  bool finished = false;
  auto ready = [&](std::size_t i) {
    const auto& e = scn.events[i];
    switch (e.when) {
      case When::kIdle:
        return agent.idle() || (agent.controller() && agent.controller()->awaiting_response_from(speaker_of[i]));
      case When::kAfterSteps: return step - last_fire >= e.n;
      case When::kAtStep: return step >= e.n;
    }
    return false;
  };
  while (step < scn.max_steps) {
    while (next < scn.events.size() && ready(next)) {
      const auto& e = scn.events[next];
      be->apply(e, speaker_of[next]);
      if (e.chat) {
        Chat c{speaker_of[next], *e.chat, agent.now(), step, e.logical_form};
        chats.push_back({{"step", step}, {"speaker", c.speaker}, {"text", c.text}});
        agent.push_chat(std::move(c));
      }
      last_fire = step;
      ++next;
    }
    if (next == scn.events.size() && agent.idle() && step > last_fire) {
      finished = true;
      break;
    }
    agent.step();
    be->step_world();
    collect_agent_chats();
    ++step;
  }
  if (!finished && next == scn.events.size() && agent.idle()) finished = true;

  nlohmann::json report;
  report["scenario"] = scn.name;
  report["agent"] = scn.agent;
  report["seed"] = scn.seed;
  report["steps"] = step;
  report["time"] = static_cast<double>(step) * scn.dt;
  report["finished"] = finished;
  report["chats"] = chats;
  nlohmann::json lfs = nlohmann::json::array();
  if (auto* dm = dynamic_cast<dialogue::DialogueManager*>(agent.controller())) {
    for (const auto& p : dm->parsed())
      lfs.push_back({{"step", p.chat.step}, {"chat", p.chat.text},
                     {"logical_form", be->report_logical_form(p.logical_form, p.chat)}});
  }
  report["logical_forms"] = lfs;
  // Chats the agent did not understand (what the dashboard's misparse queue receives): with the
  // reading it offered and how that ended.
  nlohmann::json misparses = nlohmann::json::array();
  if (auto* dm = dynamic_cast<dialogue::DialogueManager*>(agent.controller())) {
    for (const auto& m : dm->misparses()) {
      nlohmann::json j = {{"step", m.step},     {"speaker", m.speaker}, {"chat", m.text},
                          {"reason", m.reason}, {"outcome", m.outcome}, {"reading_source", m.reading_source}};
      Chat c{m.speaker, m.text, m.time, m.step, std::nullopt};
      j["reading"] = m.reading.is_null() ? m.reading : be->report_logical_form(m.reading, c);
      misparses.push_back(std::move(j));
    }
  }
  report["misparses"] = misparses;
  nlohmann::json tasks = nlohmann::json::array();
  for (const task::Task* t : agent.tasks().all()) {
    nlohmann::json tj = {{"name", t->name()}, {"status", task::to_string(t->status())},
                         {"created_step", t->created_step()}};
    tj["ended_step"] = task::is_terminal(t->status()) ? nlohmann::json(t->ended_step()) : nlohmann::json(nullptr);
    if (!t->failure().empty()) tj["failure"] = t->failure();
    tasks.push_back(tj);
  }
  report["tasks"] = tasks;
  report["world"] = be->world_report();
  report["memory"] = be->memory_report();
  nlohmann::json errors = nlohmann::json::array();
  for (const auto& e : agent.errors()) errors.push_back(e.component + ": " + e.message);
  report["errors"] = errors;
  return report;
}

}  // namespace droidlet::scenario
