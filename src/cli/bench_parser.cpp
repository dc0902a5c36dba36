// `droidlet bench parser --data FILE.jsonl`: exact match as droidlet scores it (text_span
// dropped, fixed values unwrapped, triples as sets) per dialogue type, action type and overall,
// plus median and p99 latency, next to an always-NOOP baseline scored in the same run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "cli/parser_records.hpp"
#include "cli/registry_all.hpp"
#include "droidlet/core/component.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

namespace droidlet::cli {
namespace {

struct Tally {
  int n = 0, hit = 0, base = 0;
};

}  // namespace

int bench_parser(const std::vector<std::string>& args) {
  std::string data, parser_type = "nlu/default", mismatch_path;
  std::set<std::string> formats;
  bool json_out = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--data" && i + 1 < args.size()) data = args[++i];
    else if (args[i] == "--parser" && i + 1 < args.size()) parser_type = args[++i];
    else if (args[i] == "--format" && i + 1 < args.size()) formats = split_list(args[++i]);
    else if (args[i] == "--mismatches" && i + 1 < args.size()) mismatch_path = args[++i];
    else if (args[i] == "--json") json_out = true;
    else return usage_error("bench parser: unknown argument '" + args[i] + "'");
  }
  if (data.empty()) return usage_error("bench parser: --data FILE.jsonl is required");
  ParserRecords records(data, formats, "bench parser");

  // One JSON line per miss (utterance, expected, got; both in the scored text form), so failure
  // categories can be counted without re-running the parser.
  std::ofstream mismatches;
  if (!mismatch_path.empty()) {
    mismatches.open(mismatch_path);
    if (!mismatches) throw NotFoundError("bench parser: cannot write '" + mismatch_path + "'");
  }

  ComponentRegistry registry = full_registry();
  ComponentArgs cargs;
  cargs.type = parser_type;
  auto parser = registry.of<nlu::SemanticParser>().create(parser_type, cargs, nlohmann::json::object(), "parser");
  const nlohmann::json noop_key = nlu::scoring_key(nlu::noop());

  std::map<std::string, Tally> by_dialogue, by_action;
  Tally all;
  int droidlet_data = 0;  // records from droidlet's own data: the rule parser was written against them
  std::vector<double> lat_us;
  std::size_t failed = 0;
  while (auto r = records.next()) {
   try {
    const auto& rec = r->json;
    droidlet_data += rec.contains("generator_seed") || rec.value("source", "").rfind("droidlet/", 0) == 0;
    const auto& gold = r->gold();
    const auto& turns = r->turns;
    const auto history = r->history();
    auto t0 = std::chrono::steady_clock::now();
    nlohmann::json pred = parser->parse(turns.back(), history);
    lat_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    auto gk = nlu::scoring_key(nlu::to_text_form(gold, turns));
    auto pk = nlu::scoring_key(nlu::to_text_form(pred, turns));
    bool hit = gk == pk, base = gk == noop_key;
    if (!hit && mismatches.is_open())
      mismatches << nlohmann::json{{"utterance", rec["utterance"]}, {"expected", gk}, {"got", pk}}
                            .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                     << '\n';
    auto add = [&](Tally& t) { ++t.n; t.hit += hit; t.base += base; };
    add(all);
    add(by_dialogue[gold.value("dialogue_type", "?")]);
    std::set<std::string> types;
    if (gold.contains("action_sequence") && gold["action_sequence"].is_array())
      for (const auto& a : gold["action_sequence"])
        if (a.is_object() && a.contains("action_type") && a["action_type"].is_string()) types.insert(a["action_type"]);
    for (const auto& t : types) add(by_action[t]);
   } catch (const std::exception& e) {
    // One record that breaks the parser or the scorer is reported and counted, never fatal.
    ++failed;
    std::fprintf(stderr, "bench parser: %s: record failed: %s\n", data.c_str(), e.what());
   }
  }
  std::sort(lat_us.begin(), lat_us.end());
  auto pct = [&](double p) {
    if (lat_us.empty()) return 0.0;
    return lat_us[std::min(lat_us.size() - 1, static_cast<std::size_t>(p * (lat_us.size() - 1) + 0.5))];
  };
  auto rate = [](int a, int n) { return n ? static_cast<double>(a) / n : 0.0; };
  nlohmann::json out = {{"data", data},
                        {"parser", parser_type},
                        {"records", all.n},
                        {"skipped_lines", records.skipped()},
                        {"failed_records", failed},
                        {"exact_match", rate(all.hit, all.n)},
                        {"baseline_noop_exact_match", rate(all.base, all.n)},
                        {"latency_median_ms", pct(0.5) / 1000},
                        {"latency_p99_ms", pct(0.99) / 1000},
                        {"measures", droidlet_data ? "fit: droidlet's data is the parser's development set" : "held-out"}};
  for (auto& [k, t] : by_dialogue) out["by_dialogue_type"][k] = {{"n", t.n}, {"exact_match", rate(t.hit, t.n)}};
  for (auto& [k, t] : by_action) out["by_action_type"][k] = {{"n", t.n}, {"exact_match", rate(t.hit, t.n)}};
  if (json_out) {
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }
  std::printf("parser %s on %s (%d records)\n", parser_type.c_str(), data.c_str(), all.n);
  std::printf("  %-24s %8s %10s %14s\n", "group", "n", "exact", "baseline NOOP");
  auto row = [&](const std::string& name, const Tally& t) {
    std::printf("  %-24s %8d %9.1f%% %13.1f%%\n", name.c_str(), t.n, 100 * rate(t.hit, t.n), 100 * rate(t.base, t.n));
  };
  row("overall", all);
  for (auto& [k, t] : by_dialogue) row("dialogue " + k, t);
  for (auto& [k, t] : by_action) row("action " + k, t);
  if (records.skipped() + failed > 0)
    std::printf("  %zu lines skipped (not records), %zu records failed (reported above)\n", records.skipped(), failed);
  std::printf("  latency: median %.3f ms, p99 %.3f ms\n", pct(0.5) / 1000, pct(0.99) / 1000);
  if (droidlet_data)
    std::printf("  note: %d records are droidlet's data, the rule parser's development set: this measures fit, "
                "not how it reads new wording (tests/data/nlu/frozen_test.jsonl does)\n", droidlet_data);
  return 0;
}

}  // namespace droidlet::cli
