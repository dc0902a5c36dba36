// `droidlet nlu generate --n N --seed S`: JSON Lines of generated (utterance, logical form) pairs.
// `droidlet nlu train [--n N] [--seed S] [--epochs E] [--held-out H] [--bits B] [--out FILE]`:
// trains the learned parser on generated pairs and writes its model.
#include <cstdio>
#include <fstream>
#include <string>

#include "cli/commands.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/nlu/generator.hpp"
#include "droidlet/nlu/learned_parser.hpp"

namespace droidlet::cli {
namespace {

int cmd_generate(const std::vector<std::string>& args) {
  std::size_t n = 100;
  std::uint64_t seed = 0;
  for (std::size_t i = 1; i < args.size(); ++i) {
    try {
      if (args[i] == "--n" && i + 1 < args.size()) n = std::stoull(args[++i]);
      else if (args[i] == "--seed" && i + 1 < args.size()) seed = std::stoull(args[++i]);
      else return usage_error("nlu generate: unknown argument '" + args[i] + "'");
    } catch (const std::exception&) {
      return usage_error("nlu generate: '" + args[i] + "' is not a non-negative integer");
    }
  }
  nlu::TemplateGenerator gen(seed);
  for (std::size_t i = 0; i < n; ++i) std::printf("%s\n", nlu::to_record(gen.next()).dump().c_str());
  return 0;
}

// The committed model's place in the source tree the program was built from (CMake defines it).
std::string default_model_path() {
#ifdef DROIDLET_SOURCE_DIR
  return std::string(DROIDLET_SOURCE_DIR) + "/src/nlu/models/learned_parser.bin";
#else
  return "learned_parser.bin";
#endif
}

int cmd_train(const std::vector<std::string>& args) {
  nlu::LearnedTrainOptions o;
  std::string out = default_model_path();
  for (std::size_t i = 1; i < args.size(); ++i) {
    try {
      if (args[i] == "--n" && i + 1 < args.size()) o.n = std::stoull(args[++i]);
      else if (args[i] == "--seed" && i + 1 < args.size()) o.seed = std::stoull(args[++i]);
      else if (args[i] == "--epochs" && i + 1 < args.size()) o.epochs = std::stoi(args[++i]);
      else if (args[i] == "--held-out" && i + 1 < args.size()) o.held_out = std::stoull(args[++i]);
      else if (args[i] == "--bits" && i + 1 < args.size()) o.hash_bits = std::stoi(args[++i]);
      else if (args[i] == "--out" && i + 1 < args.size()) out = args[++i];
      else return usage_error("nlu train: unknown argument '" + args[i] + "'");
    } catch (const std::exception&) {
      return usage_error("nlu train: '" + args[i] + "' is not a number");
    }
  }
  if (o.epochs < 1 || o.n == 0) return usage_error("nlu train: --n and --epochs must be at least 1");
  if (o.hash_bits < 8 || o.hash_bits > 26) return usage_error("nlu train: --bits must be 8..26");
  nlu::LearnedTrainReport r;
  auto bytes = nlu::train_learned_model(o, &r);
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  if (!f) throw NotFoundError("nlu train: cannot write '" + out + "'");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw NotFoundError("nlu train: writing '" + out + "' failed");
  std::printf("trained on %zu generated pairs (seed %llu, %d epochs, 2^%d weights) in %.1f s\n", r.train_examples,
              static_cast<unsigned long long>(o.seed), o.epochs, o.hash_bits, r.seconds);
  std::printf("held-out generated exact match: %.2f%% of %zu\n", 100 * r.held_out_exact, r.held_out_examples);
  std::printf("nlu/default confidence threshold: %.3f\n", r.confidence_threshold);
  std::printf("model: %s (%zu bytes)\n", out.c_str(), r.model_bytes);
  return 0;
}

}  // namespace

int cmd_nlu(const std::vector<std::string>& args) {
  if (args.empty()) return usage_error("nlu: expected a subcommand (generate, train)");
  if (args[0] == "generate") return cmd_generate(args);
  if (args[0] == "train") return cmd_train(args);
  return usage_error("nlu: unknown subcommand '" + args[0] + "' (known: generate, train)");
}

}  // namespace droidlet::cli
