// `droidlet nlu generate --n N --seed S`: JSON Lines of generated (utterance, logical form) pairs.
// `droidlet nlu train [--n N] [--seed S] [--epochs E] [--held-out H] [--bits B] [--out FILE]`:
// trains the learned parser on generated pairs and writes its model.
// `droidlet nlu compare --data FILE.jsonl [--format P,..] [--model FILE] [--dump FILE]`: how complementary the
// rule and the learned parser are (each one's exact match, both, either = a combination's bound).
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "cli/parser_records.hpp"
#include "cli/registry_all.hpp"
#include "droidlet/core/component.hpp"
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

// Scores nlu/grammar, nlu/learned and nlu/default on the same records as `bench parser` does
// and counts the records each gets right alone; `--dump` writes one line per record (keys,
// learned confidence) so a combination rule can be studied without re-parsing.
int cmd_compare(const std::vector<std::string>& args) {
  std::string data, dump_path, model;
  std::set<std::string> formats;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--data" && i + 1 < args.size()) data = args[++i];
    else if (args[i] == "--dump" && i + 1 < args.size()) dump_path = args[++i];
    else if (args[i] == "--model" && i + 1 < args.size()) model = args[++i];
    else if (args[i] == "--format" && i + 1 < args.size()) formats = split_list(args[++i]);
    else return usage_error("nlu compare: unknown argument '" + args[i] + "'");
  }
  if (data.empty()) return usage_error("nlu compare: --data FILE.jsonl is required");
  ParserRecords records(data, formats, "nlu compare");
  std::ofstream dump;
  if (!dump_path.empty()) {
    dump.open(dump_path);
    if (!dump) throw NotFoundError("nlu compare: cannot write '" + dump_path + "'");
  }
  ComponentRegistry registry = full_registry();
  auto make = [&](const std::string& id, const nlohmann::json& config) {
    ComponentArgs a;
    a.type = id;
    return registry.of<nlu::SemanticParser>().create(id, a, config, "parser");
  };
  auto rule = make("nlu/grammar", nlohmann::json::object());
  auto deflt = make("nlu/default", model.empty() ? nlohmann::json::object() : nlohmann::json{{"model", model}});
  auto learned = model.empty() ? nlu::LearnedParser::embedded() : nlu::LearnedParser::from_file(model);
  int n = 0, r_hit = 0, l_hit = 0, d_hit = 0, both = 0, either = 0, r_noop_l_hit = 0;
  std::size_t failed = 0;
  while (auto record = records.next()) {
   try {
    const auto& rec = record->json;
    const auto& turns = record->turns;
    const auto history = record->history();
    auto key = [&](const nlohmann::json& lf) { return nlu::scoring_key(nlu::to_text_form(lf, turns)); };
    auto gold = key(rec["logical_form"]);
    auto r = rule->parse(turns.back(), history);
    auto l = learned->parse_scored(turns.back(), history);
    auto d = key(deflt->parse(turns.back(), history));
    auto rk = key(r), lk = key(l.logical_form);
    bool rh = rk == gold, lh = lk == gold;
    ++n;
    r_hit += rh;
    l_hit += lh;
    d_hit += d == gold;
    both += rh && lh;
    either += rh || lh;
    r_noop_l_hit += r == nlu::noop() && lh;
    if (dump.is_open())
      dump << nlohmann::json{{"utterance", rec["utterance"]}, {"expected", gold}, {"rule", rk}, {"learned", lk},
                             {"default", d}, {"confidence", l.confidence}, {"valid", l.valid}, {"unexplained", l.unexplained}}
                  .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
           << '\n';
   } catch (const std::exception& e) {
    // One record that breaks a parser or the scorer is reported and counted, never fatal.
    ++failed;
    std::fprintf(stderr, "nlu compare: %s: record failed: %s\n", data.c_str(), e.what());
   }
  }
  auto pc = [&](int k) { return n ? 100.0 * k / n : 0.0; };
  std::printf("%d records of %s (learned model's nlu/default threshold %.3f)\n", n, data.c_str(),
              learned->confidence_threshold());
  std::printf("  nlu/grammar %.1f%%, nlu/learned %.1f%%, nlu/default %.1f%%\n", pc(r_hit), pc(l_hit), pc(d_hit));
  std::printf("  both right %.1f%%, either right (oracle) %.1f%%, learned right where the rule parser gives NOOP %.1f%%\n",
              pc(both), pc(either), pc(r_noop_l_hit));
  if (records.skipped() + failed > 0)
    std::printf("  %zu lines skipped (not records), %zu records failed (reported above)\n", records.skipped(), failed);
  return 0;
}

}  // namespace

const char* const kNluUsage =
    "usage: droidlet nlu generate [--n 100] [--seed 0]\n"
    "       droidlet nlu train [--n N] [--seed S] [--epochs E] [--held-out N] [--bits 8..26] [--out FILE]\n"
    "       droidlet nlu compare --data FILE.jsonl [--format F,...] [--model FILE] [--dump OUT.jsonl]\n"
    "  generate: template chats with their logical forms, one JSON record a line;\n"
    "  train: the learned parser's model (default: the committed one) and its held-out exact match;\n"
    "  compare: the rule, learned and default parsers on the same records.\n";

int cmd_nlu(const std::vector<std::string>& args) {
  if (args.empty()) return usage_error("nlu: expected a subcommand (generate, train, compare)");
  if (args[0] == "generate") return cmd_generate(args);
  if (args[0] == "train") return cmd_train(args);
  if (args[0] == "compare") return cmd_compare(args);
  return usage_error("nlu: unknown subcommand '" + args[0] + "' (known: generate, train, compare)");
}

}  // namespace droidlet::cli
