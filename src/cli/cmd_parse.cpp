// `droidlet parse "TEXT"` / `--jsonl`: the default semantic parser from the command line.
#include <cstdio>
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "cli/registry_all.hpp"
#include "droidlet/core/component.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

namespace droidlet::cli {

const char* const kParseUsage =
    "usage: droidlet parse \"TEXT\" [--spans] [--parser TYPE]\n"
    "       droidlet parse --jsonl [--spans] [--parser TYPE] < LINES\n"
    "  prints the logical form of TEXT (or of each stdin line) as JSON.\n"
    "  --spans: keep word spans instead of the words; --parser: a parser component type\n"
    "  (default nlu/default; see droidlet components).\n";

int cmd_parse(const std::vector<std::string>& args) {
  bool spans = false, jsonl = false;
  std::string parser_type = "nlu/default";
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--spans") spans = true;
    else if (args[i] == "--jsonl") jsonl = true;
    else if (args[i] == "--parser" && i + 1 < args.size()) parser_type = args[++i];
    else if (!args[i].empty() && args[i].rfind("--", 0) == 0) return usage_error("parse: unknown option '" + args[i] + "'");
    else texts.push_back(args[i]);
  }
  if (jsonl == !texts.empty()) return usage_error("parse: give one TEXT, or --jsonl to read lines from stdin");
  if (texts.size() > 1) return usage_error("parse: give the text as one argument (quote it)");
  ComponentRegistry registry = full_registry();
  ComponentArgs cargs;
  cargs.type = parser_type;
  cargs.name = parser_type;
  auto parser = registry.of<nlu::SemanticParser>().create(parser_type, cargs, nlohmann::json::object(), "parser");
  // Invalid UTF-8 is repaired (U+FFFD) before parsing, so every word can be printed as JSON.
  auto emit = [&](const std::string& raw) {
    const std::string text = is_valid_utf8(raw) ? raw : repair_utf8(raw);
    nlohmann::json lf = parser->parse(text);
    if (!spans) lf = nlu::to_text_form(lf, {text});
    std::printf("%s\n", lf.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  };
  if (!jsonl) {
    emit(texts[0]);
    return 0;
  }
  // One output line per input line; a line that fails prints {"error", "line"} in its place and
  // is reported on stderr, and the lines after it are still parsed.
  std::string line;
  std::size_t lineno = 0, failed = 0;
  while (std::getline(std::cin, line)) {
    ++lineno;
    if (!is_valid_utf8(line)) std::fprintf(stderr, "parse: line %zu: invalid UTF-8 replaced by U+FFFD\n", lineno);
    try {
      emit(line);
    } catch (const std::exception& e) {
      ++failed;
      std::fprintf(stderr, "parse: line %zu: %s\n", lineno, e.what());
      nlohmann::json err = {{"error", e.what()}, {"line", lineno}};
      std::printf("%s\n", err.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    }
  }
  std::fflush(stdout);
  return failed == 0 ? 0 : 1;
}

}  // namespace droidlet::cli
