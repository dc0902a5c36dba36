// droidlet's chat pre-processing: insert_spaces, then a re-implementation of the affix rules of
// spaCy's English tokenizer (prefix / suffix / infix searches plus special cases), so that span
// indices computed by droidlet's tools line up with ours.
#include "droidlet/dsl/tokenize.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/utf8.hpp"

namespace droidlet::dsl {
namespace {

// ----------------------------------------------------------------------------------------------
// UTF-8 decoding that never fails: a byte that does not start a valid sequence is its own
// "character" (a letter), so arbitrary bytes tokenise like an unknown word.

using Cp = droidlet::detail::Utf8Char;
constexpr std::uint32_t kInvalid = droidlet::detail::kInvalidCodePoint;

Cp decode_at(std::string_view s, std::size_t i) { return droidlet::detail::decode_utf8(s, i); }

// The character that ends at byte `end` (exclusive).
Cp decode_before(std::string_view s, std::size_t end) {
  for (std::size_t back = 1; back <= 4 && back <= end; ++back) {
    const std::size_t start = end - back;
    const auto b = static_cast<unsigned char>(s[start]);
    if ((b & 0xC0) == 0x80 && back < 4 && start > 0) continue;
    Cp c = decode_at(s, start);
    if (c.len == back) return c;
    break;
  }
  return {kInvalid, 1};
}

bool is_digit(std::uint32_t c) { return c >= '0' && c <= '9'; }
bool is_upper(std::uint32_t c) { return c >= 'A' && c <= 'Z'; }

bool is_quote(std::uint32_t c) {
  switch (c) {
    case '\'': case '"': case 0x201D: case 0x201C: case '`': case 0x2018: case 0xB4: case 0x2019:
    case 0x201A: case 0x201E: case 0xBB: case 0xAB: case 0x300C: case 0x300D: case 0x300E:
    case 0x300F: case 0xFF08: case 0xFF09: case 0x3014: case 0x3015: case 0x3010: case 0x3011:
    case 0x300A: case 0x300B: case 0x3008: case 0x3009:
      return true;
    default:
      return false;
  }
}

bool is_list_punct(std::uint32_t c) {
  switch (c) {
    case 0x2026: case ',': case ':': case ';': case '!': case '?': case 0xBF: case 0x61F:
    case 0xA1: case '(': case ')': case '[': case ']': case '{': case '}': case '<': case '>':
    case '_': case '#': case '*': case '&': case 0x3002: case 0xFF1F: case 0xFF01: case 0xFF0C:
    case 0x3001: case 0xFF1B: case 0xFF1A: case 0xFF5E: case 0xB7: case 0x964: case 0x60C:
    case 0x6D4: case 0x61B: case 0x66A:
      return true;
    default:
      return false;
  }
}

bool is_currency(std::uint32_t c) {
  return c == '$' || c == 0xA3 || c == 0x20AC || c == 0xA5 || c == 0xE3F || c == 0x20BD || c == 0x20B4 ||
         c == 0xFDFC;
}

bool is_dash(std::uint32_t c) { return c == 0x2014 || c == 0x2013; }

// "Other symbol" characters: emoji, dingbats, arrows, box drawing, degree sign, ©, ®, ™.
bool is_icon(std::uint32_t c) {
  if (c == kInvalid) return false;
  return c == 0xA9 || c == 0xAE || c == 0xB0 || c == 0x2122 || (c >= 0x2190 && c <= 0x21FF) ||
         (c >= 0x2300 && c <= 0x23FF) || (c >= 0x2500 && c <= 0x27BF) || (c >= 0x2B00 && c <= 0x2BFF) ||
         (c >= 0x1F000 && c <= 0x1FAFF);
}

// Characters that glue onto the icon before them (zero-width joiner, variation selectors).
bool is_icon_mark(std::uint32_t c) { return c == 0x200D || (c >= 0xFE00 && c <= 0xFE0F); }

bool is_other_punct(std::uint32_t c) {
  return is_quote(c) || is_list_punct(c) || is_currency(c) || is_dash(c) || is_icon(c) || is_icon_mark(c) ||
         c == '.' || c == '-' || c == '%' || c == '=' || c == '+' || c == 0xA7 || c == '/' || c == '\\' ||
         c == '@' || c == '^' || c == '~' || c == '|';
}

// Lower-case letters for the suffix/infix look-behinds; non-ASCII letters and invalid bytes
// count as lower-case letters (there is no case information to use).
bool is_lower(std::uint32_t c) {
  if (c >= 'a' && c <= 'z') return true;
  if (c == kInvalid) return true;
  return c >= 0x80 && !is_other_punct(c) && c != 0xA0;
}
bool is_alpha(std::uint32_t c) { return is_lower(c) || is_upper(c); }

// The length of an icon (with any joiners and modifiers glued on) starting at i.
std::size_t icon_len(std::string_view s, std::size_t i) {
  Cp c = decode_at(s, i);
  std::size_t n = c.len;
  while (i + n < s.size()) {
    Cp next = decode_at(s, i + n);
    if (is_icon_mark(next.cp) || (next.cp >= 0x1F3FB && next.cp <= 0x1F3FF)) {
      n += next.len;
      // a joiner carries the next pictograph with it
      if (next.cp == 0x200D && i + n < s.size()) {
        Cp after = decode_at(s, i + n);
        if (is_icon(after.cp)) n += after.len;
      }
      continue;
    }
    break;
  }
  return n;
}

std::string ascii_lower(std::string_view s) {
  std::string out(s);
  for (char& ch : out)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return out;
}

// ----------------------------------------------------------------------------------------------
// Special cases: lower-cased surface form → byte lengths of its pieces.

class Specials {
 public:
  Specials() {
    const std::array<const char*, 2> apostrophes = {"'", "\xE2\x80\x99"};
    // verb + n't, verb + nt (spaCy splits "dont" as "do nt" too)
    const std::array<const char*, 22> verbs = {"ca", "could", "do", "does", "did", "had", "has",
                                                "have", "is", "are", "was", "were", "might", "must",
                                                "need", "ought", "should", "would", "wo", "sha", "ai",
                                                "dare"};
    for (const char* v : verbs) {
      const std::string verb = v;
      for (const char* ap : apostrophes) {
        const std::string nt = std::string("n") + ap + "t";
        add(verb + nt, {verb, nt});
      }
      add(verb + "nt", {verb, "nt"});
    }
    add("cannot", {"can", "not"});
    add("gonna", {"gon", "na"});
    add("gotta", {"got", "ta"});
    for (const char* ap : apostrophes) {
      for (const char* suffix : {"s", "m", "d", "ll", "re", "ve", "em"}) add(std::string(ap) + suffix, {std::string(ap) + suffix});
      add(std::string("n") + ap + "t", {std::string("n") + ap + "t"});
      add(std::string("y") + ap + "all", {std::string("y") + ap, "all"});
      add(std::string("o") + ap + "clock", {std::string("o") + ap + "clock"});
      add(std::string("ma") + ap + "am", {std::string("ma") + ap + "am"});
    }
    for (const char* abbr : {"a.m.", "p.m.", "e.g.", "i.e.", "etc.", "mr.", "mrs.", "ms.", "dr.", "st.",
                             "vs.", "jr.", "sr.", "inc.", "co.", "corp.", "ltd.", "no.", "mt.", "u.s.",
                             "u.k.", "a.k.a.", "approx.", "dept.", "est.", "ft.", "lbs.", "min.", "max."}) {
      add(abbr, {abbr});
    }
    for (char c = 'a'; c <= 'z'; ++c) add(std::string(1, c) + ".", {std::string(1, c) + "."});
    for (const char* emoticon : {":)", ":(", ":-)", ":-(", ":P", ":p", ":D", ";)", ";-)", "<3", ":/", ":'(",
                                 "=)", "(:", "):", ":o", ":O", "xD", "XD", "^_^", "-_-", ":|", ":-|", ":]"}) {
      add(emoticon, {emoticon});
    }
  }

