// Tutorial 13: logical forms (docs/dsl.md): the chat is tokenised as droidlet does, a logical form
// with spans is read into typed structs, and its spans are resolved against the chats of the
// dialogue (sentence 0 is the current chat, 1 the one before).
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/dsl/logical_form.hpp>
#include <droidlet/dsl/tokenize.hpp>

namespace dsl = droidlet::dsl;

int main() {
  // "build a 4 x 4 cube , do n't wait !"
  std::string text = dsl::preprocess("build a 4x4 cube, don't wait!");
  // {"let", "'s", "go"}
  std::vector<std::string> words = dsl::tokenize("let's go");
  std::printf("preprocessed: %s\ntokens: %zu\n", text.c_str(), words.size());

  // "destroy the cubes": the name is a span over word 2 of this chat.
  const std::string chat = "destroy the cubes", previous_chat = "build two cubes";
  auto lf = dsl::parse_logical_form(nlohmann::json::parse(R"({"dialogue_type": "HUMAN_GIVE_COMMAND",
    "action_sequence": [{"action_type": "DESTROY", "reference_object": {"filters":
      {"triples": [{"pred_text": "has_name", "obj_text": [0, [2, 2]]}]}}}]})"));
  dsl::resolve_spans(lf, {dsl::tokenize(chat), dsl::tokenize(previous_chat)},
                     dsl::SpanText::kLemmas);
  const nlohmann::json text_form = dsl::to_json(lf, dsl::JsonStyle::kText);
  const std::string dumped = text_form.dump();
  const bool lemma =
      dumped.find("\"cube\"") != std::string::npos && dumped.find("cubes") == std::string::npos;
  std::printf("resolved: %s\n", lemma ? "has_name cube" : dumped.c_str());
  return text == "build a 4 x 4 cube , do n't wait !" &&
                 words == std::vector<std::string>{"let", "'s", "go"} && lemma
             ? 0
             : 1;
}
