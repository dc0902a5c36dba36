// A small English lemmatiser: irregular forms from a table, regular plural nouns by suffix
// rules, and -ing/-ed/-s verb forms only for verbs the table knows (without a part-of-speech
// tagger "building" or "red" must not be mangled).
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "droidlet/dsl/tokenize.hpp"

namespace droidlet::dsl {
namespace {

const std::unordered_map<std::string, std::string>& irregular() {
  static const std::unordered_map<std::string, std::string> kTable = {
      // be / have / do
      {"is", "be"}, {"are", "be"}, {"was", "be"}, {"were", "be"}, {"am", "be"}, {"been", "be"},
      {"being", "be"}, {"'m", "be"}, {"'re", "be"}, {"has", "have"}, {"had", "have"},
      {"having", "have"}, {"'ve", "have"}, {"does", "do"}, {"did", "do"}, {"done", "do"},
      {"doing", "do"}, {"n't", "not"}, {"ca", "can"}, {"wo", "will"}, {"'ll", "will"},
      // irregular verbs
      {"went", "go"}, {"gone", "go"}, {"goes", "go"}, {"built", "build"}, {"made", "make"},
      {"dug", "dig"}, {"came", "come"}, {"ran", "run"}, {"got", "get"}, {"gotten", "get"},
      {"gave", "give"}, {"given", "give"}, {"brought", "bring"}, {"took", "take"}, {"taken", "take"},
      {"saw", "see"}, {"seen", "see"}, {"found", "find"}, {"put", "put"}, {"made", "make"},
      {"said", "say"}, {"told", "tell"}, {"thought", "think"}, {"left", "left"}, {"flew", "fly"},
      {"flown", "fly"}, {"swam", "swim"}, {"threw", "throw"}, {"thrown", "throw"}, {"knew", "know"},
      {"known", "know"}, {"held", "hold"}, {"stood", "stand"}, {"sat", "sit"}, {"began", "begin"},
      {"begun", "begin"}, {"broke", "break"}, {"broken", "break"}, {"drew", "draw"}, {"drawn", "draw"},
      {"fell", "fall"}, {"fallen", "fall"}, {"wrote", "write"}, {"written", "write"}, {"spun", "spin"},
      {"stopped", "stop"}, {"stopping", "stop"}, {"digging", "dig"}, {"running", "run"},
      {"spinning", "spin"}, {"swimming", "swim"}, {"putting", "put"}, {"getting", "get"},
      {"sitting", "sit"}, {"dropped", "drop"}, {"dropping", "drop"},
      {"building", "building"}, {"buildings", "building"}, {"ceiling", "ceiling"}, {"thing", "thing"},
      // irregular plurals
      {"men", "man"}, {"women", "woman"}, {"children", "child"}, {"people", "person"}, {"feet", "foot"},
      {"teeth", "tooth"}, {"geese", "goose"}, {"mice", "mouse"}, {"oxen", "ox"}, {"sheep", "sheep"},
      {"fish", "fish"}, {"deer", "deer"}, {"wolves", "wolf"}, {"knives", "knife"}, {"leaves", "leaf"},
      {"shelves", "shelf"}, {"halves", "half"}, {"lives", "life"}, {"wives", "wife"}, {"loaves", "loaf"},
      {"thieves", "thief"}, {"scarves", "scarf"}, {"potatoes", "potato"}, {"tomatoes", "tomato"},
      {"heroes", "hero"}, {"volcanoes", "volcano"}, {"dice", "die"}, {"indices", "index"},
      {"vertices", "vertex"}, {"matrices", "matrix"}, {"cacti", "cactus"}, {"fungi", "fungus"},
      {"axes", "axis"}, {"bases", "base"}, {"houses", "house"}, {"horses", "horse"}, {"vases", "vase"},
      {"cheeses", "cheese"}, {"purses", "purse"}, {"noses", "nose"}, {"roses", "rose"},
      {"hoses", "hose"}, {"cases", "case"}, {"phases", "phase"}, {"gases", "gas"}, {"buses", "bus"},
      {"lenses", "lens"}, {"pies", "pie"}, {"ties", "tie"}, {"lies", "lie"}, {"dies", "die"},
      {"movies", "movie"}, {"cookies", "cookie"}, {"zombies", "zombie"}, {"ladies", "lady"},
      {"eyes", "eye"}, {"shoes", "shoe"}, {"toes", "toe"}, {"canoes", "canoe"},
      // pronouns and determiners keep their form
      {"it", "it"}, {"its", "its"}, {"this", "this"}, {"these", "these"}, {"those", "those"},
      {"us", "we"}, {"me", "I"}, {"him", "he"}, {"her", "she"}, {"them", "they"}, {"i", "I"},
      {"better", "well"}, {"best", "well"}, {"worse", "bad"}, {"worst", "bad"},
  };
  return kTable;
}

// Words ending in "s" that are not plurals.
const std::unordered_set<std::string>& not_plural() {
  static const std::unordered_set<std::string> kSet = {
      "his", "hers", "ours", "yours", "theirs", "yes", "as", "was", "towards", "always",
      "perhaps", "upstairs", "downstairs", "across", "less", "unless", "minus", "plus", "thus",
      "series", "species", "news", "physics", "lens", "chaos", "canvas", "atlas", "bus", "gas",
      "christmas", "whereas", "besides", "sometimes", "afterwards", "backwards", "forwards",
      "downwards", "upwards", "inwards", "outwards", "sideways", "always", "nowadays", "outdoors",
      "indoors", "various", "famous", "previous", "tis", "jesus", "lots", "bias", "iris", "tennis",
      "degrees_s"};
  return kSet;
}

// Verbs whose regular -s/-ed/-ing forms are lemmatised (the domain's command verbs).
const std::unordered_set<std::string>& known_verbs() {
  static const std::unordered_set<std::string> kSet = {
      "build", "make", "move", "go", "walk", "destroy", "remove", "delete", "fill", "spawn",
      "dance", "jump", "turn", "look", "point", "copy", "replicate", "tag", "label", "name", "call",
      "stop", "resume", "undo", "follow", "come", "bring", "give", "fetch", "get", "find", "scout",
      "explore", "search", "wander", "fly", "spin", "rotate", "create", "place", "craft", "construct",
      "erect", "complete", "finish", "start", "continue", "pause", "wait", "stay", "stand", "sit",
      "kill", "break", "demolish", "raze", "dig", "mine", "carve", "excavate", "cover", "pour",
      "face", "head", "run", "climb", "crawl", "swim", "hop", "roll", "circle", "step", "leave",
      "want", "like", "love", "see", "watch", "help", "try", "play", "work", "talk", "say", "tell",
      "ask", "answer", "show", "put", "take", "hold", "carry", "drop", "pick", "throw", "push", "pull",
      "open", "close", "paint", "colour", "color", "change", "modify", "expand", "shrink", "thicken",
      "raise", "lower", "level", "flatten", "clear", "clean", "hollow", "mirror", "shift", "tilt",
      "happen", "need", "use", "know", "think", "remember", "forget", "learn", "listen", "hear"};
  return kSet;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool is_vowel(char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u'; }

// The base of a regular -ed/-ing form, or "" when it is not a form of a known verb.
std::string verb_base(const std::string& w, std::size_t suffix_len) {
  if (w.size() <= suffix_len + 1) return "";
  const std::string stem = w.substr(0, w.size() - suffix_len);
  if (known_verbs().count(stem)) return stem;
  if (known_verbs().count(stem + "e")) return stem + "e";
  // doubled final consonant: stopped → stop
  if (stem.size() >= 3 && stem[stem.size() - 1] == stem[stem.size() - 2] && !is_vowel(stem.back())) {
    const std::string single = stem.substr(0, stem.size() - 1);
    if (known_verbs().count(single)) return single;
  }
  // copied → copy
  if (ends_with(stem, "i") && known_verbs().count(stem.substr(0, stem.size() - 1) + "y"))
    return stem.substr(0, stem.size() - 1) + "y";
  return "";
}

}  // namespace

std::string lemmatize(std::string_view word) {
  std::string w(word);
  for (char& c : w)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (w.empty()) return w;
  if (auto it = irregular().find(w); it != irregular().end()) return it->second;
  // Only plain ASCII words are inflected; numbers, punctuation and foreign words stay as they are.
  for (char c : w)
    if (!(c >= 'a' && c <= 'z')) return w;
  if (ends_with(w, "ing")) {
    if (auto base = verb_base(w, 3); !base.empty()) return base;
    return w;
  }
  if (ends_with(w, "ed")) {
    if (auto base = verb_base(w, 2); !base.empty()) return base;
    if (auto base = verb_base(w, 1); !base.empty()) return base;  // danced → dance
    return w;
  }
  if (w.size() <= 3 || !ends_with(w, "s") || not_plural().count(w)) return w;
  if (ends_with(w, "ss") || ends_with(w, "us") || ends_with(w, "is") || ends_with(w, "ous")) return w;
  if (ends_with(w, "ies") && w.size() > 4) return w.substr(0, w.size() - 3) + "y";
  if (ends_with(w, "ches") || ends_with(w, "shes") || ends_with(w, "xes") || ends_with(w, "sses") ||
      ends_with(w, "zzes"))
    return w.substr(0, w.size() - 2);
  if (ends_with(w, "oes")) return w.substr(0, w.size() - 2);  // goes, does handled above; echoes → echo
  return w.substr(0, w.size() - 1);
}

}  // namespace droidlet::dsl
