#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "droidlet/core/component.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

using namespace droidlet;
using nlohmann::json;

namespace {

// The parse of `text` in text form with triples as sets, as droidlet scores parses.
json parsed_key(const std::string& text) {
  auto parser = nlu::make_grammar_parser();
  return nlu::scoring_key(nlu::to_text_form(parser->parse(text), {text}));
}
json key_of(const std::string& lf_json) { return nlu::scoring_key(json::parse(lf_json)); }

}  // namespace

TEST_CASE("the rule parser reads a fixed set of commands per action type", "[nlu][parser]") {
  struct Case {
    const char* text;
    const char* lf;
  };
  const Case cases[] = {
      {"build a red cube",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"pred_text":"has_colour","obj_text":"red"},{"pred_text":"has_name","obj_text":"cube"}]}}}]})"},
      {"please make 3 big towers",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"pred_text":"has_size","obj_text":"big"},{"pred_text":"has_name","obj_text":"tower"}],"selector":{"return_quantity":{"random":"3"},"same":"ALLOWED"}}}}]})"},
      {"copy the house",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"house"}]}}}]})"},
      {"destroy all the blue walls",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"pred_text":"has_colour","obj_text":"blue"},{"pred_text":"has_name","obj_text":"wall"}],"selector":{"return_quantity":"ALL"}}}}]})"},
      {"dig a 2 x 4 x 5 pit",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DIG","schematic":{"filters":{"triples":[{"pred_text":"has_length","obj_text":"2"},{"pred_text":"has_width","obj_text":"4"},{"pred_text":"has_depth","obj_text":"5"},{"pred_text":"has_name","obj_text":"pit"}]}}}]})"},
      {"fill the hole with sand",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"hole"}]}},"schematic":{"filters":{"triples":[{"pred_text":"has_block_type","obj_text":"sand"}]}}}]})"},
      {"spawn a pig",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"SPAWN","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"pig"}]}}}]})"},
      {"finish the tower",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"FREEBUILD","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"tower"}]}}}]})"},
      {"go to the chair",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"chair"}]}}}}]})"},
      {"follow me",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"special_reference":"SPEAKER"}},"stop_condition":{"condition_type":"NEVER"}}]})"},
      {"walk behind the tree",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"relative_direction":"BACK","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"tree"}]}}}}]})"},
      {"turn right",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DANCE","dance_type":{"body_turn":{"relative_yaw":"-90"}}}]})"},
      {"look at the cube",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DANCE","dance_type":{"look_turn":{"location":{"reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"cube"}]}}}}}}]})"},
      {"bring me the ball",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"GET","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"ball"}]}},"receiver":{"reference_object":{"special_reference":"SPEAKER"}}}]})"},
      {"find the sword",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"SCOUT","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"sword"}]}}}]})"},
      {"stop building",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"STOP","target_action_type":"building"}]})"},
      {"keep going", R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"RESUME"}]})"},
      {"undo that", R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"UNDO"}]})"},
      {"build a wall and then destroy it",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"wall"}]}}},{"action_type":"DESTROY","reference_object":{"filters":{"contains_coreference":"yes"}}}]})"},
      {"jump 3 times",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DANCE","dance_type":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"jump"}]}}}],"remove_condition":{"condition_type":"COMPARATOR","condition":{"comparison_type":"EQUAL","input_left":{"filters":{"output":{"attribute":"RUN_COUNT"},"special":"THIS"}},"input_right":{"value":"3"}}}})"},
      {"dig a mine until you find iron",
       R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"DIG","schematic":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"mine"}]}},"stop_condition":{"condition_type":"ADJACENT_TO_BLOCK_TYPE","block_type":"iron"}}]})"},
      {"what is that",
       R"({"dialogue_type":"GET_MEMORY","filters":{"contains_coreference":"yes","output":{"attribute":"NAME"},"memory_type":"REFERENCE_OBJECT"}})"},
      {"tag the cube as mine",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"triples":[{"pred_text":"has_name","obj_text":"cube"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"pred_text":"has_tag","obj_text":"mine"}]}}})"},
      {"what can you do", R"({"dialogue_type":"GET_CAPABILITIES","action_type":"ANY"})"},
      {"i like pizza", R"({"dialogue_type":"NOOP"})"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parsed_key(c.text) == key_of(c.lf));
  }
}

TEST_CASE("spans index droidlet's pre-processed tokens", "[nlu][parser]") {
  auto parser = nlu::make_grammar_parser();
  auto lf = parser->parse("build a gold cube");
  auto triples = lf["action_sequence"][0]["schematic"]["filters"]["triples"];
  REQUIRE(triples.size() == 2);
  CHECK(triples[0]["obj_text"] == json::parse("[0, [2, 2]]"));
  CHECK(triples[1]["obj_text"] == json::parse("[0, [3, 3]]"));
  // digits are split from "x", so "3x3" is three tokens
  CHECK(nlu::tokens_of("dig a 3x3 hole") == std::vector<std::string>{"dig", "a", "3", "x", "3", "hole"});
  CHECK(nlu::tokens_of("I don't know.") == std::vector<std::string>{"i", "do", "n't", "know", "."});
}

