// The project's own template generator. Every family writes its words into a Sentence while it
// builds the logical form, so spans are the positions the words really got, and the logical
// form is HEAD from the start (no legacy intermediate format to rewrite). Phrases that may come
// first ("using stone we need ...") are simply generated first: word order and span order agree.
#include "droidlet/nlu/generator.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "nlu/generator_vocab.hpp"
#include "nlu/lexicon.hpp"

namespace droidlet::nlu {

// WordNet's words, read once per generator: verbs by the action the rule parser's lexicon files
// them under, colour and furniture nouns. Sorted lists, so a seed still gives one sequence.
struct LexiconWords {
  std::map<std::string, std::vector<std::string>> verbs;  // action type → verbs
  std::vector<std::string> colours, furniture;
};

namespace {

using nlohmann::json;
using Strings = std::vector<std::string>;
using namespace vocab;

json fixed(const std::string& v) { return {{"fixed_value", v}}; }
json special(const std::string& v) { return {{"special_reference", fixed(v)}}; }

// Words written so far; add() returns the span the words took in this sentence.
struct Sentence {
  int index = 0;  // span sentence index: 0 = the current turn, 1 = the turn before
  Strings tokens;
  json add(const std::string& words) {
    int s = static_cast<int>(tokens.size());
    std::istringstream in(words);
    std::string w;
    while (in >> w) tokens.push_back(w);
    if (static_cast<int>(tokens.size()) == s) return nullptr;
    return json::array({index, json::array({s, static_cast<int>(tokens.size()) - 1})});
  }
  std::string text() const {
    std::string out;
    for (const auto& t : tokens) out += (out.empty() ? "" : " ") + t;
    return out;
  }
};

json triple(const std::string& pred, const json& span) { return {{"pred_text", pred}, {"obj_text", span}}; }

std::string plural(const std::string& phrase) {
  static const std::vector<std::pair<std::string, std::string>> kIrregular = {
      {"shelf", "shelves"}, {"knife", "knives"}, {"wolf", "wolves"}, {"man", "men"}, {"child", "children"},
      {"mouse", "mice"}, {"foot", "feet"}, {"stairs", "stairs"}, {"sheep", "sheep"}, {"keys", "keys"}};
  auto cut = phrase.rfind(' ');
  std::string head = cut == std::string::npos ? "" : phrase.substr(0, cut + 1);
  std::string w = cut == std::string::npos ? phrase : phrase.substr(cut + 1);
  for (const auto& [one, many] : kIrregular)
    if (w == one) return head + many;
  auto ends = [&](const std::string& e) { return w.size() >= e.size() && w.compare(w.size() - e.size(), e.size(), e) == 0; };
  if (ends("s") || ends("x") || ends("ch") || ends("sh") || ends("z")) return head + w + "es";
  if (ends("y") && w.size() > 1 && std::string("aeiou").find(w[w.size() - 2]) == std::string::npos)
    return head + w.substr(0, w.size() - 1) + "ies";
  return head + w + "s";
}

const Strings kOnes = {"", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven",
                       "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
const Strings kTens = {"", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"};
std::string number_words(int n) {
  if (n < 20) return kOnes[n];
  if (n == 100) return "one hundred";
  return kTens[n / 10] + (n % 10 ? " " + kOnes[n % 10] : "");
}

// A relative direction phrase (words → value) for locations relative to an object.
struct Dir {
  const char* words;
  const char* value;
};
const std::vector<Dir> kDirs = {
    {"to the left of", "LEFT"}, {"towards the left of", "LEFT"}, {"left of", "LEFT"}, {"on the left of", "LEFT"},
    {"on the left side of", "LEFT"}, {"to the right of", "RIGHT"}, {"towards the right of", "RIGHT"},
    {"right of", "RIGHT"}, {"on the right side of", "RIGHT"}, {"on the right of", "RIGHT"},
    {"in front of", "FRONT"}, {"ahead of", "FRONT"}, {"to the front of", "FRONT"}, {"behind", "BACK"},
    {"at the back of", "BACK"}, {"to the back of", "BACK"}, {"in back of", "BACK"}, {"above", "UP"},
    {"on top of", "UP"}, {"over", "UP"}, {"to the top of", "UP"}, {"on", "UP"}, {"atop", "UP"},
    {"below", "DOWN"}, {"under", "DOWN"}, {"beneath", "DOWN"}, {"underneath", "DOWN"}, {"to the bottom of", "DOWN"},
    {"near", "NEAR"}, {"next to", "NEAR"}, {"close to", "NEAR"}, {"beside", "NEAR"}, {"by", "NEAR"},
    {"nearby", "NEAR"}, {"down from", "DOWN"}, {"away from", "AWAY"}, {"far from", "AWAY"}, {"far away from", "AWAY"},
    {"inside", "INSIDE"}, {"in", "INSIDE"}, {"within", "INSIDE"}, {"into", "INSIDE"}, {"outside", "OUTSIDE"},
    {"outside of", "OUTSIDE"}};
// Directions relative to the agent itself ("go left", "move 3 steps forward").
const std::vector<Dir> kSelfDirs = {
    {"left", "LEFT"}, {"to the left", "LEFT"}, {"right", "RIGHT"}, {"to the right", "RIGHT"},
    {"forward", "FRONT"}, {"forwards", "FRONT"}, {"ahead", "FRONT"}, {"straight", "FRONT"},
    {"back", "BACK"}, {"backward", "BACK"}, {"backwards", "BACK"}, {"up", "UP"}, {"upwards", "UP"},
    {"down", "DOWN"}, {"downwards", "DOWN"}, {"under", "DOWN"}, {"below", "DOWN"}, {"above", "UP"},
    {"to the top of", "UP"}, {"on top", "UP"}, {"away", "AWAY"}, {"away from", "AWAY"}, {"inside", "INSIDE"},
    {"outside", "OUTSIDE"}, {"in front", "FRONT"}, {"behind", "BACK"}};

const Strings kPolite = {"", "", "", "", "", "please ", "can you ", "can you please ", "could you ", "help me ",
                         "let 's ", "i want you to ", "would you ", "will you ", "i need you to ", "go ahead and ",
                         "you should ", "please , ", "hey , ", "now "};
const Strings kTails = {"", "", "", "", "", "", " please", " for me", " now", " right now", " thanks"};
// Indirect requests: what people say instead of the bare imperative; none changes the form.
const Strings kIndirect = {"i 'd like you to", "i would like you to", "i 'd love it if you could", "i 'd want you to",
                           "i would love for you to", "it would be great if you could", "do you think you could",
                           "is it possible for you to", "would you be able to", "could you maybe", "can you try to",
                           "i was hoping you could", "i 'd appreciate it if you could", "it 'd be nice if you could",
                           "you could", "maybe you could", "why do n't you", "how about you", "try to",
                           "please try to", "i 'd really like you to", "would it be possible to"};
// Ways to address the agent before a command.
const Strings kAddress = {"bot ,", "robot ,", "hey bot ,", "hey robot ,", "ok robot ,", "okay bot ,", "assistant ,",
                          "hey assistant ,", "buddy ,", "hey there ,", "listen ,", "excuse me ,", "yo ,", "alright ,",
                          "so ,", "um ,", "ok so", "right ,", "hello robot ,", "hi bot ,"};
// Reasons and hedges after a command; none changes the form.
const Strings kReasons = {", it 's in the way", ", it is in the way", ", it 's blocking the path", ", we need the space",
                          ", i need it", ", we need one", ", if you can", ", if you do n't mind", ", when you get a chance",
                          ", no rush", ", when you have time", ", thank you", ", thanks a lot", ", that would help",
                          ", i 'd appreciate it", ", quickly", ", carefully", ", if that 's ok", ", it looks bad",
                          ", i want to see it", ", that would be great", ", thanks in advance", ", for now",
                          ", as soon as you can", ", whenever you 're ready", " if possible", " when you can",
                          " as quickly as you can", " please and thank you", ", would you"};


class Gen {
 public:
  Gen(std::mt19937_64& rng, const LexiconWords& words) : rng_(rng), words_(words) {}

  // A verb WordNet files under `action`, `pct` percent of the time ("" otherwise: the caller's
  // own list), so the learned parser meets verbs no template list names.
  std::string wn_verb(const std::string& action, int pct) {
    auto it = words_.verbs.find(action);
    if (it == words_.verbs.end() || it->second.empty() || !chance(pct)) return "";
    return pick(it->second);
  }
  std::string colour() { return !words_.colours.empty() && chance(25) ? pick(words_.colours) : pick(vocab::kColours); }
  // Questions and statements are addressed too ("bot, what is that").
  void address(Sentence& s) {
    if (chance(8)) s.add(pick(kAddress));
  }
  // The opening of a command: an address, then a politeness or indirect frame (or nothing).
  void opening(Sentence& s) {
    if (chance(10)) s.add(pick(kAddress));
    if (chance(14)) s.add(pick(kIndirect));
    else s.add(pick(kPolite));
  }
  // What typing does to a finished sentence: a capital first letter, a shouted command, one
  // typo (two letters swapped or one dropped in a longer word). Spans are positions, so they hold.
  void noise(Sentence& s) {
    if (s.tokens.empty()) return;
    if (chance(3)) {
      std::vector<std::size_t> long_words;
      for (std::size_t i = 0; i < s.tokens.size(); ++i)
        if (s.tokens[i].size() >= 5 && s.tokens[i].find_first_not_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos)
          long_words.push_back(i);
      if (!long_words.empty()) {
        std::string& w = s.tokens[pick(long_words)];
        const std::size_t at = 1 + below(w.size() - 2);
        if (chance(50)) std::swap(w[at], w[at + 1]);
        else w.erase(at, 1);
      }
    }
    if (chance(6)) s.tokens[0][0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s.tokens[0][0])));
    else if (chance(1))
      for (auto& t : s.tokens)
        for (auto& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  // The close of a command: a tail word, a reason or hedge.
  void closing(Sentence& s) {
    if (chance(12)) s.add(pick(kReasons));
    else s.add(pick(kTails));
  }

  std::size_t below(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }
  bool chance(int percent) { return static_cast<int>(below(100)) < percent; }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }
  std::string pick_s(std::initializer_list<const char*> v) {
    auto i = below(v.size());
    return *(v.begin() + i);
  }

  // ---- leaves -----------------------------------------------------------------------------
  std::string count_words() {  // a count >= 2 in digits or words, or a vague amount
    int r = static_cast<int>(below(10));
    if (r < 4) return std::to_string(2 + below(98));
    if (r < 8) return number_words(2 + static_cast<int>(below(98)));
    return pick_s({"a few", "few", "some", "several", "a couple of", "many"});
  }
  std::string small_number() {
    return chance(60) ? std::to_string(1 + below(30)) : number_words(1 + static_cast<int>(below(30)));
  }
  std::string coords() {
    auto c = [&] { return std::to_string(static_cast<int>(below(200)) - 100); };
    std::string a = c(), b = c(), d = c();
    if (chance(15)) return "( " + a + " , " + b + " , " + d + " )";
    if (chance(10)) return a + " , " + b + " , " + d;
    return a + " " + b + " " + d;
  }
  json size_span(Sentence& s) {
    if (chance(25)) {
      s.add(pick(kIntensifiers));
      // the intensifier is part of the size words ("very tiny")
      auto start = s.tokens.size() - 1;
      auto w = s.add(pick(kSizes));
      w[1][0] = static_cast<int>(start);
      return w;
    }
    return s.add(pick(kSizes));
  }

  // ---- reference objects ------------------------------------------------------------------
  struct RefOpts {
    bool coref = true;      // "that", "this", "it"
    bool location = true;   // "the cube behind the house"
    bool quantity = true;   // "all the", "3", "every"
    bool generic = true;    // "the red thing"
    bool mobs = true;
    bool things = false;    // household objects
    bool speaker_look = false;  // "where I am looking"
    int depth = 0;
    std::string only;       // "hole" → hole names only, "mob" → mobs only
    int loc_pct = 22;       // how often a located selector follows
    int generic_pct = 12;   // how often a bare "thing"/"shape" heads a reference without attributes
  };

  std::string ref_name(const RefOpts& o) {
    static const Strings kHoles = {"hole", "holes", "mine", "pit", "tunnel", "trench", "ditch", "cave", "crater", "gap", "pond"};
    if (o.only == "hole") return pick(Strings{"hole", "mine", "pit", "tunnel", "trench", "ditch", "cave", "crater", "gap"});
    if (o.only == "mob") return pick(kMobs).first;
    int r = static_cast<int>(below(10));
    if (o.mobs && r < 3) return pick(kMobs).first;
    if (o.things && r < 6) return !words_.furniture.empty() && chance(20) ? pick(words_.furniture) : pick(kThings);
    (void)kHoles;
    return pick(kSchematics);
  }

  // FILTERS of a reference object, words written into `s`.
  json ref_filters(Sentence& s, const RefOpts& o) {
    json f = json::object();
    json triples = json::array();
    int form = static_cast<int>(below(20));
    if (o.speaker_look && form == 0) {
      s.add(pick_s({"where i am looking", "where i 'm looking", "what i am looking at", "what i 'm looking at",
                    "the thing i am looking at", "where i am pointing"}));
      f["selector"]["location"] = {{"reference_object", special("SPEAKER_LOOK")}};
      return f;
    }
    if (o.coref && form <= 2) {  // bare pronoun
      s.add(pick_s({"that", "this", "it", "that", "this", "these", "those", "that one", "this one"}));
      f["contains_coreference"] = "yes";
      return f;
    }
    bool plural_head = false;
    bool coref = false;
    int det = static_cast<int>(below(22));
    if (o.coref && det <= 3) {
      std::string w = pick_s({"that", "this", "that", "this", "these", "those"});
      s.add(w);
      coref = true;
      plural_head = w == "these" || w == "those";
      if (plural_head && o.quantity && chance(30)) f["selector"]["return_quantity"] = "ALL";
    } else if (o.quantity && det <= 7) {
      std::string w = pick_s({"all the", "all", "every", "each", "all of the", "each of the", "every single"});
      s.add(w);
      plural_head = w.rfind("all", 0) == 0 || w == "each of the";
      f["selector"]["return_quantity"] = "ALL";
    } else if (o.quantity && det <= 11) {
      f["selector"]["return_quantity"] = {{"random", s.add(count_words())}};
      f["selector"]["same"] = "DISALLOWED";
      if (o.coref && chance(12)) {
        s.add(pick_s({"of these", "of those", "of them"}));
        f["contains_coreference"] = "yes";
        return f;
      }
      if (chance(20)) s.add(pick_s({"of the", "of these", "of those", "of this", "of that"}));
      const std::string& w = s.tokens.back();
      if (w == "these" || w == "those" || w == "this" || w == "that") coref = true;
      plural_head = true;
    } else if (o.quantity && det == 12 && o.coref) {
      s.add(pick_s({"each of these", "all of these", "each of those", "all of those", "every one of these"}));
      f["selector"]["return_quantity"] = "ALL";
      f["contains_coreference"] = "yes";
      return f;
    } else if (det <= 19) {
      s.add(pick_s({"the", "the", "the", "a", "the", "the", "my", "your", "that"}));
      if (s.tokens.back() == "that") {
        coref = o.coref;
        if (!o.coref) s.tokens.back() = "the";
      }
      if (s.tokens.back() == "the" && chance(4)) s.add("the");  // droidlet's data has this slip too
    }  // else: no determiner ("go to the polar bear")
    if (coref) f["contains_coreference"] = "yes";
    bool has_attr = false;
    if (chance(30)) { triples.push_back(triple("has_size", size_span(s))); has_attr = true; }
    if (chance(28)) { triples.push_back(triple("has_colour", s.add(colour()))); has_attr = true; }
    if (chance(6)) { triples.push_back(triple("has_tag", s.add(pick(kTags)))); has_attr = true; }
    bool generic = o.generic && o.only.empty() && (chance(has_attr ? 40 : o.generic_pct) || (coref && chance(25)));
    if (generic) {
      std::string g = pick_s({"thing", "object", "structure", "shape", "one", "block", "item"});
      if (g == "one" && !has_attr) g = "thing";
      s.add(plural_head ? plural(g) : g);
    } else {
      std::string name = ref_name(o);
      if (plural_head) {
        bool mob = false;
        for (const auto& m : kMobs)
          if (m.first == name) { name = m.second; mob = true; }
        if (!mob) name = plural(name);
      }
      triples.push_back(triple("has_name", s.add(name)));
    }
    if (!plural_head && o.depth == 0 && chance(5)) {  // a relative clause naming a colour: "the cube that is red"
      s.add(pick_s({"that is", "which is", "that 's", "that looks"}));
      triples.push_back(triple("has_colour", s.add(colour())));
    }
    if (!triples.empty()) f["triples"] = triples;
    if (o.location && o.depth == 0 && !f.contains("selector") && !plural_head && chance(7)) {
      // a superlative with a source: "the chair (that is) nearest the door", "the one closest to me"
      if (chance(40)) s.add(pick_s({"that is", "which is", "that 's"}));
      const bool near = chance(85);
      s.add(near ? pick_s({"nearest", "closest to", "nearest to", "closest", "nearest to"})
                 : pick_s({"farthest from", "furthest from", "farthest away from"}));
      json source;
      if (chance(25)) {
        const bool me = chance(60);
        s.add(me ? "me" : "you");
        source = special(me ? "SPEAKER" : "AGENT");
      } else {
        RefOpts inner = o;
        inner.depth = 1;
        inner.only.clear();
        inner.coref = false;
        inner.quantity = false;
        source = {{"filters", ref_filters(s, inner)}};
      }
      f["selector"]["return_quantity"] = {
          {"argval", {{"ordinal", fixed("FIRST")}, {"polarity", near ? "MIN" : "MAX"},
                      {"quantity", {{"attribute", {{"linear_extent", {{"source", {{"reference_object", source}}}}}}}}}}}};
      return f;
    }
    if (o.location && o.depth == 0 && chance(o.loc_pct)) {
      if (chance(30)) s.add(pick_s({"that is", "which is", "that 's", "that are", "which are", "that sits", "that 's just"}));
      RefOpts inner = o;
      inner.depth = 1;
      inner.only.clear();
      f["selector"]["location"] = selector_location(s, inner);
    }
    return f;
  }

  // Where a reference object is: mostly relative to another object, sometimes a fixed place.
  json selector_location(Sentence& s, const RefOpts& inner) {
    int r = static_cast<int>(below(20));
    if (r < 2) {
      s.add(pick_s({"here", "over here", "there", "over there", "right here", "around here"}));
      return {{"contains_coreference", "yes"}};
    }
    if (r < 4) {
      s.add(pick_s({"at loc", "at loc :", "at location", "at location :", "at coordinates", "at coordinates :", "at"}));
      return {{"reference_object", {{"special_reference", {{"coordinates_span", s.add(coords())}}}}}};
    }
    if (r == 4) { s.add(pick_s({"where i am", "where i am standing", "where i 'm standing"})); return {{"reference_object", special("SPEAKER")}}; }
    if (r == 5) { s.add(pick_s({"where you are", "where you are standing"})); return {{"reference_object", special("AGENT")}}; }
    if (r == 6) { s.add(pick_s({"where i am looking", "where i 'm looking"})); return {{"reference_object", special("SPEAKER_LOOK")}}; }
    return location_rel(s, inner, r < 9);
  }

  json reference(Sentence& s, const RefOpts& o) { return {{"filters", ref_filters(s, o)}}; }

  // An object a location is relative to: a filters reference or a special one.
  json location_anchor(Sentence& s, const RefOpts& o, bool allow_specials) {
    int r = static_cast<int>(below(20));
    if (allow_specials && r == 0) { s.add("me"); return special("SPEAKER"); }
    if (allow_specials && r == 1) { s.add(pick_s({"where i am", "where i am standing", "where i 'm standing"})); return special("SPEAKER"); }
    if (allow_specials && r == 2) { s.add(pick_s({"where you are", "where you are standing", "you"})); return special("AGENT"); }
    if (allow_specials && r == 3) { s.add(pick_s({"where i am looking", "where i 'm looking"})); return special("SPEAKER_LOOK"); }
    if (allow_specials && r <= 5) {
      if (chance(40)) s.add(pick_s({"loc", "loc :", "location", "location :", "coordinates", "position"}));
      return {{"special_reference", {{"coordinates_span", s.add(coords())}}}};
    }
    return reference(s, o);
  }

  // "[N steps] [a bit] to the left of X", "between X and Y", ...
  json location_rel(Sentence& s, const RefOpts& o, bool allow_specials) {
    json loc = json::object();
    if (chance(between_pct_)) {  // BETWEEN
      if (chance(12)) {
        loc["steps"] = s.add(small_number());
        s.add(pick_s({"steps", "blocks"}));
      }
      s.add(pick_s({"between", "in between", "in the middle of", "in the middle of", "between"}));
      RefOpts inner = o;
      inner.depth = 1;
      if (chance(35)) {  // one plural or coreferent reference
        inner.coref = true;
        json f;
        if (chance(45)) {
          s.add(pick_s({"those", "these", "them", "that", "this", "it"}));
          f = {{"contains_coreference", "yes"}};
        } else {
          f = ref_filters(s, inner);
        }
        loc["reference_object"] = {{"filters", f}};
      } else {
        loc["reference_object_1"] = {{"filters", ref_filters(s, inner)}};
        s.add("and");
        loc["reference_object_2"] = {{"filters", ref_filters(s, inner)}};
      }
      loc["relative_direction"] = "BETWEEN";
      return loc;
    }
    if (chance(18)) {
      loc["steps"] = s.add(chance(15) ? pick_s({"a few", "few", "some"}) : small_number());
      s.add(pick_s({"steps", "steps", "blocks", "spaces", "squares"}));
    } else if (chance(15)) {
      s.add(pick_s({"a little", "a bit", "slightly", "just", "right"}));
    }
    const Dir& d = pick(kDirs);
    s.add(d.words);
    loc["relative_direction"] = d.value;
    loc["reference_object"] = location_anchor(s, o, allow_specials);
    return loc;
  }

  // A location for an action: coreference, specials, coordinates or a relative phrase.
  json location(Sentence& s, bool for_move) {
    RefOpts o;
    int r = static_cast<int>(below(20));
    if (r <= 2) {
      s.add(for_move ? pick_s({"here", "there", "over here", "over there", "to there", "right here", "back here"})
                     : pick_s({"here", "there", "over here", "over there", "right there", "right here"}));
      return {{"contains_coreference", "yes"}};
    }
    if (r == 3) {
      s.add(pick_s({"where i am", "where i am standing", "where i 'm standing", "next to me", "to me",
                    "by me", "to where i am"}));
      json loc = {{"reference_object", special("SPEAKER")}};
      if (s.tokens.back() == "me" && s.tokens[s.tokens.size() - 2] != "to") loc["relative_direction"] = "NEAR";
      return loc;
    }
    if (r == 4) {
      s.add(pick_s({"where you are", "where you are standing", "where you stand"}));
      return {{"reference_object", special("AGENT")}};
    }
    if (r == 5) {
      s.add(pick_s({"where i am looking", "where i 'm looking", "at where i am looking", "where i am pointing"}));
      return {{"reference_object", special("SPEAKER_LOOK")}};
    }
    if (r == 6) {
      s.add(pick_s({"at", "to", "at loc", "at loc :", "at location", "at location :", "at coordinates", "to location",
                    "at position", "at the point"}));
      return {{"reference_object", {{"special_reference", {{"coordinates_span", s.add(coords())}}}}}};
    }
    if (for_move && r <= 9) {
      s.add(pick_s({"to", "to", "towards", "toward", "next to", "to where", "up to", "over to"}));
      bool where = s.tokens.back() == "where";
      json ref = location_anchor(s, o, false);
      if (where) s.add(pick_s({"is", "is", "are"}));
      json loc = {{"reference_object", ref}};
      if (s.tokens.size() >= 2 && s.tokens[s.tokens.size() - 2] == "next") loc["relative_direction"] = "NEAR";
      return loc;
    }
    return location_rel(s, o, true);
  }

  // Agent-relative moves: "go left", "move 5 steps forward", "come under".
  json self_location(Sentence& s, bool steps_first) {
    json loc = {{"reference_object", special("AGENT")}};
    auto steps = [&] {
      int k = static_cast<int>(below(10));
      loc["steps"] = s.add(k == 0 ? pick_s({"a few", "few", "some"})
                           : k == 1 ? "0." + std::to_string(1 + below(9)) : k == 2 ? std::to_string(1 + below(5)) + ".5" : small_number());
      std::string unit = pick_s({"steps", "steps", "steps", "blocks", "meters", "metres", "feet", "foot", "yards",
                                 "inches", "centimeters", "cm", "spaces", "m"});
      auto u = s.add(unit);
      if (unit != "steps" && unit != "blocks" && unit != "spaces") loc["has_measure"] = u;
    };
    if (steps_first && chance(50)) steps();
    const Dir& d = pick(kSelfDirs);
    s.add(d.words);
    loc["relative_direction"] = d.value;
    if (!loc.contains("steps") && chance(35)) steps();
    return loc;
  }

  // ---- schematics -------------------------------------------------------------------------
  json block_span(Sentence& s) { return s.add(pick(kBlocks)); }
  void material_phrase(Sentence& s, json& triples) {
    s.add(pick_s({"out of", "using", "with", "from", "of", "made of", "made out of", "in"}));
    triples.push_back(triple("has_block_type", block_span(s)));
  }
  // dimension phrases after a schematic name
  void dims(Sentence& s, json& triples) {
    int r = static_cast<int>(below(11));
    auto n = [&] { return std::to_string(1 + below(50)); };
    if (r == 9) {
      s.add(pick_s({"with slope", "of slope", "with a slope of"}));
      triples.push_back(triple("has_slope", s.add(n())));
      return;
    }
    if (r == 10) {
      s.add(pick_s({"with distance", "at a distance of", "with spacing"}));
      triples.push_back(triple("has_distance", s.add(n())));
      return;
    }
    if (r == 0) {
      s.add(pick_s({"of size", "with size", "size"}));
      // Three sizes drawn in a fixed order: `n() + " " + n() + ...` left the order of the draws to
      // the compiler (gcc right to left, clang left to right), so the generated data and every
      // model trained on it differed between compilers. Last word first keeps gcc's data.
      auto three = [&](const char* sep) {
        std::string c = n(), b = n(), a = n();
        return a + sep + b + sep + c;
      };
      std::string v = chance(50) ? n() : (chance(50) ? three(" ") : three(" by "));
      triples.push_back(triple("has_size", s.add(v)));
    } else if (r == 1) {
      s.add(pick_s({"with radius", "of radius", "radius"}));
      triples.push_back(triple("has_radius", s.add(n())));
    } else if (r == 2) {
      s.add(pick_s({"with height", "of height", "height"}));
      triples.push_back(triple("has_height", s.add(n())));
    } else if (r == 3) {
      s.add(pick_s({"with thickness", "of thickness", "thickness"}));
      triples.push_back(triple("has_thickness", s.add(n())));
    } else if (r == 4) {
      s.add(pick_s({"with width", "of width"}));
      triples.push_back(triple("has_width", s.add(n())));
    } else if (r == 5) {
      s.add(pick_s({"with base", "of base"}));
      triples.push_back(triple("has_base", s.add(chance(20) ? "-" + n() : n())));
    } else if (r == 6) {
      s.add(pick_s({"with length", "of length"}));
      triples.push_back(triple("has_length", s.add(n())));
    } else if (r == 7) {
      triples.push_back(triple("has_height", s.add(n())));
      s.add(pick_s({"blocks tall", "blocks high", "high", "tall"}));
    } else {
      s.add(pick_s({"with orientation", "facing", "oriented"}));
      triples.push_back(triple("has_orientation", s.add(pick_s({"vertical", "horizontal", "vertically", "horizontally", "sideways", "flat", "xy", "yz", "xz", "upright"}))));
    }
  }

  // The schematic of a BUILD; `plural_head` tells whether a count came first.
  json schematic(Sentence& s, bool& counted, bool allow_count = true) {
    json f = json::object();
    json triples = json::array();
    bool plural_head = false;
    int r = static_cast<int>(below(10));
    if (allow_count && r < 3) {
      f["selector"] = {{"return_quantity", {{"random", s.add(count_words())}}}, {"same", "ALLOWED"}};
      plural_head = true;
      counted = true;
    } else if (r < 8) {
      s.add(pick_s({"a", "a", "an", "one", "the"}));
      if (s.tokens.back() == "an") s.tokens.back() = "a";
    }
    bool pre_material = false;
    if (chance(10)) {
      auto l = s.add(std::to_string(1 + below(20)));
      s.add(pick_s({"x", "by"}));
      auto w = s.add(std::to_string(1 + below(20)));
      if (chance(40)) {
        s.add(pick_s({"x", "by"}));
        auto h = s.add(std::to_string(1 + below(20)));
        json sz = json::array({s.index, json::array({l[1][0], h[1][1]})});
        triples.push_back(triple("has_size", sz));
      } else {
        triples.push_back(triple("has_height", l));
        triples.push_back(triple("has_base", w));
      }
    }
    if (chance(30)) triples.push_back(triple("has_size", size_span(s)));
    if (chance(20)) triples.push_back(triple("has_colour", s.add(colour())));
    if (chance(25)) { triples.push_back(triple("has_block_type", block_span(s))); pre_material = true; }
    std::string name = pick(kSchematics);
    triples.push_back(triple("has_name", s.add(plural_head ? plural(name) : name)));
    int ndims = chance(35) ? 1 + static_cast<int>(below(3)) : 0;
    for (int i = 0; i < ndims; ++i) dims(s, triples);
    if (!pre_material && chance(30)) material_phrase(s, triples);
    if (chance(8)) dims(s, triples);
    f["triples"] = triples;
    json sch = {{"filters", f}};
    if (plural_head && chance(20)) {
      static const std::vector<Dir> kRows = {{"in a row", "RIGHT"}, {"in a line", "RIGHT"}, {"side by side", "RIGHT"},
                                             {"stacked up", "UP"}, {"on top of each other", "UP"}, {"in a column", "UP"},
                                             {"in a circle", "AROUND"}, {"in a ring", "AROUND"}};
      const Dir& d = pick(kRows);
      s.add(d.words);
      sch["repeat"] = {{"repeat_dir", d.value}};
    }
    return sch;
  }

  // ---- actions ----------------------------------------------------------------------------
  json act_build(Sentence& s, bool lead_allowed = true) {
    static const Strings kVerbs = {"build", "make", "construct", "create", "assemble", "put", "place", "rebuild",
                                   "erect", "put up", "set up", "build me", "make me", "produce", "form", "craft",
                                   "generate", "shape", "raise", "install", "put down", "set down"};
    json a = {{"action_type", "BUILD"}};
    bool counted = false;
    int order = static_cast<int>(below(10));
    json lead_material;
    if (lead_allowed && order == 0) {  // "using stone build a cube"
      s.add(pick_s({"using", "with", "out of", "from", "of"}));
      lead_material = block_span(s);
    } else if (lead_allowed && order == 1) {
      a["location"] = location(s, false);
      if (chance(30)) s.add(",");
    }
    if (chance(18)) s.add(pick_s({"we need", "i need", "i want", "we want", "there should be", "i would like"}));
    else if (auto v = wn_verb("BUILD", 30); !v.empty()) s.add(v);
    else s.add(pick(kVerbs));
    json sch = schematic(s, counted);
    if (!lead_material.is_null()) sch["filters"]["triples"].push_back(triple("has_block_type", lead_material));
    if (!counted && chance(6)) {
      json n = s.add(small_number());
      s.add("times");
      sch["filters"]["selector"] = {{"return_quantity", {{"random", n}}}, {"same", "ALLOWED"}};
    }
    if (!a.contains("location") && counted && !sch.contains("repeat") && chance(12)) {
      s.add(pick_s({"around", "all around", "surrounding"}));
      sch["repeat"] = {{"repeat_dir", "AROUND"}};
      a["location"] = {{"reference_object", reference(s, RefOpts{})}};
    }
    if (!a.contains("location") && chance(55)) a["location"] = location(s, false);
    a["schematic"] = sch;
    return a;
  }
  json act_copy(Sentence& s) {
    json a = {{"action_type", "BUILD"}};
    RefOpts o;
    o.speaker_look = true;
    std::string verb = wn_verb("COPY", 20);
    if (verb.empty()) verb = pick_s({"copy", "make a copy of", "duplicate", "replicate", "reproduce", "clone",
                               "make another one of", "make another", "build another", "make copies of",
                               "make me a copy of", "create a copy of", "emulate", "mirror", "build a copy of",
                               "make one more of", "do another", "make a duplicate of"});
    s.add(verb);
    json f = ref_filters(s, o);
    if (!f.contains("selector") || !f["selector"].contains("return_quantity")) {
      if (chance(8)) {
        json n = s.add(small_number());
        s.add("times");
        f["selector"]["return_quantity"] = {{"random", n}};
        f["selector"]["same"] = "DISALLOWED";
      }
    }
    a["reference_object"] = {{"filters", f}};
    if (chance(65)) a["location"] = location(s, false);
    return a;
  }
  json act_destroy(Sentence& s) {
    if (auto v = wn_verb("DESTROY", 30); !v.empty()) s.add(v);
    else s.add(pick_s({"destroy", "remove", "break", "demolish", "tear down", "get rid of", "blow up", "chop", "chop down",
                  "dismantle", "i do n't want", "delete", "knock down", "wreck", "take down", "erase", "smash",
                  "clear", "raze", "obliterate", "break down", "kill"}));
    int r = static_cast<int>(below(20));
    if (r == 0) {
      s.add(pick_s({"anything", "something", "stuff", "things"}));
      return {{"action_type", "DESTROY"}};
    }
    if (r == 1) {
      s.add(pick_s({"everything", "all of it", "all of them", "everything here"}));
      return {{"action_type", "DESTROY"}, {"reference_object", {{"filters", {{"selector", {{"return_quantity", "ALL"}}}}}}}};
    }
    RefOpts o;
    o.speaker_look = true;
    o.loc_pct = 40;
    json a = {{"action_type", "DESTROY"}, {"reference_object", reference(s, o)}};
    return a;
  }
  json act_dig(Sentence& s) {
    json a = {{"action_type", "DIG"}};
    if (auto v = wn_verb("DIG", 30); !v.empty()) s.add(v);
    else s.add(pick_s({"dig", "dig", "mine", "excavate", "clear", "dig out", "dig up", "carve out", "make", "hollow out"}));
    int r = static_cast<int>(below(10));
    if (r < 8) {
      json f = json::object();
      json triples = json::array();
      bool plural_head = false;
      int q = static_cast<int>(below(10));
      if (q < 2) {
        f["selector"] = {{"return_quantity", {{"random", s.add(count_words())}}}, {"same", "ALLOWED"}};
        plural_head = true;
      } else if (q < 8) {
        s.add(pick_s({"a", "a", "one", "the"}));
      }
      auto n = [&] { return chance(60) ? std::to_string(1 + below(20)) : number_words(1 + static_cast<int>(below(19))); };
      int shape = static_cast<int>(below(10));
      if (shape < 2) {
        triples.push_back(triple("has_length", s.add(n())));
        s.add(pick_s({"x", "by"}));
        triples.push_back(triple("has_width", s.add(n())));
        if (chance(40)) {
          s.add(pick_s({"x", "by"}));
          triples.push_back(triple("has_depth", s.add(n())));
        }
      } else if (shape < 4) {
        triples.push_back(triple("has_size", size_span(s)));
      }
      std::string name = pick(Strings{"hole", "hole", "pit", "tunnel", "mine", "trench", "cave", "ditch", "shaft",
                                      "well", "crater", "basement", "pond", "moat", "burrow"});
      triples.push_back(triple("has_name", s.add(plural_head ? plural(name) : name)));
      if (shape >= 4 && shape < 7) {  // "3 blocks deep and 4 wide"
        static const std::vector<std::pair<const char*, const char*>> kDims = {
            {"deep", "has_depth"}, {"wide", "has_width"}, {"long", "has_length"}};
        std::size_t first = below(3);
        int k = 1 + static_cast<int>(below(3));
        for (int i = 0; i < k; ++i) {
          if (i > 0) s.add(pick_s({"and", "", ","}));
          const auto& d = kDims[(first + static_cast<std::size_t>(i)) % 3];
          triples.push_back(triple(d.second, s.add(n())));
          s.add(pick_s({"", "blocks", "block", "squares", "tiles", "steps"}));
          s.add(d.first);
        }
      }
      f["triples"] = triples;
      a["schematic"] = {{"filters", f}};
    } else if (r == 8) {
      s.add(pick_s({"down", "a hole", "deep", ""}));
      if (s.tokens.back() == "hole") a["schematic"] = {{"filters", {{"triples", json::array({triple("has_name", json::array({s.index, json::array({static_cast<int>(s.tokens.size()) - 1, static_cast<int>(s.tokens.size()) - 1})}))})}}}};
    }
    if (chance(50)) a["location"] = location(s, false);
    if (chance(18)) {
      s.add(pick_s({"until you find", "until you see", "until you hit", "until you reach", "down to", "till you find",
                    "until you get to", "until you come across"}));
      a["stop_condition"] = {{"condition_type", "ADJACENT_TO_BLOCK_TYPE"}, {"block_type", block_span(s)}};
    }
    return a;
  }
  json act_fill(Sentence& s) {
    if (auto v = wn_verb("FILL", 30); !v.empty()) s.add(v);
    else s.add(pick_s({"fill", "fill up", "fill in", "cover", "cover up", "plug", "close up", "patch up", "seal"}));
    json a = {{"action_type", "FILL"}};
    if (chance(6)) {  // nothing said about the hole
      if (chance(50)) {
        s.add(pick_s({"with", "using", "it with", "it using"}));
        a["schematic"] = {{"filters", {{"triples", json::array({triple("has_block_type", block_span(s))})}}}};
      }
      return a;
    }
    RefOpts o;
    o.only = "hole";
    o.generic = false;
    o.speaker_look = true;
    o.loc_pct = 40;
    json f;
    if (chance(15)) {
      s.add(pick_s({"that", "this", "it"}));
      f = {{"contains_coreference", "yes"}};
      if (s.tokens.back() != "it" && chance(60)) {
        f["triples"] = json::array({triple("has_name", s.add(ref_name(o)))});
      }
    } else {
      f = ref_filters(s, o);
    }
    if (chance(10)) s.add("up");

    if (chance(50)) {
      s.add(pick_s({"with", "using", "with", "using", "out of"}));
      a["schematic"] = {{"filters", {{"triples", json::array({triple("has_block_type", block_span(s))})}}}};
    }
    a["reference_object"] = {{"filters", f}};
    return a;
  }
  json act_spawn(Sentence& s) {
    s.add(pick_s({"spawn", "spawn", "summon", "create", "generate", "produce", "make", "bring out", "conjure"}));
    const auto& [one, many] = pick(kMobs);
    json f = json::object();
    int r = static_cast<int>(below(10));
    if (r < 5) {
      f["selector"] = {{"return_quantity", {{"random", s.add(count_words())}}}, {"same", "DISALLOWED"}};
      f["triples"] = json::array({triple("has_name", s.add(many))});
    } else {
      if (r < 8) s.add(pick_s({"a", "one", "a", "a new"}));
      f["triples"] = json::array({triple("has_name", s.add(one))});
      if (chance(25)) {
        json n = s.add(small_number());
        s.add("times");
        f["selector"] = {{"return_quantity", {{"random", n}}}, {"same", "DISALLOWED"}};
      }
    }
    json a = {{"action_type", "SPAWN"}, {"reference_object", {{"filters", f}}}};
    if (chance(10)) s.add(pick_s({"on the ground", "in the world", "nearby"}));
    else if (chance(15)) a["location"] = location(s, false);
    return a;
  }
  json act_freebuild(Sentence& s) {
    json a = {{"action_type", "FREEBUILD"}};
    if (chance(15)) {
      s.add(pick_s({"build something", "make something", "build anything", "create something", "make anything",
                    "build whatever you want", "make whatever you like", "surprise me with something"}));
      a["location"] = location(s, false);
      return a;
    }
    s.add(pick_s({"complete", "finish", "finish building", "complete building", "finish making", "finish off",
                  "wrap up", "complete the construction of", "finish the construction of", "fill in the rest of"}));
    RefOpts o;
    o.speaker_look = true;
    o.loc_pct = 45;
    a["reference_object"] = reference(s, o);
    if (chance(30)) s.add(pick_s({"for me", "please"}));
    return a;
  }
  json act_move(Sentence& s, json* removal) {
    int r = static_cast<int>(below(20));
    if (r <= 2) {  // follow
      if (auto v = wn_verb("FOLLOW", 30); !v.empty()) s.add(v);
    else s.add(pick_s({"follow", "keep following", "come with", "follow behind", "walk with", "keep walking with",
                    "stay with", "tail", "go after", "chase", "catch", "track", "keep up with"}));
      json ref;
      if (chance(30)) { s.add("me"); ref = special("SPEAKER"); }
      else if (chance(30)) {  // "follow this cow": droidlet names the gaze next to the filters
        s.add(pick_s({"this", "that"}));
        json triples = json::array();
        if (chance(25)) triples.push_back(triple("has_size", size_span(s)));
        if (chance(25)) triples.push_back(triple("has_colour", s.add(colour())));
        triples.push_back(triple("has_name", s.add(pick(kMobs).first)));
        ref = {{"filters", {{"triples", triples}}}, {"special_reference", fixed("SPEAKER_LOOK")}};
      }
      else { RefOpts o; o.things = true; ref = reference(s, o); }
      json a = {{"action_type", "MOVE"}, {"location", {{"reference_object", ref}}}, {"stop_condition", {{"condition_type", "NEVER"}}}};
      if (chance(20)) time_condition(s, a);
      return a;
    }
    if (r <= 6) {  // agent-relative
      s.add(pick_s({"go", "move", "walk", "head", "come", "step", "run", "turn and go", "travel", "back up", "fly"}));
      if (s.tokens.back() == "up" && s.tokens[s.tokens.size() - 2] == "back") {
        json loc = {{"relative_direction", "BACK"}, {"reference_object", special("AGENT")}};
        if (chance(40)) { loc["steps"] = s.add(small_number()); s.add("steps"); }
        return {{"action_type", "MOVE"}, {"location", loc}};
      }
      json a = {{"action_type", "MOVE"}, {"location", self_location(s, true)}};
      stop_or_count(s, a, removal);
      return a;
    }
    if (r == 7) {
      s.add(pick_s({"come here", "come back here", "come over here", "get over here", "come back", "come to me",
                    "come closer", "come", "get back here"}));
      if (s.tokens.back() == "me" || s.tokens.back() == "closer" ) return {{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}}};
      if (s.tokens.back() == "come" || s.tokens.back() == "back") return {{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}}};
      return {{"action_type", "MOVE"}, {"location", {{"contains_coreference", "yes"}}}};
    }
    if (r == 8) {
      s.add(pick_s({"move anywhere", "walk anywhere", "go somewhere", "move around a bit", "go anywhere", "wander",
                    "walk around", "move somewhere"}));
      return {{"action_type", "MOVE"}};
    }
    if (r == 9) {  // "move 5 steps [N times]"
      s.add(pick_s({"move", "walk", "go", "take"}));
      json loc = {{"steps", s.add(small_number())}};
      s.add(pick_s({"steps", "steps", "blocks"}));
      json a = {{"action_type", "MOVE"}, {"location", loc}};
      stop_or_count(s, a, removal);
      return a;
    }
    if (r == 10) {
      s.add(pick_s({"find", "go find", "find me", "locate", "go to find"}));
      RefOpts o;
      o.things = true;
      o.location = false;
      return {{"action_type", "MOVE"}, {"location", {{"reference_object", reference(s, o)}}}};
    }
    if (auto v = wn_verb("MOVE", 30); !v.empty()) s.add(v);
    else s.add(pick_s({"go", "move", "walk", "head", "come", "run", "get", "travel", "navigate", "go over", "keep walking",
                  "keep moving", "climb", "jump", "step", "stand", "go stand", "get down", "come down", "go and stand"}));
    between_pct_ = 25;
    json a = {{"action_type", "MOVE"}, {"location", location(s, true)}};
    between_pct_ = 12;
    stop_or_count(s, a, removal);
    return a;
  }
  // "until you see X", "for 5 seconds", "3 times" (the latter only when the caller can place it)
  void stop_or_count(Sentence& s, json& a, json* removal) {
    int r = static_cast<int>(below(20));
    if (r == 0) {
      s.add(pick_s({"until you see", "until you reach", "until you find", "until you hit", "till you see", "for"}));
      a["stop_condition"] = {{"condition_type", "ADJACENT_TO_BLOCK_TYPE"}, {"block_type", block_span(s)}};
    } else if (r == 1) {
      time_condition(s, a);
    } else if (r == 2 && removal) {
      *removal = run_count(s);
    }
  }
  void time_condition(Sentence& s, json& a) {
    s.add("for");
    json n = s.add(small_number());
    json unit = s.add(pick_s({"seconds", "minutes", "second", "minute", "hours", "secs"}));
    a["stop_condition"] = {{"condition_type", "TIME"},
                           {"condition", {{"comparator", {{"comparison_type", "GREATER_THAN"},
                                                          {"input_left", {{"value_extractor", "NULL"}}},
                                                          {"input_right", {{"value_extractor", n}}},
                                                          {"comparison_measure", unit}}}}}};
  }
  json run_count(Sentence& s) {
    json n = s.add(chance(20) ? pick_s({"twice", "thrice"}) : small_number());
    if (s.tokens.back() != "twice" && s.tokens.back() != "thrice") s.add("times");
    return {{"condition_type", "COMPARATOR"},
            {"condition", {{"comparison_type", "EQUAL"},
                           {"input_left", {{"filters", {{"output", {{"attribute", "RUN_COUNT"}}}, {"special", fixed("THIS")}}}}},
                           {"input_right", {{"value", n}}}}}};
  }
  json act_dance(Sentence& s, json* removal) {
    int r = static_cast<int>(below(10));
    json a = {{"action_type", "DANCE"}};
    if (r < 2) {  // "move around the X clockwise"
      s.add(pick_s({"move around", "go around", "walk around", "circle around", "run around", "circle", "orbit"}));
      json ref = reference(s, RefOpts{true, false, false, true, true, false, false, 0, ""});
      std::string dir = chance(50) ? "CLOCKWISE" : "ANTICLOCKWISE";
      if (chance(80))
        s.add(dir == "CLOCKWISE" ? pick_s({"clockwise", "clockwise", "in a clockwise direction"})
                                 : pick_s({"anticlockwise", "counterclockwise", "counter clockwise", "anti clockwise"}));
      a["location"] = {{"reference_object", ref}, {"relative_direction", dir}};
      a["dance_pattern"] = "MOVE_AROUND";
    } else {
      if (chance(25)) {
        s.add(pick_s({"do a dance", "show me a dance", "dance for me", "do a little dance", "perform a dance",
                      "do your dance", "bust a move"}));
        // the dance name is the word "dance" (or "move")
        int last = static_cast<int>(s.tokens.size()) - 1;
        int at = last;
        for (int i = last; i >= 0; --i)
          if (s.tokens[i] == "dance" || s.tokens[i] == "move") { at = i; break; }
        a["dance_type"] = {{"filters", {{"triples", json::array({triple("has_name", json::array({s.index, json::array({at, at})}))})}}}};
        if (s.tokens.back() == "me" && s.tokens.size() >= 3 && s.tokens[s.tokens.size() - 3] == "dance") {}
      } else {
        a["dance_type"] = {{"filters", {{"triples", json::array({triple("has_name", s.add(pick(kDances)))})}}}};
      }
      if (chance(35)) {
        s.add("around");
        json ref = reference(s, RefOpts{true, false, false, true, true, false, false, 0, ""});
        std::string dir = chance(50) ? "CLOCKWISE" : "ANTICLOCKWISE";
        // without a direction word droidlet picks one at random; so does this generator
        if (chance(75))
          s.add(dir == "CLOCKWISE" ? pick_s({"clockwise", "clockwise", "in a clockwise direction"})
                                   : pick_s({"anticlockwise", "counterclockwise", "counter clockwise", "anti clockwise"}));
        a["location"] = {{"reference_object", ref}, {"relative_direction", dir}};
      } else if (chance(10)) {
        std::string dir = chance(50) ? "CLOCKWISE" : "ANTICLOCKWISE";
        s.add(dir == "CLOCKWISE" ? "clockwise" : pick_s({"anticlockwise", "counterclockwise"}));
        a["location"] = {{"relative_direction", dir}, {"reference_object", special("AGENT")}};
      }
    }
    int c = static_cast<int>(below(10));
    if (c < 3 && removal) *removal = run_count(s);
    else if (c == 3) {
      s.add(pick_s({"forever", "non stop", "nonstop", "without stopping", "until i say stop", "continuously"}));
      a["stop_condition"] = {{"condition_type", "NEVER"}};
    } else if (c == 4) {
      time_condition(s, a);
    }
    return a;
  }
  json act_turn(Sentence& s) {
    int r = static_cast<int>(below(10));
    json a = {{"action_type", "DANCE"}};
    if (r < 4) {
      s.add(pick_s({"turn", "rotate", "spin", "turn yourself", "pivot", "turn your body"}));
      bool left = chance(50);
      s.add(left ? pick_s({"left", "to the left", "to your left", "anticlockwise", "counterclockwise"})
                 : pick_s({"right", "to the right", "to your right", "clockwise"}));
      std::string angle = "90";
      if (chance(50)) {
        angle = pick(Strings{"45", "90", "135", "180", "360"});
        s.add(angle + " " + pick_s({"degrees", "degrees", "deg"}));
      }
      a["dance_type"] = {{"body_turn", {{"relative_yaw", fixed(left ? angle : "-" + angle)}}}};
      return a;
    }
    if (r == 4) {
      s.add(pick_s({"turn around", "spin around", "face the other way", "do a 180", "turn back"}));
      a["dance_type"] = {{"body_turn", {{"relative_yaw", fixed("180")}}}};
      return a;
    }
    if (r == 5) {
      bool up = chance(50);
      s.add(up ? pick_s({"look up", "look upwards", "tilt your head up", "look at the sky"})
               : pick_s({"look down", "look downwards", "tilt your head down", "look at the ground"}));
      a["dance_type"] = {{"look_turn", {{"relative_pitch", fixed(up ? "90" : "-90")}}}};
      return a;
    }
    std::string kind = chance(50) ? "look_turn" : "point";
    s.add(kind == "look_turn" ? pick_s({"look at", "look toward", "look towards", "face", "turn to", "turn towards",
                                        "stare at", "watch", "turn and look at", "turn your head to"})
                              : pick_s({"point at", "point to", "point towards", "point toward", "show me", "gesture at",
                                        "point your arm at"}));
    json loc;
    int t = static_cast<int>(below(10));
    if (t == 0) { s.add("me"); loc = {{"reference_object", special("SPEAKER")}}; }
    else if (t == 1) { s.add(pick_s({"where i am looking", "where i am pointing", "where i 'm looking"})); loc = {{"reference_object", special("SPEAKER_LOOK")}}; }
    else if (t == 2) { s.add(pick_s({"that", "this", "it", "there"})); loc = s.tokens.back() == "there" ? json{{"contains_coreference", "yes"}} : json{{"reference_object", {{"filters", {{"contains_coreference", "yes"}}}}}}; }
    else if (t == 3) { if (chance(50)) s.add(pick_s({"location", "loc"})); loc = {{"reference_object", {{"special_reference", {{"coordinates_span", s.add(coords())}}}}}}; }
    else { RefOpts o; o.things = true; o.quantity = false; loc = {{"reference_object", reference(s, o)}}; }
    a["dance_type"] = {{kind, {{"location", loc}}}};
    return a;
  }
  json act_get(Sentence& s) {
    int r = static_cast<int>(below(10));
    RefOpts o;
    o.things = true;
    o.mobs = false;
    o.quantity = chance(30);
    json a = {{"action_type", "GET"}};
    if (r < 4) {  // bring me X / give me X
      s.add(pick_s({"bring me", "give me", "fetch me", "get me", "go get me", "hand me", "pass me", "grab me", "bring"}));
      if (s.tokens.back() == "bring") { a["reference_object"] = reference(s, o); s.add(pick_s({"to me", "here", "over here"}));
        a["receiver"] = s.tokens.back() == "me" ? json{{"reference_object", special("SPEAKER")}} : json{{"location", {{"contains_coreference", "yes"}}}};
        return a; }
      a["reference_object"] = reference(s, o);
      a["receiver"] = {{"reference_object", special("SPEAKER")}};
      return a;
    }
    if (r < 7) {  // bring X to Y
      s.add(pick_s({"bring", "take", "give", "carry", "deliver", "hand"}));
      a["reference_object"] = reference(s, o);
      s.add("to");
      int t = static_cast<int>(below(4));
      if (t == 0) { s.add("me"); a["receiver"] = {{"reference_object", special("SPEAKER")}}; }
      else if (t == 1) { a["receiver"] = {{"reference_object", {{"filters", {{"triples", json::array({triple("has_name", s.add(pick(kPeople)))})}}}}}}; }
      else { RefOpts w; w.things = true; w.quantity = false; w.location = false;
        if (chance(50)) a["receiver"] = {{"reference_object", reference(s, w)}};
        else { s.tokens.pop_back(); a["receiver"] = {{"location", location_rel(s, w, true)}}; } }
      return a;
    }
    if (auto v = wn_verb("GET", 20); !v.empty()) s.add(v);
    else s.add(pick_s({"get", "fetch", "grab", "pick up", "take", "collect", "retrieve", "go get", "go and get", "pick"}));
    a["reference_object"] = reference(s, o);
    if (s.tokens.back() != "up" && chance(10)) s.add("up");
    return a;
  }
  json act_drop(Sentence& s) {
    s.add(pick_s({"drop", "put down", "release", "let go of", "set down", "place down"}));
    json a = {{"action_type", "DROP"}};
    if (chance(70)) { RefOpts o; o.things = true; o.quantity = false; o.location = false; a["reference_object"] = reference(s, o); }
    if (chance(30)) a["location"] = location(s, false);
    return a;
  }
  json act_scout(Sentence& s) {
    s.add(pick_s({"look for", "search for", "scout for", "explore and find", "hunt for", "seek", "go look for",
                  "try to find", "search the area for", "explore to find", "scout the area for"}));
    RefOpts o;
    o.things = true;
    o.location = false;
    return {{"action_type", "SCOUT"}, {"reference_object", reference(s, o)}};
  }
  json act_other(Sentence& s) {
    s.add(pick_s({"paint", "kick", "push", "pull", "throw", "open", "close", "clean", "wash", "color", "decorate",
                  "rotate", "flip", "lift", "shake", "climb", "ride", "feed", "pet", "hug", "tickle", "light up"}));
    RefOpts o;
    o.things = true;
    json a = {{"action_type", "OTHERACTION"}, {"reference_object", reference(s, o)}};
    if (chance(25)) a["location"] = location(s, false);
    return a;
  }
  json act_control(Sentence& s, const std::string& type) {
    static const Strings kGerunds = {"building", "digging", "moving", "dancing", "walking", "destroying", "filling",
                                     "copying", "spawning", "tagging", "labeling", "making copies", "constructing",
                                     "mining", "following", "jumping", "flying", "making", "creating", "exploring",
                                     "excavating", "completing", "destructing", "filling holes", "building houses",
                                     "making towers", "digging holes", "breaking things", "wandering", "searching",
                                     "fetching", "spinning", "running", "demolishing", "covering holes"};
    static const Strings kVerbs = {"build", "dig", "move", "dance", "destroy", "fill", "copy", "spawn", "tag", "mine",
                                   "follow", "walk", "label", "make", "break", "create", "fetch", "jump"};
    static const Strings kPast = {"built", "dug", "made", "destroyed", "tagged", "filled", "copied", "spawned",
                                  "labeled", "created", "broke", "did"};
    json a = {{"action_type", type}};
    auto whole = [&] {  // droidlet marks "forget ..." commands by their whole sentence
      a["target_action_type"] = json::array({s.index, json::array({0, static_cast<int>(s.tokens.size()) - 1})});
      suppress_tail_ = true;
    };
    int r = static_cast<int>(below(10));
    if (type == "STOP") {
      if (r < 3) {
        s.add(pick_s({"stop", "halt", "freeze", "stop it", "stop that", "stop now", "quit it", "cut it out",
                      "stop what you are doing", "stop everything", "enough", "wait", "hold on", "pause", "stop task",
                      "do n't do that", "stop the task", "stop doing that", "cancel that", "abort", "stay still"}));
        return a;
      }
      if (r < 7) {
        s.add(pick_s({"stop", "quit", "stop", "cease", "pause", "stay", "halt", "end", "stop", "give up"}));
        a["target_action_type"] = s.add(pick(kGerunds));
        return a;
      }
      if (r < 9) {
        s.add(pick_s({"do n't", "do not", "never", "do n't", "stop"}));
        if (s.tokens.back() == "stop" || chance(30)) {
          a["target_action_type"] = s.add(pick_s({"the ", "that ", "this ", "your "}) + pick(kVerbs) +
                                          pick_s({" action", " task", " job", " command"}));
          return a;
        }
        a["target_action_type"] = s.add(pick_s({"do any ", "do the ", "", "", ""}) + pick(kVerbs) +
                                        pick_s({" anything", " any more", "", "", " anymore", " any more copies", " stuff"}));
        return a;
      }
      s.add(pick_s({"stop", "quit", "please stop", "stop"}));
      a["target_action_type"] = s.add(pick(kGerunds));
      s.add(pick_s({"now", "right now", "immediately", "at once"}));
      return a;
    }
    if (type == "RESUME") {
      if (r < 4) {
        s.add(pick_s({"resume", "continue", "keep going", "carry on", "go on", "keep doing that", "keep going on",
                      "go back to what you were doing", "go back to doing what you were doing",
                      "continue what you were doing", "resume your task", "start again", "unpause", "keep at it",
                      "pick up where you left off", "you can continue", "proceed", "resume the task"}));
        return a;
      }
      s.add(pick_s({"resume", "continue", "keep", "go back to", "carry on", "start", "restart", "continue with",
                    "keep on", "get back to", "return to"}));
      a["target_action_type"] = s.add(pick(kGerunds));
      return a;
    }
    if (r < 3) {
      s.add(pick_s({"undo", "undo that", "revert that", "undo the last action", "undo last action", "take that back",
                    "reverse that", "undo what you just did", "revert", "go back", "undo it", "undo your last move",
                    "revert the last change", "undo the last thing you did"}));
      return a;
    }
    if (r == 3) {
      s.add(pick_s({"forget", "forget", "ignore", "never mind"}));
      s.add(pick_s({"that tag", "i tagged that", "that label", "what i said", "the last tag", "i labeled that",
                    "that name", "what i told you"}));
      whole();
      return a;
    }
    s.add(pick_s({"undo", "revert", "reverse", "undo", "take back", "revert", "roll back"}));
    int t = static_cast<int>(below(4));
    if (t == 0) a["target_action_type"] = s.add("what you " + pick(kPast));
    else if (t == 1) a["target_action_type"] = s.add(pick_s({"the ", "", "the last "}) + pick(kGerunds) + pick_s({"", "", " the hole", " the house"}));
    else if (t == 2) a["target_action_type"] = s.add(pick_s({"the ", "the "}) + pick(Strings{"hole", "house", "tower", "construction", "copy", "wall", "tunnel", "tag", "label"}));
    else a["target_action_type"] = s.add(pick_s({"the ", "the last ", "that ", "your "}) + pick(kVerbs) + pick_s({" action", "", " task", " command"}));
    return a;
  }

