#pragma once
// The (utterance, logical form) JSONL records that `bench parser` and `nlu compare` score: one
// reader, so both count the same records the same way.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"

namespace droidlet::cli {

// "a,b" → {"a", "b"} (the --format list).
inline std::set<std::string> split_list(const std::string& text) {
  std::set<std::string> out;
  std::stringstream ss(text);
  for (std::string f; std::getline(ss, f, ',');)
    if (!f.empty()) out.insert(f);
  return out;
}

// One scored record: its JSON, the turns of a multi-turn utterance (" <SEP> "; the last is the
// chat to parse, the ones before are the history) and the gold logical form.
struct ParserRecord {
  nlohmann::json json;
  std::vector<std::string> turns;
  std::vector<std::string> history() const { return {turns.begin(), turns.end() - 1}; }
  const nlohmann::json& gold() const { return json["logical_form"]; }
};

// Reads `path` line by line; keeps commands whose `format` starts with one of `formats` (all when
// empty). A line that is not a record is reported on stderr with its file and line, and skipped.
class ParserRecords {
 public:
  ParserRecords(const std::string& path, std::set<std::string> formats, const std::string& who)
      : path_(path), formats_(std::move(formats)), in_(path) {
    if (!in_) throw NotFoundError(who + ": cannot open '" + path + "'");
  }
  std::optional<ParserRecord> next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++lineno_;
      if (line.empty()) continue;
      // A bad record is reported (file:line: reason) and skipped: one line never costs the rest.
      std::string error;
      auto parsed = try_parse_json(line, error);
      if (!parsed) {
        skip("invalid JSON " + error);
        continue;
      }
      nlohmann::json rec = std::move(*parsed);
      if (!rec.is_object() || !rec.contains("utterance") || !rec["utterance"].is_string() ||
          !rec.contains("logical_form")) {
        skip("expected a JSON object with utterance and logical_form");
        continue;
      }
      if (!formats_.empty()) {
        const std::string fmt = rec.value("format", "");
        bool keep = false;
        for (const auto& f : formats_) keep = keep || fmt.rfind(f, 0) == 0;  // head_resolved matches head_resolved_text
        if (!keep) continue;
      }
      if (rec.value("kind", "command") != "command" || !rec["logical_form"].is_object()) continue;
      ParserRecord r;
      r.turns = split_turns(rec["utterance"].get<std::string>());
      r.json = std::move(rec);
      return r;
    }
    return std::nullopt;
  }
  // Lines skipped as not being records (each reported on stderr when read).
  std::size_t skipped() const { return skipped_; }

 private:
  void skip(const std::string& why) {
    ++skipped_;
    std::fprintf(stderr, "%s:%d: skipped: %s\n", path_.c_str(), lineno_, why.c_str());
  }

  static std::vector<std::string> split_turns(const std::string& u) {
    std::vector<std::string> out;
    const std::string sep = " <SEP> ";
    std::size_t pos = 0;
    for (auto k = u.find(sep); k != std::string::npos; pos = k + sep.size(), k = u.find(sep, pos))
      out.push_back(u.substr(pos, k - pos));
    out.push_back(u.substr(pos));
    return out;
  }

  std::string path_;
  std::set<std::string> formats_;
  std::ifstream in_;
  int lineno_ = 0;
  std::size_t skipped_ = 0;
};

}  // namespace droidlet::cli
