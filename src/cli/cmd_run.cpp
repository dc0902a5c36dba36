// `droidlet run SCENARIO.json [--report OUT.json] [--seed N] [--max-steps N] [--backend sim|minetest]`.
#include <cstdio>
#include <fstream>

#include "cli/commands.hpp"
#include "cli/scenario_check.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/agents/minetest_backend.hpp"
#include "droidlet/agents/scenario_backends.hpp"
#include "droidlet/scenario/scenario.hpp"
#ifdef DROIDLET_WITH_TRANSPORT
#include "cli/run_remote.hpp"
#endif

namespace droidlet::cli {

const char* const kRunUsage =
    "usage: droidlet run SCENARIO.json [--report OUT.json] [--seed N] [--max-steps N]\n"
    "                    [--backend sim|minetest] [--bridge-port P] [--check]\n"
    "                    [--body in-process|remote] [--domain N]\n"
    "  runs the scenario and prints its report (JSON; see docs/scenarios.md).\n"
    "  --check: compare the report with NAME.expect.json beside the file and print PASS/FAIL per\n"
    "  check instead of the report (exit 1 when one fails; --report still writes it).\n"
    "  --backend minetest runs a voxel scenario in a Minetest server started for the run\n"
    "  (or the bridge already listening on 127.0.0.1:P).\n"
    "  --body remote runs a locobot/habitat scenario with the body and its world in a child\n"
    "  `droidlet robot-server --lockstep --body sim` reached over DDS on loopback (domain N, default\n"
    "  derived from the process id); the report is the in-process one (docs/distributed.md).\n";

int cmd_run(const std::vector<std::string>& args) {
  std::string file, report_path, backend = "sim", body = "in-process";
  int domain = -1;
  bool check = false;
  agents::MinetestBackendOptions game;
  scenario::RunOptions opt;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= args.size()) throw ConfigError("", std::string(flag) + " needs a value");
      return args[++i];
    };
    try {
      if (a == "--report") report_path = value("--report");
      else if (a == "--check") check = true;
      else if (a == "--seed") opt.seed = std::stoull(value("--seed"));
      else if (a == "--max-steps") opt.max_steps = std::stoull(value("--max-steps"));
      else if (a == "--backend") backend = value("--backend");
      else if (a == "--body") body = value("--body");
      else if (a == "--domain") domain = std::stoi(value("--domain"));
      else if (a == "--bridge-port") game.bridge_port = std::stoi(value("--bridge-port"));
      else if (!a.empty() && a[0] == '-') return usage_error("run: unknown flag '" + a + "'");
      else if (file.empty()) file = a;
      else return usage_error("run: one scenario file at a time");
    } catch (const std::logic_error&) {
      return usage_error("run: " + a + " needs a number");
    }
  }
  if (file.empty()) return usage_error("run: no scenario file given (droidlet run SCENARIO.json)");
  if (backend != "sim" && backend != "minetest") return usage_error("run: --backend is sim or minetest, not '" + backend + "'");
  if (body != "in-process" && body != "remote") return usage_error("run: --body is in-process or remote, not '" + body + "'");
  if (domain != -1 && (domain < 0 || domain > 232)) return usage_error("run: --domain must be 0..232");
  nlohmann::json report, scenario_doc, expect;
  std::string expect_path = file;
  if (check) {
    const std::string ext = ".json";
    if (expect_path.size() > ext.size() && expect_path.compare(expect_path.size() - ext.size(), ext.size(), ext) == 0)
      expect_path.resize(expect_path.size() - ext.size());
    expect_path += ".expect.json";
    std::ifstream in(expect_path);
    if (!in) {
      std::fprintf(stderr, "droidlet run: --check needs %s beside the scenario; it does not exist\n", expect_path.c_str());
      return 2;
    }
    expect = nlohmann::json::parse(in, nullptr, false);
    if (expect.is_discarded()) {
      std::fprintf(stderr, "droidlet run: %s is not valid JSON\n", expect_path.c_str());
      return 2;
    }
    std::ifstream sin(file);
    scenario_doc = nlohmann::json::parse(sin, nullptr, false);
  }
  try {
    auto scn = scenario::load_scenario(file);
    scenario::BackendRegistry backends = agents::scenario_backends();
    if (backend == "minetest") {
      if (scn.agent != "voxel")
        throw ConfigError("agent", "--backend minetest runs voxel scenarios; this one is for the " + scn.agent + " agent");
      agents::register_minetest_backend(backends, game);  // replaces the simulated voxel world
    }
    if (body == "remote") {
      if (scn.agent != "locobot" && scn.agent != "habitat")
        throw ConfigError("agent", "--body remote runs locobot and habitat scenarios; this one is for the " + scn.agent + " agent");
#ifdef DROIDLET_WITH_TRANSPORT
      use_remote_robot_body(backends, RemoteRunOptions{file, domain});
#else
      throw ConfigError("", "--body remote needs the transport component (Cyclone DDS), which this build left out");
#endif
    }
    report = scenario::run_scenario(scn, backends, opt);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "droidlet run: %s\n", e.what());
    return 2;
  }
  std::string text = report.dump(2) + "\n";
  if (check && report_path.empty()) {
    std::printf("%s against %s:\n", file.c_str(), expect_path.c_str());
    return print_checks(stdout, scenario_doc, report, expect) == 0 ? 0 : 1;
  }
  if (report_path.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    std::ofstream out(report_path);
    if (!out || !(out << text)) {
      std::fprintf(stderr, "droidlet run: cannot write %s\n", report_path.c_str());
      return 1;
    }
  }
  if (check) {
    std::printf("%s against %s:\n", file.c_str(), expect_path.c_str());
    return print_checks(stdout, scenario_doc, report, expect) == 0 ? 0 : 1;
  }
  return 0;
}

}  // namespace droidlet::cli