  json action(Sentence& s, const std::string& kind, json* removal) {
    if (kind == "build") return act_build(s);
    if (kind == "copy") return act_copy(s);
    if (kind == "destroy") return act_destroy(s);
    if (kind == "dig") return act_dig(s);
    if (kind == "fill") return act_fill(s);
    if (kind == "spawn") return act_spawn(s);
    if (kind == "freebuild") return act_freebuild(s);
    if (kind == "move") return act_move(s, removal);
    if (kind == "dance") return act_dance(s, removal);
    if (kind == "turn") return act_turn(s);
    if (kind == "get") return act_get(s);
    if (kind == "drop") return act_drop(s);
    if (kind == "scout") return act_scout(s);
    if (kind == "otheraction") return act_other(s);
    if (kind == "stop") return act_control(s, "STOP");
    if (kind == "resume") return act_control(s, "RESUME");
    return act_control(s, "UNDO");
  }

  json command(Sentence& s, const std::string& kind) {
    opening(s);
    json removal;
    json a = action(s, kind, &removal);
    if (!suppress_tail_) closing(s);
    json lf = {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", json::array({a})}};
    if (!removal.is_null()) lf["remove_condition"] = removal;
    return lf;
  }

  json composite(Sentence& s) {
    static const Strings kParts = {"build", "destroy", "dig", "fill", "spawn", "move", "move", "dance", "get", "copy",
                                   "freebuild", "stop", "resume", "turn", "scout", "undo"};
    opening(s);
    json seq = json::array();
    int n = chance(15) ? 3 : 2;
    for (int i = 0; i < n; ++i) {
      if (i > 0) {
        s.add(pick_s({"and then", "then", "and", "and then", "after that", ", then", "and after that", "and also",
                      ", and then", "next"}));
        if (chance(30)) s.add(pick(kPolite));
      }
      json removal;
      json a = action(s, pick(kParts), &removal);
      if (suppress_tail_) a.erase("target_action_type");  // "forget ..." only reads as one whole command
      suppress_tail_ = false;
      if (!removal.is_null()) a["remove_condition"] = removal;  // in a sequence the count stays on its action
      seq.push_back(a);
    }
    closing(s);
    return {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", seq}};
  }

  // ---- questions --------------------------------------------------------------------------
  static json task_question(const json& triples, const std::string& attribute) {
    json info = {{"reference_object", {{"attribute", attribute}}}};
    json output = {{"attribute", {{"task_info", info}}}};
    json f = {{"memory_type", "TASKS"}, {"triples", triples}, {"output", output}};
    return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
  }
  json get_memory(Sentence& s) {
    RefOpts o;
    o.quantity = false;
    o.loc_pct = 40;
    o.generic_pct = 35;
    o.things = chance(30);
    int r = static_cast<int>(below(24));
    auto mem = [](json f) { f["memory_type"] = "REFERENCE_OBJECT"; return f; };
    if (r < 4) {  // "is the X [loc] ADJ", "is that a NAME"
      s.add("is");
      RefOpts q = o;
      q.loc_pct = 50;
      q.generic = true;
      json f = ref_filters(s, q);
      int w = static_cast<int>(below(3));
      if (w == 2) s.add(pick_s({"a", "a", "an", "one of the"}));
      json t = w == 0 ? triple("has_colour", s.add(colour()))
                      : w == 1 ? triple("has_size", size_span(s)) : triple("has_name", s.add(pick(kSchematics)));
      f["triples"].push_back(t);
      f["output"] = "MEMORY";
      if (chance(15)) s.add("?");
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", mem(f)}};
    }
    if (r < 7) {  // colour
      s.add(pick_s({"what color is", "what colour is", "what is the colour of", "what is the color of",
                    "what color do you think is", "what colour do you think is", "tell me the colour of",
                    "which colour is", "what color are"}));
      json f = ref_filters(s, o);
      f["output"] = {{"attribute", "COLOUR"}};
      if (chance(15)) s.add("?");
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", chance(80) ? mem(f) : f}};
    }
    if (r < 9) {  // size
      s.add(pick_s({"what size is", "what size do you think is", "what is the size of", "how big is", "how large is"}));
      json f = ref_filters(s, o);
      f["output"] = {{"attribute", "SIZE"}};
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", chance(80) ? mem(f) : f}};
    }
    if (r < 12) {  // name
      s.add(pick_s({"what is", "what do you think is", "what is the name of", "what 's", "what do you call",
                    "what is that", "what is this", "name", "tell me what is"}));
      json f;
      std::string last = s.tokens.back();
      if (last == "that" || last == "this") {
        f = {{"contains_coreference", "yes"}};
        if (chance(40)) {
          json t = s.add(pick_s({"thing", "object", "structure", "shape"}));
          (void)t;
        }
      } else if (chance(30)) {
        f = json::object();
        const Dir& d = pick(kDirs);
        s.add(d.words);
        f["selector"]["location"] = {{"relative_direction", d.value}, {"reference_object", location_anchor(s, o, true)}};
      } else {
        f = ref_filters(s, o);
      }
      f["output"] = {{"attribute", "NAME"}};
      // droidlet's templates always name the memory type; its hand-written tests do not for "the name of"
      bool named = s.tokens.size() >= 4 && s.tokens[3] == "of" && s.tokens[2] == "name";
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", named ? f : mem(f)}};
    }
    if (r < 14) {  // count
      s.add(pick_s({"how many", "how many", "count the", "tell me how many"}));
      json triples = json::array();
      if (chance(25)) triples.push_back(triple("has_size", size_span(s)));
      if (chance(35)) triples.push_back(triple("has_colour", s.add(colour())));
      if (!triples.empty() && chance(40)) s.add(pick_s({"things", "objects", "structures", "blocks"}));
      else {
        int k = static_cast<int>(below(3));
        std::string n = k == 0 ? pick(kMobs).second : plural(k == 1 ? pick(kSchematics) : pick(kThings));
        triples.push_back(triple("has_name", s.add(n)));
      }
      s.add(pick_s({"are there", "do you see", "are there", "can you see", "are around", "are here", "exist", "", "do we have"}));
      json f = {{"triples", triples}, {"output", "COUNT"}};
      if (chance(40)) f["memory_type"] = "REFERENCE_OBJECT";
      if (chance(25)) s.add("?");
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
    }
    if (r < 16) {  // where
      s.add(pick_s({"where is", "where are", "where 's", "have you seen", "do you know where", "show me", "show me to",
                    "where did you put", "where can i find", "where 'd you put"}));
      std::string lead = s.tokens.back();
      json f = ref_filters(s, RefOpts{false, false, false, true, true, true, false, 0, ""});
      if (lead == "where" ) s.add("is");
      f["output"] = {{"attribute", "LOCATION"}};
      if (chance(20)) s.add("?");
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
    }
    if (r == 16) {
      bool me = chance(50);
      s.add(me ? pick_s({"where am i", "where am i standing", "what is my location", "where am i now"})
               : pick_s({"where are you", "where are you now", "what is your location", "where are you standing"}));
      return {{"dialogue_type", "GET_MEMORY"},
              {"filters", {{"output", {{"attribute", "LOCATION"}}}, {"memory_type", "REFERENCE_OBJECT"},
                           {"triples", json::array({{{"pred_text", "has_tag"}, {"obj_text", fixed(me ? "SPEAKER" : "SELF")}}})}}}};
    }
    if (r == 17) {  // tasks
      static const std::vector<std::pair<const char*, const char*>> kDoing = {
          {"building", "BUILD"}, {"digging", "DIG"}, {"destroying", "DESTROY"}, {"filling", "FILL"}, {"making", "BUILD"},
          {"spawning", "SPAWN"}, {"looking for", "SCOUT"}, {"getting", "GET"}, {"dancing", "DANCE"}};
      json triples = json::array({{{"pred_text", "has_tag"}, {"obj_text", fixed("CURRENTLY_RUNNING")}}});
      int t = static_cast<int>(below(4));
      if (t == 0) {
        s.add(pick_s({"what are you doing", "what are you up to", "what are you doing now", "what are you working on",
                      "what is your current task", "what task are you doing"}));
        return {{"dialogue_type", "GET_MEMORY"}, {"filters", {{"memory_type", "TASKS"}, {"triples", triples}, {"output", {{"attribute", "NAME"}}}}}};
      }
      if (t == 1) {
        s.add(pick_s({"where are you going", "where are you headed", "where are you walking to", "where are you moving to"}));
        triples.push_back({{"pred_text", "has_name"}, {"obj_text", fixed("MOVE")}});
        return task_question(triples, "LOCATION");
      }
      const auto& d = pick(kDoing);
      s.add(std::string("what are you ") + d.first);
      if (chance(30)) s.add("now");
      triples.push_back({{"pred_text", "has_name"}, {"obj_text", fixed(d.second)}});
      return task_question(triples, "NAME");
    }
    if (r == 18) {  // "is there anything yellow"
      s.add(pick_s({"is there anything", "is there something", "do you see anything", "can you see anything", "are there any things"}));
      json t = chance(50) ? triple("has_colour", s.add(colour())) : triple("has_size", size_span(s));
      if (chance(20)) s.add(pick_s({"here", "around", "nearby"}));
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", {{"output", "MEMORY"}, {"triples", json::array({t})}}}};
    }
    if (r == 19) {  // height / width
      bool tall = chance(50);
      s.add(tall ? pick_s({"how tall is", "how high is", "what is the height of"}) : pick_s({"how wide is", "what is the width of"}));
      json f = ref_filters(s, o);
      f["output"] = {{"attribute", tall ? "HEIGHT" : "WIDTH"}};
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
    }
    if (r == 20) {  // nearest / farthest
      bool near = chance(70);
      s.add(pick_s({"what is the name of the", "what is the", "which is the"}));
      std::string head = pick_s({"thing", "object", "structure"});
      s.add(head);
      bool to_me = chance(50);
      s.add(near ? pick_s({"closest to", "nearest to", "nearest", "closest"}) : pick_s({"farthest from", "furthest from"}));
      std::string last = s.tokens.back();
      if (last == "to" || last == "from") s.add(to_me ? "me" : "you");
      else to_me = false;
      json argval = {{"ordinal", fixed("FIRST")}, {"polarity", near ? "MIN" : "MAX"},
                     {"quantity", {{"attribute", {{"linear_extent", {{"source", {{"reference_object", special(to_me ? "SPEAKER" : "AGENT")}}}}}}}}}};
      return {{"dialogue_type", "GET_MEMORY"},
              {"filters", {{"output", {{"attribute", "NAME"}}}, {"selector", {{"return_quantity", {{"argval", argval}}}}}}}};
    }
    if (r == 21) {  // "how many blocks are in the X"
      s.add(pick_s({"how many blocks are in", "how many blocks does", "how many blocks make up", "count the blocks in"}));
      bool does = s.tokens.back() == "does";
      json f = ref_filters(s, o);
      if (does) s.add("have");
      f["output"] = {{"attribute", {{"num_blocks", {{"block_filters", json::object()}}}}}};
      f["memory_type"] = "REFERENCE_OBJECT";
      return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
    }
    // "what is it where i am pointing", "what do you see"
    s.add(pick_s({"what is where i am looking", "what am i looking at", "what is there where i am looking",
                  "what is in front of me", "what do you see"}));
    std::string last = s.tokens.back();
    json f = {{"memory_type", "REFERENCE_OBJECT"}, {"output", {{"attribute", "NAME"}}}};
    if (last == "me") f["selector"]["location"] = {{"relative_direction", "FRONT"}, {"reference_object", special("SPEAKER")}};
    else if (last == "see") f["selector"]["location"] = {{"reference_object", special("AGENT")}, {"relative_direction", "NEAR"}};
    else f["selector"]["location"] = {{"reference_object", special("SPEAKER_LOOK")}};
    return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
  }

  // The value a tag statement writes: size, colour or a free tag (with the predicate that fits).
  json tag_value(Sentence& s, bool allow_phrase) {
    int r = static_cast<int>(below(10));
    if (r < 3) return triple("has_size", size_span(s));
    if (r < 6) return triple("has_colour", s.add(colour()));
    if (allow_phrase && r == 6) {  // "a crooked tower" as one tag
      s.add(pick_s({"a", "a", "an", "one"}));
      int first = static_cast<int>(s.tokens.size());
      if (chance(40)) size_span(s);
      else if (chance(70)) s.add(pick(kTags));
      s.add(chance(30) ? pick(kMobs).first : pick(kSchematics));
      return triple("has_tag", json::array({s.index, json::array({first, static_cast<int>(s.tokens.size()) - 1})}));
    }
    return triple("has_tag", s.add(pick(kTags)));
  }

  json put_memory(Sentence& s) {
    int r = static_cast<int>(below(10));
    if (r < 2) {
      bool good = chance(60);
      s.add(good ? pick_s({"good job", "well done", "great job", "nice work", "good work", "awesome", "perfect",
                           "that is right", "that 's correct", "excellent", "good bot", "you did great", "great",
                           "nice", "that was perfect", "exactly right", "bravo", "nicely done", "you are doing great"})
                 : pick_s({"bad job", "wrong", "that is wrong", "that 's not right", "that was completely wrong",
                           "not what i wanted", "terrible", "bad bot", "no that is wrong", "you did it wrong",
                           "that was bad", "incorrect", "awful", "that is not correct", "you messed up"}));
      json lf = {{"dialogue_type", "PUT_MEMORY"},
                 {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", good ? "POSITIVE" : "NEGATIVE"}}}}}};
      if (chance(50)) lf["filters"] = json::object();
      return lf;
    }
    json f;
    json value;
    if (r < 5) {  // "that is shiny", "this big cube is red"
      RefOpts o;
      o.quantity = false;
      if (chance(40)) {
        s.add(pick_s({"that", "this", "it", "that one", "this one"}));
        f = {{"contains_coreference", "yes"}};
      } else {
        s.add(pick_s({"that", "this"}));
        f = {{"contains_coreference", "yes"}};
        json triples = json::array();
        if (chance(30)) triples.push_back(triple("has_size", size_span(s)));
        if (chance(30)) triples.push_back(triple("has_colour", s.add(colour())));
        if (!triples.empty() && chance(50)) s.add(pick_s({"thing", "object", "structure", "shape"}));
        else triples.push_back(triple("has_name", s.add(ref_name(o))));
        f["triples"] = triples;
      }
      s.add(pick_s({"is", "looks", "is", "seems", "is really", "looks like"}));
      bool phrase = s.tokens.back() == "is" || s.tokens.back() == "like";
      value = tag_value(s, phrase);
    } else if (r < 7) {  // "the X [loc] is Y"
      RefOpts o;
      o.quantity = false;
      o.coref = false;
      o.loc_pct = 45;
      o.generic_pct = 35;
      f = ref_filters(s, o);
      s.add(pick_s({"is", "is", "looks", "seems"}));
      value = tag_value(s, s.tokens.back() == "is");
    } else {  // "tag X as Y", "name X with Y"
      s.add(pick_s({"tag", "label", "name", "call", "mark", "tag", "label"}));
      RefOpts o;
      o.loc_pct = 45;
      o.generic_pct = 35;
      f = ref_filters(s, o);
      s.add(pick_s({"as", "with", "as", "as being"}));
      value = tag_value(s, false);
    }
    if (chance(10)) s.add(pick_s({"now", "please", "ok"}));
    return {{"dialogue_type", "PUT_MEMORY"},
            {"filters", f},
            {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({value})}}}}}};
  }

