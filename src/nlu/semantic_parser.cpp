// The SemanticParser contract, text-form conversion and scoring, the structural check, and the
// registered parsers ("nlu/ground_truth", "nlu/grammar", "nlu/default").
#include "droidlet/nlu/semantic_parser.hpp"

#include <algorithm>
#include <fstream>
#include <mutex>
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

std::optional<Reading> SemanticParser::best_reading(const ParseRequest& request) {
  try {
    auto r = on_best_reading(request);
    if (r && !check_logical_form(r->logical_form).empty()) return std::nullopt;
    return r;
  } catch (...) {
    return std::nullopt;  // a reading is a courtesy; failing to find one is no error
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
    {"OTHERACTION", {"reference_object", "location", "repeat", "replace"}},
    {"MODIFY", {"reference_object", "modify_dict", "location", "replace"}}};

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

// Reads `utterance|json` lines or JSONL pairs; a bad line is an error naming the file and line.
std::unordered_map<std::string, json> load_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw NotFoundError("ground-truth table '" + file.string() + "' cannot be opened");
  std::unordered_map<std::string, json> table;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(n) + ": ";
    std::string text;
    json lf;
    if (line[0] == '{') {  // JSONL, as the dashboard exports and `nlu train --extra` reads
      json j = json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) throw ParseError(where + "invalid JSON");
      const char* key = j.contains("text") ? "text" : "utterance";
      if (!j.contains(key) || !j[key].is_string()) throw ParseError(where + "text: expected a string");
      if (!j.contains("logical_form")) throw ParseError(where + "logical_form: missing");
      text = j[key].get<std::string>();
      lf = j["logical_form"];
    } else {
      auto bar = line.find('|');
      if (bar == std::string::npos) throw ParseError(where + "expected 'utterance|json' or a JSON object");
      lf = json::parse(line.substr(bar + 1), nullptr, false);
      if (lf.is_discarded()) throw ParseError(where + "invalid JSON");
      text = line.substr(0, bar);
    }
    auto bad = check_logical_form(lf);
    if (!bad.empty()) throw ParseError(where + bad);
    table[table_key(text)] = lf;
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
    std::string path;  ///< `utterance|json` or JSONL lines, relative to the agent's base directory
    void load(ConfigReader& r) {
      r.require("path", path);
      r.finish();
    }
  };
  GroundTruthParser(const ComponentArgs& args, Config c) : table_(resolve(args, c.path)) {}

 protected:
  json on_parse(const ParseRequest& request) override { return table_.find(request.text).value_or(noop()); }

 private:
  GroundTruthTable table_;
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
  /// Shares a table that others teach (make_default_parser(table)).
  void set_table(std::shared_ptr<GroundTruthTable> table) { table_ = std::move(table); }
  DefaultParser(const ComponentArgs& args, Config c) {
    if (!c.ground_truth.empty()) table_ = std::make_shared<GroundTruthTable>(resolve(args, c.ground_truth));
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
    if (table_) {
      if (auto taught = table_->find(text)) return *taught;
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
  // The best reading of a chat on_parse answered with NOOP (docs/nlu.md, "When a chat is not
  // understood"): first a relaxed rule parse, which reads the chat without words at its edges
  // (a leading address or filler, a trailing clause) or without one word inside it, the spans
  // mapped back to the chat; then the learned parser's parse below its confidence bar.
  std::optional<Reading> on_best_reading(const ParseRequest& request) override {
    const auto toks = detail::prepare(request.text);
    const long n = static_cast<long>(toks.size());
    if (n == 0 || n > 40) return std::nullopt;
    // Candidate sub-sequences as lists of kept token indices, most words kept first.
    std::vector<std::vector<long>> kept;
    auto window = [&](long b, long e) {
      std::vector<long> k;
      for (long i = b; i < e; ++i) k.push_back(i);
      return k;
    };
    for (long drop = 1; drop <= std::min<long>(4, n - 1); ++drop) {
      for (long b = 0; b <= drop; ++b) kept.push_back(window(b, n - (drop - b)));
      if (drop == 1)
        for (long d = 1; d + 1 < n; ++d) {
          auto k = window(0, n);
          k.erase(k.begin() + d);
          kept.push_back(std::move(k));
        }
    }
    for (const auto& k : kept) {
      std::vector<std::string> sub;
      for (long i : k) sub.push_back(toks[static_cast<std::size_t>(i)]);
      json lf = detail::grammar_parse_dialogue(sub, request.history, &lexicon_);
      if (lf == noop() || !well_formed(lf)) continue;
      remap_spans(lf, k);
      if (!well_formed(lf)) continue;
      std::string dropped;
      for (long i = 0, j = 0; i < n; ++i) {
        if (j < static_cast<long>(k.size()) && k[static_cast<std::size_t>(j)] == i) {
          ++j;
          continue;
        }
        dropped += (dropped.empty() ? "'" : " '") + toks[static_cast<std::size_t>(i)] + "'";
      }
      return Reading{lf, "relaxed rule parse without " + dropped};
    }
    // The learned parser answers every chat with something; its reading is worth offering only
    // where most words are English it could have read (WordNet words or short function words),
    // not made-up words it copied into a span.
    long known = 0;
    for (const auto& t : toks) known += t.size() <= 3 || lexicon_.is_verb(t) || lexicon_.is_noun(t) ? 1 : 0;
    if (learned_ && known * 2 >= n) {
      ScoredParse p = learned_->parse_scored(request.text, request.history);
      if (p.valid && p.logical_form != noop() && well_formed(p.logical_form))
        return Reading{p.logical_form, fmt_learned(p)};
    }
    return std::nullopt;
  }

 private:
  std::string fmt_learned(const ScoredParse& p) const {
    std::ostringstream out;
    out << "learned parser's reading below its bar (confidence " << p.confidence << ", needs " << min_confidence_;
    if (p.unexplained > 0) out << "; " << p.unexplained << " unknown word" << (p.unexplained == 1 ? "" : "s");
    out << ")";
    return out.str();
  }

  // Spans of sentence 0 index the kept tokens; map them back to the chat's own tokens.
  static void remap_spans(json& v, const std::vector<long>& kept) {
    auto at = [&](long i) {
      return i >= 0 && i < static_cast<long>(kept.size()) ? kept[static_cast<std::size_t>(i)] : i;
    };
    if (is_span(v)) {
      if (v[0].get<long>() == 0) v = json::array({0, json::array({at(v[1][0].get<long>()), at(v[1][1].get<long>())})});
      return;
    }
    if (v.is_object())
      for (auto it = v.begin(); it != v.end(); ++it) remap_spans(it.value(), kept);
    else if (v.is_array())
      for (auto& x : v) remap_spans(x, kept);
  }

  std::shared_ptr<GroundTruthTable> table_;
  std::unique_ptr<LearnedParser> learned_;
  double min_confidence_ = 0;
  double override_confidence_ = -1;
  detail::Lexicon lexicon_;
};

}  // namespace

