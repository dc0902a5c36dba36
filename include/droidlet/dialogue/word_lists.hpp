#pragma once
/// @file Answers people give: yes, no, greetings.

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

}  // namespace droidlet::dialogue
