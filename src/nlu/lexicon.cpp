// WordNet lookups for the rule parser (see lexicon.hpp). File formats: wndb(5WN) — index lines
// "lemma pos synset_cnt p_cnt [ptr_symbol]... sense_cnt tagsense_cnt offset..." in sorted order,
// data lines found by byte offset "offset lex_filenum ss_type w_cnt (word lex_id)... p_cnt
// (symbol offset pos source_target)... | gloss", exception lines "inflected base...".
#include "nlu/lexicon.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <iterator>
#include <set>
#include <sstream>

#include "droidlet/core/error.hpp"

namespace droidlet::nlu::detail {
namespace {

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// The class anchors: a synset (lemma, sense number) and how far up a chain it may be met. The
// nearest anchor on the chain wins, so "follow" (a kind of travelling) is FOLLOW, not MOVE.
struct Anchor {
  const char* lemma;
  std::size_t sense;
  const char* cls;
  int depth;  // the most hypernym steps from a sense to this anchor (broad synsets: few)
};
constexpr int kVerbDepth = 4;   // hypernym steps searched from a sense
constexpr int kNounDepth = 12;
constexpr Anchor kVerbAnchors[] = {
    {"follow", 1, "FOLLOW", kVerbDepth}, {"travel", 1, "MOVE", kVerbDepth},     {"destroy", 1, "DESTROY", kVerbDepth},
    {"destroy", 2, "DESTROY", kVerbDepth}, {"destroy", 3, "DESTROY", kVerbDepth}, {"kill", 1, "DESTROY", 1},
    {"remove", 1, "DESTROY", 1},         {"break", 2, "DESTROY", 1},           {"break", 4, "DESTROY", 1},
    {"build", 1, "BUILD", kVerbDepth},   {"make", 3, "BUILD", 1},              {"make", 6, "BUILD", 1},
    {"dig", 1, "DIG", kVerbDepth},       {"dig", 2, "DIG", kVerbDepth},        {"dig", 6, "DIG", kVerbDepth},
    {"hollow", 2, "DIG", kVerbDepth},    {"fill", 1, "FILL", kVerbDepth},      {"copy", 1, "COPY", kVerbDepth},
    {"copy", 3, "COPY", kVerbDepth},     {"copy", 4, "COPY", kVerbDepth},      {"look", 1, "LOOK", kVerbDepth},
    {"search", 1, "SCOUT", kVerbDepth},  {"bring", 1, "GET", kVerbDepth},      {"bring", 4, "GET", kVerbDepth},
    {"stop", 1, "STOP", kVerbDepth},     {"stop", 2, "STOP", kVerbDepth},      {"dance", 1, "DANCE", kVerbDepth},
    {"jump", 1, "DANCE", kVerbDepth}};
constexpr Anchor kNounAnchors[] = {
    {"chromatic_color", 1, "colour", kNounDepth}, {"achromatic_color", 1, "colour", kNounDepth},
    {"animal", 1, "animal", kNounDepth},          {"material", 1, "material", kNounDepth},
    {"furniture", 1, "furniture", kNounDepth},    {"room", 1, "room", kNounDepth},
    {"structure", 1, "structure", kNounDepth},    {"physical_entity", 1, "object", kNounDepth},
    {"process", 6, "process", kNounDepth},         {"object", 1, "thing", kNounDepth},
    {"location", 1, "location", kNounDepth}};
constexpr int kVerbSenses = 3;  // a verb's most frequent senses decide its class
constexpr int kNounSenses = 2;

const char* class_name(NounClass c) {
  switch (c) {
    case NounClass::kColour: return "colour";
    case NounClass::kAnimal: return "animal";
    case NounClass::kMaterial: return "material";
    case NounClass::kFurniture: return "furniture";
    case NounClass::kRoom: return "room";
    case NounClass::kStructure: return "structure";
    case NounClass::kObject: return "object";
    case NounClass::kThing: return "thing";
    case NounClass::kLocation: return "location";
  }
  return "";
}

}  // namespace

std::string Lexicon::default_dir() {
  if (const char* d = std::getenv("DROIDLET_WORDNET_DIR"); d && *d) return d;
  return "/usr/share/wordnet";
}

namespace {
void open_pos(std::ifstream& index, std::ifstream& data, std::vector<std::pair<std::string, std::string>>& exc,
              const std::string& dir, const std::string& pos) {
  const std::string hint = " (the rule parser reads WordNet's dictionary: install the Debian package wordnet-base, "
                           "or point DROIDLET_WORDNET_DIR at a WordNet 3.0 dict directory)";
  index.open(dir + "/index." + pos, std::ios::binary);
  data.open(dir + "/data." + pos, std::ios::binary);
  std::ifstream ex(dir + "/" + pos + ".exc");
  if (!index || !data || !ex) throw NotFoundError("nlu: WordNet file missing in '" + dir + "' for " + pos + hint);
  for (std::string line; std::getline(ex, line);) {
    auto w = split_ws(line);
    if (w.size() >= 2) exc.emplace_back(w[0], w[1]);
  }
  std::sort(exc.begin(), exc.end());
}
}  // namespace

Lexicon::Lexicon(const std::string& dir) {
  open_pos(verb_.index, verb_.data, verb_.exceptions, dir, "verb");
  open_pos(noun_.index, noun_.data, noun_.exceptions, dir, "noun");
  open_pos(adj_.index, adj_.data, adj_.exceptions, dir, "adj");
  open_pos(adv_.index, adv_.data, adv_.exceptions, dir, "adv");
  for (Pos* p : {&verb_, &noun_, &adj_, &adv_}) {
    p->index.seekg(0, std::ios::end);
    p->index_size = static_cast<std::int64_t>(p->index.tellg());
  }
  // The verb files (3 MB) and every index (6 MB) are asked on every command and by the learned
  // parser for each word: kept in memory, so a lookup is a binary search without system calls;
  // the noun, adjective and adverb data files are read at the offset an index gives.
  for (auto [file, text] : {std::pair{&verb_.index, &verb_.index_text}, std::pair{&verb_.data, &verb_.data_text},
                            std::pair{&noun_.index, &noun_.index_text}, std::pair{&adj_.index, &adj_.index_text},
                            std::pair{&adv_.index, &adv_.index_text}}) {
    file->clear();
    file->seekg(0);
    std::ostringstream all;
    all << file->rdbuf();
    *text = all.str();
  }
  for (Pos* p : {&verb_, &noun_, &adj_, &adv_}) p->in_memory = true;
  for (const auto& a : kVerbAnchors)
    if (auto off = sense(verb_, a.lemma, a.sense)) verb_anchors_.emplace(*off, std::make_pair(a.cls, a.depth));
  for (const auto& a : kNounAnchors)
    if (auto off = sense(noun_, a.lemma, a.sense)) noun_anchors_.emplace(*off, std::make_pair(a.cls, a.depth));
  if (verb_anchors_.empty() || noun_anchors_.empty())
    throw ParseError("nlu: the WordNet dictionary in '" + dir + "' has none of the expected synsets (not WordNet 3.0?)");
}

// Binary search of the sorted index file by seeking: the line whose first field is `lemma`. A
// probe at byte `mid` reads the first whole line after it, so the lines probed move monotonically.
std::vector<std::uint32_t> Lexicon::senses(Pos& pos, const std::string& lemma, int* tagged) {
  std::int64_t lo = 0, hi = pos.index_size;
  std::string line;
  while (lo < hi) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    if (!line_after(pos, mid, line)) { hi = mid; continue; }
    const std::string key = line.substr(0, line.find(' '));
    if (line.rfind("  ", 0) == 0 || key < lemma) lo = mid + 1;
    else if (key > lemma) hi = mid;
    else {
      auto w = split_ws(line);
      if (w.size() < 4) return {};
      const std::size_t p_cnt = std::strtoul(w[3].c_str(), nullptr, 10);
      if (tagged && 4 + p_cnt + 1 < w.size()) *tagged = std::atoi(w[4 + p_cnt + 1].c_str());
      std::vector<std::uint32_t> out;
      for (std::size_t k = 4 + p_cnt + 2; k < w.size(); ++k)
        out.push_back(static_cast<std::uint32_t>(std::strtoul(w[k].c_str(), nullptr, 10)));
      return out;
    }
  }
  return {};
}

