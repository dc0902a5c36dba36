#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "dsl/examples.hpp"

using nlohmann::json;
namespace dsl = droidlet::dsl;

namespace {

std::vector<std::vector<std::string>> chat(const std::string& text) { return {dsl::tokenize(text)}; }

// Every span of the example points inside its chat.
void check_spans_in_range(dsl::LogicalForm lf, const std::string& text) {
  const auto words = dsl::tokenize(text);
  dsl::for_each_leaf(lf, [&](dsl::Leaf& leaf, const std::string& path) {
    if (!leaf.span) return;
    INFO(path);
    CHECK(leaf.span->start >= 0);
    CHECK(leaf.span->end < static_cast<int>(words.size()));
    CHECK(leaf.span->start <= leaf.span->end);
  });
}

std::string parse_error(const json& j) {
  try {
    dsl::parse_logical_form(j);
  } catch (const droidlet::ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("every example round-trips JSON -> structs -> JSON exactly") {
  for (const auto& ex : dsl_test::examples()) {
    INFO(ex.name);
    const json in = json::parse(ex.json);
    const dsl::LogicalForm lf = dsl::parse_logical_form(in);
    CHECK(dsl::to_json(lf, dsl::JsonStyle::kSpans) == in);
    check_spans_in_range(lf, ex.chat);
    // copies are deep and equal
    dsl::LogicalForm copy = lf;
    CHECK(dsl::to_json(copy) == in);
  }
}

TEST_CASE("the typed structs hold what the JSON says") {
  auto lf = dsl::parse_logical_form(json::parse(dsl_test::example("move steps relative to the agent").json));  // go left 3 steps
  REQUIRE(lf.dialogue_type == dsl::DialogueType::kHumanGiveCommand);
  REQUIRE(lf.action_sequence.size() == 1);
  const dsl::Action& a = lf.action_sequence[0];
  CHECK(a.action_type == dsl::ActionType::kMove);
  REQUIRE(a.location);
  CHECK(a.location->relative_direction == "LEFT");
  REQUIRE(a.location->steps);
  CHECK(a.location->steps->span == dsl::Span{0, 2, 2});
  REQUIRE(a.location->reference_object);
  CHECK(a.location->reference_object->special_reference == dsl::Leaf::of_fixed("AGENT"));

  auto turn = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DANCE","dance_type":{"body_turn":{"relative_yaw":{"fixed_value":"-90"}}}}]})"));
  CHECK(turn.action_sequence[0].dance_type->body_turn->relative_yaw == dsl::Leaf::of_fixed("-90"));

  auto count = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"GET_MEMORY","filters":{"output":"COUNT","comparator":[{"comparison_type":"LESS_THAN"},{"comparison_type":"EQUAL"}]}})"));
  CHECK(count.filters->output->kind == dsl::Output::Kind::kCount);
  CHECK(count.filters->comparator.size() == 2);
  CHECK(dsl::to_json(count)["filters"]["comparator"].is_array());
}

TEST_CASE("text style resolves spans and unwraps fixed values") {
  const auto& ex = dsl_test::example("move steps relative to the agent");
  auto lf = dsl::parse_logical_form(json::parse(ex.json));
  dsl::resolve_spans(lf, chat(ex.chat));
  const json text = dsl::to_json(lf, dsl::JsonStyle::kText);
  const json& loc = text["action_sequence"][0]["location"];
  CHECK(loc["steps"] == "3");
  CHECK(loc["reference_object"]["special_reference"] == "AGENT");
  // span style still writes the span after resolution
  CHECK(dsl::to_json(lf, dsl::JsonStyle::kSpans)["action_sequence"][0]["location"]["steps"] == json::parse("[0,[2,2]]"));

  auto running = dsl::parse_logical_form(json::parse(dsl_test::example("get_memory: the running task").json));
  CHECK(dsl::to_json(running, dsl::JsonStyle::kText)["filters"]["triples"][0]["obj_text"] == "CURRENTLY_RUNNING");

  // a text-style form reads back into the same structs
  const json back = dsl::to_json(dsl::parse_logical_form(text), dsl::JsonStyle::kText);
  CHECK(back == text);
}

