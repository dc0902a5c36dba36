// The SemanticParser contract, text-form conversion and scoring, the structural check, and the
// registered parsers ("nlu/ground_truth", "nlu/grammar", "nlu/default").
#include "droidlet/nlu/semantic_parser.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <unordered_map>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "droidlet/nlu/learned_parser.hpp"
#include "nlu/grammar.hpp"
#include "nlu/lexicon.hpp"
#include "nlu/text.hpp"

namespace droidlet::nlu {

using nlohmann::json;

json noop() { return {{"dialogue_type", "NOOP"}}; }

json SemanticParser::parse(const ParseRequest& request) {
  try {
    json lf = on_parse(request);
    if (!check_logical_form(lf).empty()) return noop();
    return lf;
  } catch (...) {
    // A parser must answer every chat; a failure inside one is a NOOP, not an agent crash.
    return noop();
  }
}

std::vector<std::string> tokens_of(const std::string& text) { return detail::prepare(text); }

namespace {

bool is_span(const json& v) {
  return v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array() && v[1].size() == 2 &&
         v[1][0].is_number_integer() && v[1][1].is_number_integer();
}

json text_form(const json& v, const std::vector<std::vector<std::string>>& toks) {
  if (is_span(v)) {
    long s = v[0].get<long>();
    long idx = static_cast<long>(toks.size()) - 1 - s;
    if (idx < 0 || idx >= static_cast<long>(toks.size())) return "";
    return detail::span_text(toks[static_cast<std::size_t>(idx)], v[1][0].get<long>(), v[1][1].get<long>());
  }
  if (v.is_object()) {
    if (v.size() == 1 && v.contains("fixed_value")) return v["fixed_value"];
    json out = json::object();
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.key() == "text_span") continue;
      out[it.key()] = text_form(it.value(), toks);
    }
    return out;
  }
  if (v.is_array()) {
    json out = json::array();
    for (const auto& x : v) out.push_back(text_form(x, toks));
    return out;
  }
  return v;
}

bool chat_has(const std::vector<std::string>& toks, std::initializer_list<const char*> ws) {
  for (const auto& t : toks)
    for (const char* w : ws)
      if (t == w) return true;
  return false;
}

void resolve_deictic(json& v, bool deictic) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) resolve_deictic(it.value(), deictic);
    if (v.contains("filters") && v["filters"].is_object()) {
      json& f = v["filters"];
      if (f.value("contains_coreference", "") == "yes" && deictic) {
        f.erase("contains_coreference");
        f["selector"]["location"] = {{"reference_object", {{"special_reference", {{"fixed_value", "SPEAKER_LOOK"}}}}}};
      }
    }
  } else if (v.is_array()) {
    for (auto& x : v) resolve_deictic(x, deictic);
  }
}

// Text written into a gold form ("meters", "Laurens") against a predicted span, which reads as
// lemmatised lower-case words ("meter", "lauren"): both go through the span lemmatiser, so a
// span on the right words scores as right. Only keys that hold the speaker's words; fixed values
// stay exact.
void normalise_text_leaves(json& v) {
  static const std::set<std::string> kTextKeys = {"obj_text", "subj_text", "has_measure", "comparison_measure"};
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.value().is_string() && kTextKeys.count(it.key())) {
        std::istringstream words(it.value().get<std::string>());
        std::string w, out;
        while (words >> w) out += (out.empty() ? "" : " ") + dsl::lemmatize(w);  // lower-cased too
        it.value() = out;
      } else {
        normalise_text_leaves(it.value());
      }
    }
  } else if (v.is_array()) {
    for (auto& x : v) normalise_text_leaves(x);
  }
}

void sort_triples(json& v) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) sort_triples(it.value());
    if (v.contains("triples") && v["triples"].is_array()) {
      auto& arr = v["triples"];
      std::vector<json> items(arr.begin(), arr.end());
      std::sort(items.begin(), items.end(), [](const json& a, const json& b) { return a.dump() < b.dump(); });
      arr = json(items);
    }
  } else if (v.is_array()) {
    for (auto& x : v) sort_triples(x);
  }
}

