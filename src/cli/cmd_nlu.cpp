// `droidlet nlu generate --n N --seed S`: JSON Lines of generated (utterance, logical form) pairs.
// `droidlet nlu train [--n N] [--seed S] [--epochs E] [--held-out H] [--bits B] [--out FILE]`:
// trains the learned parser on generated pairs and writes its model.
// `droidlet nlu compare --data FILE.jsonl [--format P,..] [--model FILE] [--dump FILE]`: how complementary the
// rule and the learned parser are (each one's exact match, both, either = a combination's bound).
// `droidlet nlu calibrate [--data FILE.jsonl,...] [--generated N] [--seed S] [--model FILE] [--target P] [--json]`:
// the confidences from which nlu/default takes the learned parse (where the rule parser reads
// nothing, and over a rule parse it disagrees with), set where the learned parse is right often enough.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <cmath>
#include <fstream>
#include <functional>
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

// Labelled pairs in the annotation store's format (droidlet's annotated.jsonl: utterance with
// " <SEP> " between turns, a HEAD logical form in span form into the tokens of each turn). A
// record that is not such a pair is an error naming the file and line: training on a broken
// label would teach the parser something nobody said.
std::vector<nlu::GeneratedExample> read_extra(const std::string& path) {
  std::vector<nlu::GeneratedExample> out;
  ParserRecords records(path, {}, "nlu train --extra");
  std::size_t k = 0;
  while (auto rec = records.next()) {
    ++k;
    const std::string where = path + ": record " + std::to_string(k);
    const std::string fmt = rec->json.value("format", "head_spans");
    if (fmt.rfind("head_spans", 0) != 0)
      throw ParseError(where + ": format '" + fmt + "' (training needs span-form labels, format head_spans)");
    std::vector<std::string> turns;
    for (const auto& t : rec->turns) {
      std::string joined;
      for (const auto& w : nlu::tokens_of(t)) joined += (joined.empty() ? "" : " ") + w;
      turns.push_back(joined);
    }
    const auto& lf = rec->gold();
    if (auto problem = nlu::check_logical_form(lf); !problem.empty())
      throw ParseError(where + ": logical_form: " + problem);
    // every span points into its turn (sentence 0 = the last turn)
    std::function<void(const nlohmann::json&, const std::string&)> spans_fit = [&](const nlohmann::json& v,
                                                                                  const std::string& at) {
      if (v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array() && v[1].size() == 2) {
        const long sentence = v[0].get<long>(), last = v[1][1].is_number_integer() ? v[1][1].get<long>() : -1;
        if (sentence < 0 || sentence >= static_cast<long>(turns.size()))
          throw ParseError(where + ": " + at + ": span into sentence " + std::to_string(sentence) + " of " +
                           std::to_string(turns.size()));
        const auto n = nlu::tokens_of(turns[turns.size() - 1 - static_cast<std::size_t>(sentence)]).size();
        if (last < 0 || last >= static_cast<long>(n))
          throw ParseError(where + ": " + at + ": span ends at token " + std::to_string(last) + " of " + std::to_string(n));
        return;
      }
      if (v.is_object())
        for (auto it = v.begin(); it != v.end(); ++it) spans_fit(it.value(), at + "." + it.key());
      else if (v.is_array())
        for (std::size_t i = 0; i < v.size(); ++i) spans_fit(v[i], at + "[" + std::to_string(i) + "]");
    };
    spans_fit(lf, "logical_form");
    nlu::GeneratedExample e;
    e.utterance = turns.back();
    e.history.assign(turns.begin(), turns.end() - 1);
    e.logical_form = lf;
    e.kind = "extra";
    out.push_back(std::move(e));
  }
  if (records.skipped() > 0)
    throw ParseError(path + ": " + std::to_string(records.skipped()) + " lines are not records (reported above)");
  return out;
}

// The shipped model's configuration: `nlu train` with no options rebuilds it byte for byte.
constexpr std::size_t kShippedPairs = 120000;
constexpr int kShippedEpochs = 8;
constexpr int kShippedBits = 21;