TEST_CASE("span resolution: words or lemmas, 'it' kept, clamping, sentence index") {
  auto lf = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[
      {"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":[0,[2,3]]}]}}},
      {"action_type":"BUILD","schematic":{"filters":{"triples":[{"pred_text":"has_name","obj_text":[0,[5,5]]},{"pred_text":"has_colour","obj_text":[1,[0,0]]}]}}}]})"));
  const std::vector<std::vector<std::string>> sentences = {dsl::tokenize("destroy the red houses and it"),
                                                           dsl::tokenize("Blue")};
  dsl::resolve_spans(lf, sentences, dsl::SpanText::kWords);
  json t = dsl::to_json(lf, dsl::JsonStyle::kText);
  CHECK(t["action_sequence"][0]["reference_object"]["filters"]["triples"][0]["obj_text"] == "red houses");
  CHECK(t["action_sequence"][1]["schematic"]["filters"]["triples"][0]["obj_text"] == "it");
  CHECK(t["action_sequence"][1]["schematic"]["filters"]["triples"][1]["obj_text"] == "Blue");

  dsl::resolve_spans(lf, sentences, dsl::SpanText::kLemmas);
  t = dsl::to_json(lf, dsl::JsonStyle::kText);
  CHECK(t["action_sequence"][0]["reference_object"]["filters"]["triples"][0]["obj_text"] == "red house");
  CHECK(t["action_sequence"][1]["schematic"]["filters"]["triples"][0]["obj_text"] == "it");
  CHECK(t["action_sequence"][1]["schematic"]["filters"]["triples"][1]["obj_text"] == "blue");

  // clamping: start > end → start = end; start < 0 → 0; end past the last word → last word
  auto clamp = [&](const char* span) {
    auto f = dsl::parse_logical_form(json::parse(std::string(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"steps":)") + span + "}}]}"));
    dsl::resolve_spans(f, chat("go forward three steps"));
    return dsl::to_json(f, dsl::JsonStyle::kText)["action_sequence"][0]["location"]["steps"].get<std::string>();
  };
  CHECK(clamp("[0,[3,1]]") == "forward");
  CHECK(clamp("[0,[-2,0]]") == "go");
  CHECK(clamp("[0,[2,9]]") == "three steps");
  CHECK(clamp("[0,[7,9]]") == "steps");

  auto far = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"steps":[2,[0,0]]}}]})"));
  REQUIRE_THROWS_WITH(dsl::resolve_spans(far, chat("go")),
                      "action_sequence[0].location.steps: span refers to sentence 2 but the dialogue has 1");
}

TEST_CASE("coreference is kept as a flag and listed by path") {
  auto lf = dsl::parse_logical_form(json::parse(dsl_test::example("build a described shape here").json));
  CHECK(dsl::coreference_paths(lf) == std::vector<std::string>{"action_sequence[0].location.contains_coreference"});
  dsl::resolve_spans(lf, chat(dsl_test::example("build a described shape here").chat));
  CHECK(dsl::to_json(lf, dsl::JsonStyle::kText)["action_sequence"][0]["location"]["contains_coreference"] == "yes");
  auto fill = dsl::parse_logical_form(json::parse(dsl_test::example("fill a hole with a block type").json));
  CHECK(dsl::coreference_paths(fill) ==
        std::vector<std::string>{"action_sequence[0].reference_object.filters.contains_coreference"});
}

TEST_CASE("legacy forms convert to canonical HEAD") {
  for (const auto& ex : dsl_test::legacy_examples()) {
    INFO(ex.name);
    const auto converted = dsl::parse_logical_form(json::parse(ex.legacy));
    const auto expected = dsl::parse_logical_form(json::parse(ex.head));
    CHECK(dsl::canonical_key(converted) == dsl::canonical_key(expected));
    CHECK(dsl::to_json(expected) == json::parse(ex.head));
  }
}