const std::set<std::string> kDialogueTypes = {"HUMAN_GIVE_COMMAND", "GET_MEMORY", "PUT_MEMORY", "NOOP",
                                              "GET_CAPABILITIES"};
const std::unordered_map<std::string, std::set<std::string>> kActionKeys = {
    {"BUILD", {"location", "schematic", "reference_object", "replace", "repeat", "remove_condition"}},
    {"SPAWN", {"reference_object", "location", "replace", "repeat"}},
    {"FILL", {"schematic", "reference_object", "replace"}},
    {"DESTROY", {"reference_object", "replace"}},
    {"MOVE", {"location", "stop_condition", "remove_condition", "replace"}},
    {"DIG", {"location", "schematic", "stop_condition", "replace", "remove_condition"}},
    {"FREEBUILD", {"reference_object", "location", "replace"}},
    {"DANCE", {"location", "dance_type", "stop_condition", "remove_condition", "replace", "dance_pattern"}},
    {"GET", {"reference_object", "receiver", "replace"}},
    {"SCOUT", {"reference_object", "replace"}},
    {"DROP", {"reference_object", "location", "replace"}},
    {"STOP", {"target_action_type"}},
    {"RESUME", {"target_action_type"}},
    {"UNDO", {"target_action_type"}},
    {"OTHERACTION", {"reference_object", "location", "repeat", "replace"}}};

std::string check_leaves(const json& v, const std::string& path) {
  if (v.is_array()) {
    if (v.size() == 2 && v[0].is_number_integer() && v[1].is_array()) {
      if (!is_span(v)) return path + ": malformed span";
      if (v[1][0].get<long>() < 0 || v[1][1].get<long>() < v[1][0].get<long>()) return path + ": span out of order";
      return "";
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      auto r = check_leaves(v[i], path + "[" + std::to_string(i) + "]");
      if (!r.empty()) return r;
    }
  } else if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      auto r = check_leaves(it.value(), json_path(path, it.key()));
      if (!r.empty()) return r;
    }
  }
  return "";
}

}  // namespace

json to_text_form(const json& lf, const std::vector<std::string>& sentences) {
  std::vector<std::vector<std::string>> toks;
  for (const auto& s : sentences) toks.push_back(detail::prepare(s));
  return text_form(lf, toks);
}

json resolve_deictic_coreference(const json& lf, const std::string& chat) {
  json out = lf;
  resolve_deictic(out, chat_has(detail::prepare(chat), {"this", "that"}));
  return out;
}

json scoring_key(const json& text_form_lf) {
  json out = text_form_lf;
  normalise_text_leaves(out);
  sort_triples(out);
  return out;
}

std::string check_logical_form(const json& lf) {
  if (!lf.is_object()) return "logical form: expected an object";
  if (!lf.contains("dialogue_type") || !lf["dialogue_type"].is_string()) return "dialogue_type: missing";
  std::string dt = lf["dialogue_type"];
  if (!kDialogueTypes.count(dt)) return "dialogue_type: unknown value \"" + dt + "\"";
  if (dt == "HUMAN_GIVE_COMMAND") {
    if (!lf.contains("action_sequence") || !lf["action_sequence"].is_array() || lf["action_sequence"].empty())
      return "action_sequence: expected a non-empty array";
    for (std::size_t i = 0; i < lf["action_sequence"].size(); ++i) {
      const json& a = lf["action_sequence"][i];
      std::string p = "action_sequence[" + std::to_string(i) + "]";
      if (!a.is_object() || !a.contains("action_type") || !a["action_type"].is_string())
        return p + ".action_type: missing";
      auto it = kActionKeys.find(a["action_type"].get<std::string>());
      if (it == kActionKeys.end()) return p + ".action_type: unknown value \"" + a["action_type"].get<std::string>() + "\"";
      for (auto k = a.begin(); k != a.end(); ++k)
        if (k.key() != "action_type" && !it->second.count(k.key())) return p + "." + k.key() + ": unknown key";
    }
  } else if (dt == "GET_MEMORY") {
    if (!lf.contains("filters") || !lf["filters"].is_object()) return "filters: missing";
  } else if (dt == "PUT_MEMORY") {
    if (!lf.contains("upsert") || !lf["upsert"].is_object()) return "upsert: missing";
  }
  return check_leaves(lf, "");
}

