#pragma once
/// @file Answers people give: yes, no, greetings; and whether a chat reads as an instruction.

#include <string>
#include <string_view>

namespace droidlet::dialogue {

/// How an answer to a yes/no question reads.
enum class YesNo { kYes, kNo, kUnknown };

/// Classifies an answer ("yes", "sure", "yep, go ahead" → yes; "no", "nope", "don't" → no).
YesNo classify_yes_no(std::string_view answer);

/// Kinds of greeting.
enum class Greeting { kNone, kHello, kGoodbye };

/// Recognises a chat that is only a greeting ("hello", "hi there", "bye").
Greeting classify_greeting(std::string_view chat);

/// Whether a chat reads as an instruction to the agent, from its form alone (no parser): a
/// polite or indirect request ("please ...", "could you ...", "I'd like you to ..."), or a
/// sentence that, after an address ("bot, ..."), starts with a word that is no pronoun,
/// determiner, question word, auxiliary or interjection (English imperatives are verb-initial).
/// Questions ("is it red?") and statements ("that is a tree") are not instructions.
bool looks_like_instruction(std::string_view chat);

}  // namespace droidlet::dialogue
