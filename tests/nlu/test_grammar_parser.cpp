// The rule parser on a fixed set of commands written for this test (never taken from droidlet's
// data): at least three per action type and per dialogue type, compared in droidlet's scored text
// form (spans as lemmatised words, fixed values unwrapped, triples as sets).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "nlu/grammar.hpp"

using namespace droidlet;
using nlohmann::json;

namespace {

json parsed_key(const std::string& text, const std::vector<std::string>& history = {}) {
  auto parser = nlu::make_grammar_parser();
  std::vector<std::string> turns = history;
  turns.push_back(text);
  return nlu::scoring_key(nlu::to_text_form(parser->parse(text, history), turns));
}

}  // namespace

TEST_CASE("grammar parser: commands of every action and dialogue type", "[nlu][grammar]") {
  struct Case {
    const char* text;
    const char* lf;
  };
  const Case cases[] = {
      // BUILD
      {"build a small stone tower behind me",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"special_reference":"SPEAKER"},"relative_direction":"BACK"},"schematic":{"filters":{"triples":[{"obj_text":"small","pred_text":"has_size"},{"obj_text":"stone","pred_text":"has_block_type"},{"obj_text":"tower","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"make 4 red cubes in a row",
       R"({"action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"selector":{"return_quantity":{"random":"4"},"same":"ALLOWED"},"triples":[{"obj_text":"cube","pred_text":"has_name"},{"obj_text":"red","pred_text":"has_colour"}]},"repeat":{"repeat_dir":"RIGHT"}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"put up 3 glass towers",
       R"({"action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"selector":{"return_quantity":{"random":"3"},"same":"ALLOWED"},"triples":[{"obj_text":"glass","pred_text":"has_block_type"},{"obj_text":"tower","pred_text":"has_name"}]},"repeat":{"repeat_dir":"UP"}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"build a 4 x 6 wall of cobblestone",
       R"({"action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"obj_text":"4 x 6","pred_text":"has_size"},{"obj_text":"cobblestone","pred_text":"has_block_type"},{"obj_text":"wall","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"with sandstone build a dome next to the tree",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"filters":{"triples":[{"obj_text":"tree","pred_text":"has_name"}]}},"relative_direction":"NEAR"},"schematic":{"filters":{"triples":[{"obj_text":"dome","pred_text":"has_name"},{"obj_text":"sandstone","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // COPY
      {"make 2 copies of the barn",
       R"({"action_sequence":[{"action_type":"BUILD","reference_object":{"filters":{"selector":{"return_quantity":{"random":"2"},"same":"DISALLOWED"},"triples":[{"obj_text":"barn","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"copy that house 3 times",
       R"({"action_sequence":[{"action_type":"BUILD","reference_object":{"filters":{"contains_coreference":"yes","selector":{"return_quantity":{"random":"3"},"same":"DISALLOWED"},"triples":[{"obj_text":"house","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"build another one of the big tower to the left of the pond",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"filters":{"triples":[{"obj_text":"pond","pred_text":"has_name"}]}},"relative_direction":"LEFT"},"reference_object":{"filters":{"triples":[{"obj_text":"big","pred_text":"has_size"},{"obj_text":"tower","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // SPAWN
      {"spawn 3 pigs",
       R"({"action_sequence":[{"action_type":"SPAWN","reference_object":{"filters":{"selector":{"return_quantity":{"random":"3"},"same":"DISALLOWED"},"triples":[{"obj_text":"pig","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"create two polar bears",
       R"({"action_sequence":[{"action_type":"SPAWN","reference_object":{"filters":{"selector":{"return_quantity":{"random":"two"},"same":"DISALLOWED"},"triples":[{"obj_text":"polar bear","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"summon a chicken 4 times",
       R"({"action_sequence":[{"action_type":"SPAWN","reference_object":{"filters":{"selector":{"return_quantity":{"random":"4"},"same":"DISALLOWED"},"triples":[{"obj_text":"chicken","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // DESTROY
      {"destroy the blue barn",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"},{"obj_text":"blue","pred_text":"has_colour"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"chop down every tree near the lake",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"lake","pred_text":"has_name"}]}},"relative_direction":"NEAR"},"return_quantity":"ALL"},"triples":[{"obj_text":"tree","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"clear the small shed",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"obj_text":"shed","pred_text":"has_name"},{"obj_text":"small","pred_text":"has_size"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // DIG
      {"dig a 3 by 2 by 4 hole",
       R"({"action_sequence":[{"action_type":"DIG","schematic":{"filters":{"triples":[{"obj_text":"2","pred_text":"has_width"},{"obj_text":"3","pred_text":"has_length"},{"obj_text":"4","pred_text":"has_depth"},{"obj_text":"hole","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"excavate 2 deep tunnels under the bridge",
       R"({"action_sequence":[{"action_type":"DIG","location":{"reference_object":{"filters":{"triples":[{"obj_text":"bridge","pred_text":"has_name"}]}},"relative_direction":"DOWN"},"schematic":{"filters":{"selector":{"return_quantity":{"random":"2"},"same":"ALLOWED"},"triples":[{"obj_text":"deep","pred_text":"has_size"},{"obj_text":"tunnel","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"dig down to gravel",
       R"({"action_sequence":[{"action_type":"DIG","stop_condition":{"block_type":"gravel","condition_type":"ADJACENT_TO_BLOCK_TYPE"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"mine a pit 5 blocks wide",
       R"({"action_sequence":[{"action_type":"DIG","schematic":{"filters":{"triples":[{"obj_text":"5","pred_text":"has_width"},{"obj_text":"pit","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // FILL
      {"fill the pond with sand",
       R"({"action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"triples":[{"obj_text":"pond","pred_text":"has_name"}]}},"schematic":{"filters":{"triples":[{"obj_text":"sand","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"cover the hole up",
       R"({"action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"triples":[{"obj_text":"hole","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"fill",
       R"({"action_sequence":[{"action_type":"FILL"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // FREEBUILD
      {"finish the castle",
       R"({"action_sequence":[{"action_type":"FREEBUILD","reference_object":{"filters":{"triples":[{"obj_text":"castle","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"help me build something over there",
       R"({"action_sequence":[{"action_type":"FREEBUILD","location":{"contains_coreference":"yes"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"complete that wall",
       R"({"action_sequence":[{"action_type":"FREEBUILD","reference_object":{"filters":{"contains_coreference":"yes","triples":[{"obj_text":"wall","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // MOVE
      {"go to the barn",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"walk 5 steps forward",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"special_reference":"AGENT"},"relative_direction":"FRONT","steps":"5"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"follow the pig",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"pig","pred_text":"has_name"}]}}},"stop_condition":{"condition_type":"NEVER"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // DANCE
      {"jump until I tell you to stop",
       R"({"action_sequence":[{"action_type":"DANCE","dance_type":{"filters":{"triples":[{"obj_text":"jump","pred_text":"has_name"}]}},"stop_condition":{"condition_type":"NEVER"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"spin 3 times",
       R"({"action_sequence":[{"action_type":"DANCE","dance_type":{"filters":{"triples":[{"obj_text":"spin","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND","remove_condition":{"condition":{"comparison_type":"EQUAL","input_left":{"filters":{"output":{"attribute":"RUN_COUNT"},"special":"THIS"}},"input_right":{"value":"3"}},"condition_type":"COMPARATOR"}})"},
      {"turn left",
       R"({"action_sequence":[{"action_type":"DANCE","dance_type":{"body_turn":{"relative_yaw":"90"}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // GET
      {"bring me the apple",
       R"({"action_sequence":[{"action_type":"GET","receiver":{"reference_object":{"special_reference":"SPEAKER"}},"reference_object":{"filters":{"triples":[{"obj_text":"apple","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"fetch the red ball",
       R"({"action_sequence":[{"action_type":"GET","reference_object":{"filters":{"triples":[{"obj_text":"ball","pred_text":"has_name"},{"obj_text":"red","pred_text":"has_colour"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"grab the key",
       R"({"action_sequence":[{"action_type":"GET","reference_object":{"filters":{"triples":[{"obj_text":"key","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // SCOUT
      {"find the lantern",
       R"({"action_sequence":[{"action_type":"SCOUT","reference_object":{"filters":{"triples":[{"obj_text":"lantern","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"look for a diamond",
       R"({"action_sequence":[{"action_type":"SCOUT","reference_object":{"filters":{"triples":[{"obj_text":"diamond","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"search for the tower",
       R"({"action_sequence":[{"action_type":"SCOUT","reference_object":{"filters":{"triples":[{"obj_text":"tower","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // STOP
      {"stop",
       R"({"action_sequence":[{"action_type":"STOP"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"stop digging",
       R"({"action_sequence":[{"action_type":"STOP","target_action_type":"dig"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"halt",
       R"({"action_sequence":[{"action_type":"STOP"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // RESUME
      {"resume",
       R"({"action_sequence":[{"action_type":"RESUME"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"continue building",
       R"({"action_sequence":[{"action_type":"RESUME","target_action_type":"building"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"keep going",
       R"({"action_sequence":[{"action_type":"RESUME"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // UNDO
      {"undo",
       R"({"action_sequence":[{"action_type":"UNDO"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"undo that",
       R"({"action_sequence":[{"action_type":"UNDO"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"revert",
       R"({"action_sequence":[{"action_type":"UNDO"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // GET_MEMORY
      {"how many pigs are there",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":"COUNT","triples":[{"obj_text":"pig","pred_text":"has_name"}]}})"},
      {"what colour is the tower",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"COLOUR"},"triples":[{"obj_text":"tower","pred_text":"has_name"}]}})"},
      {"what is that",
       R"({"dialogue_type":"GET_MEMORY","filters":{"contains_coreference":"yes","memory_type":"REFERENCE_OBJECT","output":{"attribute":"NAME"}}})"},
      // PUT_MEMORY
      {"tag the barn as old",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"old","pred_text":"has_tag"}]}}})"},
      {"that is a house",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"contains_coreference":"yes"},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"house","pred_text":"has_tag"}]}}})"},
      {"good job",
       R"({"dialogue_type":"PUT_MEMORY","upsert":{"memory_data":{"memory_type":"REWARD","reward_value":"POSITIVE"}}})"},
      // GET_CAPABILITIES
      {"what can you do",
       R"({"action_type":"ANY","dialogue_type":"GET_CAPABILITIES"})"},
      {"what are your capabilities",
       R"({"action_type":"ANY","dialogue_type":"GET_CAPABILITIES"})"},
      {"what can you do ?",
       R"({"action_type":"ANY","dialogue_type":"GET_CAPABILITIES"})"},
      // NOOP
      {"i like pizza",
       R"({"dialogue_type":"NOOP"})"},
      {"the weather is nice today",
       R"({"dialogue_type":"NOOP"})"},
      {"hello there friend",
       R"({"dialogue_type":"NOOP"})"},
      // composite
      {"build a house and then go to the tree",
       R"({"action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"obj_text":"house","pred_text":"has_name"}]}}},{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"tree","pred_text":"has_name"}]}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parsed_key(c.text) == nlu::scoring_key(json::parse(c.lf)));
  }
}

