// `droidlet play minetest [...]`: the voxel agent in a headless Minetest server that people join
// with the ordinary Minetest client, with the agent's dashboard beside it.
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "cli/serve_loop.hpp"
#include "droidlet/agents/minetest_backend.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/dashboard/dashboard_app.hpp"
#include "droidlet/minetest/minetest_mover.hpp"
#include "droidlet/minetest/server.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::cli {

const char* const kPlayUsage =
    "usage: droidlet play minetest [--world-dir DIR] [--game minetest|devtest] [--port 30000]\n"
    "                              [--bridge-port 30100] [--dashboard-port 8000] [--rate 10] [--seconds S]\n\n"
    "Starts a headless minetestserver on 127.0.0.1 (a fresh world, or DIR kept between runs) with the\n"
    "droidlet_bridge mod, lays out the voxel agent's default world, and runs the agent with its dashboard\n"
    "until Ctrl-C; the server stops with it (and is restarted if it dies meanwhile).\n";

int cmd_play(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kPlayUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] != "minetest") return usage_error("play: unknown game '" + args[0] + "' (only: minetest)");
  minetest::MinetestServer::Config sc;
  dashboard::DashboardConfig dc;
  double rate = 10, seconds = 0;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&] { return flag_value(args, i, "play: "); };
    try {
      if (a == "--world-dir") sc.world_dir = value();
      else if (a == "--game") sc.game = value();
      else if (a == "--port") sc.port = std::stoi(value());
      else if (a == "--bridge-port") sc.bridge_port = std::stoi(value());
      else if (a == "--dashboard-port") dc.port = std::stoi(value());
      else if (a == "--rate") rate = std::stod(value());
      else if (a == "--seconds") seconds = std::stod(value());
      else if (a == "--help" || a == "-h") {
        std::fputs(kPlayUsage, stdout);
        return 0;
      } else return usage_error("play: unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      return usage_error("play: " + a + " needs a number");
    }
  }
  if (!(rate > 0 && rate <= 100)) return usage_error("play: --rate must be in (0, 100]");

  minetest::MinetestServer server(sc);
  server.start();
  std::printf("minetest: server running on 127.0.0.1:%d (world %s, log %s)\n", sc.port, server.world_dir().string().c_str(),
              server.log_file().string().c_str());

  minetest::MinetestMover* body = nullptr;
  std::unique_ptr<agents::GameWorld> game;
  dashboard::DashboardAppOptions opt;
  opt.agent = "voxel";
  opt.voxel_body = [&](const nlohmann::json& w) -> std::unique_ptr<lowlevel::LowLevelMover> {
    // The dashboard's default voxel world without its scripted player: the people are real.
    nlohmann::json laid_out = w;
    laid_out.erase("players");
    const sim::VoxelWorld start = sim::VoxelWorld::from_json(laid_out, "world");
    minetest::MinetestMover::Config mc;
    mc.port = sc.bridge_port;
    mc.bounds_min = start.bounds_min();
    mc.bounds_max = start.bounds_max();
    mc.ground_top = start.ground_top();
    mc.start = start.agent().at;
    mc.start_yaw = start.agent().yaw;
    mc.wait_for_reply = false;  // the loop never waits on the server; replies arrive a step later
    auto b = std::make_unique<minetest::MinetestMover>(mc);
    body = b.get();
    game = std::make_unique<agents::GameWorld>(*b, start);
    return b;
  };
  dashboard::DashboardApp app(opt, dc);
  std::printf(
      "minetest: open Minetest, join 127.0.0.1:%d as any name (no password), and chat to the agent, "
      "e.g. 'build a red cube' or 'come here'\n",
      sc.port);
  std::fflush(stdout);
  auto last_restart = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  int rc = run_dashboard_loop(app, rate, 0, seconds, [&] {
    if (!server.running() && std::chrono::steady_clock::now() - last_restart > std::chrono::seconds(2)) {
      last_restart = std::chrono::steady_clock::now();
      std::fprintf(stderr, "minetest: the server stopped; starting it again\n");
      try {
        server.start();
      } catch (const Error& e) {
        std::fprintf(stderr, "minetest: %s\n", e.what());
      }
    }
    for (auto& c : body->take_chats()) {
      c.time = app.agent().now();
      app.agent().push_chat(c);
    }
    game->step();
    return true;
  });
  game.reset();
  server.stop();
  std::printf("minetest: server stopped\n");
  return rc;
}

}  // namespace droidlet::cli
