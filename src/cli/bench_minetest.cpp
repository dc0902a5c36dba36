// `droidlet bench minetest [--pings N] [--blocks N] [--seconds S] [--step 0.03] [--json]`: the
// game body against a headless Minetest server this program starts on loopback: one command's
// round trip, a build of N blocks, and the agent loop rate while connected, each beside the
// same thing on the in-process simulated body, measured in the same run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/agents/minetest_backend.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/minetest/minetest_mover.hpp"
#include "droidlet/minetest/server.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::cli {

namespace {
using Clock = std::chrono::steady_clock;
using nlohmann::json;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Stats {
  double mean = 0, median = 0, p90 = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, v.size() * 9 / 10)];
  return s;
}
json to_json(const Stats& s) { return {{"mean_ms", s.mean}, {"median_ms", s.median}, {"p90_ms", s.p90}}; }

// Places `n` blocks in rows on the ground through a body, stepping until all are done.
template <class Body, class Step>
double build(Body& body, Step step, int n) {
  std::vector<lowlevel::MoveHandle> hs;
  for (int i = 0; i < n; ++i) hs.push_back(body.place_block({-15 + i % 30, 65 + (i / 900), -15 + (i / 30) % 30}, "red wool"));
  const auto t0 = Clock::now();
  for (;;) {
    step();
    bool done = true;
    for (auto h : hs)
      if (!body.poll(h).done()) {
        done = false;
        break;
      }
    if (done) break;
    if (since(t0) > 600) throw Error("bench minetest: the build did not finish in 10 minutes");
  }
  const double s = since(t0);
  for (auto h : hs)
    if (body.poll(h).status != lowlevel::CommandStatus::kSucceeded)
      throw Error("bench minetest: a block failed: " + body.poll(h).message);
  return s;
}
}  // namespace

