// Entry point of the droidlet command-line program.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/version.hpp"

namespace droidlet::cli {

#ifdef DROIDLET_WITH_TRANSPORT
int cmd_robot_server(const std::vector<std::string>& args);  // cmd_robot_server.cpp (transport)
int cmd_dds_keys(const std::vector<std::string>& args);      // cmd_dds_keys.cpp (transport)
extern const char* const kRobotServerUsage;
extern const char* const kDdsKeysUsage;
int cmd_perception_worker(const std::vector<std::string>& args);  // cmd_perception_worker.cpp (transport)
extern const char* const kPerceptionWorkerUsage;
#endif

const char* const kHelpUsage =
    "usage: droidlet help [COMMAND | --list]\n"
    "  without arguments: every command with one line about it; with COMMAND: that command's flags\n"
    "  (the same as droidlet COMMAND --help); --list: the command names, one a line.\n";
const char* const kVersionUsage = "usage: droidlet version\n  prints the library version (also droidlet --version).\n";

namespace {
// The command main() dispatched to, so a usage error names that command's own flags.
const Command* g_running = nullptr;
}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> kCommands = {
      {"help", "show this help", kHelpUsage, cmd_help},
      {"version", "print the library version", kVersionUsage, cmd_version},
      {"demo", "run the demo agent and say what it did", kDemoUsage, cmd_demo},
      {"components", "list registered component types as JSON", kComponentsUsage, cmd_components},
      {"bench", "run a benchmark (droidlet bench --list)", kBenchUsage, cmd_bench},
      {"run", "run a scenario file and print its report", kRunUsage, cmd_run},
      {"parse", "parse chat into a logical form (--spans, --jsonl)", kParseUsage, cmd_parse},
      {"nlu", "language tools: nlu generate --n N --seed S, nlu train [--n N] [--seed S] [--epochs E] [--out FILE], nlu compare --data F [--format ..] [--dump R]", kNluUsage, cmd_nlu},
      {"zoo", "model zoo: list, fetch [ID...], verify [ID...]", kZooUsage, cmd_zoo},
      {"serve", "an example agent with the web dashboard: serve --agent voxel|locobot|habitat", kServeUsage, cmd_serve},
      {"play", "the voxel agent in a real game people join: play minetest (--help)", kPlayUsage, cmd_play},
#ifdef DROIDLET_WITH_TRANSPORT
      {"robot-server", "the simulated robot served on ROS 2 topics over DDS: robot-server --world FILE", kRobotServerUsage, cmd_robot_server},
      {"dds-keys", "DDS Security files (CA, identities, signed governance and permissions): dds-keys DIR", kDdsKeysUsage, cmd_dds_keys},
      {"perception-worker", "a perception module in its own process, on frames over DDS: perception-worker --module TYPE", kPerceptionWorkerUsage, cmd_perception_worker},
#endif
  };
  return kCommands;
}

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: droidlet COMMAND [ARGS...]   (droidlet COMMAND --help: its flags)\n\ncommands:\n");
  std::fprintf(out, "  %-12s %s\n", "test", "build and run every test (launcher only)");
  for (const auto& c : commands()) std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "droidlet: %s\n", message.c_str());
  if (g_running != nullptr)
    std::fputs(g_running->usage, stderr);
  else
    print_usage(stderr);
  return 2;
}

int cmd_help(const std::vector<std::string>& args) {
  if (args.size() > 1) return usage_error("help takes one COMMAND at most");
  if (args.empty()) {
    print_usage(stdout);
    return 0;
  }
  if (args[0] == "--list") {
    for (const auto& c : commands()) std::printf("%s\n", c.name);
    return 0;
  }
  for (const auto& c : commands()) {
    if (args[0] != c.name) continue;
    std::fputs(c.usage, stdout);
    return 0;
  }
  return usage_error("help: unknown command '" + args[0] + "' (droidlet help --list)");
}

int cmd_version(const std::vector<std::string>& args) {
  if (!args.empty()) return usage_error("version takes no arguments");
  std::printf("droidlet %s\n", kVersion);
  return 0;
}

}  // namespace droidlet::cli

int main(int argc, char** argv) {
  using namespace droidlet::cli;
  if (argc < 2) return usage_error("no command given");
  std::string name = argv[1];
  if (name == "-h" || name == "--help") name = "help";
  if (name == "--version") name = "version";
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : commands()) {
    if (name != c.name) continue;
    g_running = &c;
    // `--help` anywhere is the command's flags (also `nlu train --help`); only a benchmark
    // (`bench NAME --help`) answers it itself.
    const bool bench_own = name == "bench" && !args.empty() && args[0][0] != '-';
    const bool wants_help = std::any_of(args.begin(), args.end(), [](const std::string& a) { return a == "--help" || a == "-h"; });
    if (wants_help && !bench_own) {
      std::fputs(c.usage, stdout);
      return 0;
    }
    try {
      return c.run(args);
    } catch (const droidlet::ConfigError& e) {
      std::fprintf(stderr, "droidlet %s: %s\n", c.name, e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "droidlet %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  return usage_error("unknown command '" + name + "'");
}
