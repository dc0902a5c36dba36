#pragma once
/// @file Semantic parsers: chat text (+ dialogue history) → droidlet HEAD logical form, and the
/// helpers to turn span-form logical forms into text form and to score them as droidlet does.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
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

/// A reading of a chat that the parser did not answer with: what the dialogue layer offers back
/// ("Do you want me to ...?") when the chat looks like an instruction but parsed to NOOP.
struct Reading {
  nlohmann::json logical_form;  ///< span form, accepted by the typed DSL reader
  std::string source;           ///< how it was found, in words (for logs and the misparse queue)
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
  /// The parser's best reading short of an answer (a next-best candidate or a relaxed parse), for
  /// chats `parse` answers with NOOP; nullopt when it has none. Never throws.
  std::optional<Reading> best_reading(const ParseRequest& request);

 protected:
  /// The implementation; may throw, parse() turns any failure into NOOP.
  virtual nlohmann::json on_parse(const ParseRequest& request) = 0;
  /// The best reading below the parser's bar; the default has none. May throw (nullopt then).
  virtual std::optional<Reading> on_best_reading(const ParseRequest&) { return std::nullopt; }
};

/// (chat, logical form) pairs matched after pre-processing: the ground-truth table. Thread-safe,
/// so the dashboard can teach it pairs while the agent parses. A table read from a file re-reads
/// it when the file changes (checked on each lookup), so an edited or re-exported file needs no
/// restart; pairs added with `add` stay on top of the file's.
class GroundTruthTable {
 public:
  /// An empty table, filled by `add`.
  GroundTruthTable();
  /// A table over `file`: `utterance|json` lines or JSONL objects {"text" (or "utterance"),
  /// "logical_form"}; '#' lines are comments. NotFoundError / ParseError naming file and line.
  explicit GroundTruthTable(std::filesystem::path file);
  ~GroundTruthTable();
  GroundTruthTable(const GroundTruthTable&) = delete;
  GroundTruthTable& operator=(const GroundTruthTable&) = delete;

  /// Adds or replaces a pair; ParseError naming the JSON path when the typed reader rejects it.
  void add(const std::string& text, const nlohmann::json& logical_form);
  /// The form taught for `text`, or nullopt. Re-reads the file first when it changed; a file that
  /// became unreadable keeps the last good contents (the error is in `last_error`).
  std::optional<nlohmann::json> find(const std::string& text);
  /// Pairs held now (file and added).
  std::size_t size() const;
  /// Why the last re-read failed; "" when it did not.
  std::string last_error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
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

/// "nlu/default" whose ground-truth table is `table` (shared with whoever teaches it, e.g. the
/// dashboard's misparse queue); a null table is none.
std::unique_ptr<SemanticParser> make_default_parser(std::shared_ptr<GroundTruthTable> table);

/// Registers "nlu/ground_truth", "nlu/grammar", "nlu/learned" and "nlu/default".
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::nlu
