// The learned parser: droidlet's linearised tree decoded greedily, one decision at a time, each
// scored by a hashed linear model trained with the averaged perceptron (see learned_parser.hpp
// and docs/nlu.md for the design and the figures).
#include "droidlet/nlu/learned_parser.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "nlu/learned_model.hpp"
#include "nlu/lexicon.hpp"

namespace droidlet::nlu {

using nlohmann::json;

namespace {

// ---------------------------------------------------------------------------------------------
// Hashing: own FNV-1a and a 64-bit finaliser, so a model means the same on every platform.

constexpr std::uint64_t kFnvBasis = 1469598103934665603ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

std::uint64_t fnv(std::string_view s, std::uint64_t h = kFnvBasis) {
  for (unsigned char c : s) {
    h ^= c;
    h *= kFnvPrime;
  }
  return h;
}

std::uint64_t fnv2(std::string_view tag, std::string_view a) { return fnv(a, fnv("\x1f", fnv(tag))); }
std::uint64_t fnv3(std::string_view tag, std::string_view a, std::string_view b) {
  return fnv(b, fnv("\x1f", fnv2(tag, a)));
}

std::uint64_t fmix(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return k;
}

// Actions that are not in the vocabulary: the two span pointers.
constexpr std::uint32_t kStartPointer = 0xFFFF0001u;
constexpr std::uint32_t kEndPointer = 0xFFFF0002u;
constexpr int kMaxSpanLength = 16;
constexpr int kMaxDepth = 14;
constexpr int kMaxKeys = 16;
constexpr int kMaxListItems = 6;

// Keys whose literal value decides what the rest of their dict may hold; they are decoded first
// and their value becomes part of the dict's context.
int key_rank(const std::string& key) {
  static const std::unordered_map<std::string, int> kRank = {
      {"dialogue_type", 0}, {"action_type", 1},        {"pred_text", 2},       {"condition_type", 3},
      {"comparison_type", 4}, {"relative_direction", 5}, {"memory_type", 6}};
  auto it = kRank.find(key);
  return it == kRank.end() ? 100 : it->second;
}

bool is_type_key(const std::string& key) { return key_rank(key) <= 3; }

bool key_less(const std::string& a, const std::string& b) {
  int ra = key_rank(a), rb = key_rank(b);
  return ra != rb ? ra < rb : a < b;
}

bool is_span(const json& v) {
  return v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array() && v[1].size() == 2 &&
         v[1][0].is_number_integer() && v[1][1].is_number_integer();
}

bool is_fixed(const json& v) { return v.is_object() && v.size() == 1 && v.contains("fixed_value"); }

bool is_object_list(const json& v) {
  if (!v.is_array() || v.empty() || is_span(v)) return false;
  return std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_object() && !is_fixed(x); });
}

// The action that writes `key: value` (the linearisation of droidlet's NSP, §9 of the DSL notes).
std::string action_of(const std::string& key, const json& value) {
  if (is_span(value)) return key + ":S" + std::to_string(value[0].get<long>());
  if (is_fixed(value)) return key + "=F" + value["fixed_value"].dump();
  if (value.is_object()) return key + "{";
  if (is_object_list(value)) return key + "[";
  return key + "=" + value.dump();
}

// The parts of an action string.
struct ActionParts {
  enum Kind { kEnd, kItem, kObject, kList, kSpan, kFixed, kLiteral } kind = kEnd;
  std::string key;
  json value;  // kFixed / kLiteral
  int sentence = 0;  // kSpan
};

ActionParts parse_action(const std::string& a) {
  ActionParts p;
  if (a == "END") return p;
  if (a == "ITEM") {
    p.kind = ActionParts::kItem;
    return p;
  }
  auto eq = a.find('=');
  auto sp = a.find(":S");
  if (eq != std::string::npos && (sp == std::string::npos || eq < sp)) {
    p.key = a.substr(0, eq);
    if (a.size() > eq + 1 && a[eq + 1] == 'F') {  // a JSON dump never starts with 'F'
      p.kind = ActionParts::kFixed;
      p.value = json::parse(a.substr(eq + 2), nullptr, false);
    } else {
      p.kind = ActionParts::kLiteral;
      p.value = json::parse(a.substr(eq + 1), nullptr, false);
    }
    if (p.value.is_discarded()) p.kind = ActionParts::kEnd;
    return p;
  }
  if (sp != std::string::npos) {
    p.kind = ActionParts::kSpan;
    p.key = a.substr(0, sp);
    p.sentence = std::atoi(a.c_str() + sp + 2);
    return p;
  }
  p.key = a.substr(0, a.size() - 1);
  p.kind = a.back() == '{' ? ActionParts::kObject : ActionParts::kList;
  return p;
}