namespace {

std::string table_key(const std::string& text) {
  std::string key;
  for (const auto& t : detail::prepare(text)) key += (key.empty() ? "" : " ") + t;
  return key;
}

// Reads `utterance|json` lines; a bad line is an error naming the file and line.
std::unordered_map<std::string, json> load_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw NotFoundError("ground-truth table '" + file.string() + "' cannot be opened");
  std::unordered_map<std::string, json> table;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    auto bar = line.find('|');
    if (bar == std::string::npos) throw ParseError(file.string() + ":" + std::to_string(n) + ": expected 'utterance|json'");
    json lf = json::parse(line.substr(bar + 1), nullptr, false);
    if (lf.is_discarded()) throw ParseError(file.string() + ":" + std::to_string(n) + ": invalid JSON");
    auto bad = check_logical_form(lf);
    if (!bad.empty()) throw ParseError(file.string() + ":" + std::to_string(n) + ": " + bad);
    table[table_key(line.substr(0, bar))] = lf;
  }
  return table;
}

std::filesystem::path resolve(const ComponentArgs& args, const std::string& p) {
  std::filesystem::path path(p);
  return path.is_absolute() || args.base_dir.empty() ? path : args.base_dir / path;
}

/// Exact match after pre-processing against a table of known commands.
class GroundTruthParser final : public SemanticParser {
 public:
  struct Config {
    std::string path;  ///< `utterance|json` lines, relative to the agent's base directory
    void load(ConfigReader& r) {
      r.require("path", path);
      r.finish();
    }
  };
  GroundTruthParser(const ComponentArgs& args, Config c) : table_(load_table(resolve(args, c.path))) {}

 protected:
  json on_parse(const ParseRequest& request) override {
    auto it = table_.find(table_key(request.text));
    return it == table_.end() ? noop() : it->second;
  }

 private:
  std::unordered_map<std::string, json> table_;
};

/// The rule parser as a component.
class GrammarComponent final : public SemanticParser {
 public:
  struct Config {
    void load(ConfigReader& r) { r.finish(); }
  };
  GrammarComponent(const ComponentArgs&, Config) {}

 protected:
  json on_parse(const ParseRequest& request) override {
    return detail::grammar_parse_dialogue(detail::prepare(request.text), request.history, &lexicon_);
  }

 private:
  detail::Lexicon lexicon_;
};

// The learned parser of a config: the file `model` names, else the library's embedded model.
std::unique_ptr<LearnedParser> load_learned(const ComponentArgs& args, const std::string& model) {
  if (!model.empty()) return LearnedParser::from_file(resolve(args, model));
  return LearnedParser::embedded();
}

/// The learned parser as a component.
class LearnedComponent final : public SemanticParser {
 public:
  struct Config {
    std::string model;  ///< optional model file (relative to the agent's base directory); default: embedded
    void load(ConfigReader& r) {
      r.get("model", model);
      r.finish();
    }
  };
  LearnedComponent(const ComponentArgs& args, Config c) : learned_(load_learned(args, c.model)) {}

 protected:
  json on_parse(const ParseRequest& request) override { return learned_->parse(request); }

 private:
  std::unique_ptr<LearnedParser> learned_;
};

// The schema check of the combination: the structural check, then the typed DSL reader, which
// knows every key and value of droidlet's HEAD DSL (dsl::parse_logical_form names what is wrong).
bool well_formed(const json& lf) {
  if (!check_logical_form(lf).empty()) return false;
  try {
    (void)dsl::parse_logical_form(lf);
    return true;
  } catch (const Error&) {
    return false;
  }
}

// nlu/default's thresholds as `droidlet nlu calibrate --data tests/data/nlu/dev.jsonl` sets them
// for the shipped model (docs/nlu.md, "Calibration"); retraining the model means recalibrating.
constexpr double kCalibratedMinConfidence = 55.7;
constexpr double kCalibratedOverrideConfidence = -1;