std::optional<std::uint32_t> Lexicon::sense(Pos& pos, const std::string& lemma, std::size_t n) {
  auto s = senses(pos, lemma);
  if (n == 0 || n > s.size()) return std::nullopt;
  return s[n - 1];
}

// The first whole index line after byte `mid` (the line at 0 when mid is 0).
bool Lexicon::line_after(Pos& pos, std::int64_t mid, std::string& line) {
  if (pos.in_memory) {
    std::size_t start = static_cast<std::size_t>(mid);
    if (mid > 0) {
      start = pos.index_text.find('\n', start);
      if (start == std::string::npos) return false;
      ++start;
    }
    if (start >= pos.index_text.size()) return false;
    const std::size_t end = pos.index_text.find('\n', start);
    line = pos.index_text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    return true;
  }
  pos.index.clear();
  pos.index.seekg(mid);
  if (mid > 0) std::getline(pos.index, line);
  return static_cast<bool>(std::getline(pos.index, line));
}

std::string Lexicon::data_line(Pos& pos, std::uint32_t offset) {
  std::string line;
  if (!pos.data_text.empty()) {
    if (offset >= pos.data_text.size()) return {};
    const std::size_t end = pos.data_text.find('\n', offset);
    line = pos.data_text.substr(offset, end == std::string::npos ? std::string::npos : end - offset);
  } else {
    pos.data.clear();
    pos.data.seekg(offset);
    if (!std::getline(pos.data, line)) return {};
  }
  return line;
}