std::string lower(std::string s) {
  for (auto& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

bool is_number(const std::string& w) {
  if (w.empty()) return false;
  std::size_t i = (w[0] == '-' || w[0] == '+') && w.size() > 1 ? 1 : 0;
  bool digit = false;
  for (; i < w.size(); ++i) {
    if (w[i] >= '0' && w[i] <= '9') digit = true;
    else if (w[i] != '.') return false;
  }
  return digit;
}

bool is_number_word(const std::string& w) {
  static const std::vector<std::string> kWords = {
      "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve",
      "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen", "twenty",
      "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety", "hundred", "a", "an"};
  return is_number(w) || std::find(kWords.begin(), kWords.end(), w) != kWords.end();
}

// ---------------------------------------------------------------------------------------------
// The input: tokens of each turn (0 = current chat), their lemmas, and the hashed features.

struct Sentence {
  std::vector<std::string> words;   // lower-cased tokens
  std::vector<std::string> lemmas;
  std::vector<int> segment;         // clauses split at "and" / "then" (sentence 0 only)
  std::vector<std::vector<std::string>> classes;  // WordNet classes per word ("V:MOVE", "N:colour")
  std::vector<std::vector<std::uint64_t>> start_feats;  // static span-start features per position
};

struct Input {
  std::vector<Sentence> sentences;
  int segments = 1;
  std::vector<std::vector<std::uint64_t>> structure_feats;  // per action index (lazily)

  const std::string& word(int s, int i) const {
    static const std::string kBos = "<s>", kEos = "</s>";
    const auto& w = sentences[static_cast<std::size_t>(s)].words;
    if (i < 0) return kBos;
    if (i >= static_cast<int>(w.size())) return kEos;
    return w[static_cast<std::size_t>(i)];
  }
};

// What WordNet says a word is: the action class of a verb (as the rule parser's lexicon reads
// it) and the noun classes, so a verb or noun the generator never wrote still scores like its
// class-mates. A word is asked once per lexicon (it caches); short function words are skipped.
std::vector<std::string> word_classes(detail::Lexicon* lex, const std::string& w) {
  std::vector<std::string> out;
  if (!lex || w.size() < 3 || w.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos) return out;
  if (auto a = lex->verb_action(w)) out.push_back("V:" + *a);
  using detail::NounClass;
  static const std::pair<NounClass, const char*> kClasses[] = {
      {NounClass::kColour, "N:colour"}, {NounClass::kAnimal, "N:animal"}, {NounClass::kFurniture, "N:furniture"},
      {NounClass::kStructure, "N:structure"}, {NounClass::kRoom, "N:room"}, {NounClass::kMaterial, "N:material"}};
  const auto has = lex->noun_classes(w);
  for (const auto& [c, name] : kClasses)  // this order: the features are the same as one noun_is per class
    if (std::find(has.begin(), has.end(), c) != has.end()) out.emplace_back(name);
  return out;
}

Sentence make_sentence(const std::vector<std::string>& tokens, bool current, detail::Lexicon* lex) {
  Sentence s;
  for (const auto& t : tokens) {
    s.words.push_back(lower(t));
    s.lemmas.push_back(dsl::lemmatize(s.words.back()));
    s.classes.push_back(current ? word_classes(lex, s.words.back()) : std::vector<std::string>{});
  }
  int seg = 0;
  for (std::size_t i = 0; i < s.words.size(); ++i) {
    const auto& w = s.words[i];
    if (current && (w == "and" || (w == "then" && (i == 0 || s.words[i - 1] != "and")))) ++seg;
    s.segment.push_back(seg);
  }
  return s;
}

void add_start_features(Input& in, int si) {
  Sentence& s = in.sentences[static_cast<std::size_t>(si)];
  const int n = static_cast<int>(s.words.size());
  s.start_feats.assign(static_cast<std::size_t>(n), {});
  for (int i = 0; i < n; ++i) {
    auto& f = s.start_feats[static_cast<std::size_t>(i)];
    f.push_back(fnv("sbias"));
    f.push_back(fnv2("s0", in.word(si, i)));
    f.push_back(fnv2("sl", s.lemmas[static_cast<std::size_t>(i)]));
    f.push_back(fnv2("s-1", in.word(si, i - 1)));
    f.push_back(fnv2("s-2", in.word(si, i - 2)));
    f.push_back(fnv2("s+1", in.word(si, i + 1)));
    f.push_back(fnv3("sb-", in.word(si, i - 1), in.word(si, i)));
    f.push_back(fnv3("sb+", in.word(si, i), in.word(si, i + 1)));
    f.push_back(fnv3("sb--", in.word(si, i - 2), in.word(si, i - 1)));
    f.push_back(fnv2("sn", is_number(in.word(si, i)) ? "1" : "0"));
    f.push_back(fnv3("snn", is_number_word(in.word(si, i - 1)) ? "1" : "0", is_number(in.word(si, i)) ? "1" : "0"));
    for (const auto& c : s.classes[static_cast<std::size_t>(i)]) f.push_back(fnv2("sc0", c));
    if (i > 0)
      for (const auto& c : s.classes[static_cast<std::size_t>(i - 1)]) f.push_back(fnv2("sc-1", c));
    const std::string& w = s.words[static_cast<std::size_t>(i)];
    if (w.size() >= 5) f.push_back(fnv2("spre", w.substr(0, 4)));  // survives a typo at the end
  }
}

Input make_input(const std::string& text, const std::vector<std::string>& history, detail::Lexicon* lex) {
  Input in;
  in.sentences.push_back(make_sentence(dsl::tokenize(text), true, lex));
  for (auto it = history.rbegin(); it != history.rend() && in.sentences.size() < 3; ++it)
    in.sentences.push_back(make_sentence(dsl::tokenize(*it), false, lex));
  in.segments = in.sentences[0].segment.empty() ? 1 : in.sentences[0].segment.back() + 1;
  for (int s = 0; s < static_cast<int>(in.sentences.size()); ++s) add_start_features(in, s);
  return in;
}

const std::vector<std::uint64_t>& structure_features(Input& in, int action_index) {
  if (action_index < 0) action_index = 0;
  if (action_index > 4) action_index = 4;
  if (in.structure_feats.size() <= static_cast<std::size_t>(action_index))
    in.structure_feats.resize(static_cast<std::size_t>(action_index) + 1);
  auto& f = in.structure_feats[static_cast<std::size_t>(action_index)];
  if (!f.empty()) return f;
  const Sentence& s = in.sentences[0];
  const int n = static_cast<int>(s.words.size());
  f.push_back(fnv("bias"));
  f.push_back(fnv2("len", std::to_string(std::min(n, 12))));
  f.push_back(fnv2("f1", in.word(0, 0)));
  f.push_back(fnv3("f2", in.word(0, 0), in.word(0, 1)));
  f.push_back(fnv2("last", in.word(0, n - 1)));
  f.push_back(fnv2("ai", std::to_string(action_index)));
  f.push_back(fnv2("nseg", std::to_string(std::min(in.segments, 4))));
  const bool multi = in.segments > 1;
  for (int i = 0; i < n; ++i) {
    const auto& w = s.words[static_cast<std::size_t>(i)];
    f.push_back(fnv2("w", w));
    if (s.lemmas[static_cast<std::size_t>(i)] != w) f.push_back(fnv2("l", s.lemmas[static_cast<std::size_t>(i)]));
    f.push_back(fnv3("bg", in.word(0, i - 1), w));
    for (const auto& c : s.classes[static_cast<std::size_t>(i)]) {
      f.push_back(fnv2("wc", c));
      if (i == 0 || (i > 0 && s.classes[static_cast<std::size_t>(i - 1)].empty() && i < 4)) f.push_back(fnv2("wc1", c));
    }
    if (w.size() >= 5) {  // subword pieces: a typo or an inflection keeps one of them
      f.push_back(fnv2("pre", w.substr(0, 4)));
      f.push_back(fnv2("suf", w.substr(w.size() - 3)));
    }
    if (multi) {
      int seg = s.segment[static_cast<std::size_t>(i)];
      // The words of this action's own clause, and the first word of that clause (its verb).
      if (seg == action_index) {
        f.push_back(fnv2("sw", w));
        if (i == 0 || s.segment[static_cast<std::size_t>(i - 1)] != seg ||
            (i > 0 && (in.word(0, i - 1) == "and" || in.word(0, i - 1) == "then")))
          f.push_back(fnv2("sf", w));
      }
    }
  }
  if (in.sentences.size() > 1) {
    const Sentence& h = in.sentences[1];
    f.push_back(fnv("hist"));
    f.push_back(fnv2("hf1", in.word(1, 0)));
    for (const auto& w : h.words) f.push_back(fnv2("h", w));
  }
  return f;
}

// ---------------------------------------------------------------------------------------------
// The model.

struct Model {
  int bits = 20;
  std::uint64_t mask = (1ULL << 20) - 1;
  std::uint64_t seed = 0;
  double threshold = 0;
  std::vector<std::string> actions;
  std::unordered_map<std::string, std::uint32_t> action_ids;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> allowed;  // context → actions
  std::unordered_set<std::string> vocab;  // every word of the training chats (version 2 on)
  std::vector<float> w;

  void init(int b) {
    bits = b;
    mask = (1ULL << b) - 1;
    w.assign(std::size_t{1} << b, 0.0f);
  }
  std::uint32_t intern(const std::string& a) {
    auto it = action_ids.find(a);
    if (it != action_ids.end()) return it->second;
    auto id = static_cast<std::uint32_t>(actions.size());
    actions.push_back(a);
    action_ids.emplace(a, id);
    return id;
  }
  std::size_t slot(std::uint64_t ctx, std::uint64_t feat, std::uint32_t action) const {
    return static_cast<std::size_t>(fmix(ctx ^ (feat * 0x9E3779B97F4A7C15ULL) ^ ((action + 1ULL) * 0xC2B2AE3D27D4EB4FULL)) & mask);
  }
};

// Training state: the perceptron's running sums for averaging (w_avg = w - u / c).
struct Trainer {
  std::vector<double> u;
  double c = 1;
};

// What one decoding pass does: collect the action inventory, train against gold, or decode.
enum class Mode { kCollect, kTrain, kDecode };

// Walks the linearised tree: with gold it follows (and, training, learns from) the gold tree;
// without it decodes greedily among the actions seen in that context.
class Walker {
 public:
  Walker(Model& m, Trainer* t, Input& in, Mode mode) : m_(m), t_(t), in_(in), mode_(mode) {}

  json run(const json* gold) {
    path_ = {"^"};
    return object(gold, 0);
  }
  double min_margin() const { return min_margin_; }
  bool failed() const { return failed_; }
  int errors() const { return errors_; }

 private:
  std::string full() const {
    std::string s;
    for (const auto& p : path_) (s += p) += '.';
    return s;
  }
  std::string back() const {
    std::string s;
    std::size_t from = path_.size() > 2 ? path_.size() - 2 : 0;
    for (std::size_t i = from; i < path_.size(); ++i) (s += path_[i]) += '.';
    return s;
  }

  void update(std::uint64_t cf, std::uint64_t cb, const std::vector<std::uint64_t>& feats, std::uint32_t a, float d) {
    for (auto f : feats) {
      for (auto ctx : {cf, cb}) {
        auto k = m_.slot(ctx, f, a);
        m_.w[k] += d;
        t_->u[k] += t_->c * d;
      }
    }
  }
  float score(std::uint64_t cf, std::uint64_t cb, const std::vector<std::uint64_t>& feats, std::uint32_t a) const {
    float s = 0;
    for (auto f : feats) s += m_.w[m_.slot(cf, f, a)] + m_.w[m_.slot(cb, f, a)];
    return s;
  }
  void note_margin(float best, float second) {
    min_margin_ = std::min(min_margin_, static_cast<double>(best - second));
  }

  // One categorical decision; returns the chosen action id, or -1 when nothing is allowed.
  long choose(const std::string& ctx_full, const std::string& ctx_back, std::int64_t gold) {
    const std::uint64_t cf = fnv(ctx_full), cb = fnv2("B", ctx_back);
    if (mode_ == Mode::kCollect) {
      auto& v = m_.allowed[cf];
      if (std::find(v.begin(), v.end(), static_cast<std::uint32_t>(gold)) == v.end())
        v.push_back(static_cast<std::uint32_t>(gold));
      return gold;
    }
    auto it = m_.allowed.find(cf);
    if (it == m_.allowed.end() || it->second.empty()) {
      failed_ = true;
      return gold;
    }
    const auto& cands = it->second;
    const auto& feats = structure_features(in_, action_index_);
    long best = -1;
    float bs = -std::numeric_limits<float>::infinity(), second = bs;
    for (auto a : cands) {
      float s = score(cf, cb, feats, a);
      if (s > bs) {
        second = bs;
        bs = s;
        best = a;
      } else if (s > second) {
        second = s;
      }
    }
    if (cands.size() > 1) note_margin(bs, second);
    if (mode_ == Mode::kTrain && gold >= 0 && best != gold) {
      ++errors_;
      update(cf, cb, feats, static_cast<std::uint32_t>(gold), 1.0f);
      update(cf, cb, feats, static_cast<std::uint32_t>(best), -1.0f);
    }
    return gold >= 0 ? gold : best;
  }

  // Span pointers: start over the sentence, then end from start on.
  std::pair<int, int> span(const std::string& key, int sentence, const json* gold) {
    const std::string cfs = full() + "|" + key, cbs = back() + "|" + key;
    const std::uint64_t cf = fnv2("P", cfs), cb = fnv2("PB", cbs);
    int ga = -1, gb = -1;
    if (gold) {
      ga = (*gold)[1][0].get<int>();
      gb = (*gold)[1][1].get<int>();
    }
    if (mode_ == Mode::kCollect) return {ga, gb};
    if (sentence < 0 || sentence >= static_cast<int>(in_.sentences.size())) {
      failed_ = true;
      return {0, 0};
    }
    const Sentence& s = in_.sentences[static_cast<std::size_t>(sentence)];
    const int n = static_cast<int>(s.words.size());
    if (n == 0) {
      failed_ = true;
      return {0, 0};
    }
    if (gold && (ga < 0 || gb < ga || gb >= n || gb - ga >= kMaxSpanLength)) {
      failed_ = true;  // the gold span does not fit this tokenisation: learn nothing from it
      return {ga, gb};
    }
    const int last = sentence == 0 ? last_end_ : -1;
    auto start_feats = [&](int i) {
      std::vector<std::uint64_t> f = s.start_feats[static_cast<std::size_t>(i)];
      const char* rel = last < 0 ? "none" : i <= last ? "before" : i == last + 1 ? "adjacent" : "after";
      f.push_back(fnv2("srel", rel));
      f.push_back(fnv3("srelw", rel, in_.word(sentence, i)));
      if (sentence == 0 && in_.segments > 1)
        f.push_back(fnv2("sseg", s.segment[static_cast<std::size_t>(i)] == action_index_ ? "own" : "other"));
      return f;
    };
    auto end_feats = [&](int a, int j) {
      std::vector<std::uint64_t> f;
      f.push_back(fnv("ebias"));
      f.push_back(fnv2("e0", in_.word(sentence, j)));
      f.push_back(fnv2("e+1", in_.word(sentence, j + 1)));
      f.push_back(fnv2("e+2", in_.word(sentence, j + 2)));
      f.push_back(fnv2("e-1", in_.word(sentence, j - 1)));
      f.push_back(fnv3("eb+", in_.word(sentence, j), in_.word(sentence, j + 1)));
      f.push_back(fnv2("elen", std::to_string(std::min(j - a, 8))));
      f.push_back(fnv3("ese", in_.word(sentence, a), in_.word(sentence, j)));
      f.push_back(fnv3("elenw", std::to_string(std::min(j - a, 8)), in_.word(sentence, j + 1)));
      f.push_back(fnv2("en+1", is_number(in_.word(sentence, j + 1)) ? "1" : "0"));
      f.push_back(fnv2("en0", is_number(in_.word(sentence, j)) ? "1" : "0"));
      if (sentence == 0 && in_.segments > 1)
        f.push_back(fnv2("eseg", s.segment[static_cast<std::size_t>(j)] == s.segment[static_cast<std::size_t>(a)] ? "same" : "cross"));
      return f;
    };
    auto pick = [&](int lo, int hi, int g, auto feats_of, std::uint32_t act) {
      int best = lo;
      float bs = -std::numeric_limits<float>::infinity(), second = bs;
      std::vector<std::uint64_t> best_f, gold_f;
      for (int i = lo; i <= hi; ++i) {
        auto f = feats_of(i);
        float sc = score(cf, cb, f, act);
        if (sc > bs) {
          second = bs;
          bs = sc;
          best = i;
          if (mode_ == Mode::kTrain) best_f = f;
        } else if (sc > second) {
          second = sc;
        }
        if (mode_ == Mode::kTrain && i == g) gold_f = std::move(f);
      }
      if (hi > lo) note_margin(bs, second);
      if (mode_ == Mode::kTrain && g >= 0 && best != g) {
        ++errors_;
        update(cf, cb, gold_f, act, 1.0f);
        update(cf, cb, best_f, act, -1.0f);
      }
      return g >= 0 ? g : best;
    };
    int a = pick(0, n - 1, ga, start_feats, kStartPointer);
    int b = pick(a, std::min(n - 1, a + kMaxSpanLength - 1), gb, [&](int j) { return end_feats(a, j); }, kEndPointer);
    if (sentence == 0) last_end_ = b;
    return {a, b};
  }

  std::int64_t gold_id(const std::string& action) {
    if (mode_ == Mode::kCollect) return m_.intern(action);
    auto it = m_.action_ids.find(action);
    if (it == m_.action_ids.end()) {
      failed_ = true;
      return -1;
    }
    return it->second;
  }

  // `first_prev` is the context of the first key: "^", or for a list item also what the item
  // before it was (its pred_text), so the second triple knows what the first one said.
  json object(const json* gold, int depth, const std::string& first_prev = "^") {
    json out = json::object();
    if (depth > kMaxDepth) {
      failed_ = true;
      return out;
    }
    std::vector<std::string> keys;
    if (gold) {
      for (auto it = gold->begin(); it != gold->end(); ++it) keys.push_back(it.key());
      std::sort(keys.begin(), keys.end(), key_less);
    }
    std::string prev = first_prev;
    for (std::size_t step = 0;; ++step) {
      if (gold && step > keys.size()) break;
      if (step >= static_cast<std::size_t>(kMaxKeys)) {
        failed_ = true;
        break;
      }
      if (failed_ && mode_ != Mode::kDecode) return out;
      std::int64_t g = -1;
      const json* gv = nullptr;
      if (gold) {
        if (step == keys.size()) {
          g = gold_id("END");
        } else {
          gv = &(*gold)[keys[step]];
          g = gold_id(action_of(keys[step], *gv));
        }
        if (g < 0) return out;
      }
      long a = choose(full() + "|" + prev, back() + "|" + prev, g);
      if (a < 0) break;
      ActionParts p = parse_action(m_.actions[static_cast<std::size_t>(a)]);
      if (p.kind == ActionParts::kEnd || p.kind == ActionParts::kItem) break;
      if (out.contains(p.key)) {  // a context shared by different trees: never write a key twice
        failed_ = true;
        break;
      }
      switch (p.kind) {
        case ActionParts::kObject:
          path_.push_back(p.key);
          out[p.key] = object(gv, depth + 1);
          path_.pop_back();
          break;
        case ActionParts::kList:
          out[p.key] = list(p.key, gv, depth + 1);
          break;
        case ActionParts::kSpan: {
          auto [s, e] = span(p.key, p.sentence, gv);
          out[p.key] = json::array({p.sentence, json::array({s, e})});
          break;
        }
        case ActionParts::kFixed:
          out[p.key] = {{"fixed_value", p.value}};
          break;
        case ActionParts::kLiteral:
          out[p.key] = p.value;
          if (is_type_key(p.key) && p.value.is_string()) path_.back() += "=" + p.value.get<std::string>();
          break;
        default:
          break;
      }
      prev = p.key;
    }
    return out;
  }

  json list(const std::string& key, const json* gold, int depth) {
    json out = json::array();
    const bool actions = key == "action_sequence";
    const int saved_index = action_index_;
    const std::size_t n = gold ? gold->size() : 0;
    // Triples are read in sentence order (a span's start; copied values first), so each one's
    // span comes after the one before and the start pointer's "after the last span" feature
    // carries the walk; droidlet compares triples as sets, so the order is free.
    json ordered;
    if (gold && key == "triples") {
      std::vector<json> items(gold->begin(), gold->end());
      auto start = [](const json& t) {
        if (!t.is_object() || !t.contains("obj_text") || !is_span(t["obj_text"])) return -1L;
        return t["obj_text"][0].get<long>() * 1000 + t["obj_text"][1][0].get<long>();
      };
      std::stable_sort(items.begin(), items.end(), [&](const json& a, const json& b) { return start(a) < start(b); });
      ordered = json(items);
      gold = &ordered;
    }
    std::string before;  // the pred_text of the item before, if any
    for (std::size_t i = 0; i <= static_cast<std::size_t>(kMaxListItems); ++i) {
      if (failed_ && mode_ != Mode::kDecode) break;
      path_.push_back(key + "[]");
      std::int64_t g = -1;
      if (gold) g = gold_id(i < n ? "ITEM" : "END");
      const std::string prev = "#" + std::to_string(std::min<std::size_t>(i, 3)) + before;
      long a = gold && g < 0 ? -1 : choose(full() + "|" + prev, back() + "|" + prev, g);
      if (a < 0 || m_.actions[static_cast<std::size_t>(a)] != "ITEM") {
        path_.pop_back();
        break;
      }
      if (actions) action_index_ = static_cast<int>(i);
      out.push_back(object(gold ? &(*gold)[i] : nullptr, depth, "^" + before));
      path_.pop_back();
      const json& item = out.back();
      before = item.is_object() && item.contains("pred_text") && item["pred_text"].is_string()
                   ? "~" + item["pred_text"].get<std::string>()
                   : "";
      if (gold && i >= n) break;
    }
    action_index_ = saved_index;
    if (!gold && out.empty()) failed_ = true;
    return out;
  }

  Model& m_;
  Trainer* t_;
  Input& in_;
  Mode mode_;
  std::vector<std::string> path_;
  int action_index_ = 0;
  int last_end_ = -1;
  double min_margin_ = std::numeric_limits<double>::infinity();
  bool failed_ = false;
  int errors_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Serialisation: magic, header, action inventory, contexts, sparse int16 weights, checksum.

constexpr char kMagic[8] = {'D', 'L', 'N', 'L', 'U', 'M', '0', '1'};
// Version 2 adds the training vocabulary; a version-1 file loads with none (no unknown-word gate).
constexpr std::uint32_t kVersion = 2;

struct Writer {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      b.push_back(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    b.push_back(static_cast<std::uint8_t>(v));
  }
  void str(const std::string& s) {
    varint(s.size());
    b.insert(b.end(), s.begin(), s.end());
  }
  void f64(double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, 8);
    u64(v);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::size_t n, i = 0;
  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError("learned parser model: " + what + " at byte " + std::to_string(i));
  }
  void need(std::size_t k) const {
    if (n - i < k) fail("truncated");
  }
  std::uint8_t u8() {
    need(1);
    return p[i++];
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[i++]) << (8 * k);
    return v;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(p[i++]) << (8 * k);
    return v;
  }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      std::uint8_t c = u8();
      v |= static_cast<std::uint64_t>(c & 0x7F) << shift;
      if (!(c & 0x80)) return v;
    }
    fail("bad varint");
  }
  std::string str() {
    auto len = varint();
    if (len > n - i) fail("truncated string");
    std::string s(reinterpret_cast<const char*>(p + i), static_cast<std::size_t>(len));
    i += static_cast<std::size_t>(len);
    return s;
  }
  double f64() {
    std::uint64_t v = u64();
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  }
};