int cmd_train(const std::vector<std::string>& args) {
  nlu::LearnedTrainOptions o;
  o.n = kShippedPairs;
  o.epochs = kShippedEpochs;
  o.hash_bits = kShippedBits;
  o.seed = 1;
  std::string out = default_model_path();
  for (std::size_t i = 1; i < args.size(); ++i) {
    try {
      if (args[i] == "--n" && i + 1 < args.size()) o.n = std::stoull(args[++i]);
      else if (args[i] == "--seed" && i + 1 < args.size()) o.seed = std::stoull(args[++i]);
      else if (args[i] == "--epochs" && i + 1 < args.size()) o.epochs = std::stoi(args[++i]);
      else if (args[i] == "--held-out" && i + 1 < args.size()) o.held_out = std::stoull(args[++i]);
      else if (args[i] == "--bits" && i + 1 < args.size()) o.hash_bits = std::stoi(args[++i]);
      else if (args[i] == "--out" && i + 1 < args.size()) out = args[++i];
      else if (args[i] == "--extra" && i + 1 < args.size()) {
        auto more = read_extra(args[++i]);
        o.extra.insert(o.extra.end(), more.begin(), more.end());
      } else return usage_error("nlu train: unknown argument '" + args[i] + "'");
    } catch (const Error&) {
      throw;
    } catch (const std::exception&) {
      return usage_error("nlu train: '" + args[i] + "' is not a number");
    }
  }
  if (o.epochs < 1 || o.n == 0) return usage_error("nlu train: --n and --epochs must be at least 1");
  if (o.hash_bits < 8 || o.hash_bits > 26) return usage_error("nlu train: --bits must be 8..26");
  // A progress bar on stderr (stdout keeps the figures): one step per epoch, then evaluation.
  o.progress = [](int done, int all) {
    const int width = 30, fill = all > 0 ? done * width / all : width;
    std::fprintf(stderr, "\r  training [%s%s] epoch %d/%d%s", std::string(static_cast<std::size_t>(fill), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - fill), ' ').c_str(), done, all,
                 done == all ? ", scoring the held-out pairs\n" : "");
    std::fflush(stderr);
  };
  std::fprintf(stderr, "  generating %zu + %zu held-out pairs (seed %llu)\n", o.n, o.held_out,
               static_cast<unsigned long long>(o.seed));
  nlu::LearnedTrainReport r;
  auto bytes = nlu::train_learned_model(o, &r);
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  if (!f) throw NotFoundError("nlu train: cannot write '" + out + "'");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw NotFoundError("nlu train: writing '" + out + "' failed");
  if (!o.extra.empty()) std::printf("with %zu labelled pairs from --extra\n", o.extra.size());
  std::printf("trained on %zu pairs (seed %llu, %d epochs, 2^%d weights) in %.1f s\n", r.train_examples,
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

// One calibration observation: the learned parse's confidence, whether nlu/default could take it
// at all (valid, every word explained, not NOOP), and who is right.
struct Observation {
  double confidence = 0;
  bool eligible = false;
  bool rule_noop = false;
  bool differs = false;  // the learned parse is not the rule parse
  bool learned_right = false;
  bool rule_right = false;
};

// The least threshold t such that, over the observations taken at confidence >= t, the learned
// parse is right at least `target` of the time; the gain over the alternative is reported too.
struct Threshold {
  double t = std::numeric_limits<double>::infinity();  // infinity: never
  int taken = 0, learned_right = 0, alternative_right = 0;
};
Threshold pick_threshold(std::vector<const Observation*> obs, double target) {
  std::sort(obs.begin(), obs.end(), [](auto* a, auto* b) { return a->confidence > b->confidence; });
  Threshold best;
  int taken = 0, lr = 0, ar = 0;
  int best_gain = 0;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    ++taken;
    lr += obs[k]->learned_right;
    ar += obs[k]->rule_right;  // in the NOOP branch the rule's answer is NOOP
    if (k + 1 < obs.size() && obs[k + 1]->confidence == obs[k]->confidence) continue;
    const bool precise = lr >= target * taken;
    if (precise && lr - ar > best_gain) {
      best_gain = lr - ar;
      best = {obs[k]->confidence, taken, lr, ar};
    }
  }
  return best;
}

