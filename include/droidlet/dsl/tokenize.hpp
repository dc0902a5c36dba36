#pragma once
/// @file droidlet's chat pre-processing and tokenisation (spans index these tokens), and the
/// English lemmatiser used for span text.

#include <string>
#include <string_view>
#include <vector>

namespace droidlet::dsl {

/// Inserts spaces between a digit and any of `[ ( { , : x` on either side ("4x4" → "4 x 4"), as
/// droidlet does before tokenising so coordinates and sizes become separate words.
std::string insert_spaces(std::string_view text);

/// Splits chat text into droidlet's word tokens: insert_spaces, then an English tokeniser that
/// behaves like spaCy's (punctuation split off, "let's" → "let 's", "don't" → "do n't",
/// "can't" → "ca n't"). Case is kept. Never throws: invalid UTF-8 bytes count as letters.
std::vector<std::string> tokenize(std::string_view text);

/// The pre-processed chat: tokenize(text) joined by single spaces (the text spans index).
std::string preprocess(std::string_view text);

/// English lemma of one word, lower-cased ("cubes" → "cube", "built" → "build", "it" → "it");
/// droidlet resolves spans to lemmatised words at run time.
std::string lemmatize(std::string_view word);

}  // namespace droidlet::dsl