  // Everyday talk that asks nothing of the agent: canned lines and composed ones.
  void chit_chat(Sentence& s) {
    int r = static_cast<int>(below(10));
    if (r < 3) { s.add(pick(kChat)); return; }
    if (chance(35)) s.add(pick(kTalkFillers));
    if (r < 7) {
      s.add(pick(kTalkSubjects));
      s.add(pick(kTalkPredicates));
      if (chance(20)) s.add(pick_s({"and", "but", "because", "so"}) + std::string(" ") + pick(kTalkSubjects) + " " + pick(kTalkPredicates));
    } else if (r < 9) {
      s.add(pick(kTalkQuestions));
    } else {
      s.add(pick(kTalkFillers));
    }
    if (chance(25)) s.add(chance(50) ? pick(kTalkNames) : pick(kTalkFillers));
  }

  json capabilities(Sentence& s) {
    if (chance(30)) s.add(pick_s({"hey ,", "so", "tell me ,", "ok ,", "hi ,", "robot ,", "bot ,", "um ,", "well ,"}));
    int r = static_cast<int>(below(10));
    if (r < 5) {
      s.add(pick_s({"what can you do", "what are your capabilities", "what do you know how to do", "help",
                    "what actions can you do", "what are you able to do", "what commands do you understand",
                    "list your skills", "what can i ask you to do", "how can you help me"}));
      return {{"dialogue_type", "GET_CAPABILITIES"}, {"action_type", "ANY"}};
    }
    if (r < 7) {
      s.add(pick_s({"what can you build", "what things can you make", "what can you construct", "what shapes can you build"}));
      return {{"dialogue_type", "GET_CAPABILITIES"}, {"action_type", "BUILD"}};
    }
    s.add(pick_s({"can you", "are you able to", "do you know how to", "can you please"}));
    s.add(pick_s({"topple", "juggle", "sing", "cook", "paint", "swim", "drive", "read", "write", "play chess with me",
                  "knit", "fold", "melt", "tickle", "bake", "tip over", "polish", "squash", "water", "iron", "sew",
                  "wash", "hammer", "sculpt", "feed", "dye", "shrink", "inflate", "unlock", "repair"}));
    if (chance(60)) { RefOpts o; o.things = true; o.coref = false; o.quantity = false; o.location = false; ref_filters(s, o); }
    return {{"dialogue_type", "GET_CAPABILITIES"}, {"action_type", "UNKNOWN"}};
  }

