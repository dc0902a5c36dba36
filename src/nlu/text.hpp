#pragma once
// Private text preparation of the nlu module: droidlet's chat pre-processing and an English
// tokenisation close to spaCy's, so spans index the same tokens droidlet's parser saw. The dsl
// module owns the public version (dsl/tokenize.hpp); this copy keeps nlu buildable on its own.
#include <string>
#include <string_view>
#include <vector>

namespace droidlet::nlu::detail {

/// Lower-cases and spaces digits away from `[ ( { , : x` as droidlet's preprocess does.
std::string preprocess(std::string_view text);
/// Splits pre-processed text into tokens (punctuation and contractions split off).
std::vector<std::string> tokenize(std::string_view text);
/// preprocess + tokenize.
std::vector<std::string> prepare(std::string_view text);
/// A cheap English lemma (plural nouns and common verb forms), used when spans become text.
std::string lemmatize(const std::string& word);
/// Tokens i..j (inclusive, clamped) joined with spaces, lemmatised as droidlet resolves spans.
std::string span_text(const std::vector<std::string>& tokens, long i, long j);

}  // namespace droidlet::nlu::detail
