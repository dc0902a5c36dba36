#pragma once
// Forwarding shim: the tokenizer and lemmatiser live in the dsl module (dsl/tokenize.hpp). These
// names stay only for the nlu sources that still call them (semantic_parser.cpp); new code calls
// detail::chat_tokens (grammar.hpp) or dsl directly.
#include <string>
#include <string_view>
#include <vector>

#include "droidlet/dsl/tokenize.hpp"
#include "nlu/grammar.hpp"

namespace droidlet::nlu::detail {

/// Lower-cased chat split into droidlet's tokens (see chat_tokens).
inline std::vector<std::string> prepare(std::string_view text) { return chat_tokens(text); }
/// dsl::lemmatize.
inline std::string lemmatize(const std::string& word) { return dsl::lemmatize(word); }
/// Tokens i..j (inclusive, clamped) joined with spaces, lemmatised as droidlet resolves spans.
inline std::string span_text(const std::vector<std::string>& tokens, long i, long j) {
  return chat_span_text(tokens, i, j);
}

}  // namespace droidlet::nlu::detail