TEST_CASE("bad input is NOOP, never a crash", "[nlu][parser]") {
  auto parser = nlu::make_grammar_parser();
  const json noop = nlu::noop();
  CHECK(parser->parse("") == noop);
  CHECK(parser->parse(std::string(10000, 'a')) == noop);
  std::string words;
  for (int i = 0; i < 2000; ++i) words += "build a cube and ";
  CHECK(parser->parse(words) == noop);
  CHECK(parser->parse("\xff\xfe\x80 build \xc3") == noop);
  CHECK(parser->parse("\xF0\x9F\x98\x80\xF0\x9F\x8E\x89") == noop);
  CHECK(parser->parse("?!?! ... ,,, ;") == noop);
  CHECK(parser->parse("build") == noop);
  CHECK(parser->parse("destroy the") == noop);
}

TEST_CASE("the scenario commands parse to the scenario logical forms", "[nlu][parser][scenarios]") {
  const char* shared = std::getenv("DROIDLET_SHARED_DIR");
  if (!shared) {
    FAIL("DROIDLET_SHARED_DIR is not set: export it to the shared project data (./droidlet test sets it, default ../shared beside the checkout)");
  }
  auto parser = nlu::make_grammar_parser();
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::filesystem::path(shared) / "scenarios")) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 8 || name.compare(name.size() - 8, 8, "-lf.json") != 0) continue;
    std::ifstream in(entry.path());
    json scenario = json::parse(in);
    for (const auto& ev : scenario["events"]) {
      if (!ev.contains("chat") || !ev.contains("logical_form") || ev["logical_form"].is_null()) continue;
      const std::string chat = ev["chat"];
      INFO(name << ": " << chat);
      json got = nlu::resolve_deictic_coreference(parser->parse(chat), chat);
      json want = ev["logical_form"];
      // The one known convention conflict: the shared scenario counts spawned mobs with
      // same ALLOWED, droidlet's data (which the parser follows) with DISALLOWED; the
      // interpreter ignores `same` for SPAWN.
      for (json* lf : {&got, &want})
        if (lf->contains("action_sequence"))
          for (auto& a : (*lf)["action_sequence"])
            if (a.value("action_type", "") == "SPAWN" && a.contains("reference_object"))
              a["reference_object"]["filters"]["selector"].erase("same");
      CHECK(nlu::scoring_key(nlu::to_text_form(got, {chat})) == nlu::scoring_key(nlu::to_text_form(want, {chat})));
      ++checked;
    }
  }
  CHECK(checked >= 20);
}

TEST_CASE("the structural check names the JSON path of what is wrong", "[nlu][check]") {
  CHECK(nlu::check_logical_form(json::parse(R"({"dialogue_type":"NOOP"})")).empty());
  CHECK(nlu::check_logical_form(json::parse(R"({"dialogue_type":"CHAT"})")) == "dialogue_type: unknown value \"CHAT\"");
  CHECK(nlu::check_logical_form(json::parse(
            R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"JUMP"}]})")) ==
        "action_sequence[0].action_type: unknown value \"JUMP\"");
  CHECK(nlu::check_logical_form(json::parse(
            R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"STOP","colour":"red"}]})")) ==
        "action_sequence[0].colour: unknown key");
  CHECK(nlu::check_logical_form(json::parse(
            R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"STOP","target_action_type":[0,[3,1]]}]})")) ==
        "action_sequence[0].target_action_type: span out of order");
}

