#pragma once
// One UTF-8 decoder for the library's text readers (the bounded JSON reader, the tokenizer):
// overlong forms, surrogates and code points past U+10FFFF are invalid.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace droidlet::detail {

/// A decoded character: its code point, or kInvalidCodePoint for a byte that starts no valid
/// sequence (then `len` is 1, so a reader can step over it).
struct Utf8Char {
  std::uint32_t cp = 0;  ///< code point
  std::size_t len = 0;   ///< bytes
};

/// The code point of a byte that starts no valid sequence.
inline constexpr std::uint32_t kInvalidCodePoint = 0xFFFFFFFFu;

/// The character that starts at byte `i` of `s` (i < s.size()).
inline Utf8Char decode_utf8(std::string_view s, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) return {b0, 1};
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if ((b0 & 0xE0) == 0xC0) {
    n = 2;
    cp = b0 & 0x1F;
  } else if ((b0 & 0xF0) == 0xE0) {
    n = 3;
    cp = b0 & 0x0F;
  } else if ((b0 & 0xF8) == 0xF0) {
    n = 4;
    cp = b0 & 0x07;
  } else {
    return {kInvalidCodePoint, 1};
  }
  if (i + n > s.size()) return {kInvalidCodePoint, 1};
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0) != 0x80) return {kInvalidCodePoint, 1};
    cp = (cp << 6) | (b & 0x3F);
  }
  if ((n == 2 && cp < 0x80) || (n == 3 && cp < 0x800) ||
      (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
    return {kInvalidCodePoint, 1};
  return {cp, n};
}

}  // namespace droidlet::detail