  // ---- two-turn dialogues -----------------------------------------------------------------
  // The first turn is a whole command or question, the second adds or corrects one part (a
  // location, a material, which object); the logical form is the merged one with
  // `replace: true`, spans pointing into both turns (sentence 1 = the first turn).

  // "the very little brown ones", "the one behind the cow": a clarifying reference.
  json clarify_ref(Sentence& now, bool want_location) {
    now.add(pick_s({"the", "the", "i mean the", "no , the", "sorry , the"}));
    RefOpts o;
    json triples = json::array();
    if (chance(35)) triples.push_back(triple("has_size", size_span(now)));
    if (chance(40)) triples.push_back(triple("has_colour", now.add(colour())));
    if (chance(40)) triples.push_back(triple("has_name", now.add(ref_name(o))));
    else now.add(pick_s({"one", "ones", "thing", "object", "structure", "shape"}));
    json f = json::object();
    if (!triples.empty()) f["triples"] = triples;
    if (want_location || triples.empty() || chance(40)) {
      if (chance(15)) now.add(pick_s({"that is", "which is"}));
      RefOpts inner;
      inner.depth = 1;
      f["selector"]["location"] = selector_location(now, inner);
    }
    return f;
  }
  // The first turn's filters completed by the second's: triples joined, the new location wins,
  // the coreference is resolved by the clarification.
  static json merge_filters(json old, const json& add) {
    old.erase("contains_coreference");
    if (add.contains("triples")) {
      json t = old.value("triples", json::array());
      std::set<std::string> preds;
      for (const auto& x : add["triples"]) preds.insert(x["pred_text"].get<std::string>());
      json kept = json::array();
      for (const auto& x : t)
        if (!preds.count(x["pred_text"].get<std::string>())) kept.push_back(x);
      for (const auto& x : add["triples"]) kept.push_back(x);
      old["triples"] = kept;
    }
    if (add.contains("selector") && add["selector"].contains("location")) old["selector"]["location"] = add["selector"]["location"];
    if (old.contains("triples") && old["triples"].empty()) old.erase("triples");
    return old;
  }

