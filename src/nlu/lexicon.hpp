#pragma once
// The rule parser's word knowledge from WordNet: which action a verb names (through its senses
// and their hypernym chains), a word's base form, and noun classes (colours, animals, materials).
// WordNet is read at run time from the Debian package's dictionary (wordnet-base): its index files
// are sorted, so a word costs a binary search by seek plus a few synset reads, and nothing is
// loaded up front. Answers are cached per word.
#include <cstdint>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace droidlet::nlu::detail {

/// A WordNet noun class the parser asks about (kObject: WordNet's physical entity, an anchor of
/// can_be_object; kThing: its physical object; kLocation: a point or extent in space; the
/// learned parser's features read only the first six).
enum class NounClass { kColour, kAnimal, kMaterial, kFurniture, kRoom, kStructure, kObject, kThing, kLocation };

class Lexicon {
 public:
  /// Opens the dictionary in `dir`; throws NotFoundError naming the directory and the package
  /// when a file is missing.
  explicit Lexicon(const std::string& dir = default_dir());
  Lexicon(const Lexicon&) = delete;
  Lexicon& operator=(const Lexicon&) = delete;

  /// $DROIDLET_WORDNET_DIR, else the Debian package's dictionary directory.
  static std::string default_dir();

  /// The action a verb names (MOVE, FOLLOW, DESTROY, BUILD, DIG, FILL, COPY, LOOK, SCOUT, GET,
  /// STOP, DANCE), or nothing. `verb` may be inflected ("strolled") or a collocation with '_'
  /// ("pull_down"); its first senses are searched up their hypernym chains for a class anchor.
  std::optional<std::string> verb_action(const std::string& verb);
  /// verb_action for a word that stands where an imperative's verb stands, right before its
  /// object ("level the castle", "tail me"): there a word used more as a noun is still the verb,
  /// so the noun-frequency part of verb_action's guard does not apply (the adjective and adverb
  /// parts do: "clean the pipes" is no command to destroy).
  std::optional<std::string> verb_action_before_object(const std::string& verb);
  /// Whether WordNet knows `word` as a verb (any form).
  bool is_verb(const std::string& word);
  /// The base form of a verb ("built" → "build", "coming" → "come"); the word when unknown.
  std::string verb_base(const std::string& word);
  /// Whether WordNet knows `word` as a common noun (any form); names of people are not.
  bool is_noun(const std::string& word);
  /// Whether one of the first senses of noun `word` (any form) is a kind of `cls`.
  bool noun_is(const std::string& word, NounClass cls);
  /// Whether some sense of noun `word` (any form) is a physical thing, a physical entity that is
  /// no process: what can be seen and pointed at ("cube", "cow", "pond"; not "problem",
  /// "weather"). Words WordNet does not know as nouns are not.
  bool can_be_object(const std::string& word);
  /// Every class of noun_is that `word` belongs to, from one walk up its chains (what the
  /// learned parser asks of each word: one walk instead of one per class).
  std::vector<NounClass> noun_classes(const std::string& word);
  /// Every verb WordNet files under `action` (as verb_action reads it): the lemmas of the
  /// hyponyms of the action's anchors, each kept only when verb_action gives it back, sorted,
  /// collocations with spaces ("pull down"). The generator draws its verbs from here.
  std::vector<std::string> verbs_for(const std::string& action);
  /// Single-word nouns of class `cls` within `depth` hyponym steps of its anchors, sorted, at
  /// most `limit` (the first in that order); noun_is(word, cls) holds for each.
  std::vector<std::string> nouns_of(NounClass cls, int depth, std::size_t limit);

 private:
  struct Pos {
    std::ifstream index, data;
    std::vector<std::pair<std::string, std::string>> exceptions;  // sorted inflected → base
    std::int64_t index_size = 0;
    bool in_memory = false;  // index_text holds the index file (data_text the data file when not empty)
    std::string index_text, data_text;
  };
  bool line_after(Pos& pos, std::int64_t mid, std::string& line);
  std::vector<std::uint32_t> senses(Pos& pos, const std::string& lemma, int* tagged = nullptr);
  int tagged_senses(Pos& pos, const std::string& word, bool verb);
  std::vector<std::uint32_t> hypernyms(Pos& pos, std::uint32_t offset);
  std::string data_line(Pos& pos, std::uint32_t offset);
  // the lemmas of synset `offset` and the synsets its pointers with one of `symbols` lead to
  void synset(Pos& pos, std::uint32_t offset, const std::vector<std::string>& symbols, std::vector<std::string>* words,
              std::vector<std::uint32_t>* links);
  std::vector<std::string> base_forms(Pos& pos, const std::string& word, bool verb);
  std::optional<std::uint32_t> sense(Pos& pos, const std::string& lemma, std::size_t n);
  using AnchorMap = std::unordered_map<std::uint32_t, std::pair<std::string, int>>;  // synset → class, depth
  std::optional<std::string> classify_verb(const std::string& verb, bool guard);
  std::optional<std::string> nearest_anchor(Pos& pos, const std::vector<std::uint32_t>& starts, const AnchorMap& anchors,
                                            int depth);

  std::mutex mutex_;
  Pos verb_, noun_, adj_, adv_;
  AnchorMap verb_anchors_, noun_anchors_;
  std::unordered_map<std::string, std::optional<std::string>> verb_cache_, noun_cache_;
};

}  // namespace droidlet::nlu::detail