void Lexicon::synset(Pos& pos, std::uint32_t offset, const std::vector<std::string>& symbols,
                     std::vector<std::string>* words, std::vector<std::uint32_t>* links) {
  const std::string line = data_line(pos, offset);
  const auto bar = line.find(" | ");
  auto w = split_ws(line.substr(0, bar));
  if (w.size() < 4) return;
  const std::size_t w_cnt = std::strtoul(w[3].c_str(), nullptr, 16);
  if (words)
    for (std::size_t i = 0; i < w_cnt && 4 + 2 * i < w.size(); ++i) words->push_back(w[4 + 2 * i]);
  std::size_t k = 4 + 2 * w_cnt;
  if (k >= w.size() || !links) return;
  const std::size_t p_cnt = std::strtoul(w[k].c_str(), nullptr, 10);
  for (std::size_t p = 0, q = k + 1; p < p_cnt && q + 1 < w.size(); ++p, q += 4)
    if (std::find(symbols.begin(), symbols.end(), w[q]) != symbols.end())
      links->push_back(static_cast<std::uint32_t>(std::strtoul(w[q + 1].c_str(), nullptr, 10)));
}

std::vector<std::uint32_t> Lexicon::hypernyms(Pos& pos, std::uint32_t offset) {
  std::vector<std::uint32_t> out;
  synset(pos, offset, {"@", "@i"}, nullptr, &out);
  return out;
}

// WordNet's morphy: the exception list, then the detachment rules of the part of speech.
std::vector<std::string> Lexicon::base_forms(Pos& pos, const std::string& word, bool verb) {
  std::vector<std::string> out = {word};
  auto it = std::lower_bound(pos.exceptions.begin(), pos.exceptions.end(), std::make_pair(word, std::string()));
  for (; it != pos.exceptions.end() && it->first == word; ++it) out.push_back(it->second);
  static const std::vector<std::pair<std::string, std::string>> kVerb = {
      {"s", ""}, {"ies", "y"}, {"es", "e"}, {"es", ""}, {"ed", "e"}, {"ed", ""}, {"ing", "e"}, {"ing", ""}};
  static const std::vector<std::pair<std::string, std::string>> kNoun = {
      {"s", ""}, {"ses", "s"}, {"xes", "x"}, {"zes", "z"}, {"ches", "ch"}, {"shes", "sh"}, {"men", "man"}, {"ies", "y"}};
  for (const auto& [suffix, repl] : verb ? kVerb : kNoun)
    if (word.size() > suffix.size() + 1 && word.compare(word.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(word.substr(0, word.size() - suffix.size()) + repl);
  // "stopped", "digging": a doubled final consonant
  if (verb)
    for (const std::string suffix : {"ed", "ing"})
      if (word.size() > suffix.size() + 2 && word.compare(word.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const std::string stem = word.substr(0, word.size() - suffix.size());
        if (stem[stem.size() - 1] == stem[stem.size() - 2]) out.push_back(stem.substr(0, stem.size() - 1));
      }
  return out;
}

std::optional<std::string> Lexicon::nearest_anchor(Pos& pos, const std::vector<std::uint32_t>& starts,
                                                   const AnchorMap& anchors,
                                                   int depth) {
  std::vector<std::uint32_t> level = starts;
  for (int d = 0; d <= depth && !level.empty(); ++d) {
    for (auto off : level)
      if (auto it = anchors.find(off); it != anchors.end() && d <= it->second.second) return it->second.first;
    std::vector<std::uint32_t> next;
    for (auto off : level)
      for (auto h : hypernyms(pos, off)) next.push_back(h);
    level = std::move(next);
  }
  return std::nullopt;
}

// How many senses of `word` the tagged corpus attests as this part of speech (-1: none known).
int Lexicon::tagged_senses(Pos& pos, const std::string& word, bool verb) {
  int best = -1;
  for (const auto& base : base_forms(pos, word, verb)) {
    int t = -1;
    if (!senses(pos, base, &t).empty()) best = std::max(best, t);
  }
  return best;
}

std::optional<std::string> Lexicon::verb_action(const std::string& verb) { return classify_verb(verb, true); }

std::optional<std::string> Lexicon::verb_action_before_object(const std::string& verb) {
  return classify_verb(verb, false);
}

std::optional<std::string> Lexicon::classify_verb(const std::string& verb, bool guard) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = guard ? verb : verb + "#object";
  if (auto it = verb_cache_.find(key); it != verb_cache_.end()) return it->second;
  std::optional<std::string> found;
  // A word used more as a noun, adjective or adverb than as a verb ("near", "back", "fine") does not start a command: the verb reading must be at least as attested.
  const int tv = tagged_senses(verb_, verb, true);
  // Before an object only the noun reading gives way: an adjective there ("clean the pipes") is
  // still read as one.
  const bool verb_first = verb.find('_') != std::string::npos ||
                          ((!guard || tv >= tagged_senses(noun_, verb, false)) && tv > tagged_senses(adj_, verb, false) &&
                           tv > tagged_senses(adv_, verb, false));
  for (const auto& base : base_forms(verb_, verb, true)) {
    if (!verb_first) break;
    auto s = senses(verb_, base);
    if (s.empty()) continue;
    // the most frequent senses in order: the first one that reaches an anchor decides
    for (std::size_t k = 0; k < s.size() && k < static_cast<std::size_t>(kVerbSenses) && !found; ++k)
      found = nearest_anchor(verb_, {s[k]}, verb_anchors_, kVerbDepth);
    break;
  }
  verb_cache_.emplace(key, found);
  return found;
}

bool Lexicon::is_verb(const std::string& word) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& base : base_forms(verb_, word, true))
    if (!senses(verb_, base).empty()) return true;
  return false;
}