  GeneratedExample multi_turn() {
    Sentence first, now;
    first.index = 1;
    now.index = 0;
    json lf;
    int r = static_cast<int>(below(12));
    auto tail = [&] { if (chance(25)) now.add(pick_s({"please", "thanks", "instead", "then"})); };
    auto command = [&](json a) {
      a["replace"] = true;
      return json{{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", json::array({a})}};
    };
    if (r == 0) {  // move somewhere else
      first.add(pick(kPolite));
      json a = act_move(first, nullptr);
      if (chance(25)) now.add(pick_s({"no ,", "i mean", "actually", "sorry ,", "go", "move"}));
      a["location"] = location_rel(now, RefOpts{}, true);
      a.erase("stop_condition");
      tail();
      lf = command(a);
    } else if (r == 1) {  // dance in a direction
      first.add(pick(kPolite));
      std::string d = pick(kDances);
      json name = first.add(d);
      now.add(pick(kPolite));
      now.add(chance(60) ? d : "do it");
      std::string dir = chance(50) ? "CLOCKWISE" : "ANTICLOCKWISE";
      now.add(dir == "CLOCKWISE" ? "clockwise" : pick_s({"anticlockwise", "counterclockwise"}));
      json a = {{"action_type", "DANCE"},
                {"dance_type", {{"filters", {{"triples", json::array({triple("has_name", name)})}}}}},
                {"location", {{"relative_direction", dir}, {"reference_object", special("AGENT")}}}};
      lf = command(a);
    } else if (r <= 4) {  // build / dig / copy / freebuild: a location in the second turn
      first.add(pick(kPolite));
      json a = r == 2 ? act_build(first, false) : r == 3 ? act_dig(first) : chance(50) ? act_copy(first) : act_freebuild(first);
      a.erase("stop_condition");
      if (chance(40)) now.add(pick_s({"put it", "build it", "make it", "do it", "copy", "reproduce", "replicate",
                                      "dig", "place it", "no ,"}));
      a["location"] = location(now, false);
      tail();
      lf = command(a);
    } else if (r == 5) {  // build / fill: a material in the second turn
      first.add(pick(kPolite));
      bool fill = chance(50);
      json a = fill ? act_fill(first) : act_build(first, false);
      now.add(pick_s({"use", "using", "with", "make it with", "fill using", "fill with", "make using", "out of",
                      "use some", "try"}));
      json block = block_span(now);
      if (fill) {
        a["schematic"] = {{"filters", {{"triples", json::array({triple("has_block_type", block)})}}}};
      } else {
        json t = json::array();
        for (const auto& x : a["schematic"]["filters"]["triples"])
          if (x["pred_text"] != "has_block_type") t.push_back(x);
        t.push_back(triple("has_block_type", block));
        a["schematic"]["filters"]["triples"] = t;
      }
      tail();
      lf = command(a);
    } else if (r <= 8) {  // destroy / fill / freebuild / copy: which object
      first.add(pick(kPolite));
      int k = static_cast<int>(below(4));
      json a = k == 0 ? act_destroy(first) : k == 1 ? act_fill(first) : k == 2 ? act_freebuild(first) : act_copy(first);
      if (!a.contains("reference_object")) a = act_destroy(first);
      if (!a.contains("reference_object") || !a["reference_object"].contains("filters")) {
        first.add("that");
        a["reference_object"] = {{"filters", {{"contains_coreference", "yes"}}}};
      }
      json add = clarify_ref(now, k == 1);
      a["reference_object"]["filters"] = merge_filters(a["reference_object"]["filters"], add);
      tail();
      lf = command(a);
    } else if (r <= 10) {  // a question about "that", then which one
      bool attr = chance(40);
      json f = {{"memory_type", "REFERENCE_OBJECT"}};
      if (attr) {
        bool colour = chance(50);
        first.add(colour ? pick_s({"what color is", "what colour is", "what color do you think is", "what is the colour of"})
                         : pick_s({"what size is", "what size do you think is", "what is the size of"}));
        first.add(pick_s({"that", "this", "it", "that thing", "this one"}));
        f["output"] = {{"attribute", colour ? "COLOUR" : "SIZE"}};
      } else {
        first.add("is");
        first.add(pick_s({"that", "this", "it", "that thing", "this shape", "that object"}));
        int w = static_cast<int>(below(3));
        if (w == 2) first.add(pick_s({"a", "an"}));
        json t = w == 0 ? triple("has_colour", first.add(colour()))
                        : w == 1 ? triple("has_size", size_span(first)) : triple("has_name", first.add(pick(kSchematics)));
        f["triples"] = json::array({t});
        f["output"] = "MEMORY";
      }
      json add = clarify_ref(now, true);
      f = merge_filters(f, add);
      lf = {{"dialogue_type", "GET_MEMORY"}, {"filters", f}, {"replace", true}};
    } else {  // tag "it", then which one
      first.add(pick_s({"it is", "that is", "this is", "it looks", "that looks", "this looks"}));
      json value = tag_value(first, first.tokens.back() == "is");
      json f = clarify_ref(now, false);
      lf = {{"dialogue_type", "PUT_MEMORY"}, {"filters", f}, {"replace", true},
            {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({value})}}}}}};
    }
    GeneratedExample ex;
    ex.history = {first.text()};
    ex.utterance = now.text();
    ex.logical_form = lf;
    ex.kind = "multi_turn";
    return ex;
  }

 private:
  std::mt19937_64& rng_;
  const LexiconWords& words_;
  bool suppress_tail_ = false;
  int between_pct_ = 12;  // moves go "between" things more often than builds  // a span covering the whole sentence must stay the whole sentence
};