TEST_CASE("scoring equality drops text_span, unwraps fixed values and compares triples as sets") {
  auto a = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","schematic":{"text_span":[0,[1,3]],"filters":{"triples":[{"pred_text":"has_name","obj_text":[0,[3,3]]},{"pred_text":"has_colour","obj_text":[0,[2,2]]}]}}}]})"));
  auto b = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"pred_text":"has_colour","obj_text":[0,[2,2]]},{"pred_text":"has_name","obj_text":[0,[3,3]]}]}}}]})"));
  CHECK(dsl::logical_forms_equal(a, b));
  auto c = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"pred_text":"has_colour","obj_text":[0,[2,2]]},{"pred_text":"has_name","obj_text":[0,[4,4]]}]}}}]})"));
  CHECK_FALSE(dsl::logical_forms_equal(a, c));
  auto wrapped = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"GET_MEMORY","filters":{"triples":[{"pred_text":"has_tag","obj_text":{"fixed_value":"SELF"}}]}})"));
  auto bare = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"GET_MEMORY","filters":{"triples":[{"pred_text":"has_tag","obj_text":"SELF"}]}})"));
  CHECK(dsl::logical_forms_equal(wrapped, bare));
  auto speaker = dsl::parse_logical_form(json::parse(R"({"dialogue_type":"GET_MEMORY","filters":{"triples":[{"pred_text":"has_tag","obj_text":"SPEAKER"}]}})"));
  CHECK_FALSE(dsl::logical_forms_equal(wrapped, speaker));
  CHECK_FALSE(dsl::logical_forms_equal(dsl::parse_logical_form(json::parse(R"({"dialogue_type":"NOOP"})")), wrapped));
}

TEST_CASE("malformed logical forms fail with the JSON path") {
  const std::vector<std::pair<const char*, const char*>> cases = {
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"relative_direction":"LEFTT"}}]})",
       R"(action_sequence[0].location.relative_direction: unknown value "LEFTT")"},
      {R"([1,2])", "expected an object, got an array"},
      {R"({"action_sequence":[]})", "dialogue_type: missing"},
      {R"({"dialogue_type":"SING"})", R"(dialogue_type: unknown value "SING")"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND"})", "action_sequence: missing"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":{}})", "action_sequence: expected a list of actions, got an object"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"location":{}}]})", "action_sequence[0]: missing action_type"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"FLY"}]})", R"(action_sequence[0].action_type: unknown value "FLY")"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DIG","receiver":{}}]})", "action_sequence[0].receiver: not allowed in a DIG action"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","colour":"red"}]})", "action_sequence[0].colour: unknown key"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"steps":[0,[1]]}}]})", "action_sequence[0].location.steps: expected a span [sentence, [start, end]]"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"steps":[0,["a",2]]}}]})", "action_sequence[0].location.steps: expected a span [sentence, [start, end]] of integers"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"steps":true}}]})", "action_sequence[0].location.steps: expected a span, a text or a fixed value, got a boolean"},
      {R"({"dialogue_type":"GET_MEMORY","filters":{"triples":[{"obj_text":"cow"}]}})", "filters.triples[0]: a triple needs pred_text"},
      {R"({"dialogue_type":"GET_MEMORY","filters":{"triples":[{"pred_text":"has_name"}]}})", "filters.triples[0]: a triple needs obj_text or subj_text"},
      {R"({"dialogue_type":"GET_MEMORY","filters":{"where_clause":{}}})", "filters.where_clause: unknown key"},
      {R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"SMELL"}}})", R"(filters.output.attribute: unknown value "SMELL")"},
      {R"({"dialogue_type":"GET_MEMORY","filters":{"selector":{"return_quantity":"SOME"}}})", R"(filters.selector.return_quantity: unknown value "SOME")"},
      {R"({"dialogue_type":"GET_MEMORY"})", "filters: missing"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","stop_condition":{"condition_type":"NOT","not_condition":[]}}]})", "action_sequence[0].stop_condition.not_condition: NOT takes exactly one condition"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","stop_condition":{"condition_type":"NEVER","block_type":[0,[1,1]]}}]})", "action_sequence[0].stop_condition.block_type: not allowed in a NEVER condition"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"special_reference":"ME"}}}]})", R"(action_sequence[0].location.reference_object.special_reference: unknown value "ME")"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"GET","receiver":{"location":{},"reference_object":{}}}]})", "action_sequence[0].receiver: expected exactly one of reference_object, location"},
      {R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","replace":"yes"}]})", "action_sequence[0].replace: expected a boolean, got a string"},
      {R"({"dialogue_type":"NOOP","filters":{}})", "filters: unknown key"},
  };
  for (const auto& [text, message] : cases) {
    INFO(text);
    CHECK(parse_error(json::parse(text)) == message);
  }
}

