// `droidlet demo`: the voxel agent in a small world. On a terminal it serves the web dashboard
// (printing its address) and takes chats typed in the terminal too; `--no-dashboard` keeps the
// terminal-only session (type a chat, see the replies and a top-down view of the world). With
// input piped in it reads one chat per line; with no input it plays a short built-in
// conversation (`--dashboard` serves the page in these cases too).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "cli/commands.hpp"
#include "cli/serve_loop.hpp"
#include "droidlet/dashboard/dashboard_app.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::cli {
namespace {

std::shared_ptr<sim::VoxelWorld> demo_world() {
  auto doc = dashboard::default_voxel_world();
  return std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(doc, "world"));
}

// Says `chat` as the player and runs the agent until it is idle again; prints what it said.
void converse(agents::VoxelAgent& va, const std::string& chat) {
  Agent& a = va.agent();
  std::size_t said = a.said().size();
  a.push_chat(Chat{"you", chat, 0, 0, std::nullopt});
  a.step();  // the chat is taken before waiting for the agent to settle
  a.run_until([](const Agent& ag) {
    return ag.idle() || (ag.controller() && ag.controller()->awaiting_response_from("you"));
  }, 3000);
  for (std::size_t i = said; i < a.said().size(); ++i) std::printf("agent> %s\n", a.said()[i].text.c_str());
}

// The dashboard demo: the page on 127.0.0.1 (port 8000, or any free one when taken); lines
// typed in the terminal are chats too, and the agent's replies are printed.
int dashboard_demo() {
  dashboard::DashboardConfig cfg;
  if (const char* t = std::getenv("DROIDLET_TOKEN")) cfg.token = t;
  std::unique_ptr<dashboard::DashboardApp> app;
  try {
    app = std::make_unique<dashboard::DashboardApp>(dashboard::DashboardAppOptions{}, cfg);
    app->start();
  } catch (const ConfigError&) {
    cfg.port = 0;  // 8000 is taken
    app = std::make_unique<dashboard::DashboardApp>(dashboard::DashboardAppOptions{}, cfg);
    app->start();
  }
  auto lines = std::make_shared<std::pair<std::mutex, std::deque<std::string>>>();
  std::printf("libdroidlet demo: the voxel agent with its dashboard. Open the address below; you can also\n"
              "type chats here (\"build a red cube\", \"that is a chair\"), \"quit\" to leave.\n");
  std::thread([lines] {
    std::string line;
    while (std::getline(std::cin, line)) {
      std::lock_guard lock(lines->first);
      lines->second.push_back(line);
    }
  }).detach();
  Agent& a = app->agent();
  std::size_t said = a.said().size();
  return run_dashboard_loop(*app, 20, 0, 0, [&] {
    std::deque<std::string> todo;
    {
      std::lock_guard lock(lines->first);
      todo.swap(lines->second);
    }
    for (const auto& l : todo) {
      if (l == "quit" || l == "exit") return false;
      if (!l.empty()) a.push_chat(Chat{"you", l, a.now(), a.step_count(), std::nullopt});
    }
    for (; said < a.said().size(); ++said) std::printf("agent> %s\n", a.said()[said].text.c_str());
    std::fflush(stdout);
    return true;
  });
}

}  // namespace

const char* const kDemoUsage =
    "usage: droidlet demo [--dashboard | --no-dashboard]\n"
    "  the voxel agent in a small world; type chats to it (\"build a tower\", \"undo that\").\n"
    "  --dashboard: also serve the web dashboard (the default on a terminal);\n"
    "  --no-dashboard: the terminal only.\n";

int cmd_demo(const std::vector<std::string>& args) {
  bool dashboard = isatty(STDIN_FILENO) != 0, terminal_only = false;
  for (const auto& a : args) {
    if (a == "--dashboard") dashboard = true;
    else if (a == "--no-dashboard") terminal_only = true;
    else return usage_error("demo: unknown argument '" + a + "' (--dashboard, --no-dashboard)");
  }
  if (dashboard && !terminal_only) return dashboard_demo();
  auto world = demo_world();
  agents::VoxelAgent va(world);
  va.agent().run(2);
  const bool tty = isatty(STDIN_FILENO) != 0;
  std::printf("libdroidlet demo: the voxel agent. You are 'you' at (0, 63, 6), looking at (0, 62, -2).\n");
  std::vector<std::string> script;
  if (tty) {
    std::printf("Type a command (\"build a red cube\", \"go left 3\", \"how many cubes are there\", \"destroy that\"),\n"
                "\"look X Y Z\" to look somewhere else, \"quit\" to leave.\n\n%s\n",
                sim::top_down_view(*world, world->agent().at, 10).c_str());
  }
  std::string line;
  bool from_stdin = false;
  while (true) {
    if (tty) std::printf("you> "), std::fflush(stdout);
    if (!std::getline(std::cin, line)) break;
    from_stdin = true;
    if (line == "quit" || line == "exit") break;
    if (line.empty()) continue;
    if (line.rfind("look ", 0) == 0) {
      int x, y, z;
      if (std::sscanf(line.c_str() + 5, "%d %d %d", &x, &y, &z) == 3) {
        world->set_player_look("you", Eigen::Vector3i(x, y, z));
        std::printf("(you now look at %d %d %d)\n", x, y, z);
      } else {
        std::printf("(usage: look X Y Z)\n");
      }
      continue;
    }
    if (!tty) std::printf("you> %s\n", line.c_str());
    converse(va, line);
    if (tty) std::printf("%s\n", sim::top_down_view(*world, world->agent().at, 10).c_str());
  }
  if (!from_stdin && !tty) {
    for (const char* chat : {"hello", "how many cubes are there", "build a gold cube", "what color is the tower",
                             "that is my cube", "turn left", "the weather is good"}) {
      std::printf("you> %s\n", chat);
      converse(va, chat);
    }
    std::printf("%s\n", sim::top_down_view(*world, world->agent().at, 8).c_str());
  }
  const Agent& a = va.agent();
  std::printf("ran %llu steps (%.1f s of simulated time), %zu world cells changed, %zu failure(s) recorded; %s\n",
              static_cast<unsigned long long>(a.step_count()), a.now(), world->changed_count(), a.errors().size(),
              a.idle() ? "idle at the end" : "still busy");
  return 0;
}

}  // namespace droidlet::cli