struct Family {
  const char* name;
  int weight;  // visits per round of the schedule
};
const std::vector<Family> kFamilies = {
    {"build", 6}, {"copy", 4}, {"destroy", 4}, {"dig", 4}, {"fill", 4}, {"spawn", 2}, {"freebuild", 3},
    {"move", 6}, {"dance", 3}, {"turn", 2}, {"get", 2}, {"drop", 1}, {"scout", 1}, {"otheraction", 1},
    {"stop", 1}, {"resume", 1}, {"undo", 1}, {"get_memory", 6}, {"put_memory", 4}, {"noop", 8},
    {"get_capabilities", 1}, {"composite", 5}, {"multi_turn", 5}};

// Round-robin by weight: the first round visits every family once, later rounds only the heavier ones.
const std::vector<std::string>& schedule() {
  static const std::vector<std::string> order = [] {
    std::vector<std::string> o;
    int max_w = 0;
    for (const auto& f : kFamilies) max_w = std::max(max_w, f.weight);
    for (int round = 0; round < max_w; ++round)
      for (const auto& f : kFamilies)
        if (f.weight > round) o.emplace_back(f.name);
    return o;
  }();
  return order;
}

}  // namespace

namespace {
std::shared_ptr<const LexiconWords> read_lexicon_words() {
  detail::Lexicon lex;
  auto w = std::make_shared<LexiconWords>();
  for (const char* a : {"BUILD", "DESTROY", "DIG", "FILL", "FOLLOW", "MOVE", "GET", "COPY"}) {
    for (auto& v : lex.verbs_for(a))
      if (std::count(v.begin(), v.end(), ' ') <= 1) w->verbs[a].push_back(v);  // at most a particle verb
  }
  w->colours = lex.nouns_of(detail::NounClass::kColour, 2, 400);
  w->furniture = lex.nouns_of(detail::NounClass::kFurniture, 2, 400);
  return w;
}
}  // namespace

