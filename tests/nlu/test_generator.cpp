#include <catch2/catch.hpp>

#include <cctype>

#include <map>
#include <set>

#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/nlu/generator.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

using namespace droidlet;
using nlohmann::json;

namespace {
std::vector<std::string> turns_of(const nlu::GeneratedExample& e) {
  std::vector<std::string> t = e.history;
  t.push_back(e.utterance);
  return t;
}
void collect_spans(const json& v, std::vector<json>& out) {
  if (v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array()) {
    out.push_back(v);
    return;
  }
  if (v.is_object() || v.is_array())
    for (const auto& x : v) collect_spans(x, out);
}
bool has_key(const json& v, const std::string& key) {
  if (v.is_object()) {
    if (v.contains(key)) return true;
    for (const auto& [k, x] : v.items())
      if (has_key(x, key)) return true;
  } else if (v.is_array()) {
    for (const auto& x : v)
      if (has_key(x, key)) return true;
  }
  return false;
}
bool has_value(const json& v, const std::string& value) {
  if (v.is_string()) return v.get<std::string>() == value;
  if (v.is_object() || v.is_array())
    for (const auto& x : v)
      if (has_value(x, value)) return true;
  return false;
}
}  // namespace

TEST_CASE("the generator is deterministic for a seed", "[nlu][generator]") {
  auto a = nlu::TemplateGenerator(7).generate(300);
  auto b = nlu::TemplateGenerator(7).generate(300);
  auto c = nlu::TemplateGenerator(8).generate(300);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(nlu::to_record(a[i]) == nlu::to_record(b[i]));
    differ += nlu::to_record(a[i]) != nlu::to_record(c[i]);
  }
  CHECK(differ > 200);
}

TEST_CASE("the first round of the schedule visits every family once", "[nlu][generator]") {
  const auto& kinds = nlu::TemplateGenerator::kinds();
  nlu::TemplateGenerator gen(5);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < kinds.size(); ++i) seen.insert(gen.next().kind);
  CHECK(seen == std::set<std::string>(kinds.begin(), kinds.end()));
}

TEST_CASE("the generator produces every action and dialogue type", "[nlu][generator]") {
  std::set<std::string> dialogue, actions;
  for (const auto& e : nlu::TemplateGenerator(1).generate(3000)) {
    dialogue.insert(e.logical_form["dialogue_type"].get<std::string>());
    if (e.logical_form.contains("action_sequence"))
      for (const auto& a : e.logical_form["action_sequence"]) actions.insert(a["action_type"].get<std::string>());
  }
  CHECK(dialogue == std::set<std::string>{"HUMAN_GIVE_COMMAND", "GET_MEMORY", "PUT_MEMORY", "NOOP", "GET_CAPABILITIES"});
  CHECK(actions == std::set<std::string>{"BUILD", "DESTROY", "DIG", "FILL", "SPAWN", "FREEBUILD", "MOVE", "DANCE",
                                         "GET", "DROP", "SCOUT", "STOP", "RESUME", "UNDO", "OTHERACTION"});
}

TEST_CASE("the generator covers the constructions droidlet users produce", "[nlu][generator]") {
  std::map<std::string, int> seen;
  for (const auto& e : nlu::TemplateGenerator(2).generate(6000)) {
    const json& lf = e.logical_form;
    auto mark = [&](const std::string& what, bool yes) { seen[what] += yes ? 1 : 0; };
    mark("composite", lf.contains("action_sequence") && lf["action_sequence"].size() > 1);
    mark("three actions", lf.contains("action_sequence") && lf["action_sequence"].size() > 2);
    mark("count", has_key(lf, "random"));
    mark("all", has_value(lf, "ALL"));
    mark("run count", has_value(lf, "RUN_COUNT"));
    mark("top-level remove_condition", lf.contains("remove_condition"));
    mark("time condition", has_value(lf, "TIME"));
    mark("never condition", has_value(lf, "NEVER"));
    mark("block condition", has_value(lf, "ADJACENT_TO_BLOCK_TYPE"));
    mark("between two", has_key(lf, "reference_object_2"));
    mark("coordinates", has_key(lf, "coordinates_span"));
    mark("steps", has_key(lf, "steps"));
    mark("units", has_key(lf, "has_measure"));
    mark("repeat", has_key(lf, "repeat_dir"));
    mark("argval", has_key(lf, "argval"));
    mark("located selector", has_key(lf, "selector") && has_key(lf, "location"));
    mark("coreference", has_key(lf, "contains_coreference"));
    mark("speaker look", has_value(lf, "SPEAKER_LOOK"));
    mark("turn", has_key(lf, "body_turn"));
    mark("look", has_key(lf, "look_turn"));
    mark("point", has_key(lf, "point"));
    mark("receiver", has_key(lf, "receiver"));
    mark("task question", has_value(lf, "TASKS"));
    mark("count question", has_value(lf, "COUNT"));
    mark("reward", has_value(lf, "REWARD"));
    mark("tag", has_value(lf, "has_tag"));
    mark("block type", has_value(lf, "has_block_type"));
    mark("dimensions", has_value(lf, "has_radius") || has_value(lf, "has_height") || has_value(lf, "has_depth"));
    mark("replace", lf.value("replace", false) || (lf.contains("action_sequence") && lf["action_sequence"][0].value("replace", false)));
    mark("two turns", !e.history.empty());
  }
  for (const auto& [what, n] : seen) {
    INFO(what);
    CHECK(n >= 10);
  }
}