int bench_minetest(const std::vector<std::string>& args) {
  bool as_json = false;
  int pings = 100, blocks = 1000;
  double seconds = 5, step = 0.03;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&] { return flag_value(args, i, "bench minetest: "); };
    try {
      if (a == "--json") as_json = true;
      else if (a == "--pings") pings = std::stoi(value());
      else if (a == "--blocks") blocks = std::stoi(value());
      else if (a == "--seconds") seconds = std::stod(value());
      else if (a == "--step") step = std::stod(value());
      else if (a == "--help" || a == "-h") {
        std::printf("usage: droidlet bench minetest [--pings N] [--blocks N] [--seconds S] [--step 0.03] [--json]\n");
        return 0;
      } else return usage_error("bench minetest: unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      return usage_error("bench minetest: " + a + " needs a number");
    }
  }
  if (pings < 1 || blocks < 1 || blocks > 27000 || !(seconds > 0)) return usage_error("bench minetest: bad figures");

  minetest::MinetestServer::Config sc;
  sc.port = agents::free_loopback_port(true);
  sc.bridge_port = agents::free_loopback_port(false);
  sc.step = step;
  minetest::MinetestServer server(sc);
  const auto t_start = Clock::now();
  server.start();
  const double start_s = since(t_start);

  const json world_j = json::parse(R"({"bounds": [[-16, 54, -16], [15, 85, 15]], "players": [{"name": "you", "at": [0, 63, 6]}]})");
  auto make_body = [&](bool wait, int edits) {
    minetest::MinetestMover::Config mc;
    mc.port = sc.bridge_port;
    mc.wait_for_reply = wait;
    mc.edits_per_step = edits;
    return std::make_unique<minetest::MinetestMover>(mc);
  };

  // 1. One command's round trip, sent at a random phase of the server's step.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> gap(0, 50);
  std::vector<double> isolated, b2b, sim_rt;
  {
    auto body = make_body(true, 1);
    for (int i = 0; i < pings; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(gap(rng)));
      const auto t0 = Clock::now();
      body->request(json::array({{{"op", "ping"}}}));
      isolated.push_back(since(t0) * 1e3);
    }
    for (int i = 0; i < pings; ++i) {
      const auto t0 = Clock::now();
      body->request(json::array({{{"op", "ping"}}}));
      b2b.push_back(since(t0) * 1e3);
    }
  }
  {
    auto w = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(world_j, "world"));
    auto simulation = std::make_shared<sim::VoxelSimulation>(w);
    auto body = std::make_shared<sim::VoxelSimMover>(simulation);
    for (int i = 0; i < pings; ++i) {
      const auto t0 = Clock::now();
      auto h = body->place_block({i % 30 - 15, 63, 0}, "stone");
      simulation->step();
      (void)body->poll(h);
      sim_rt.push_back(since(t0) * 1e3);
    }
  }

  // 2. A build of `blocks` blocks: one block per agent step (the scenario rule), then batched.
  double game_one = 0, game_batched = 0, sim_one = 0;
  const int batch = 100;
  {
    auto body = make_body(true, 1);
    Agent a;
    auto* b = body.get();
    a.set_mover(std::move(body));
    b->request(json::array({{{"op", "fill"}, {"p1", {-16, 54, -16}}, {"p2", {16, 85, 16}}, {"block", "air"}}}));
    b->refresh_cache();
    game_one = build(*b, [&] { b->observe(a.context()); }, blocks);
  }
  {
    auto body = make_body(true, batch);
    Agent a;
    auto* b = body.get();
    a.set_mover(std::move(body));
    b->request(json::array({{{"op", "fill"}, {"p1", {-16, 54, -16}}, {"p2", {16, 85, 16}}, {"block", "air"}}}));
    b->refresh_cache();
    game_batched = build(*b, [&] { b->observe(a.context()); }, blocks);
  }
  {
    auto w = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(world_j, "world"));
    auto simulation = std::make_shared<sim::VoxelSimulation>(w);
    auto body = std::make_shared<sim::VoxelSimMover>(simulation);
    sim_one = build(*body, [&] { simulation->step(); }, blocks);
  }

  // 3. The voxel agent's loop rate while connected (pipelined: the loop never waits on the server).
  auto loop_hz = [&](agents::VoxelAgent& agent) {
    const auto t0 = Clock::now();
    std::uint64_t n = 0;
    while (since(t0) < seconds) {
      agent.agent().step();
      ++n;
    }
    return static_cast<double>(n) / since(t0);
  };
  double hz_game = 0, hz_game_wait = 0, hz_sim = 0;
  {
    auto w = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(world_j, "world"));
    agents::VoxelAgent agent(w, {}, make_body(false, 1));
    hz_game = loop_hz(agent);
  }
  {
    auto w = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(world_j, "world"));
    agents::VoxelAgent agent(w, {}, make_body(true, 1));
    hz_game_wait = loop_hz(agent);
  }
  {
    auto w = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(world_j, "world"));
    agents::VoxelAgent agent(w);
    hz_sim = loop_hz(agent);
  }
  server.stop();

  const Stats iso = stats(isolated), bb = stats(b2b), sim = stats(sim_rt);
  if (as_json) {
    json out = {{"server_step_s", step},
                {"server_start_s", start_s},
                {"round_trip_isolated", to_json(iso)},
                {"round_trip_back_to_back", to_json(bb)},
                {"baseline_sim_command", to_json(sim)},
                {"build_blocks", blocks},
                {"build_one_per_step_s", game_one},
                {"build_batched_s", game_batched},
                {"build_batch", batch},
                {"baseline_sim_build_s", sim_one},
                {"agent_hz_pipelined", hz_game},
                {"agent_hz_waiting", hz_game_wait},
                {"baseline_sim_agent_hz", hz_sim}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("minetest bench (dedicated_server_step %.3f s; server up in %.2f s)\n\n", step, start_s);
  std::printf("%-44s %12s %12s %12s\n", "", "mean", "median", "p90");
  std::printf("%-44s %9.2f ms %9.2f ms %9.2f ms\n", "command round trip, random phase (game)", iso.mean, iso.median, iso.p90);
  std::printf("%-44s %9.2f ms %9.2f ms %9.2f ms\n", "command round trip, back to back (game)", bb.mean, bb.median, bb.p90);
  std::printf("%-44s %9.3f ms %9.3f ms %9.3f ms\n", "baseline: place + step, simulated body", sim.mean, sim.median, sim.p90);
  std::printf("\n%d-block build\n", blocks);
  std::printf("  game, one block per agent step            %8.2f s\n", game_one);
  std::printf("  game, %d blocks per step (one batch)     %8.2f s\n", batch, game_batched);
  std::printf("  baseline: simulated body, one per step    %8.3f s\n", sim_one);
  std::printf("\nvoxel agent loop while connected\n");
  std::printf("  game body, pipelined (never waits)        %8.1f Hz\n", hz_game);
  std::printf("  game body, waiting for each reply         %8.1f Hz\n", hz_game_wait);
  std::printf("  baseline: simulated body                  %8.1f Hz\n", hz_sim);
  return 0;
}

}  // namespace droidlet::cli
