#pragma once
// The droidlet command-line program: one table of subcommands; each lives in cmd_<name>.cpp.
#include <cstdio>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"

namespace droidlet::cli {

/// A subcommand: `droidlet NAME ARGS...`.
struct Command {
  const char* name;     ///< what the user types
  const char* summary;  ///< one line for `droidlet help`
  const char* usage;    ///< the flags, for `droidlet NAME --help`, `droidlet help NAME` and usage errors
  int (*run)(const std::vector<std::string>& args);  ///< returns the exit status
};

/// Every subcommand, in the order `help` lists them.
const std::vector<Command>& commands();
/// Prints `message` and the running command's usage (the program's outside one) to stderr;
/// returns 2 (the exit status for bad usage).
int usage_error(const std::string& message);
/// Prints the usage to `out`.
void print_usage(std::FILE* out);

// Each command's usage text, defined beside the command so flags and their help change together.
extern const char* const kHelpUsage;
extern const char* const kVersionUsage;
extern const char* const kDemoUsage;
extern const char* const kComponentsUsage;
extern const char* const kBenchUsage;
extern const char* const kRunUsage;
extern const char* const kParseUsage;
extern const char* const kNluUsage;
extern const char* const kZooUsage;
extern const char* const kServeUsage;
extern const char* const kPlayUsage;

int cmd_help(const std::vector<std::string>& args);
int cmd_version(const std::vector<std::string>& args);
int cmd_demo(const std::vector<std::string>& args);
int cmd_components(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args);
int cmd_parse(const std::vector<std::string>& args);
int cmd_nlu(const std::vector<std::string>& args);
int cmd_zoo(const std::vector<std::string>& args);
int cmd_serve(const std::vector<std::string>& args);
int cmd_play(const std::vector<std::string>& args);

/// The value after the flag at args[i], advancing i past it: the one reader of a flag's value for
/// every command, so that a missing value is the same ConfigError ("PREFIX--flag needs a value").
inline std::string flag_value(const std::vector<std::string>& args, std::size_t& i, const std::string& prefix) {
  if (i + 1 >= args.size()) throw ConfigError("", prefix + args[i] + " needs a value");
  return args[++i];
}

}  // namespace droidlet::cli