int cmd_calibrate(const std::vector<std::string>& args) {
  std::vector<std::string> data;
  std::string model;
  std::size_t generated = 4000;
  std::uint64_t seed = 7;
  double target = 0.97;
  bool as_json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    try {
      if (args[i] == "--data" && i + 1 < args.size()) {
        for (const auto& f : split_list(args[++i])) data.push_back(f);
      } else if (args[i] == "--model" && i + 1 < args.size()) model = args[++i];
      else if (args[i] == "--generated" && i + 1 < args.size()) generated = std::stoull(args[++i]);
      else if (args[i] == "--seed" && i + 1 < args.size()) seed = std::stoull(args[++i]);
      else if (args[i] == "--target" && i + 1 < args.size()) target = std::stod(args[++i]);
      else if (args[i] == "--json") as_json = true;
      else return usage_error("nlu calibrate: unknown argument '" + args[i] + "'");
    } catch (const std::exception&) {
      return usage_error("nlu calibrate: '" + args[i] + "' is not a number");
    }
  }
  if (target <= 0 || target > 1) return usage_error("nlu calibrate: --target must be in (0, 1]");
  ComponentRegistry registry = full_registry();
  ComponentArgs a;
  a.type = "nlu/grammar";
  auto rule = registry.of<nlu::SemanticParser>().create("nlu/grammar", a, nlohmann::json::object(), "parser");
  auto learned = model.empty() ? nlu::LearnedParser::embedded() : nlu::LearnedParser::from_file(model);
  std::vector<Observation> obs;
  std::vector<std::string> source;  // which set each observation came from
  auto observe = [&](const std::vector<std::string>& turns, const nlohmann::json& gold_lf, const std::string& from) {
    auto key = [&](const nlohmann::json& lf) { return nlu::scoring_key(nlu::to_text_form(lf, turns)); };
    const std::vector<std::string> history(turns.begin(), turns.end() - 1);
    auto gold = key(gold_lf);
    auto r = rule->parse(turns.back(), history);
    auto l = learned->parse_scored(turns.back(), history);
    Observation o;
    o.confidence = l.confidence;
    o.eligible = l.valid && l.unexplained == 0 && l.logical_form != nlu::noop();
    o.rule_noop = r == nlu::noop();
    const auto rk = key(r), lk = key(l.logical_form);
    o.differs = rk != lk;
    o.learned_right = lk == gold;
    o.rule_right = rk == gold;
    obs.push_back(o);
    source.push_back(from);
  };
  if (generated > 0) {
    nlu::TemplateGenerator gen(seed);
    for (std::size_t i = 0; i < generated; ++i) {
      auto e = gen.next();
      std::vector<std::string> turns = e.history;
      turns.push_back(e.utterance);
      observe(turns, e.logical_form, "generated");
    }
  }
  for (const auto& f : data) {
    ParserRecords records(f, {}, "nlu calibrate");
    while (auto rec = records.next()) {
      try {
        observe(rec->turns, rec->gold(), f);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "nlu calibrate: %s: record failed: %s\n", f.c_str(), e.what());
      }
    }
  }
  std::vector<const Observation*> noop_branch, over_branch;
  for (const auto& o : obs) {
    if (!o.eligible) continue;
    if (o.rule_noop) noop_branch.push_back(&o);
    else if (o.differs) over_branch.push_back(&o);
  }
  const Threshold tn = pick_threshold(noop_branch, target);
  const Threshold to = pick_threshold(over_branch, target);
  // The precision of each branch at a few fixed confidences, to show how steep it is.
  auto table = [&](const std::vector<const Observation*>& v) {
    nlohmann::json rows = nlohmann::json::array();
    for (double t : {0.0, 5.0, 10.0, 20.0, 30.0, 40.0, 60.0, 80.0}) {
      int n = 0, lr = 0, rr = 0;
      for (auto* o : v)
        if (o->confidence >= t) { ++n; lr += o->learned_right; rr += o->rule_right; }
      rows.push_back({{"min_confidence", t}, {"taken", n}, {"learned_right", lr}, {"rule_right", rr}});
    }
    return rows;
  };
  auto jt = [](const Threshold& t) {
    return nlohmann::json{{"threshold", std::isinf(t.t) ? nlohmann::json("never") : nlohmann::json(t.t)},
                          {"taken", t.taken}, {"learned_right", t.learned_right}, {"alternative_right", t.alternative_right}};
  };
  nlohmann::json out = {{"observations", obs.size()}, {"generated", generated}, {"seed", seed}, {"data", data},
                        {"target_precision", target},
                        {"min_confidence", jt(tn)}, {"override_confidence", jt(to)},
                        {"rule_noop_branch", table(noop_branch)}, {"disagreement_branch", table(over_branch)}};
  if (as_json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%zu observations (%zu generated with seed %llu", obs.size(), generated, static_cast<unsigned long long>(seed));
  for (const auto& f : data) std::printf(", %s", f.c_str());
  std::printf("), target precision %.0f%%\n", 100 * target);
  auto show = [](const char* name, const Threshold& t, const char* alt) {
    if (std::isinf(t.t)) std::printf("  %s: never (no confidence at which the learned parse is precise and gains)\n", name);
    else
      std::printf("  %s: %.3f (takes %d, learned right %d, %s right %d)\n", name, t.t, t.taken, t.learned_right, alt,
                  t.alternative_right);
  };
  show("min_confidence (rule parser reads NOOP)", tn, "NOOP");
  show("override_confidence (rule parse differs)", to, "rule");
  std::printf("  %-14s %22s %30s\n", "confidence >=", "NOOP branch taken/right", "disagreement taken/learned/rule");
  auto a1 = out["rule_noop_branch"], a2 = out["disagreement_branch"];
  for (std::size_t k = 0; k < a1.size(); ++k)
    std::printf("  %-14.0f %15d / %-6d %19d / %d / %d\n", a1[k]["min_confidence"].get<double>(), a1[k]["taken"].get<int>(),
                a1[k]["learned_right"].get<int>(), a2[k]["taken"].get<int>(), a2[k]["learned_right"].get<int>(),
                a2[k]["rule_right"].get<int>());
  return 0;
}

}  // namespace

