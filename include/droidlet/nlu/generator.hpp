#pragma once
/// @file The project's own template generator: (utterance, HEAD logical form) pairs for every
/// action and dialogue type, composites, counts, conditions and multi-turn dialogues.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace droidlet::nlu {

/// One generated pair. Spans in `logical_form` index the whitespace tokens of the turns
/// (sentence 0 = `utterance`, sentence 1 = the last entry of `history`, ...).
struct GeneratedExample {
  std::string utterance;                ///< the current turn, pre-tokenised (single spaces)
  std::vector<std::string> history;     ///< earlier turns, oldest first (empty for one turn)
  nlohmann::json logical_form;          ///< span form, fixed values wrapped
  std::string kind;                     ///< template family: "build", "composite", "multi_turn", ...
};

/// Words the generator draws from WordNet (verbs by action class, colours, furniture).
struct LexiconWords;

/// Deterministic for a seed: the same seed gives the same sequence on every platform (own
/// integer sampling, no std distributions).
class TemplateGenerator {
 public:
  /// Starts the pseudo-random sequence at `seed`. Reads verbs and noun classes from WordNet
  /// (the rule parser's dictionary, so both read words alike); NotFoundError names the package
  /// when the dictionary is missing.
  explicit TemplateGenerator(std::uint64_t seed);
  ~TemplateGenerator();
  /// The next pair. Families are visited round-robin by weight (commands droidlet's data has
  /// most of come more often); the first round visits every family once, so small n covers all.
  GeneratedExample next();
  /// `n` pairs.
  std::vector<GeneratedExample> generate(std::size_t n);
  /// Every template family name (the `kind` of an example), in the order of the first round.
  static const std::vector<std::string>& kinds();

 private:
  std::mt19937_64 rng_;
  std::size_t counter_ = 0;
  std::shared_ptr<const LexiconWords> words_;
};

/// The JSON Lines record `nlu generate` prints: {"utterance", "logical_form"} (+ "history").
nlohmann::json to_record(const GeneratedExample& example);

}  // namespace droidlet::nlu
