#pragma once
/// @file The learned semantic parser: a grammar-constrained transition decoder over droidlet's
/// linearised tree (keys, categorical and fixed values as actions, spans as two pointer
/// decisions), each decision scored by a linear model over hashed sparse features and trained
/// with the averaged perceptron on the project's own template generator.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "droidlet/nlu/generator.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

namespace droidlet::nlu {

/// How `train_learned_model` trains; the same options give a byte-identical model.
struct LearnedTrainOptions {
  std::size_t n = 40000;          ///< generated training pairs (generator seed = `seed`)
  std::size_t held_out = 2000;    ///< generated held-out pairs (a different generator seed)
  std::uint64_t seed = 1;         ///< generator seed and shuffling seed
  int epochs = 6;                 ///< passes over the training pairs
  int hash_bits = 20;             ///< weight table of 2^hash_bits slots
  /// Labelled pairs trained on besides the generated ones (`nlu train --extra`), in this order.
  std::vector<GeneratedExample> extra;
  /// Called after each training epoch with (epochs done, epochs) so a caller can show progress.
  std::function<void(int, int)> progress;
};

/// What a training run measured.
struct LearnedTrainReport {
  double seconds = 0;               ///< wall time of generation + training + evaluation
  std::size_t train_examples = 0;   ///< pairs trained on
  std::size_t held_out_examples = 0;  ///< pairs evaluated on
  double held_out_exact = 0;        ///< exact match (droidlet's scoring) on the held-out pairs
  double confidence_threshold = 0;  ///< nlu/default uses the learned parse where the rule parser gives NOOP, no word is unexplained and confidence >= this
  std::size_t model_bytes = 0;      ///< size of the serialised model
};

/// A parse with the model's confidence (smallest score margin of any decision it made).
struct ScoredParse {
  nlohmann::json logical_form;  ///< span form; NOOP when decoding gave nothing the DSL accepts
  double confidence = 0;        ///< smallest margin between the best and the runner-up decision
  bool valid = false;           ///< false when decoding failed and `logical_form` is the fallback NOOP
  /// Words of the chat never seen in training and copied by no span of the parse (0 for a model
  /// without a vocabulary); nlu/default takes a learned parse only when this is 0.
  int unexplained = 0;
};

/// Trains on `train`, evaluates on `held_out`, and returns the serialised model.
std::vector<std::uint8_t> train_learned_model(const std::vector<GeneratedExample>& train,
                                              const std::vector<GeneratedExample>& held_out,
                                              const LearnedTrainOptions& options,
                                              LearnedTrainReport* report = nullptr);

/// Generates the training and held-out pairs with TemplateGenerator and trains on them.
std::vector<std::uint8_t> train_learned_model(const LearnedTrainOptions& options, LearnedTrainReport* report = nullptr);

/// The learned parser ("nlu/learned"). Loading a malformed model throws droidlet::ParseError.
class LearnedParser final : public SemanticParser {
 public:
  /// A parser over a serialised model (as train_learned_model returns it).
  explicit LearnedParser(const std::vector<std::uint8_t>& model_bytes);
  ~LearnedParser() override;
  LearnedParser(const LearnedParser&) = delete;
  LearnedParser& operator=(const LearnedParser&) = delete;

  /// Reads a model file; a missing file is droidlet::NotFoundError.
  static std::unique_ptr<LearnedParser> from_file(const std::filesystem::path& path);
  /// The model embedded in the library at build time; NotFoundError when it was built without one.
  static std::unique_ptr<LearnedParser> embedded();
  /// True when the library was built with a model.
  static bool has_embedded_model();

  /// Parses and reports the confidence; never throws.
  ScoredParse parse_scored(const std::string& text, const std::vector<std::string>& history = {}) const;
  /// The confidence threshold tuned at training time for nlu/default (see LearnedTrainReport).
  double confidence_threshold() const;

 protected:
  nlohmann::json on_parse(const ParseRequest& request) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::nlu