std::vector<std::uint8_t> serialise(const Model& m) {
  Writer w;
  w.b.insert(w.b.end(), kMagic, kMagic + 8);
  w.u32(kVersion);
  w.u32(static_cast<std::uint32_t>(m.bits));
  w.u64(m.seed);
  w.f64(m.threshold);
  w.varint(m.actions.size());
  for (const auto& a : m.actions) w.str(a);
  std::vector<std::uint64_t> ctxs;
  for (const auto& [k, v] : m.allowed) ctxs.push_back(k);
  std::sort(ctxs.begin(), ctxs.end());
  w.varint(ctxs.size());
  for (auto k : ctxs) {
    w.u64(k);
    const auto& v = m.allowed.at(k);
    w.varint(v.size());
    for (auto a : v) w.varint(a);
  }
  std::vector<std::string> words(m.vocab.begin(), m.vocab.end());
  std::sort(words.begin(), words.end());
  w.varint(words.size());
  for (const auto& x : words) w.str(x);
  float maxabs = 0;
  for (float x : m.w) maxabs = std::max(maxabs, std::fabs(x));
  const double scale = maxabs > 0 ? maxabs / 32767.0 : 1.0;
  w.f64(scale);
  std::size_t nz = 0;
  std::vector<std::int16_t> q(m.w.size());
  for (std::size_t k = 0; k < m.w.size(); ++k) {
    q[k] = static_cast<std::int16_t>(std::lround(m.w[k] / scale));
    nz += q[k] != 0;
  }
  w.varint(nz);
  std::size_t last = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (!q[k]) continue;
    w.varint(k - last);
    last = k;
    auto v = static_cast<std::uint16_t>(q[k]);
    w.u8(static_cast<std::uint8_t>(v & 0xFF));
    w.u8(static_cast<std::uint8_t>(v >> 8));
  }
  w.u64(fnv(std::string_view(reinterpret_cast<const char*>(w.b.data()), w.b.size())));
  return w.b;
}

