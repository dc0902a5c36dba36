#pragma once
// Private entry of the rule parser, shared by the registered parsers.
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace droidlet::nlu::detail {

class Lexicon;

/// droidlet's chat pre-processing: lower-case, then dsl::tokenize (spans index these tokens).
std::vector<std::string> chat_tokens(std::string_view text);
/// Tokens i..j (inclusive, clamped) joined with spaces and lemmatised by dsl::lemmatize, the
/// text droidlet compares spans by.
std::string chat_span_text(const std::vector<std::string>& tokens, long i, long j);

/// Rule parse of pre-processed tokens → span-form logical form (NOOP when nothing fits). With a
/// lexicon, verbs outside the parser's own tables are read through WordNet, and a chat nothing
/// reads directly is read again after the front end (address, politeness, indirect requests,
/// trailing reasons and hedges, relative clauses, partitives, "go V") with spans mapped back.
nlohmann::json grammar_parse(const std::vector<std::string>& tokens, Lexicon* lexicon = nullptr);
/// The same with dialogue history (oldest first): a fragment that clarifies the last turn
/// ("behind the spider" after "come there") completes that turn's logical form.
nlohmann::json grammar_parse_dialogue(const std::vector<std::string>& tokens, const std::vector<std::string>& history,
                                      Lexicon* lexicon = nullptr);

}  // namespace droidlet::nlu::detail
