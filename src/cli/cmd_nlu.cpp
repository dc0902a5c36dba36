// `droidlet nlu generate --n N --seed S`: JSON Lines of generated (utterance, logical form) pairs.
#include <cstdio>
#include <string>

#include "cli/commands.hpp"
#include "droidlet/nlu/generator.hpp"

namespace droidlet::cli {

int cmd_nlu(const std::vector<std::string>& args) {
  if (args.empty()) return usage_error("nlu: expected a subcommand (generate)");
  if (args[0] != "generate") return usage_error("nlu: unknown subcommand '" + args[0] + "' (known: generate)");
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

}  // namespace droidlet::cli