/// Table (when configured) → the learned parse where its calibrated confidence says it is right
/// more often than the rule parse it disagrees with → rule parser → where that gives NOOP, the
/// learned parser when every word is one it was trained on or one its parse copies, and its
/// confidence is high enough → NOOP. Both thresholds come from `droidlet nlu calibrate`.
class DefaultParser final : public SemanticParser {
 public:
  struct Config {
    std::string ground_truth;  ///< optional `utterance|json` table checked first
    std::string model;         ///< optional learned-parser model file; default: the embedded one
    /// On by default: it answers where the rule parser reads nothing (docs/nlu.md, "Measured").
    bool learned = true;
    /// The least confidence a learned parse needs where the rule parser reads NOOP (the model's
    /// tuned threshold when higher). A fallback that acts wrongly is worse than one that asks, so
    /// it answers only where the learned parser is as precise as the parser target (97%) on
    /// held-out data (`nlu calibrate --data tests/data/nlu/dev.jsonl`: 4,000 generated pairs of
    /// seed 7, never trained on, and the dev split; docs/nlu.md has the table).
    double min_confidence = kCalibratedMinConfidence;
    /// The least confidence at which a learned parse replaces a rule parse it disagrees with
    /// (negative: never); from the same calibration, where the learned parse is right on 97% of
    /// such disagreements and more often than the rule parse.
    double override_confidence = kCalibratedOverrideConfidence;
    void load(ConfigReader& r) {
      r.get("ground_truth", ground_truth);
      r.get("model", model);
      r.get("learned", learned);
      r.get("min_confidence", min_confidence);
      r.get("override_confidence", override_confidence);
      r.finish();
    }
  };
  DefaultParser(const ComponentArgs& args, Config c) {
    if (!c.ground_truth.empty()) table_ = load_table(resolve(args, c.ground_truth));
    // Without a model (a build before the first `nlu train`) the default is the grammar alone.
    if (c.learned && (!c.model.empty() || LearnedParser::has_embedded_model())) {
      learned_ = load_learned(args, c.model);
      min_confidence_ = std::max(c.min_confidence, learned_->confidence_threshold());
      override_confidence_ = c.override_confidence;
    }
  }

 protected:
  json on_parse(const ParseRequest& request) override {
    const std::string& text = request.text;
    const std::vector<std::string>& history = request.history;
    if (!table_.empty()) {
      auto it = table_.find(table_key(text));
      if (it != table_.end()) return it->second;
    }
    json lf = detail::grammar_parse_dialogue(detail::prepare(text), history, &lexicon_);
    if (!well_formed(lf)) lf = noop();
    if (!learned_ || (lf != noop() && override_confidence_ < 0)) return lf;
    // Where the rule parser reads nothing, the learned parser answers when it is confident
    // enough; over a rule parse only when it is very confident (the calibration's two branches).
    ScoredParse p = learned_->parse_scored(text, history);
    // A word the model never saw that its parse does not copy means it did not read the chat.
    if (!p.valid || p.unexplained > 0 || p.logical_form == noop() || !well_formed(p.logical_form)) return lf;
    const double needed = lf == noop() ? min_confidence_ : override_confidence_;
    if (needed >= 0 && p.confidence >= needed) return p.logical_form;
    return lf;
  }

 private:
  std::unordered_map<std::string, json> table_;
  std::unique_ptr<LearnedParser> learned_;
  double min_confidence_ = 0;
  double override_confidence_ = -1;
  detail::Lexicon lexicon_;
};

}  // namespace

std::unique_ptr<SemanticParser> make_default_parser() {
  static const ComponentArgs args;
  return std::make_unique<DefaultParser>(args, DefaultParser::Config{});
}

void register_components(ComponentRegistry& registry) {
  auto& r = registry.of<SemanticParser>("semantic parser");
  r.add<GroundTruthParser>("nlu/ground_truth", "exact match of pre-processed chat against a table of utterance|json lines",
                           {"table"});
  r.add<GrammarComponent>("nlu/grammar", "rule parser for the commands the agents need", {"heuristic"});
  r.add<LearnedComponent>("nlu/learned", "transition decoder over the linearised tree, trained on the generator",
                          {"learned"});
  r.add<DefaultParser>("nlu/default",
                       "ground-truth table, then the rule parser, the learned parser where the rule parser reads "
                       "nothing and the learned one is confident; NOOP otherwise",
                       {"heuristic", "learned"});
}

}  // namespace droidlet::nlu