Model deserialise(const std::uint8_t* data, std::size_t size) {
  if (size < 8 + 8 || std::memcmp(data, kMagic, 8) != 0)
    throw ParseError("learned parser model: not a model file (bad magic)");
  std::uint64_t stored = 0;
  for (int k = 0; k < 8; ++k) stored |= static_cast<std::uint64_t>(data[size - 8 + k]) << (8 * k);
  if (stored != fnv(std::string_view(reinterpret_cast<const char*>(data), size - 8)))
    throw ParseError("learned parser model: checksum mismatch (the file is corrupt or truncated)");
  Reader r{data, size - 8};
  r.i = 8;
  const auto version = r.u32();
  if (version < 1 || version > kVersion) r.fail("unsupported version " + std::to_string(version));
  Model m;
  auto bits = r.u32();
  if (bits < 8 || bits > 26) r.fail("bad table size 2^" + std::to_string(bits));
  m.init(static_cast<int>(bits));
  m.seed = r.u64();
  m.threshold = r.f64();
  auto na = r.varint();
  if (na > size) r.fail("bad action count");
  for (std::uint64_t k = 0; k < na; ++k) m.intern(r.str());
  auto nc = r.varint();
  if (nc > size) r.fail("bad context count");
  for (std::uint64_t k = 0; k < nc; ++k) {
    auto key = r.u64();
    auto cnt = r.varint();
    if (cnt > na) r.fail("bad context entry");
    auto& v = m.allowed[key];
    for (std::uint64_t j = 0; j < cnt; ++j) {
      auto a = r.varint();
      if (a >= na) r.fail("action id out of range");
      v.push_back(static_cast<std::uint32_t>(a));
    }
  }
  if (version >= 2) {
    auto nv = r.varint();
    if (nv > size) r.fail("bad vocabulary size");
    for (std::uint64_t k = 0; k < nv; ++k) m.vocab.insert(r.str());
  }
  double scale = r.f64();
  auto nz = r.varint();
  if (nz > m.w.size()) r.fail("bad weight count");
  std::size_t pos = 0;
  for (std::uint64_t k = 0; k < nz; ++k) {
    pos += static_cast<std::size_t>(r.varint());
    if (pos >= m.w.size()) r.fail("weight index out of range");
    std::uint16_t lo = r.u8(), hi = r.u8();
    m.w[pos] = static_cast<float>(static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8))) * scale);
  }
  if (r.i != r.n) r.fail("trailing bytes");
  return m;
}

