#include <catch2/catch.hpp>

#include <set>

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
  CHECK(differ > 100);
}

TEST_CASE("the generator produces every action and dialogue type", "[nlu][generator]") {
  std::set<std::string> dialogue, actions, kinds;
  bool composite = false, counted = false, condition = false, multi = false;
  for (const auto& e : nlu::TemplateGenerator(1).generate(2000)) {
    kinds.insert(e.kind);
    dialogue.insert(e.logical_form["dialogue_type"].get<std::string>());
    if (e.logical_form.contains("action_sequence")) {
      composite = composite || e.logical_form["action_sequence"].size() > 1;
      for (const auto& a : e.logical_form["action_sequence"]) {
        actions.insert(a["action_type"].get<std::string>());
        condition = condition || a.contains("stop_condition");
      }
    }
    auto d = e.logical_form.dump();
    counted = counted || d.find("\"random\"") != std::string::npos;
    condition = condition || e.logical_form.contains("remove_condition");
    multi = multi || !e.history.empty();
  }
  CHECK(dialogue == std::set<std::string>{"HUMAN_GIVE_COMMAND", "GET_MEMORY", "PUT_MEMORY", "NOOP", "GET_CAPABILITIES"});
  CHECK(actions == std::set<std::string>{"BUILD", "DESTROY", "DIG", "FILL", "SPAWN", "FREEBUILD", "MOVE", "DANCE",
                                         "GET", "SCOUT", "STOP", "RESUME", "UNDO"});
  CHECK(kinds.size() == nlu::TemplateGenerator::kinds().size());
  CHECK(composite);
  CHECK(counted);
  CHECK(condition);
  CHECK(multi);
}

TEST_CASE("generated logical forms are valid and their spans lie inside their turns", "[nlu][generator]") {
  for (const auto& e : nlu::TemplateGenerator(3).generate(1000)) {
    INFO(e.utterance);
    CHECK(nlu::check_logical_form(e.logical_form) == "");
    auto turns = turns_of(e);
    std::vector<json> spans;
    collect_spans(e.logical_form, spans);
    for (const auto& s : spans) {
      auto sentence = s[0].get<std::size_t>();
      REQUIRE(sentence < turns.size());
      auto tokens = nlu::tokens_of(turns[turns.size() - 1 - sentence]);
      CHECK(s[1][1].get<std::size_t>() < tokens.size());
    }
    // the utterance is already in droidlet's tokenisation: re-tokenising changes nothing
    std::string joined;
    for (const auto& t : nlu::tokens_of(e.utterance)) joined += (joined.empty() ? "" : " ") + t;
    CHECK(joined == e.utterance);
  }
}

TEST_CASE("the rule parser reads the generator's single-turn commands", "[nlu][generator][parser]") {
  auto parser = nlu::make_grammar_parser();
  int n = 0, hit = 0;
  for (const auto& e : nlu::TemplateGenerator(11).generate(1000)) {
    if (!e.history.empty()) continue;
    ++n;
    auto got = nlu::scoring_key(nlu::to_text_form(parser->parse(e.utterance), {e.utterance}));
    auto want = nlu::scoring_key(nlu::to_text_form(e.logical_form, {e.utterance}));
    if (got == want) ++hit;
    else UNSCOPED_INFO("missed: " << e.utterance);
  }
  CHECK(hit >= n * 9 / 10);
}