  // The piece lengths if `s` is a special case, else empty.
  // Called once per affix peeled off a chunk, so it must not cost the chunk's length: only the
  // table's longest key is ever lower-cased, and the clitic rule looks at the tail first.
  std::vector<std::size_t> match(std::string_view s) const {
    if (s.size() <= longest_) {
      if (auto it = table_.find(ascii_lower(s)); it != table_.end()) return it->second;
    }
    // A word followed by a clitic ('ll, 're, 've, 'd, 'm) splits before the apostrophe, as
    // spaCy's exception table does for the pronouns and question words.
    auto lower_char = [](char ch) { return ch >= 'A' && ch <= 'Z' ? static_cast<char>(ch - 'A' + 'a') : ch; };
    for (const char* ap : {"'", "\xE2\x80\x99"}) {
      for (const char* clitic : {"ll", "re", "ve", "d", "m"}) {
        const std::string tail = std::string(ap) + clitic;
        if (s.size() <= tail.size()) continue;
        const std::string_view end = s.substr(s.size() - tail.size());
        if (!std::equal(end.begin(), end.end(), tail.begin(), [&](char a, char b) { return lower_char(a) == b; }))
          continue;
        const std::string_view head = s.substr(0, s.size() - tail.size());
        if (std::all_of(head.begin(), head.end(), [&](char ch) { return lower_char(ch) >= 'a' && lower_char(ch) <= 'z'; }))
          return {head.size(), tail.size()};
      }
    }
    return {};
  }