std::string Lexicon::verb_base(const std::string& word) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& base : base_forms(verb_, word, true))
    if (!senses(verb_, base).empty()) return base;
  return word;
}

bool Lexicon::is_noun(const std::string& word) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = word + "#noun";
  if (auto it = noun_cache_.find(key); it != noun_cache_.end()) return it->second.has_value();
  bool yes = false;
  for (const auto& base : base_forms(noun_, word, false)) yes = yes || !senses(noun_, base).empty();
  noun_cache_.emplace(key, yes ? std::optional<std::string>("yes") : std::nullopt);
  return yes;
}

bool Lexicon::noun_is(const std::string& word, NounClass cls) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = word + "#" + class_name(cls);
  if (auto it = noun_cache_.find(key); it != noun_cache_.end()) return it->second.has_value();
  bool yes = false;
  for (const auto& base : base_forms(noun_, word, false)) {
    auto s = senses(noun_, base);
    if (s.empty()) continue;
    for (std::size_t k = 0; k < s.size() && k < static_cast<std::size_t>(kNounSenses) && !yes; ++k) {
      // every anchor on the chain counts here (a colour is also an attribute), not only the nearest
      std::vector<std::uint32_t> level = {s[k]};
      for (int d = 0; d <= kNounDepth && !level.empty() && !yes; ++d) {
        for (auto off : level)
          if (auto it = noun_anchors_.find(off); it != noun_anchors_.end() && it->second.first == class_name(cls)) yes = true;
        std::vector<std::uint32_t> next;
        for (auto off : level)
          for (auto h : hypernyms(noun_, off)) next.push_back(h);
        level = std::move(next);
      }
    }
    break;
  }
  noun_cache_.emplace(key, yes ? std::optional<std::string>("yes") : std::nullopt);
  return yes;
}

bool Lexicon::can_be_object(const std::string& word) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = word + "#object-any";
  if (auto it = noun_cache_.find(key); it != noun_cache_.end()) return it->second.has_value();
  bool yes = false;
  constexpr int kDepth = 24;  // "cow" (domestic cattle) is 17 steps below physical entity
  for (const auto& base : base_forms(noun_, word, false)) {
    auto s = senses(noun_, base);
    if (s.empty()) continue;
    // a sense is a thing when its chains reach physical entity through no process (weather,
    // light and fire are phenomena, i.e. processes; a pond, slime or a cow are things)
    for (std::size_t k = 0; k < s.size() && !yes; ++k) {
      bool entity = false, process = false;
      std::vector<std::uint32_t> level = {s[k]};
      std::set<std::uint32_t> seen(level.begin(), level.end());
      for (int d = 0; d <= kDepth && !level.empty(); ++d) {
        for (auto off : level)
          if (auto it = noun_anchors_.find(off); it != noun_anchors_.end()) {
            entity = entity || it->second.first == std::string("object");
            process = process || it->second.first == std::string("process");
          }
        std::vector<std::uint32_t> next;
        for (auto off : level)
          for (auto h : hypernyms(noun_, off))
            if (seen.insert(h).second) next.push_back(h);
        level = std::move(next);
      }
      yes = entity && !process;
    }
    break;
  }
  noun_cache_.emplace(key, yes ? std::optional<std::string>("yes") : std::nullopt);
  return yes;
}

