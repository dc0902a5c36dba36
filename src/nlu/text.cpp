// Chat pre-processing and tokenisation for the parser (see text.hpp for why it lives here).
#include "nlu/text.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <unordered_map>

namespace droidlet::nlu::detail {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_split_char(char c) { return c == '[' || c == '(' || c == '{' || c == ',' || c == ':' || c == 'x'; }
bool is_prefix_punct(char c) { return c == '"' || c == '\'' || c == '(' || c == '[' || c == '{' || c == '`'; }
bool is_suffix_punct(char c) {
  // ':' stays on its word ("location:"), as droidlet's tokenisation leaves it
  return c == '.' || c == ',' || c == '!' || c == '?' || c == ';' || c == ')' || c == ']' ||
         c == '}' || c == '"' || c == '\'';
}

// Splits one whitespace-free chunk into prefix punctuation, the word, contractions and suffixes.
void split_chunk(std::string w, std::vector<std::string>& out) {
  std::vector<std::string> suffixes;
  static const char* kAlone[] = {"'s", "'m", "'re", "'ve", "'ll", "'d", "n't"};
  for (const char* c : kAlone)
    if (w == c) {
      out.push_back(w);
      return;
    }
  while (!w.empty() && is_prefix_punct(w.front()) && w.size() > 1) {
    out.emplace_back(1, w.front());
    w.erase(0, 1);
  }
  bool changed = true;
  while (changed && !w.empty()) {
    changed = false;
    if (w.size() > 1 && is_suffix_punct(w.back()) && !(w.back() == '\'' && w.size() > 1 && w[w.size() - 2] == 's')) {
      // keep "-7." style numbers whole only when the dot is a decimal point (not at the end)
      suffixes.emplace_back(1, w.back());
      w.pop_back();
      changed = true;
      continue;
    }
    static const char* kContractions[] = {"n't", "'s", "'m", "'re", "'ve", "'ll", "'d"};
    for (const char* c : kContractions) {
      std::string cs(c);
      if (w.size() > cs.size() && w.compare(w.size() - cs.size(), cs.size(), cs) == 0) {
        suffixes.push_back(cs);
        w.erase(w.size() - cs.size());
        changed = true;
        break;
      }
    }
  }
  if (w == "can" && !suffixes.empty() && suffixes.back() == "n't") w = "ca";
  if (w == "won") {
    if (!suffixes.empty() && suffixes.back() == "n't") w = "wo";
  }
  if (!w.empty()) out.push_back(w);
  for (auto it = suffixes.rbegin(); it != suffixes.rend(); ++it) out.push_back(*it);
}

}  // namespace

std::string preprocess(std::string_view text) {
  std::string low;
  low.reserve(text.size());
  for (char c : text) low.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  std::string out;
  out.reserve(low.size() * 2);
  for (std::size_t i = 0; i < low.size(); ++i) {
    char c = low[i];
    if (i > 0) {
      char p = low[i - 1];
      if ((is_digit(p) && is_split_char(c)) || (is_split_char(p) && is_digit(c))) out.push_back(' ');
    }
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> tokenize(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) split_chunk(cur, out);
    cur.clear();
  };
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') flush();
    else cur.push_back(c);
  }
  flush();
  return out;
}

std::vector<std::string> prepare(std::string_view text) { return tokenize(preprocess(text)); }

std::string lemmatize(const std::string& w) {
  static const std::unordered_map<std::string, std::string> kIrregular = {
      {"is", "be"},       {"are", "be"},      {"was", "be"},     {"were", "be"},    {"am", "be"},
      {"'s", "'s"},       {"men", "man"},     {"women", "woman"}, {"children", "child"},
      {"mice", "mouse"},  {"geese", "goose"}, {"feet", "foot"},  {"teeth", "tooth"}, {"people", "person"},
      {"wolves", "wolf"}, {"leaves", "leaf"}, {"knives", "knife"}, {"shelves", "shelf"},
      {"built", "build"}, {"made", "make"},   {"dug", "dig"},    {"went", "go"},    {"done", "do"},
      {"did", "do"},      {"has", "have"},    {"had", "have"},   {"does", "do"},    {"this", "this"},
      {"gas", "gas"},     {"glass", "glass"}, {"grass", "grass"}, {"moss", "moss"}, {"lens", "lens"},
      {"its", "its"},     {"us", "us"},       {"yes", "yes"},    {"has", "have"},   {"bus", "bus"},
      {"towards", "towards"}, {"always", "always"}, {"sheep", "sheep"}, {"fish", "fish"},
      {"meters", "meter"}, {"metres", "metre"}, {"degrees", "degree"}, {"times", "time"},
      {"stairs", "stair"}, {"boxes", "box"},  {"torches", "torch"}, {"benches", "bench"},
      {"circles", "circle"}, {"spheres", "sphere"}, {"cubes", "cube"}, {"houses", "house"},
      {"horses", "horse"}, {"cows", "cow"},   {"pigs", "pig"},   {"chickens", "chicken"}};
  auto it = kIrregular.find(w);
  if (it != kIrregular.end()) return it->second;
  auto ends = [&](const char* s) {
    std::string e(s);
    return w.size() > e.size() + 1 && w.compare(w.size() - e.size(), e.size(), e) == 0;
  };
  if (ends("ies")) return w.substr(0, w.size() - 3) + "y";
  if (ends("sses") || ends("shes") || ends("ches") || ends("xes") || ends("zes")) return w.substr(0, w.size() - 2);
  if (ends("ss") || ends("us") || ends("is")) return w;
  if (ends("s") && !std::isdigit(static_cast<unsigned char>(w[0]))) return w.substr(0, w.size() - 1);
  return w;
}

std::string span_text(const std::vector<std::string>& tokens, long i, long j) {
  if (tokens.empty()) return "";
  long n = static_cast<long>(tokens.size());
  if (i < 0) i = 0;
  if (i >= n) i = n - 1;
  if (j < i) j = i;
  if (j >= n) j = n - 1;
  std::string out;
  for (long k = i; k <= j; ++k) {
    if (k > i) out.push_back(' ');
    out += tokens[static_cast<std::size_t>(k)] == "it" ? std::string("it") : lemmatize(tokens[static_cast<std::size_t>(k)]);
  }
  return out;
}

}  // namespace droidlet::nlu::detail