TEST_CASE("registered parsers: ground-truth table first, then the rule parser", "[nlu][registry]") {
  auto reg = ComponentRegistry::with_builtins();
  auto& parsers = reg.of<nlu::SemanticParser>();
  CHECK(parsers.contains("nlu/grammar"));
  auto dir = std::filesystem::temp_directory_path() / "droidlet_nlu_table_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "table.txt");
    out << "# known commands\n";
    out << "Do the thing!|{\"dialogue_type\":\"HUMAN_GIVE_COMMAND\",\"action_sequence\":[{\"action_type\":\"DANCE\"}]}\n";
  }
  ComponentArgs args;
  args.base_dir = dir;
  args.json_path = "parser";
  auto table = parsers.create("nlu/ground_truth", args, json{{"path", "table.txt"}}, "parser");
  CHECK(table->parse("do the thing !")["action_sequence"][0]["action_type"] == "DANCE");
  CHECK(table->parse("build a cube") == nlu::noop());
  auto def = parsers.create("nlu/default", args, json{{"ground_truth", "table.txt"}}, "parser");
  CHECK(def->parse("do the thing!")["action_sequence"][0]["action_type"] == "DANCE");
  CHECK(def->parse("build a cube")["action_sequence"][0]["action_type"] == "BUILD");
  REQUIRE_THROWS_WITH(parsers.create("nlu/grammar", args, json{{"model", "x"}}, "parser"), Catch::Contains("parser.model"));
  {
    std::ofstream out(dir / "bad.txt");
    out << "hello world\n";
  }
  REQUIRE_THROWS_WITH(parsers.create("nlu/ground_truth", args, json{{"path", "bad.txt"}}, "parser"),
                      Catch::Contains("bad.txt:1: expected 'utterance|json'"));
  REQUIRE_THROWS_WITH(parsers.create("nlu/ground_truth", args, json{{"path", "missing.txt"}}, "parser"),
                      Catch::Contains("cannot be opened"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a fragment completes the previous turn's command", "[nlu][parser][dialogue]") {
  auto parser = nlu::make_grammar_parser();
  auto lf = parser->parse("behind the spider", {"come there"});
  CHECK(lf == json::parse(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","replace":true,
        "location":{"relative_direction":"BACK","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":[0,[2,2]]}]}}}}]})"));
  // words of the earlier turn keep sentence index 1, the fragment's words are sentence 0
  auto b = parser->parse("next to the tree", {"build a red cube"});
  REQUIRE(b["dialogue_type"] == "HUMAN_GIVE_COMMAND");
  CHECK(b["action_sequence"][0]["schematic"]["filters"]["triples"][0]["obj_text"] == json::parse("[1, [2, 2]]"));
  CHECK(nlu::to_text_form(b, {"build a red cube", "next to the tree"})["action_sequence"][0] ==
        json::parse(R"({"action_type":"BUILD","replace":true,
          "schematic":{"filters":{"triples":[{"pred_text":"has_colour","obj_text":"red"},{"pred_text":"has_name","obj_text":"cube"}]}},
          "location":{"relative_direction":"NEAR","reference_object":{"filters":{"triples":[{"pred_text":"has_name","obj_text":"tree"}]}}}})"));
  // a description narrows the object of the earlier command (droidlet keeps both)
  auto d = parser->parse("the red ones", {"destroy those cubes"});
  CHECK(nlu::to_text_form(d, {"destroy those cubes", "the red ones"})["action_sequence"][0]["reference_object"] ==
        json::parse(R"({"filters":{"triples":[{"pred_text":"has_name","obj_text":"cube"},{"pred_text":"has_colour","obj_text":"red"}]}})"));
  // without history the fragment is not a command
  CHECK(parser->parse("behind the spider") == nlu::noop());
}

TEST_CASE("nlu/default: the learned parser answers where the rule parser reads nothing", "[nlu][registry][learned]") {
  auto reg = ComponentRegistry::with_builtins();
  auto& parsers = reg.of<nlu::SemanticParser>();
  ComponentArgs args;
  args.json_path = "parser";
  auto grammar = parsers.create("nlu/grammar", args, json::object(), "parser");
  auto learned = parsers.create("nlu/learned", args, json::object(), "parser");
  auto def = parsers.create("nlu/default", args, json::object(), "parser");
  auto rule_only = parsers.create("nlu/default", args, json{{"learned", false}}, "parser");
  auto strict = parsers.create("nlu/default", args, json{{"min_confidence", 1e9}}, "parser");
  // Generated phrasings the rules do not cover; the shipped model reads them with a wide margin.
  for (const std::string text : {"what can you construct", "patch up the mine thanks"}) {
    INFO(text);
    REQUIRE(grammar->parse(text) == nlu::noop());
    const json lf = learned->parse(text);
    REQUIRE(lf != nlu::noop());
    CHECK(def->parse(text) == lf);
    CHECK(rule_only->parse(text) == nlu::noop());
    CHECK(strict->parse(text) == nlu::noop());
  }
  CHECK(def->parse("what can you construct")["dialogue_type"] == "GET_CAPABILITIES");
  // What the rule parser reads stays its reading.
  CHECK(def->parse("build a gold cube") == grammar->parse("build a gold cube"));
  // Talk in words the model never saw is not turned into a command.
  CHECK(def->parse("zorblax quibbled fervently with grommets yesterday") == nlu::noop());
  REQUIRE_THROWS_WITH(parsers.create("nlu/default", args, json{{"min_confidence", "high"}}, "parser"),
                      Catch::Contains("parser.min_confidence"));
}