 private:
  void add(const std::string& key, const std::vector<std::string>& pieces) {
    std::vector<std::size_t> lengths;
    for (const auto& p : pieces) lengths.push_back(p.size());
    table_[key] = lengths;
    longest_ = std::max(longest_, key.size());
  }
  std::unordered_map<std::string, std::vector<std::size_t>> table_;
  std::size_t longest_ = 0;
};

const Specials& specials() {
  static const Specials table;
  return table;
}

// ----------------------------------------------------------------------------------------------
// Affix searches. Each returns the byte length of the match (0 = none).

std::size_t prefix_len(std::string_view s) {
  if (s.size() >= 2 && s[0] == '.' && s[1] == '.') {
    std::size_t n = 0;
    while (n < s.size() && s[n] == '.') ++n;
    return n;
  }
  Cp c = decode_at(s, 0);
  if (c.cp == '+') return (s.size() > 1 && is_digit(static_cast<unsigned char>(s[1]))) ? 0 : 1;
  if (is_icon(c.cp)) return icon_len(s, 0);
  if (is_list_punct(c.cp) || is_quote(c.cp) || is_currency(c.cp) || is_dash(c.cp) || c.cp == 0xA7 ||
      c.cp == '%' || c.cp == '=')
    return c.len;
  return 0;
}

const std::vector<std::string>& units() {
  static const std::vector<std::string> kUnits = {
      "km", "km\xC2\xB2", "km\xC2\xB3", "m", "m\xC2\xB2", "m\xC2\xB3", "dm", "dm\xC2\xB2", "dm\xC2\xB3",
      "cm", "cm\xC2\xB2", "cm\xC2\xB3", "mm", "mm\xC2\xB2", "mm\xC2\xB3", "ha", "\xC2\xB5m", "nm", "yd",
      "in", "ft", "kg", "g", "mg", "\xC2\xB5g", "t", "lb", "oz", "m/s", "km/h", "kmh", "mph", "hPa",
      "Pa", "mbar", "mb", "MB", "kb", "KB", "gb", "GB", "tb", "TB", "T", "G", "M", "K", "%"};
  return kUnits;
}

// The start byte of the leftmost suffix match, or s.size() for none.
std::size_t suffix_start(std::string_view s) {
  const std::size_t n = s.size();
  std::size_t best = n;
  auto consider = [&](std::size_t start) {
    if (start < best) best = start;
  };
  // ellipses
  if (n >= 2 && s[n - 1] == '.' && s[n - 2] == '.') {
    std::size_t k = n;
    while (k > 0 && s[k - 1] == '.') --k;
    consider(k);
  }
  const Cp last = decode_before(s, n);
  const std::size_t last_start = n - last.len;
  if (last.cp == 0x2026 || is_list_punct(last.cp) || is_quote(last.cp) || is_dash(last.cp)) consider(last_start);
  // icons, possibly with joiners/modifiers at the end
  {
    std::size_t k = n;
    while (k > 0) {
      Cp c = decode_before(s, k);
      if (is_icon_mark(c.cp) || (c.cp >= 0x1F3FB && c.cp <= 0x1F3FF)) {
        k -= c.len;
        continue;
      }
      if (is_icon(c.cp)) consider(k - c.len);
      break;
    }
  }
  // possessive 's
  for (const char* ap : {"'", "\xE2\x80\x99"}) {
    for (const char* ss : {"s", "S"}) {
      const std::string tail = std::string(ap) + ss;
      if (n >= tail.size() && s.compare(n - tail.size(), tail.size(), tail) == 0) consider(n - tail.size());
    }
  }
  // digit + '+', digit + currency
  if (n >= 2 && s[n - 1] == '+' && is_digit(static_cast<unsigned char>(s[n - 2]))) consider(n - 1);
  if (is_currency(last.cp) && last_start > 0 && is_digit(static_cast<unsigned char>(s[last_start - 1])))
    consider(last_start);
  // digit + unit
  for (const auto& u : units()) {
    if (n > u.size() && s.compare(n - u.size(), u.size(), u) == 0 &&
        is_digit(static_cast<unsigned char>(s[n - u.size() - 1])))
      consider(n - u.size());
  }
  // a final period after a digit, a lower-case letter, punctuation or a quote, or after two
  // upper-case letters
  if (n >= 2 && s[n - 1] == '.') {
    const Cp before = decode_before(s, n - 1);
    if (is_digit(before.cp) || is_lower(before.cp) || is_quote(before.cp) || is_list_punct(before.cp) ||
        before.cp == '%' || before.cp == 0xB0)
      consider(n - 1);
    else if (n >= 3 && is_upper(before.cp) && is_upper(static_cast<unsigned char>(s[n - 3])))
      consider(n - 1);
  }
  return best;
}

// The length of an infix match at byte i (0 = none).
std::size_t infix_at(std::string_view s, std::size_t i) {
  const Cp c = decode_at(s, i);
  if (c.cp == '.' && i + 1 < s.size() && s[i + 1] == '.') {
    std::size_t k = i;
    while (k < s.size() && s[k] == '.') ++k;
    return k - i;
  }
  if (c.cp == 0x2026) return c.len;
  if (is_icon(c.cp)) return icon_len(s, i);
  if (i == 0 || i + c.len >= s.size()) return 0;
  const Cp prev = decode_before(s, i);
  const Cp next = decode_at(s, i + c.len);
  if (is_digit(prev.cp) && (c.cp == '+' || c.cp == '-' || c.cp == '*' || c.cp == '^') &&
      (is_digit(next.cp) || next.cp == '-'))
    return c.len;
  if (c.cp == '.' && (is_lower(prev.cp) || is_quote(prev.cp)) && (is_upper(next.cp) || is_quote(next.cp)))
    return c.len;
  if (c.cp == ',' && is_alpha(prev.cp) && is_alpha(next.cp)) return c.len;
  if (is_alpha(prev.cp) || is_digit(prev.cp)) {
    // hyphens: ---, --, ——, -, –, —, ~
    for (std::string_view h : {std::string_view("---"), std::string_view("--"),
                               std::string_view("\xE2\x80\x94\xE2\x80\x94"), std::string_view("-"),
                               std::string_view("\xE2\x80\x93"), std::string_view("\xE2\x80\x94"),
                               std::string_view("~")}) {
      if (s.compare(i, h.size(), h) == 0 && i + h.size() < s.size() && is_alpha(decode_at(s, i + h.size()).cp))
        return h.size();
    }
    if ((c.cp == ':' || c.cp == '<' || c.cp == '>' || c.cp == '=' || c.cp == '/') && is_alpha(next.cp))
      return c.len;
  }
  return 0;
}

void split_infixes(std::string_view s, std::vector<std::string>& out) {
  std::size_t piece = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t len = infix_at(s, i);
    if (len == 0) {
      i += decode_at(s, i).len;
      continue;
    }
    if (i > piece) out.emplace_back(s.substr(piece, i - piece));
    out.emplace_back(s.substr(i, len));
    i += len;
    piece = i;
  }
  if (piece < s.size()) out.emplace_back(s.substr(piece));
}

void emit_special(std::string_view s, const std::vector<std::size_t>& lengths, std::vector<std::string>& out) {
  std::size_t at = 0;
  for (std::size_t len : lengths) {
    out.emplace_back(s.substr(at, len));
    at += len;
  }
}

void tokenize_chunk(std::string_view s, std::vector<std::string>& out) {
  std::vector<std::string> suffixes;  // collected outermost first
  while (!s.empty()) {
    if (!specials().match(s).empty()) break;
    if (std::size_t pre = prefix_len(s); pre > 0) {
      out.emplace_back(s.substr(0, pre));
      s.remove_prefix(pre);
      continue;
    }
    if (std::size_t start = suffix_start(s); start < s.size()) {
      if (start == 0) break;  // the whole rest is one suffix-like token
      suffixes.emplace_back(s.substr(start));
      s = s.substr(0, start);
      continue;
    }
    break;
  }
  if (!s.empty()) {
    if (auto lengths = specials().match(s); !lengths.empty())
      emit_special(s, lengths, out);
    else
      split_infixes(s, out);
  }
  for (auto it = suffixes.rbegin(); it != suffixes.rend(); ++it) out.push_back(*it);
}

bool is_space(char ch) { return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' || ch == '\f'; }

bool spaced_char(char ch) { return ch == '[' || ch == '(' || ch == '{' || ch == ',' || ch == ':' || ch == 'x'; }

}  // namespace

std::string insert_spaces(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 4);
  for (std::size_t i = 0; i < text.size(); ++i) {
    out.push_back(text[i]);
    if (i + 1 < text.size()) {
      const char a = text[i];
      const char b = text[i + 1];
      const bool da = a >= '0' && a <= '9';
      const bool db = b >= '0' && b <= '9';
      if ((da && spaced_char(b)) || (spaced_char(a) && db)) out.push_back(' ');
    }
  }
  return out;
}

std::vector<std::string> tokenize(std::string_view text) {
  const std::string spaced = insert_spaces(text);
  std::vector<std::string> out;
  const std::string_view s(spaced);
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !is_space(s[j])) ++j;
    if (j > i) tokenize_chunk(s.substr(i, j - i), out);
    i = j;
  }
  return out;
}

std::string preprocess(std::string_view text) {
  std::string out;
  for (const auto& token : tokenize(text)) {
    if (!out.empty()) out.push_back(' ');
    out += token;
  }
  return out;
}

}  // namespace droidlet::dsl