TEST_CASE("grammar parser: a fragment completes the last turn with sentence-1 spans", "[nlu][grammar]") {
  auto parser = nlu::make_grammar_parser();
  json lf = parser->parse("behind the barn", {"build a tower"});
  REQUIRE(lf["dialogue_type"] == "HUMAN_GIVE_COMMAND");
  const json& act = lf["action_sequence"][0];
  CHECK(act["action_type"] == "BUILD");
  CHECK(act["replace"] == true);
  // the schematic's span points into the earlier turn (sentence index 1), the location's into this one
  CHECK(act["schematic"]["filters"]["triples"][0]["obj_text"] == json::parse("[1, [2, 2]]"));
  CHECK(act["location"]["reference_object"]["filters"]["triples"][0]["obj_text"] == json::parse("[0, [2, 2]]"));
  CHECK(act["location"]["relative_direction"] == "BACK");
}

TEST_CASE("grammar parser: verbs without objects and odd input never crash", "[nlu][grammar]") {
  auto parser = nlu::make_grammar_parser();
  for (const char* text : {"", "build", "can you please build", "dig", "make me", "copy", "spawn", "fill up", "the",
                           "5 x", "with", "behind", "and then", "put up", "clear", "help me", "((( 3 4", "\xff\xfe"}) {
    INFO(text);
    json lf = parser->parse(text);
    CHECK(lf.contains("dialogue_type"));
    CHECK(nlu::check_logical_form(lf).empty());
  }
}