TemplateGenerator::TemplateGenerator(std::uint64_t seed) : rng_(seed), words_(read_lexicon_words()) {}
TemplateGenerator::~TemplateGenerator() = default;

const std::vector<std::string>& TemplateGenerator::kinds() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& f : kFamilies) v.emplace_back(f.name);
    return v;
  }();
  return k;
}

GeneratedExample TemplateGenerator::next() {
  const std::string kind = schedule()[counter_++ % schedule().size()];
  Gen g(rng_, *words_);
  if (kind == "multi_turn") return g.multi_turn();
  Sentence s;
  json lf;
  if (kind == "get_memory" || kind == "put_memory" || kind == "get_capabilities") g.address(s);
  if (kind == "get_memory") lf = g.get_memory(s);
  else if (kind == "put_memory") lf = g.put_memory(s);
  else if (kind == "noop") { g.chit_chat(s); lf = {{"dialogue_type", "NOOP"}}; }
  else if (kind == "get_capabilities") lf = g.capabilities(s);
  else if (kind == "composite") lf = g.composite(s);
  else lf = g.command(s, kind);
  g.noise(s);
  return GeneratedExample{s.text(), {}, std::move(lf), kind};
}

std::vector<GeneratedExample> TemplateGenerator::generate(std::size_t n) {
  std::vector<GeneratedExample> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(next());
  return out;
}

nlohmann::json to_record(const GeneratedExample& e) {
  json r = {{"utterance", e.utterance}, {"logical_form", e.logical_form}};
  if (!e.history.empty()) r["history"] = e.history;
  return r;
}

}  // namespace droidlet::nlu
