// `droidlet parse "TEXT"` / `--jsonl`: the default semantic parser from the command line.
#include <cstdio>
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "cli/registry_all.hpp"
#include "droidlet/core/component.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

namespace droidlet::cli {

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
  auto emit = [&](const std::string& text) {
    nlohmann::json lf = parser->parse(text);
    if (!spans) lf = nlu::to_text_form(lf, {text});
    std::printf("%s\n", lf.dump().c_str());
  };
  if (!jsonl) {
    emit(texts[0]);
    return 0;
  }
  std::string line;
  while (std::getline(std::cin, line)) emit(line);
  std::fflush(stdout);
  return 0;
}

}  // namespace droidlet::cli
