#pragma once
/// @file The chat safety filter: phrase matching on normalised tokens (droidlet intersected
/// single tokens, so its multi-word entries could never match).

#include <string>
#include <string_view>
#include <vector>

namespace droidlet::dialogue {

/// Lower-cased alphanumeric tokens of `text` (apostrophes dropped, everything else splits), so
/// "F*ck!" and "f ck" compare the way a reader sees them.
std::vector<std::string> normalise_tokens(std::string_view text);

/// Refuses chats that contain a listed phrase as a run of whole tokens.
class SafetyFilter {
 public:
  /// A filter with `phrases` (each normalised into tokens; empty ones ignored).
  explicit SafetyFilter(const std::vector<std::string>& phrases = {});
  /// The default English list (common profanities and slurs).
  static const std::vector<std::string>& default_phrases();
  /// The first listed phrase found in `text`, or "" when the text is safe.
  std::string find(std::string_view text) const;
  /// True when no listed phrase occurs.
  bool is_safe(std::string_view text) const { return find(text).empty(); }
  /// Number of phrases.
  std::size_t size() const noexcept { return phrases_.size(); }

 private:
  std::vector<std::vector<std::string>> phrases_;
};

}  // namespace droidlet::dialogue
