// `droidlet serve --agent voxel|locobot|habitat [--scenario FILE] [--host H] [--port P]
// [--token T] [--annotation-db FILE] [--rate STEPS_PER_S] [--steps N] [--seconds S]`: an example
// agent with the dashboard, stepped in real time until SIGINT/SIGTERM (or the step / time limit).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <thread>

#include "cli/commands.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "cli/serve_loop.hpp"
#include "droidlet/dashboard/dashboard_app.hpp"
#include "droidlet/dashboard/dashboard_server.hpp"

namespace droidlet::cli {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int run_dashboard_loop(dashboard::DashboardApp& app, double rate, std::uint64_t max_steps, double max_seconds,
                       const std::function<bool()>& before_step) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (app.server().port() == 0) app.start();  // the demo starts it itself to pick a free port
  std::printf("dashboard: %s\n", app.url().c_str());
  std::fflush(stdout);
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next = start;
  std::uint64_t steps = 0;
  while (!g_stop) {
    if (max_steps && steps >= max_steps) break;
    if (max_seconds > 0 && std::chrono::duration<double>(clock::now() - start).count() >= max_seconds) break;
    if (before_step && !before_step()) break;
    app.step();
    ++steps;
    next += period;
    auto now = clock::now();
    if (next < now) next = now;  // fell behind: do not try to catch up in a burst
    std::this_thread::sleep_until(next);
  }
  app.stop();
  std::printf("dashboard: stopped after %llu steps\n", static_cast<unsigned long long>(steps));
  return 0;
}

const char* const kServeUsage =
    "usage: droidlet serve [--agent voxel|locobot|habitat] [--scenario FILE] [--host 127.0.0.1] [--port 8000]\n"
    "                      [--token T] [--annotation-db FILE] [--rate 20] [--steps N] [--seconds S]\n"
    "  an example agent with the web dashboard. Without --scenario: voxel is a small world with a\n"
    "  cube, a tower and a cow; locobot a floor with a cup and a ball; habitat the two-room\n"
    "  apartment scene (apartment.obj from DROIDLET_SCENE_DIR, else the install's\n"
    "  share/droidlet/scenes, else the source tree's tests/data; the folder used is printed).\n"
    "  A host other than loopback needs --token (or DROIDLET_TOKEN); annotations are kept in\n"
    "  --annotation-db (or DROIDLET_ANNOTATION_DB). The page's clock message pauses and single-steps\n"
    "  the agent.\n";

int cmd_serve(const std::vector<std::string>& args) {
  dashboard::DashboardAppOptions opt;
  dashboard::DashboardConfig cfg;
  if (const char* t = std::getenv("DROIDLET_TOKEN")) cfg.token = t;
  // The flag wins over the variable; without either the annotations live in memory.
  if (const char* db = std::getenv("DROIDLET_ANNOTATION_DB"); db && *db) cfg.annotation_db = db;
  double rate = 20, seconds = 0;
  std::uint64_t steps = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&] { return flag_value(args, i, "serve: "); };
    try {
      if (a == "--agent") opt.agent = value();
      else if (a == "--scenario") opt.scenario = value();
      else if (a == "--host") cfg.host = value();
      else if (a == "--port") cfg.port = std::stoi(value());
      else if (a == "--token") cfg.token = value();
      else if (a == "--annotation-db") cfg.annotation_db = value();
      else if (a == "--rate") rate = std::stod(value());
      else if (a == "--steps") steps = std::stoull(value());
      else if (a == "--seconds") seconds = std::stod(value());
      else return usage_error("serve: unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      return usage_error("serve: " + a + " needs a number");
    }
  }
  if (!(rate > 0 && rate <= 1000)) return usage_error("serve: --rate must be in (0, 1000]");
  if (cfg.annotation_db.empty()) return usage_error("serve: --annotation-db needs a file name");
  dashboard::DashboardApp app(opt, cfg);
  // Which apartment a user is looking at, when it is not a scenario's: the install's or a checkout's.
  if (opt.scenario.empty() && opt.agent == "habitat")
    std::printf("habitat: the apartment scene from %s\n", dashboard::default_scene_dir().string().c_str());
  return run_dashboard_loop(app, rate, steps, seconds, {});
}

}  // namespace droidlet::cli