TEST_CASE("every HEAD-format record of droidlet's data parses and round-trips") {
  const char* dir = std::getenv("DROIDLET_NSP_DATA_DIR");
  if (!dir) {
    FAIL("DROIDLET_NSP_DATA_DIR is not set: export it to the shared data/nsp directory (./droidlet test sets it from "
         "DROIDLET_SHARED_DIR)");
  }
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(dir) / "templated"))
    if (entry.path().extension() == ".jsonl") files.push_back(entry.path());
  files.push_back(fs::path(dir) / "annotated.jsonl");
  // The input scored the way droidlet scores (text_span dropped, fixed values unwrapped, triples
  // as sorted sets), with attribute names upper-cased as the canonical form writes them.
  std::function<json(const json&)> score_form = [&](const json& j) -> json {
    if (j.is_object()) {
      if (j.size() == 1 && j.contains("fixed_value")) return score_form(j["fixed_value"]);
      json out = json::object();
      for (const auto& [k, v] : j.items()) {
        if (k == "text_span") continue;
        if (k == "attribute" && v.is_string()) {
          std::string u = v.get<std::string>();
          for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
          out[k] = u;
          continue;
        }
        json n = score_form(v);
        if (k == "triples" && n.is_array()) {
          std::vector<std::string> dumped;
          for (const auto& t : n) dumped.push_back(t.dump());
          std::sort(dumped.begin(), dumped.end());
          json sorted = json::array();
          for (const auto& d : dumped) sorted.push_back(json::parse(d));
          n = sorted;
        }
        out[k] = n;
      }
      return out;
    }
    if (j.is_array()) {
      json out = json::array();
      for (const auto& e : j) out.push_back(score_form(e));
      return out;
    }
    return j;
  };
  std::size_t records = 0;
  for (const auto& file : files) {
    std::ifstream in(file);
    REQUIRE(in.good());
    std::string line;
    while (std::getline(in, line)) {
      const json r = json::parse(line);
      if (r.contains("kind") && r["kind"] != "command") continue;
      if (r.contains("format") && r["format"] != "head_spans" && r["format"] != "head_resolved_text") continue;
      ++records;
      INFO(file.filename().string() << ": " << r["utterance"]);
      const json& lf_json = r["logical_form"];
      dsl::LogicalForm lf;
      REQUIRE_NOTHROW(lf = dsl::parse_logical_form(lf_json));
      const auto again = dsl::parse_logical_form(dsl::to_json(lf));
      REQUIRE(dsl::to_json(again) == dsl::to_json(lf));
      // nothing lost or invented: the canonical form scores exactly like the input
      REQUIRE(dsl::canonical_key(lf) == score_form(lf_json).dump());
    }
  }
  CHECK(records > 28000);
}