TEST_CASE("grammar parser: tokens are dsl's, with droidlet's whole words", "[nlu][grammar]") {
  using Tokens = std::vector<std::string>;
  // lower-cased, punctuation and contractions split as dsl::tokenize does
  CHECK(nlu::detail::chat_tokens("Don't build it, Bob!") == Tokens{"do", "n't", "build", "it", ",", "bob", "!"});
  // sizes and coordinates are spaced apart
  CHECK(nlu::detail::chat_tokens("a 3x4 wall at (1,2,3)") ==
        Tokens{"a", "3", "x", "4", "wall", "at", "(", "1", ",", "2", ",", "3", ")"});
  // hyphenated names and "location:" stay one word, as droidlet's spans count them
  CHECK(nlu::detail::chat_tokens("build a semi-truck at location: 1 2 3") ==
        Tokens{"build", "a", "semi-truck", "at", "location:", "1", "2", "3"});
  CHECK(nlu::detail::chat_span_text({"two", "red", "cubes"}, 1, 2) == "red cube");
  CHECK(nlu::detail::chat_span_text({"two", "red", "cubes"}, 2, 9) == "cube");
}

TEST_CASE("grammar parser: constructions of droidlet's templated commands", "[nlu][grammar]") {
  struct Case {
    const char* text;
    const char* lf;
  };
  const Case cases[] = {
      // statements: only the plain size scale is a size; "tall", "deep" are tags
      {"tag the barn as tall",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"tall","pred_text":"has_tag"}]}}})"},
      {"that looks purple",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"contains_coreference":"yes"},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"purple","pred_text":"has_colour"}]}}})"},
      {"the barn looks medium sized",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"medium sized","pred_text":"has_size"}]}}})"},
      {"the old barn near the lake is shiny",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"lake","pred_text":"has_name"}]}},"relative_direction":"NEAR"}},"triples":[{"obj_text":"old barn","pred_text":"has_name"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"shiny","pred_text":"has_tag"}]}}})"},
      {"label everything as shiny",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"selector":{"return_quantity":"ALL"}},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"shiny","pred_text":"has_tag"}]}}})"},
      // a pointed-at mob is where the speaker looks
      {"that fox is sleepy",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"selector":{"location":{"reference_object":{"special_reference":"SPEAKER_LOOK"}}},"triples":[{"obj_text":"fox","pred_text":"has_name"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"sleepy","pred_text":"has_tag"}]}}})"},
      {"follow that fox",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"fox","pred_text":"has_name"}]},"special_reference":"SPEAKER_LOOK"}},"stop_condition":{"condition_type":"NEVER"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"you did great",
       R"({"dialogue_type":"PUT_MEMORY","upsert":{"memory_data":{"memory_type":"REWARD","reward_value":"POSITIVE"}}})"},
      // questions
      {"what colour is the lamp behind the tent",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":{"attribute":"COLOUR"},"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"tent","pred_text":"has_name"}]}},"relative_direction":"BACK"}},"triples":[{"obj_text":"lamp","pred_text":"has_name"}]}})"},
      {"what colour is the lamp",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"COLOUR"},"triples":[{"obj_text":"lamp","pred_text":"has_name"}]}})"},
      {"is that hut very tall",
       R"({"dialogue_type":"GET_MEMORY","filters":{"contains_coreference":"yes","memory_type":"REFERENCE_OBJECT","output":"MEMORY","triples":[{"obj_text":"hut","pred_text":"has_name"},{"obj_text":"very tall","pred_text":"has_size"}]}})"},
      {"what do you see near the well",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":{"attribute":"NAME"},"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"well","pred_text":"has_name"}]}},"relative_direction":"NEAR"}}}})"},
      {"what is that green hut",
       R"({"dialogue_type":"GET_MEMORY","filters":{"contains_coreference":"yes","output":{"attribute":"NAME"},"triples":[{"obj_text":"green","pred_text":"has_colour"},{"obj_text":"hut","pred_text":"has_name"}]}})"},
      {"where is the lamp",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"LOCATION"},"triples":[{"obj_text":"lamp","pred_text":"has_name"}]}})"},
      {"where am i now",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":{"attribute":"LOCATION"},"triples":[{"obj_text":"SPEAKER","pred_text":"has_tag"}]}})"},
      {"is there anything green",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":"MEMORY","triples":[{"obj_text":"green","pred_text":"has_colour"}]}})"},
      {"how wide is the bridge",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"WIDTH"},"triples":[{"obj_text":"bridge","pred_text":"has_name"}]}})"},
      {"what size is the lamp",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"SIZE"},"triples":[{"obj_text":"lamp","pred_text":"has_name"}]}})"},
      {"how many blocks are in the red tower",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":{"attribute":{"num_blocks":{"block_filters":{}}}},"triples":[{"obj_text":"red","pred_text":"has_colour"},{"obj_text":"tower","pred_text":"has_name"}]}})"},
      {"what are you making",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"TASKS","output":{"attribute":{"task_info":{"reference_object":{"attribute":"NAME"}}}},"triples":[{"obj_text":"BUILD","pred_text":"has_name"},{"obj_text":"CURRENTLY_RUNNING","pred_text":"has_tag"}]}})"},
      {"where are you heading",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"TASKS","output":{"attribute":{"task_info":{"reference_object":{"attribute":"LOCATION"}}}},"triples":[{"obj_text":"CURRENTLY_RUNNING","pred_text":"has_tag"},{"obj_text":"MOVE","pred_text":"has_name"}]}})"},
      {"what is where i 'm looking",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":{"attribute":"NAME"},"selector":{"location":{"reference_object":{"special_reference":"SPEAKER_LOOK"}}}}})"},
      {"bring the ball to sam",
       R"({"action_sequence":[{"action_type":"GET","receiver":{"reference_object":{"filters":{"triples":[{"obj_text":"sam","pred_text":"has_name"}]}}},"reference_object":{"filters":{"triples":[{"obj_text":"ball","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"go get me a cookie",
       R"({"action_sequence":[{"action_type":"GET","receiver":{"reference_object":{"special_reference":"SPEAKER"}},"reference_object":{"filters":{"triples":[{"obj_text":"cookie","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"step right 4",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"special_reference":"AGENT"},"relative_direction":"RIGHT","steps":"4"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"walk forward 0.5 meters",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"has_measure":"meter","reference_object":{"special_reference":"AGENT"},"relative_direction":"FRONT","steps":"0.5"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"what is the name of the object nearest to me",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"NAME"},"selector":{"return_quantity":{"argval":{"ordinal":"FIRST","polarity":"MIN","quantity":{"attribute":{"linear_extent":{"source":{"reference_object":{"special_reference":"SPEAKER"}}}}}}}}}})"},
      {"demolish where I am pointing",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"selector":{"location":{"reference_object":{"special_reference":"SPEAKER_LOOK"}}}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"walk to 1 2 3 then 4 5 6",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"special_reference":{"coordinates_span":"1 2 3"}}}},{"action_type":"MOVE","location":{"reference_object":{"special_reference":{"coordinates_span":"4 5 6"}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // "don't" stops a task only when a task is named; otherwise it is chat
      {"do n't worry about the rain", R"({"dialogue_type":"NOOP"})"},
      {"do n't excavate", R"({"action_sequence":[{"action_type":"STOP","target_action_type":"excavate"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"stay the build action",
       R"({"action_sequence":[{"action_type":"STOP","target_action_type":"the build action"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"stop your task", R"({"action_sequence":[{"action_type":"STOP"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // filling, moving, finding
      {"fill the pit where I am with clay",
       R"({"action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"selector":{"location":{"reference_object":{"special_reference":"SPEAKER"}}},"triples":[{"obj_text":"pit","pred_text":"has_name"}]}},"schematic":{"filters":{"triples":[{"obj_text":"clay","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"fill with sand",
       R"({"action_sequence":[{"action_type":"FILL","schematic":{"filters":{"triples":[{"obj_text":"sand","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"keep walking behind the barn until you see gravel",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}},"relative_direction":"BACK"},"stop_condition":{"block_type":"gravel","condition_type":"ADJACENT_TO_BLOCK_TYPE"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"keep walking now",
       R"({"action_sequence":[{"action_type":"RESUME","target_action_type":"walk"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"find a wolf",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"wolf","pred_text":"has_name"}]}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"run anywhere", R"({"action_sequence":[{"action_type":"MOVE"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"walk around now", R"({"action_sequence":[{"action_type":"MOVE"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"spin clockwise",
       R"({"action_sequence":[{"action_type":"DANCE","dance_type":{"filters":{"triples":[{"obj_text":"spin","pred_text":"has_name"}]}},"location":{"reference_object":{"special_reference":"AGENT"},"relative_direction":"CLOCKWISE"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // building, copying, destroying, digging
      {"make something for me out of clay behind the tent",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"filters":{"triples":[{"obj_text":"tent","pred_text":"has_name"}]}},"relative_direction":"BACK"},"schematic":{"filters":{"triples":[{"obj_text":"clay","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"let 's build something near the tree",
       R"({"action_sequence":[{"action_type":"FREEBUILD","location":{"reference_object":{"filters":{"triples":[{"obj_text":"tree","pred_text":"has_name"}]}},"relative_direction":"NEAR"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"make 3 copies of the hut behind that",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"special_reference":"AGENT"},"relative_direction":"BACK"},"reference_object":{"filters":{"contains_coreference":"yes","selector":{"return_quantity":{"random":"3"},"same":"DISALLOWED"},"triples":[{"obj_text":"hut","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"wreck everything",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"selector":{"return_quantity":"ALL"}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"destroy the iron farm",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"obj_text":"iron farm","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"dig a pit of size 3 by 4",
       R"({"action_sequence":[{"action_type":"DIG","schematic":{"filters":{"triples":[{"obj_text":"3","pred_text":"has_length"},{"obj_text":"4","pred_text":"has_width"},{"obj_text":"pit","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"dig a 5 2 times",
       R"({"action_sequence":[{"action_type":"DIG","schematic":{"filters":{"selector":{"return_quantity":{"random":"2"},"same":"ALLOWED"},"triples":[{"obj_text":"5","pred_text":"has_length"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"dig for coal",
       R"({"action_sequence":[{"action_type":"DIG","stop_condition":{"block_type":"coal","condition_type":"ADJACENT_TO_BLOCK_TYPE"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // undoing a tagging is named by the whole clause; the last action is plain undo
      {"could you undo my tagging",
       R"({"action_sequence":[{"action_type":"UNDO","target_action_type":"could you undo my tag"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"undo the last action", R"({"action_sequence":[{"action_type":"UNDO"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
  };
  auto parser = nlu::make_grammar_parser();
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parsed_key(c.text) == nlu::scoring_key(json::parse(c.lf)));
    const json lf = parser->parse(c.text);
    CHECK(nlu::check_logical_form(lf).empty());  // the DSL accepts it, typed reader included
    CHECK_NOTHROW(dsl::parse_logical_form(lf));
  }
}

TEST_CASE("grammar parser: a follow-up turn restates or completes the last command", "[nlu][grammar]") {
  struct Case {
    const char* before;
    const char* text;
    const char* lf;
  };
  const Case cases[] = {
      // the same command with more said replaces the last one
      {"bounce", "bounce clockwise",
       R"({"action_sequence":[{"action_type":"DANCE","dance_type":{"filters":{"triples":[{"obj_text":"bounce","pred_text":"has_name"}]}},"location":{"reference_object":{"special_reference":"AGENT"},"relative_direction":"CLOCKWISE"},"replace":true}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"build a wall behind the barn", "construct using glass",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}},"relative_direction":"BACK"},"replace":true,"schematic":{"filters":{"triples":[{"obj_text":"glass","pred_text":"has_block_type"},{"obj_text":"wall","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a material alone, a location for the filled holes, a location with its stop condition
      {"make something here", "use clay",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"contains_coreference":"yes"},"replace":true,"schematic":{"filters":{"triples":[{"obj_text":"clay","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"fill all the pits there", "behind the cow",
       R"({"action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"cow","pred_text":"has_name"}]}},"relative_direction":"BACK"},"return_quantity":"ALL"},"triples":[{"obj_text":"pit","pred_text":"has_name"}]}},"replace":true}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"go to the left of", "to the left of until you find clay",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"special_reference":"AGENT"},"relative_direction":"LEFT"},"replace":true,"stop_condition":{"block_type":"clay","condition_type":"ADJACENT_TO_BLOCK_TYPE"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"make a copy of the hut", "replicate near the tent",
       R"({"action_sequence":[{"action_type":"BUILD","location":{"reference_object":{"filters":{"triples":[{"obj_text":"tent","pred_text":"has_name"}]}},"relative_direction":"NEAR"},"reference_object":{"filters":{"triples":[{"obj_text":"hut","pred_text":"has_name"}]}},"replace":true}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // "the ones behind the cow" says which of the pointed-at ones; "the pond ..." describes anew
      {"fill those a few pits", "the ones behind the cow",
       R"({"action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"contains_coreference":"yes","selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"cow","pred_text":"has_name"}]}},"relative_direction":"BACK"},"return_quantity":{"random":"a few"},"same":"DISALLOWED"},"triples":[{"obj_text":"pit","pred_text":"has_name"}]}},"replace":true}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"destroy this structure", "the structure near the cow",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"cow","pred_text":"has_name"}]}},"relative_direction":"NEAR"}}}},"replace":true}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"fill these 4 holes", "use sand",
       R"({"action_sequence":[{"action_type":"FILL","reference_object":{"filters":{"contains_coreference":"yes","selector":{"return_quantity":{"random":"4"},"same":"DISALLOWED"},"triples":[{"obj_text":"hole","pred_text":"has_name"}]}},"replace":true,"schematic":{"filters":{"triples":[{"obj_text":"sand","pred_text":"has_block_type"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a new command of the same kind is its own command
      {"build a wall", "build a big tower",
       R"({"action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"obj_text":"big","pred_text":"has_size"},{"obj_text":"tower","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
  };
  for (const auto& c : cases) {
    INFO(c.before << " / " << c.text);
    CHECK(parsed_key(c.text, {c.before}) == nlu::scoring_key(json::parse(c.lf)));
    const json lf = nlu::make_grammar_parser()->parse(c.text, {c.before});
    CHECK(nlu::check_logical_form(lf).empty());
    CHECK_NOTHROW(dsl::parse_logical_form(lf));
  }
}

TEST_CASE("grammar parser: the front end reads people's own wording of a command", "[nlu][grammar][front_end]") {
  struct Case {
    const char* text;
    const char* lf;
  };
  const json barn = R"({"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}})"_json;
  const std::string move_barn =
      R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})";
  const std::string destroy_shed =
      R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"obj_text":"shed","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})";
  const Case cases[] = {
      // verbs only WordNet knows, a phrasal "over to"
      {"saunter over to the barn", move_barn.c_str()},
      {"amble to the barn", move_barn.c_str()},
      {"bulldoze the shed", destroy_shed.c_str()},
      // address, politeness, indirect requests, reasons and hedges
      {"droid, would you please bulldoze the shed", destroy_shed.c_str()},
      {"i would really like you to go to the barn", move_barn.c_str()},
      {"i'd love it if you demolished the shed", destroy_shed.c_str()},
      {"bulldoze the shed, nobody uses it", destroy_shed.c_str()},
      {"go to the barn when you get a chance", move_barn.c_str()},
      {"when you can, go to the barn", move_barn.c_str()},
      // "go V X"
      {"go bulldoze the shed", destroy_shed.c_str()},
      // a relative clause, a partitive, a superlative with a source
      {"dig a hole next to the tree that is behind the barn",
       R"({"action_sequence":[{"action_type":"DIG","location":{"reference_object":{"filters":{"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}},"relative_direction":"BACK"}},"triples":[{"obj_text":"tree","pred_text":"has_name"}]}},"relative_direction":"NEAR"},"schematic":{"filters":{"triples":[{"obj_text":"hole","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"destroy three of the sheds",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"selector":{"return_quantity":{"random":"three"},"same":"DISALLOWED"},"triples":[{"obj_text":"shed","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"destroy the shed nearest the barn",
       R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"selector":{"return_quantity":{"argval":{"ordinal":"FIRST","polarity":"MIN","quantity":{"attribute":{"linear_extent":{"source":{"reference_object":{"filters":{"triples":[{"obj_text":"barn","pred_text":"has_name"}]}}}}}}}}},"triples":[{"obj_text":"shed","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // control idioms, capability and embedded where-questions
      {"knock it off", R"({"action_sequence":[{"action_type":"STOP"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"as you were", R"({"action_sequence":[{"action_type":"RESUME"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"take it back", R"({"action_sequence":[{"action_type":"UNDO"}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      {"what kinds of things are you able to do", R"({"action_type":"ANY","dialogue_type":"GET_CAPABILITIES"})"},
      {"could you tell me where the ladder is",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"LOCATION"},"triples":[{"obj_text":"ladder","pred_text":"has_name"}]}})"},
      // talk stays talk
      {"well that changes everything", R"({"dialogue_type":"NOOP"})"},
      {"my uncle demolished his shed", R"({"dialogue_type":"NOOP"})"},
  };
  (void)barn;
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parsed_key(c.text) == nlu::scoring_key(json::parse(c.lf)));
    const json lf = nlu::make_grammar_parser()->parse(c.text);
    CHECK(nlu::check_logical_form(lf).empty());
  }
}

TEST_CASE("grammar parser: existence questions, judgements and statements people make", "[nlu][grammar][front_end]") {
  struct Case {
    const char* text;
    const char* lf;
  };
  const std::string noop = R"({"dialogue_type":"NOOP"})";
  const Case cases[] = {
      // does such a thing exist: the matching memories
      {"is there a ladder", R"({"dialogue_type":"GET_MEMORY","filters":{"output":"MEMORY","triples":[{"obj_text":"ladder","pred_text":"has_name"}]}})"},
      {"are there any yellow sheep",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":"MEMORY","triples":[{"obj_text":"sheep","pred_text":"has_name"},{"obj_text":"yellow","pred_text":"has_colour"}]}})"},
      {"can you see any goats", R"({"dialogue_type":"GET_MEMORY","filters":{"output":"MEMORY","triples":[{"obj_text":"goat","pred_text":"has_name"}]}})"},
      // ... of things one can see: a problem or a chance is none (WordNet: no physical entity)
      {"is there a problem", noop.c_str()},
      {"is there a chance", noop.c_str()},
      // judgements of what was just done
      {"that was bad", R"({"dialogue_type":"PUT_MEMORY","upsert":{"memory_data":{"memory_type":"REWARD","reward_value":"NEGATIVE"}}})"},
      {"that's really excellent", R"({"dialogue_type":"PUT_MEMORY","upsert":{"memory_data":{"memory_type":"REWARD","reward_value":"POSITIVE"}}})"},
      // a colour said of the pointed-at thing; a tag only of a thing ("the storm" is weather)
      {"that's purple",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"contains_coreference":"yes"},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"purple","pred_text":"has_colour"}]}}})"},
      {"the kettle is hot",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"triples":[{"obj_text":"kettle","pred_text":"has_name"}]},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"hot","pred_text":"has_tag"}]}}})"},
      {"the storm is scary", noop.c_str()},
      // "that's" and "these are" with a thing; talk with an abstract noun stays talk
      {"that's the toaster",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"contains_coreference":"yes"},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"toaster","pred_text":"has_tag"}]}}})"},
      {"these are my mugs",
       R"({"dialogue_type":"PUT_MEMORY","filters":{"contains_coreference":"yes"},"upsert":{"memory_data":{"memory_type":"TRIPLE","triples":[{"obj_text":"mug","pred_text":"has_tag"}]}}})"},
      {"that's the idea", noop.c_str()},
      {"those are rumours", noop.c_str()},
      // memory questions in more of their forms
      {"where could i find the stapler",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"LOCATION"},"triples":[{"obj_text":"stapler","pred_text":"has_name"}]}})"},
      {"do you remember where the ladder is",
       R"({"dialogue_type":"GET_MEMORY","filters":{"output":{"attribute":"LOCATION"},"triples":[{"obj_text":"ladder","pred_text":"has_name"}]}})"},
      {"what do you call this",
       R"({"dialogue_type":"GET_MEMORY","filters":{"contains_coreference":"yes","memory_type":"REFERENCE_OBJECT","output":{"attribute":"NAME"}}})"},
      {"how many mugs are on the table",
       R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":"COUNT","selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"table","pred_text":"has_name"}]}},"relative_direction":"UP"}},"triples":[{"obj_text":"mug","pred_text":"has_name"}]}})"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parsed_key(c.text) == nlu::scoring_key(json::parse(c.lf)));
  }
}