const char* const kNluUsage =
    "usage: droidlet nlu generate [--n 100] [--seed 0]\n"
    "       droidlet nlu train [--n 120000] [--seed 1] [--epochs 8] [--held-out 2000] [--bits 21] [--extra FILE.jsonl]... [--out FILE]\n"
    "       droidlet nlu compare --data FILE.jsonl [--format F,...] [--model FILE] [--dump OUT.jsonl]\n"
    "       droidlet nlu calibrate [--data FILE.jsonl,...] [--generated 4000] [--seed 7] [--model FILE] [--target 0.97] [--json]\n"
    "  generate: template chats with their logical forms, one JSON record a line;\n"
    "  train: the learned parser's model (default: the committed one) and its held-out exact match;\n"
    "  compare: the rule, learned and default parsers on the same records;\n"
    "  calibrate: nlu/default's min_confidence and override_confidence from held-out generated pairs and FILEs.\n";

int cmd_nlu(const std::vector<std::string>& args) {
  if (args.empty()) return usage_error("nlu: expected a subcommand (generate, train, compare, calibrate)");
  if (args[0] == "generate") return cmd_generate(args);
  if (args[0] == "train") return cmd_train(args);
  if (args[0] == "compare") return cmd_compare(args);
  if (args[0] == "calibrate") return cmd_calibrate(args);
  return usage_error("nlu: unknown subcommand '" + args[0] + "' (known: generate, train, compare, calibrate)");
}

}  // namespace droidlet::cli