// Model of a GeneratedExample's turns: sentence 0 = utterance.
std::vector<std::string> turns_of(const GeneratedExample& e) {
  std::vector<std::string> t = e.history;
  t.push_back(e.utterance);
  return t;
}

// A greedy decoder does not see the triples it already wrote, so it can write one twice; a
// repeated triple says nothing more (droidlet compares triples as sets).
void drop_repeated_triples(json& v) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.key() == "triples" && it.value().is_array()) {
        json kept = json::array();
        for (const auto& t : it.value())
          if (std::find(kept.begin(), kept.end(), t) == kept.end()) kept.push_back(t);
        it.value() = std::move(kept);
      }
      drop_repeated_triples(it.value());
    }
  } else if (v.is_array()) {
    for (auto& x : v) drop_repeated_triples(x);
  }
}

void mark_spans(const json& v, std::vector<bool>& covered) {
  if (is_span(v)) {
    if (v[0].get<long>() != 0) return;
    const long n = static_cast<long>(covered.size());
    for (long i = std::max(0L, v[1][0].get<long>()); i <= v[1][1].get<long>() && i < n; ++i)
      covered[static_cast<std::size_t>(i)] = true;
  } else if (v.is_object() || v.is_array()) {
    for (const auto& x : v) mark_spans(x, covered);
  }
}