struct GroundTruthTable::Impl {
  mutable std::mutex mutex;
  std::filesystem::path file;  // empty: no file
  std::filesystem::file_time_type mtime{};
  std::uintmax_t file_size = 0;
  std::unordered_map<std::string, json> from_file, added;
  std::string error;

  // Re-reads the file when its time or size changed; keeps the last good contents on failure.
  void refresh() {
    if (file.empty()) return;
    std::error_code ec;
    auto t = std::filesystem::last_write_time(file, ec);
    if (ec) {
      error = "ground-truth table '" + file.string() + "' cannot be read: " + ec.message();
      return;
    }
    auto size = std::filesystem::file_size(file, ec);
    if (t == mtime && size == file_size) return;
    try {
      from_file = load_table(file);
      mtime = t;
      file_size = size;
      error.clear();
    } catch (const Error& e) {
      error = e.what();
      mtime = t;  // do not re-read a bad file on every lookup; the next edit is read again
      file_size = size;
    }
  }
};

GroundTruthTable::GroundTruthTable() : impl_(std::make_unique<Impl>()) {}

GroundTruthTable::GroundTruthTable(std::filesystem::path file) : impl_(std::make_unique<Impl>()) {
  impl_->from_file = load_table(file);  // the first read's errors are the caller's
  impl_->file = std::move(file);
  impl_->mtime = std::filesystem::last_write_time(impl_->file);
  impl_->file_size = std::filesystem::file_size(impl_->file);
}

GroundTruthTable::~GroundTruthTable() = default;

void GroundTruthTable::add(const std::string& text, const json& logical_form) {
  auto bad = check_logical_form(logical_form);
  if (!bad.empty()) throw ParseError(bad);
  (void)dsl::parse_logical_form(logical_form);  // the typed reader's ParseError names the path
  const std::string key = table_key(text);
  if (key.empty()) throw ParseError("text: empty after pre-processing");
  std::lock_guard lock(impl_->mutex);
  impl_->added[key] = logical_form;
}

std::optional<json> GroundTruthTable::find(const std::string& text) {
  const std::string key = table_key(text);
  std::lock_guard lock(impl_->mutex);
  impl_->refresh();
  if (auto it = impl_->added.find(key); it != impl_->added.end()) return it->second;
  if (auto it = impl_->from_file.find(key); it != impl_->from_file.end()) return it->second;
  return std::nullopt;
}

std::size_t GroundTruthTable::size() const {
  std::lock_guard lock(impl_->mutex);
  std::size_t n = impl_->added.size();
  for (const auto& [k, v] : impl_->from_file) n += impl_->added.count(k) ? 0 : 1;
  return n;
}

std::string GroundTruthTable::last_error() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error;
}

std::unique_ptr<SemanticParser> make_default_parser() {
  static const ComponentArgs args;
  return std::make_unique<DefaultParser>(args, DefaultParser::Config{});
}

std::unique_ptr<SemanticParser> make_default_parser(std::shared_ptr<GroundTruthTable> table) {
  static const ComponentArgs args;
  auto p = std::make_unique<DefaultParser>(args, DefaultParser::Config{});
  p->set_table(std::move(table));
  return p;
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
