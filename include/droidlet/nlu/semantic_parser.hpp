#pragma once
/// @file Semantic parsers: chat text (+ dialogue history) → droidlet HEAD logical form, and the
/// helpers to turn span-form logical forms into text form and to score them as droidlet does.

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

namespace droidlet {
class ComponentRegistry;
struct ComponentArgs;
}  // namespace droidlet

namespace droidlet::nlu {

/// One chat to parse: what a parser may know of it.
struct ParseRequest {
  std::string text;                  ///< the chat
  std::vector<std::string> history;  ///< earlier turns, oldest first (span sentence 1 = the last)
  std::string speaker;               ///< who said it; "" when unknown
};

/// Text → logical form. `parse` never throws on any text and always returns a valid HEAD
/// logical form in span form (`[0, [s, e]]` into the pre-processed tokens, fixed values
/// wrapped); `{"dialogue_type": "NOOP"}` when nothing fits.
class SemanticParser {
 public:
  virtual ~SemanticParser() = default;
  /// Parses one request.
  nlohmann::json parse(const ParseRequest& request);
  /// Shorthand for parse({text, history}) for callers that know no speaker.
  nlohmann::json parse(const std::string& text, const std::vector<std::string>& history = {}) {
    return parse(ParseRequest{text, history, {}});
  }

 protected:
  /// The implementation; may throw, parse() turns any failure into NOOP.
  virtual nlohmann::json on_parse(const ParseRequest& request) = 0;
};

/// The NOOP logical form.
nlohmann::json noop();

/// The pre-processed tokens of `text` that spans index (droidlet pre-processing + tokenisation).
std::vector<std::string> tokens_of(const std::string& text);

/// Span form → text form: spans become lemmatised words of `sentences` (sentence index 0 is the
/// last element), fixed values are unwrapped, `text_span` keys dropped. Coreference stays marked.
nlohmann::json to_text_form(const nlohmann::json& lf, const std::vector<std::string>& sentences);

/// droidlet's deictic coreference step without memory: filters marked `contains_coreference`
/// in a chat with "this"/"that" select by the speaker's gaze (a SPEAKER_LOOK selector location).
nlohmann::json resolve_deictic_coreference(const nlohmann::json& lf, const std::string& chat);

/// Canonical comparison key as droidlet scores parses: text form, triples sorted as sets; words
/// the speaker said (obj_text, subj_text, has_measure, comparison_measure) lower-cased and
/// lemmatised as span text is, so gold written as text compares with predicted spans.
nlohmann::json scoring_key(const nlohmann::json& text_form_lf);

/// A structural check of a HEAD logical form (dialogue types, action types, known keys); returns
/// an empty string when valid, else the JSON path and what is wrong.
std::string check_logical_form(const nlohmann::json& lf);

/// The rule parser used by "nlu/grammar" (exposed so tools and tests can use it without a registry).
std::unique_ptr<SemanticParser> make_grammar_parser();

/// "nlu/default" as configured by default (rule parser, the learned parser where it reads nothing
/// and is confident, NOOP), for agents and tools assembled without a registry.
std::unique_ptr<SemanticParser> make_default_parser();

/// Registers "nlu/ground_truth", "nlu/grammar", "nlu/learned" and "nlu/default".
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::nlu