// Words of the chat that training never showed and that no span of the parse copies. Such a
// word is something the model cannot have read: in a command it is a name the parse copies into
// a span; left over, the chat is most likely talk the generator has no words for.
// A verb WordNet files under an action class is explained too: the class feature is what the
// model read, and it saw that class on the generator's WordNet verbs.
int unexplained_words(const Model& m, const Sentence& s, const json& lf) {
  if (m.vocab.empty()) return 0;
  const auto& words = s.words;
  std::vector<bool> covered(words.size(), false);
  mark_spans(lf, covered);
  int n = 0;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const auto& w = words[i];
    if (covered[i] || is_number(w) || m.vocab.count(w)) continue;
    if (std::any_of(s.classes[i].begin(), s.classes[i].end(), [](const std::string& c) { return c.rfind("V:", 0) == 0; }))
      continue;
    if (std::any_of(w.begin(), w.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); })) ++n;
  }
  return n;
}

ScoredParse decode(const Model& m, const std::string& text, const std::vector<std::string>& history,
                   detail::Lexicon* lex) {
  ScoredParse out;
  out.logical_form = noop();
  try {
    Input in = make_input(text, history, lex);
    const auto& words = in.sentences[0].words;
    // Nothing to read (empty, punctuation, stray bytes): nothing to do.
    if (std::none_of(words.begin(), words.end(), [](const std::string& w) {
          return std::any_of(w.begin(), w.end(), [](char c) {
            return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
          });
        })) {
      out.valid = true;
      return out;
    }
    Walker w(const_cast<Model&>(m), nullptr, in, Mode::kDecode);
    json lf = w.run(nullptr);
    if (w.failed()) return out;
    drop_repeated_triples(lf);
    if (!check_logical_form(lf).empty()) return out;
    (void)dsl::parse_logical_form(lf);  // only what the typed DSL accepts
    out.unexplained = unexplained_words(m, in.sentences[0], lf);
    out.logical_form = std::move(lf);
    out.confidence = std::isfinite(w.min_margin()) ? w.min_margin() : 1e9;
    out.valid = true;
  } catch (...) {
    out.logical_form = noop();
    out.valid = false;
  }
  return out;
}