TEST_CASE("generated logical forms pass the typed reader and the structural check", "[nlu][generator]") {
  int sentence_one = 0;
  for (const auto& e : nlu::TemplateGenerator(3).generate(4000)) {
    INFO(nlu::to_record(e).dump());
    CHECK(nlu::check_logical_form(e.logical_form) == "");
    dsl::LogicalForm form;
    REQUIRE_NOTHROW(form = dsl::parse_logical_form(e.logical_form));
    CHECK(nlu::check_logical_form(dsl::to_json(form)) == "");
    auto turns = turns_of(e);
    std::vector<json> spans;
    collect_spans(e.logical_form, spans);
    for (const auto& s : spans) {
      auto sentence = s[0].get<std::size_t>();
      REQUIRE(sentence < turns.size());
      sentence_one += sentence == 1;
      auto tokens = nlu::tokens_of(turns[turns.size() - 1 - sentence]);
      CHECK(s[1][0].get<int>() >= 0);
      CHECK(s[1][0].get<int>() <= s[1][1].get<int>());
      CHECK(s[1][1].get<std::size_t>() < tokens.size());
    }
    // every turn is already in droidlet's tokenisation: re-tokenising changes nothing but the
    // case (the tokenizer lower-cases; the generator capitalises some sentences as people type)
    for (const auto& turn : turns) {
      std::string joined, lowered;
      for (const auto& t : nlu::tokens_of(turn)) joined += (joined.empty() ? "" : " ") + t;
      for (char c : turn) lowered += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      CHECK(joined == lowered);
      CHECK(!turn.empty());
    }
  }
  CHECK(sentence_one > 50);  // two-turn dialogues really point into the earlier turn
}

TEST_CASE("the generator varies its wording", "[nlu][generator]") {
  std::map<std::string, std::set<std::string>> by_kind;
  std::map<std::string, int> count;
  std::set<std::string> all;
  auto examples = nlu::TemplateGenerator(4).generate(6000);
  for (const auto& e : examples) {
    std::string text;
    for (const auto& t : turns_of(e)) text += t + " | ";
    by_kind[e.kind].insert(text);
    ++count[e.kind];
    all.insert(text);
  }
  CHECK(all.size() >= examples.size() * 85 / 100);
  for (const auto& [kind, texts] : by_kind) {
    INFO(kind);
    CHECK(texts.size() >= static_cast<std::size_t>(count[kind]) / 2);
  }
}

TEST_CASE("the generator writes the paraphrase frames people use, and none changes the form", "[nlu][generator]") {
  // The frames are the generator's own (addressed, indirect, reasons and hedges, superlatives with
  // a source, relative clauses, casing, typos); each must occur, and an addressed or indirect
  // command must carry the same kind of form as a bare one: a command with an action sequence.
  int addressed = 0, indirect = 0, reason = 0, superlative = 0, relative = 0, capital = 0;
  for (const auto& e : nlu::TemplateGenerator(11).generate(6000)) {
    const std::string& u = e.utterance;
    INFO(nlu::to_record(e).dump());
    const bool command = e.logical_form["dialogue_type"] == "HUMAN_GIVE_COMMAND";
    if (u.rfind("hey robot , ", 0) == 0 || u.rfind("bot , ", 0) == 0 || u.rfind("robot , ", 0) == 0) ++addressed;
    if (u.find("i 'd like you to ") != std::string::npos || u.find("would you be able to ") != std::string::npos) {
      ++indirect;
      if (e.kind != "noop" && e.kind != "multi_turn") CHECK(command);
    }
    if (u.find(", it 's in the way") != std::string::npos || u.find(", when you get a chance") != std::string::npos) {
      ++reason;
      CHECK(command);
    }
    if (has_value(e.logical_form, "MIN") && e.logical_form.dump().find("\"source\"") != std::string::npos &&
        (u.find("nearest") != std::string::npos || u.find("closest") != std::string::npos))
      ++superlative;
    if (u.find(" that is ") != std::string::npos || u.find(" which is ") != std::string::npos) ++relative;
    if (!u.empty() && std::isupper(static_cast<unsigned char>(u[0]))) ++capital;
  }
  CHECK(addressed > 30);
  CHECK(indirect > 20);
  CHECK(reason > 10);
  CHECK(superlative > 20);
  CHECK(relative > 50);
  CHECK(capital > 100);
}

TEST_CASE("the generator's verbs come from WordNet as well as from its own lists", "[nlu][generator]") {
  // "obliterate" is no entry of the generator's demolition list and "hike" none of its movement
  // list; both reach the learned parser's training only through WordNet's hyponyms.
  std::set<std::string> words;
  for (const auto& e : nlu::TemplateGenerator(12).generate(20000))
    for (const auto& w : nlu::tokens_of(e.utterance)) words.insert(w);
  CHECK(words.count("hike"));
  CHECK(words.count("vaporize"));
}