TEST_CASE("scoring: gold written as text compares with predicted spans, fixed values stay exact", "[nlu][scoring]") {
  const std::string chat = "go left 3 feet to Laurens";
  // The span form a parser writes, and the same form with the words typed in, as some gold does.
  json spans = json::parse(R"({"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "MOVE",
      "location": {"relative_direction": "LEFT", "steps": [0, [2, 2]], "has_measure": [0, [3, 3]],
                   "reference_object": {"filters": {"triples": [{"pred_text": "has_name", "obj_text": [0, [5, 5]]}]}}}}]})");
  json typed = spans;
  auto& loc = typed["action_sequence"][0]["location"];
  loc["steps"] = "3";
  loc["has_measure"] = "feet";
  loc["reference_object"]["filters"]["triples"][0]["obj_text"] = "Laurens";
  CHECK(nlu::scoring_key(nlu::to_text_form(spans, {chat})) == nlu::scoring_key(nlu::to_text_form(typed, {chat})));
  json wrong_word = typed;
  wrong_word["action_sequence"][0]["location"]["has_measure"] = "meters";
  CHECK(nlu::scoring_key(nlu::to_text_form(spans, {chat})) != nlu::scoring_key(nlu::to_text_form(wrong_word, {chat})));
  json lower_fixed = typed;
  lower_fixed["action_sequence"][0]["location"]["relative_direction"] = "left";
  CHECK(nlu::scoring_key(nlu::to_text_form(spans, {chat})) != nlu::scoring_key(nlu::to_text_form(lower_fixed, {chat})));
}

TEST_CASE("the ground-truth table takes pairs at run time and re-reads a changed file", "[nlu][table]") {
  const json dance = {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", {{{"action_type", "DANCE"}}}}};
  const json dig = {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", {{{"action_type", "DIG"}}}}};
  // In memory, shared with nlu/default: a pair added later is read at once.
  auto table = std::make_shared<nlu::GroundTruthTable>();
  auto parser = nlu::make_default_parser(table);
  CHECK(parser->parse("florp zibble") == nlu::noop());
  table->add("Florp zibble!", dance);
  CHECK(parser->parse("florp zibble !") == dance);
  CHECK(table->size() == 1);
  REQUIRE_THROWS_WITH(table->add("x", json{{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", {{{"action_type", "DANCE"}, {"bogus", 1}}}}}),
                      Catch::Contains("bogus"));
  REQUIRE_THROWS_WITH(table->add("   ", dance), Catch::Contains("empty"));

  // From a file: JSONL and `utterance|json` lines; an edit is picked up on the next lookup, a
  // broken edit keeps the last good contents and says why.
  auto dir = std::filesystem::temp_directory_path() / "droidlet_nlu_table_reload";
  std::filesystem::create_directories(dir);
  auto file = dir / "pairs.jsonl";
  {
    std::ofstream out(file);
    out << json{{"utterance", "florp zibble"}, {"logical_form", dance}}.dump() << "\n";
  }
  nlu::GroundTruthTable from_file(file);
  CHECK(from_file.find("florp zibble") == dance);
  CHECK_FALSE(from_file.find("wib wob"));
  {
    std::ofstream out(file);
    out << json{{"text", "florp zibble"}, {"logical_form", dig}}.dump() << "\n";
    out << "wib wob|" << dance.dump() << "\n";
  }
  CHECK(from_file.find("florp zibble") == dig);
  CHECK(from_file.find("wib wob") == dance);
  CHECK(from_file.last_error().empty());
  {
    std::ofstream out(file);
    out << "not a pair\n";
  }
  CHECK(from_file.find("wib wob") == dance);
  CHECK_THAT(from_file.last_error(), Catch::Contains("pairs.jsonl:1"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("nlu/default offers a best reading for chats it answers with NOOP", "[nlu][reading]") {
  auto parser = nlu::make_default_parser();
  // Read directly: no reading is needed, and none is made up for chit-chat.
  CHECK_FALSE(parser->best_reading({"", {}, {}}));
  CHECK_FALSE(parser->best_reading({std::string(200, 'x'), {}, {}}));
  // A filler word the rule parser does not know, before a command it reads: the relaxed parse
  // drops it, and the spans point at the chat's own tokens.
  const std::string chat = "florp destroy the red cube";
  REQUIRE(parser->parse(chat) == nlu::noop());
  auto r = parser->best_reading({chat, {}, {}});
  REQUIRE(r);
  CHECK_THAT(r->source, Catch::Contains("relaxed rule parse") && Catch::Contains("'florp'"));
  const json text = nlu::to_text_form(r->logical_form, {chat});
  CHECK(text["action_sequence"][0]["action_type"] == "DESTROY");
  CHECK(text.dump().find("cube") != std::string::npos);
  CHECK(text.dump().find("florp") == std::string::npos);
}
