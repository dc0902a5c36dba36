// Entry point of the droidlet command-line program.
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
#endif

const std::vector<Command>& commands() {
  static const std::vector<Command> kCommands = {
      {"help", "show this help", cmd_help},
      {"version", "print the library version", cmd_version},
      {"demo", "run the demo agent and say what it did", cmd_demo},
      {"components", "list registered component types as JSON", cmd_components},
      {"bench", "run a benchmark (droidlet bench --list)", cmd_bench},
      {"run", "run a scenario file and print its report", cmd_run},
      {"parse", "parse chat into a logical form (--spans, --jsonl)", cmd_parse},
      {"nlu", "language tools: nlu generate --n N --seed S, nlu train [--n N] [--seed S] [--epochs E] [--out FILE], nlu compare --data F [--format ..] [--dump R]", cmd_nlu},
      {"zoo", "model zoo: list, fetch [ID...], verify [ID...]", cmd_zoo},
      {"serve", "an example agent with the web dashboard: serve --agent voxel|locobot|habitat", cmd_serve},
      {"play", "the voxel agent in a real game people join: play minetest (--help)", cmd_play},
#ifdef DROIDLET_WITH_TRANSPORT
      {"robot-server", "the simulated robot served on ROS 2 topics over DDS: robot-server --world FILE", cmd_robot_server},
      {"dds-keys", "DDS Security files (CA, identities, signed governance and permissions): dds-keys DIR", cmd_dds_keys},
#endif
  };
  return kCommands;
}

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: droidlet COMMAND [ARGS...]\n\ncommands:\n");
  std::fprintf(out, "  %-12s %s\n", "test", "build and run every test (launcher only)");
  for (const auto& c : commands()) std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "droidlet: %s\n", message.c_str());
  print_usage(stderr);
  return 2;
}

int cmd_help(const std::vector<std::string>& args) {
  if (!args.empty()) return usage_error("help takes no arguments");
  print_usage(stdout);
  return 0;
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