std::vector<NounClass> Lexicon::noun_classes(const std::string& word) {
  static constexpr NounClass kAll[] = {NounClass::kColour, NounClass::kAnimal, NounClass::kMaterial,
                                       NounClass::kFurniture, NounClass::kRoom, NounClass::kStructure};
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string key = word + "#classes";
  std::string found;  // one letter per class, in kAll's order
  if (auto it = noun_cache_.find(key); it != noun_cache_.end()) {
    found = it->second.value_or("");
  } else {
    std::vector<bool> has(std::size(kAll), false);
    for (const auto& base : base_forms(noun_, word, false)) {
      auto s = senses(noun_, base);
      if (s.empty()) continue;
      for (std::size_t k = 0; k < s.size() && k < static_cast<std::size_t>(kNounSenses); ++k) {
        std::vector<std::uint32_t> level = {s[k]};
        for (int d = 0; d <= kNounDepth && !level.empty(); ++d) {
          for (auto off : level)
            if (auto it = noun_anchors_.find(off); it != noun_anchors_.end())
              for (std::size_t c = 0; c < std::size(kAll); ++c)
                if (it->second.first == class_name(kAll[c])) has[c] = true;
          std::vector<std::uint32_t> next;
          for (auto off : level)
            for (auto h : hypernyms(noun_, off)) next.push_back(h);
          level = std::move(next);
        }
      }
      break;
    }
    for (std::size_t c = 0; c < has.size(); ++c)
      if (has[c]) found += static_cast<char>('a' + c);
    noun_cache_.emplace(key, found);
  }
  std::vector<NounClass> out;
  for (char c : found) out.push_back(kAll[c - 'a']);
  return out;
}

namespace {
// Lemmas of the synsets within `depth` hyponym steps of `starts` (breadth first, each synset once).
template <class Visit>
void walk_down(const std::vector<std::uint32_t>& starts, int depth, Visit&& visit) {
  std::vector<std::uint32_t> level = starts;
  std::set<std::uint32_t> seen(starts.begin(), starts.end());
  for (int d = 0; d <= depth && !level.empty(); ++d) {
    std::vector<std::uint32_t> next;
    for (auto off : level) visit(off, d < depth ? &next : nullptr);
    level.clear();
    for (auto n : next)
      if (seen.insert(n).second) level.push_back(n);
  }
}
std::string spaced(std::string w) {
  std::replace(w.begin(), w.end(), '_', ' ');
  return w;
}
}  // namespace

std::vector<std::string> Lexicon::verbs_for(const std::string& action) {
  std::set<std::string> lemmas;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [off, cls] : verb_anchors_) {
      if (cls.first != action) continue;
      walk_down({off}, cls.second, [&](std::uint32_t o, std::vector<std::uint32_t>* next) {
        std::vector<std::string> words;
        synset(verb_, o, {"~"}, &words, next);
        for (auto& w : words) {
          // lemmas carry a syntactic marker in adjective files only; verbs are plain
          std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
          if (w.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string::npos) lemmas.insert(w);
        }
      });
    }
  }
  std::vector<std::string> out;
  for (const auto& w : lemmas)  // verb_action takes the lock itself
    if (verb_action(w) == action) out.push_back(spaced(w));
  return out;
}

std::vector<std::string> Lexicon::nouns_of(NounClass cls, int depth, std::size_t limit) {
  std::set<std::string> lemmas;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::uint32_t> starts;
    for (const auto& [off, c] : noun_anchors_)
      if (c.first == class_name(cls)) starts.push_back(off);
    std::sort(starts.begin(), starts.end());
    walk_down(starts, depth, [&](std::uint32_t o, std::vector<std::uint32_t>* next) {
      std::vector<std::string> words;
      synset(noun_, o, {"~", "~i"}, &words, next);
      for (const auto& w : words)
        if (w.size() > 2 && w.find_first_not_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos) lemmas.insert(w);
    });
  }
  std::vector<std::string> out;
  for (const auto& w : lemmas) {
    if (out.size() >= limit) break;
    if (noun_is(w, cls)) out.push_back(w);
  }
  return out;
}

}  // namespace droidlet::nlu::detail