bool same_parse(const json& pred, const GeneratedExample& e) {
  auto turns = turns_of(e);
  return scoring_key(to_text_form(pred, turns)) == scoring_key(to_text_form(e.logical_form, turns));
}

// Own Fisher-Yates over splitmix64 so the training order is the same everywhere.
void shuffle(std::vector<std::size_t>& v, std::uint64_t& state) {
  for (std::size_t i = v.size(); i > 1; --i) {
    state += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = fmix(state);
    std::swap(v[i - 1], v[static_cast<std::size_t>(z % i)]);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<std::uint8_t> train_learned_model(const std::vector<GeneratedExample>& train,
                                              const std::vector<GeneratedExample>& held_out,
                                              const LearnedTrainOptions& options, LearnedTrainReport* report) {
  if (options.hash_bits < 8 || options.hash_bits > 26)
    throw ConfigError("hash_bits", "expected 8..26, got " + std::to_string(options.hash_bits));
  const auto t0 = std::chrono::steady_clock::now();
  Model m;
  m.init(options.hash_bits);
  m.seed = options.seed;
  Trainer t;
  t.u.assign(m.w.size(), 0.0);
  m.intern("END");
  m.intern("ITEM");
  detail::Lexicon lexicon;  // the generator reads it too: a missing dictionary already failed there
  std::vector<Input> inputs;
  inputs.reserve(train.size());
  for (const auto& e : train) {
    inputs.push_back(make_input(e.utterance, e.history, &lexicon));
    for (const auto& s : inputs.back().sentences) m.vocab.insert(s.words.begin(), s.words.end());
    Walker w(m, &t, inputs.back(), Mode::kCollect);
    w.run(&e.logical_form);
  }
  std::vector<std::size_t> order(train.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::uint64_t state = options.seed ^ 0x5DEECE66DULL;
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    shuffle(order, state);
    for (auto i : order) {
      Walker w(m, &t, inputs[i], Mode::kTrain);
      w.run(&train[i].logical_form);
      t.c += 1;
    }
    if (options.progress) options.progress(epoch + 1, options.epochs);
  }
  for (std::size_t k = 0; k < m.w.size(); ++k) m.w[k] = static_cast<float>(m.w[k] - t.u[k] / t.c);
  inputs.clear();

  // Evaluate the model as it will be loaded (quantised), and tune nlu/default's rule on it.
  auto bytes = serialise(m);
  Model q = deserialise(bytes.data(), bytes.size());
  auto grammar = make_grammar_parser();
  std::size_t hits = 0;
  // nlu/default's rule: the rule parser, and where it gives NOOP the learned parser when its
  // confidence reaches t. Only those pairs depend on t: gain = learned right - NOOP right.
  std::vector<std::pair<double, int>> gain;  // (confidence, gain)
  for (const auto& e : held_out) {
    ScoredParse p = decode(q, e.utterance, e.history, &lexicon);
    bool lr = same_parse(p.logical_form, e);
    hits += lr;
    if (!p.valid || p.unexplained > 0 || grammar->parse(e.utterance, e.history) != noop()) continue;
    gain.emplace_back(p.confidence, static_cast<int>(lr) - static_cast<int>(same_parse(noop(), e)));
  }
  // Learned for every such pair with confidence >= t; pick the best t.
  std::sort(gain.begin(), gain.end());
  double best_t = gain.empty() ? 0 : gain.front().first;
  long total = 0, best_total = std::numeric_limits<long>::min();
  // Using learned for all with conf >= t: sum of gains over those; scan t from high to low.
  std::vector<long> suffix(gain.size() + 1, 0);
  for (std::size_t k = gain.size(); k-- > 0;) suffix[k] = suffix[k + 1] + gain[k].second;
  for (std::size_t k = 0; k <= gain.size(); ++k) {
    total = suffix[k];
    if (k > 0 && k < gain.size() && gain[k].first == gain[k - 1].first) continue;
    if (total > best_total) {
      best_total = total;
      best_t = k < gain.size() ? gain[k].first : std::numeric_limits<double>::max() / 4;
    }
  }
  m.threshold = best_t;
  bytes = serialise(m);
  if (report) {
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report->train_examples = train.size();
    report->held_out_examples = held_out.size();
    report->held_out_exact = held_out.empty() ? 0 : static_cast<double>(hits) / static_cast<double>(held_out.size());
    report->confidence_threshold = best_t;
    report->model_bytes = bytes.size();
  }
  return bytes;
}

std::vector<std::uint8_t> train_learned_model(const LearnedTrainOptions& options, LearnedTrainReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  TemplateGenerator gen(options.seed);
  auto train = gen.generate(options.n);
  train.insert(train.end(), options.extra.begin(), options.extra.end());
  TemplateGenerator held(options.seed ^ 0xA5A5A5A5DEADBEEFULL);
  auto held_out = held.generate(options.held_out);
  auto bytes = train_learned_model(train, held_out, options, report);
  if (report) report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return bytes;
}

struct LearnedParser::Impl {
  Model model;
  std::unique_ptr<detail::Lexicon> lexicon;  // WordNet classes; none when the dictionary is missing
};

LearnedParser::LearnedParser(const std::vector<std::uint8_t>& model_bytes) : impl_(std::make_unique<Impl>()) {
  impl_->model = deserialise(model_bytes.data(), model_bytes.size());
  try {
    impl_->lexicon = std::make_unique<detail::Lexicon>();
  } catch (const std::exception&) {
    impl_->lexicon.reset();  // the parser still reads words; it loses the classes (and the rule parser says why)
  }
}

LearnedParser::~LearnedParser() = default;

std::unique_ptr<LearnedParser> LearnedParser::from_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw NotFoundError("learned parser model '" + path.string() + "' cannot be opened (build one with `droidlet nlu train --out " +
                        path.string() + "`)");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return std::make_unique<LearnedParser>(bytes);
  } catch (const ParseError& e) {
    throw ParseError(path.string() + ": " + e.what() + " (rebuild it with `droidlet nlu train --out " + path.string() + "`)");
  }
}

bool LearnedParser::has_embedded_model() { return detail::embedded_model().size > 0; }

std::unique_ptr<LearnedParser> LearnedParser::embedded() {
  auto blob = detail::embedded_model();
  if (blob.size == 0)
    throw NotFoundError("learned parser: the library was built without a model (run `droidlet nlu train` and rebuild)");
  return std::make_unique<LearnedParser>(std::vector<std::uint8_t>(blob.data, blob.data + blob.size));
}

ScoredParse LearnedParser::parse_scored(const std::string& text, const std::vector<std::string>& history) const {
  return decode(impl_->model, text, history, impl_->lexicon.get());
}

double LearnedParser::confidence_threshold() const { return impl_->model.threshold; }

json LearnedParser::on_parse(const ParseRequest& request) {
  return decode(impl_->model, request.text, request.history, impl_->lexicon.get()).logical_form;
}

}  // namespace droidlet::nlu