TEST_CASE("grammar parser: verbs right before their object, reasons and frames", "[nlu][grammar][front_end]") {
  struct Case {
    const char* text;
    const char* lf;
  };
  const std::string destroy_hut =
      R"({"action_sequence":[{"action_type":"DESTROY","reference_object":{"filters":{"triples":[{"obj_text":"hut","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})";
  const Case cases[] = {
      // a word used more as a noun is still the verb right before its object
      {"shadow the goat",
       R"({"action_sequence":[{"action_type":"MOVE","location":{"reference_object":{"filters":{"triples":[{"obj_text":"goat","pred_text":"has_name"}]}}},"stop_condition":{"condition_type":"NEVER"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a reason after "because" names nothing
      {"destroy the hut because it looks old", destroy_hut.c_str()},
      // any one word of judgement in "it would be ... if you"
      {"it would be lovely if you destroyed the hut", destroy_hut.c_str()},
      {"could you be so kind as to destroy the hut", destroy_hut.c_str()},
      // "right now" is when
      {"come over here right now", R"({"action_sequence":[{"action_type":"MOVE","location":{"contains_coreference":"yes"}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a collocation completing a table verb
      {"put together a cottage",
       R"({"action_sequence":[{"action_type":"BUILD","schematic":{"filters":{"triples":[{"obj_text":"cottage","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a relative clause says which object is copied, not where the copy goes
      {"copy the hut that is behind the well",
       R"({"action_sequence":[{"action_type":"BUILD","reference_object":{"filters":{"selector":{"location":{"reference_object":{"filters":{"triples":[{"obj_text":"well","pred_text":"has_name"}]}},"relative_direction":"BACK"}},"triples":[{"obj_text":"hut","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a partitive after copy picks which are copied
      {"copy two of the huts",
       R"({"action_sequence":[{"action_type":"BUILD","reference_object":{"filters":{"selector":{"return_quantity":{"random":"two"},"same":"DISALLOWED"},"triples":[{"obj_text":"hut","pred_text":"has_name"}]}}}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"},
      // a particle after the object belongs to the verb
      {"tear the hut down", destroy_hut.c_str()},
      {"would you mind destroying the hut", destroy_hut.c_str()},
      {"we should destroy the hut", destroy_hut.c_str()},
      // an adjective before an object is still an adjective
      {"clean the floor", R"({"dialogue_type":"NOOP"})"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK(parsed_key(c.text) == nlu::scoring_key(json::parse(c.lf)));
  }
}

TEST_CASE("grammar parser: capability questions by their grammar, control of the last piece of work", "[nlu][grammar][front_end]") {
  const std::string can = R"({"action_type":"ANY","dialogue_type":"GET_CAPABILITIES"})";
  for (const char* text : {"which tasks are you able to handle", "what else could you help us with", "what are you good at",
                           "describe your talents", "tell me what kinds of chores you can do"}) {
    INFO(text);
    CHECK(parsed_key(text) == nlu::scoring_key(json::parse(can)));
  }
  // talk about the agent's skills that asks nothing
  CHECK(parsed_key("which jobs can you recommend") == nlu::scoring_key(json::parse(R"({"dialogue_type":"NOOP"})")));
  auto plain = [](const char* type) {
    return nlu::scoring_key(json::parse(std::string(R"({"action_sequence":[{"action_type":")") + type +
                                        R"("}],"dialogue_type":"HUMAN_GIVE_COMMAND"})"));
  };
  CHECK(parsed_key("undo your previous three edits") == plain("UNDO"));
  CHECK(parsed_key("resume the job") == plain("RESUME"));
  CHECK(parsed_key("cancel it") == plain("STOP"));
  CHECK(parsed_key("continue where you stopped") == plain("RESUME"));
  // a named task stays named
  CHECK(parsed_key("stop digging").dump().find("target_action_type") != std::string::npos);
}

TEST_CASE("grammar parser: spans read through the front end point at the chat's own words", "[nlu][grammar][front_end]") {
  // "robot , could you bulldoze the shed , it is old": "shed" is chat token 6
  const json lf = nlu::make_grammar_parser()->parse("robot, could you bulldoze the shed, it is old");
  REQUIRE(lf.value("dialogue_type", "") == "HUMAN_GIVE_COMMAND");
  CHECK(lf["action_sequence"][0]["reference_object"]["filters"]["triples"][0]["obj_text"] == json::parse("[0,[6,6]]"));
}

TEST_CASE("grammar parser: bad input is NOOP, never a crash", "[nlu][grammar]") {
  auto parser = nlu::make_grammar_parser();
  const json noop = nlu::noop();
  CHECK(parser->parse("") == noop);
  CHECK(parser->parse(std::string(100 * 1024, 'x')) == noop);
  std::string words;
  for (int i = 0; i < 20000; ++i) words += "go to the barn , ";
  CHECK_NOTHROW(parser->parse(words));
  CHECK(parser->parse("\xff\xfe build \xc3") .is_object());
  CHECK(parser->parse(std::string("build\0a\x01\x02 cube", 14)).is_object());
  CHECK(parser->parse(R"({"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": []})") == noop);
  CHECK(parser->parse(", , , ,") == noop);
  CHECK(parser->parse("could you") == noop);
  CHECK(parser->parse("robot,") == noop);
}

// Issue 19's perception questions (their rules are one block of grammar_parser.cpp).
TEST_CASE("grammar parser: perception questions about who is seen and who gestures", "[nlu][grammar]") {
  const json who = parsed_key("what is that");
  CHECK(parsed_key("who is that") == who);
  CHECK(parsed_key("who is this person") == who);
  const json waving = parsed_key("is anyone waving");
  CHECK(waving == nlu::scoring_key(nlu::to_text_form(
                      json::parse(R"({"dialogue_type":"GET_MEMORY","filters":{"memory_type":"REFERENCE_OBJECT","output":"COUNT",
                                      "triples":[{"pred_text":"has_tag","obj_text":[0,[2,2]]}]}})"),
                      {"is anyone waving"})));
  CHECK(parsed_key("is somebody waving") == waving);
  const json who_points = parsed_key("who is pointing");
  CHECK(who_points.dump().find("point") != std::string::npos);  // the scoring form lemmatises the span
  CHECK(who_points.dump().find("NAME") != std::string::npos);
  // Not every "who is" is a perception question.
  CHECK(parsed_key("who is the tallest") != who);
}
