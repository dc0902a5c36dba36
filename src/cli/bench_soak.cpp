// `droidlet bench soak`: the voxel agent for many steps with a player who talks every few
// (simulated) seconds and walks about: follow, build, destroy, undo, dig, questions, stop. It
// prints the process's resident memory and the agent memory's node count at intervals, so a
// leak or an unbounded table shows as a line that keeps climbing. The baseline is the same agent
// with nobody talking, measured in the same run: its growth is what the loop itself costs.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::cli {
namespace {

// Resident set size in MB, from /proc/self/statm (pages).
double rss_mb() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

const std::vector<std::string>& chats() {
  static const std::vector<std::string> kChats = {
      "follow me",          "stop",         "build a red cube",     "destroy the cube", "undo",
      "come here",          "dig a hole",   "how many cubes are there", "build a tower", "undo",
      "what are you doing", "go left",      "build a blue wall",    "destroy that",     "stop"};
  return kChats;
}

struct Sample {
  std::uint64_t step;
  double rss;
  std::size_t nodes;
  std::size_t errors;
  std::size_t said;   // agent utterances so far
  std::size_t tasks;  // tasks the scheduler holds
};

std::vector<Sample> soak(std::uint64_t steps, std::uint64_t every, std::uint64_t chat_every, bool talk) {
  auto world = std::make_shared<sim::VoxelWorld>();
  world->add_player("speaker", {3, 63, 3}, Eigen::Vector3i(0, 63, 0));
  world->mark_start();
  agents::VoxelAgent va(world);
  Agent& agent = va.agent();
  std::vector<Sample> out;
  std::size_t next_chat = 0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    if (talk && s % chat_every == 0) {
      agent.push_chat(Chat{"speaker", chats()[next_chat++ % chats().size()], agent.now(), agent.step_count(), std::nullopt});
      // The player strolls around a square, so "follow me" and "come here" have work to do.
      const int k = static_cast<int>((s / chat_every) % 4);
      const Eigen::Vector3i corners[4] = {{3, 63, 3}, {-3, 63, 3}, {-3, 63, -3}, {3, 63, -3}};
      world->move_player("speaker", corners[k]);
    }
    agent.step();
    if ((s + 1) % every == 0)
      out.push_back({s + 1, rss_mb(), va.memory().node_count(), agent.errors().size(), agent.said().size(),
                     agent.tasks().all().size()});
  }
  return out;
}

}  // namespace

int bench_soak(const std::vector<std::string>& args) {
  bool json = false, check = false;
  std::uint64_t steps = 20000, every = 0, chat_every = 30;  // dt 0.1 s: a chat every 3 s
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--json") json = true;
      else if (args[i] == "--check") check = true;
      else if (args[i] == "--steps" && i + 1 < args.size()) steps = std::stoull(args[++i]);
      else if (args[i] == "--every" && i + 1 < args.size()) every = std::stoull(args[++i]);
      else if (args[i] == "--chat-every" && i + 1 < args.size()) chat_every = std::stoull(args[++i]);
      else if (args[i] == "--help") {
        std::printf("usage: droidlet bench soak [--steps N] [--every N] [--chat-every N] [--json] [--check]\n"
                    "  --check: exit 1 unless RSS and memory nodes level off (second-half growth at most\n"
                    "           the first half's and RSS growth under 16 MB)\n");
        return 0;
      } else return usage_error("bench soak: unknown argument '" + args[i] + "'");
    }
  } catch (const std::exception&) {
    return usage_error("bench soak: --steps, --every and --chat-every take whole numbers");
  }
  if (steps < 10 || chat_every == 0) return usage_error("bench soak: --steps must be >= 10 and --chat-every >= 1");
  if (every == 0) every = std::max<std::uint64_t>(1, steps / 10);
  const auto t0 = std::chrono::steady_clock::now();
  const auto base = soak(steps, every, chat_every, false);
  const auto busy = soak(steps, every, chat_every, true);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Growth over the second half: a loop that levels off grows little once warm.
  auto half_growth = [](const std::vector<Sample>& v, auto field) {
    const Sample& mid = v[v.size() / 2];
    const Sample& end = v.back();
    return static_cast<double>(field(end)) - static_cast<double>(field(mid));
  };
  auto rss = [](const Sample& s) { return s.rss; };
  auto nodes = [](const Sample& s) { return s.nodes; };
  nlohmann::json out = {{"steps", steps},
                        {"chat_every_steps", chat_every},
                        {"seconds", secs},
                        {"rss_mb_end", busy.back().rss},
                        {"rss_mb_growth_second_half", half_growth(busy, rss)},
                        {"baseline_rss_mb_growth_second_half", half_growth(base, rss)},
                        {"nodes_end", busy.back().nodes},
                        {"nodes_growth_second_half", half_growth(busy, nodes)},
                        {"baseline_nodes_growth_second_half", half_growth(base, nodes)},
                        {"errors", busy.back().errors}};
  nlohmann::json series = nlohmann::json::array();
  for (std::size_t i = 0; i < busy.size(); ++i)
    series.push_back({{"step", busy[i].step}, {"rss_mb", busy[i].rss}, {"nodes", busy[i].nodes},
                      {"baseline_rss_mb", base[i].rss}, {"baseline_nodes", base[i].nodes}});
  out["series"] = series;
  // Levelling off: RSS grows no more in the second half than in the first (warm-up included
  // there) and by less than 16 MB. Memory keeps every chat and task it was given, so its node
  // count grows with the chats; it must not grow faster than that (at most 10 nodes a chat, and
  // no faster late than early).
  auto first_half_growth = [](const std::vector<Sample>& v, auto field) {
    return static_cast<double>(field(v[v.size() / 2])) - static_cast<double>(field(v.front()));
  };
  const double chats_second_half = static_cast<double>(steps - busy[busy.size() / 2].step) / static_cast<double>(chat_every);
  const double nodes_per_chat = half_growth(busy, nodes) / std::max(1.0, chats_second_half);
  const bool rss_level = half_growth(busy, rss) < 16.0 && half_growth(busy, rss) <= std::max(1.0, first_half_growth(busy, rss));
  const bool nodes_bounded = nodes_per_chat <= 10.0 && half_growth(busy, nodes) <= 1.25 * first_half_growth(busy, nodes) + 10.0;
  const bool level = rss_level && nodes_bounded;
  out["nodes_per_chat_second_half"] = nodes_per_chat;
  out["agent_utterances"] = busy.back().said;
  out["tasks"] = busy.back().tasks;
  out["levels_off"] = level;
  const int status = check && !level ? 1 : 0;
  if (json) {
    std::printf("%s\n", out.dump().c_str());
    return status;
  }
  std::printf("soak: voxel agent, %llu steps, a chat every %llu steps (%.1f s)\n", static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(chat_every), secs);
  std::printf("  %10s %10s %10s   %14s %14s\n", "step", "RSS MB", "nodes", "baseline RSS", "baseline nodes");
  for (std::size_t i = 0; i < busy.size(); ++i)
    std::printf("  %10llu %10.1f %10zu   %14.1f %14zu\n", static_cast<unsigned long long>(busy[i].step), busy[i].rss,
                busy[i].nodes, base[i].rss, base[i].nodes);
  std::printf("  second-half growth: RSS %+.1f MB (baseline %+.1f), nodes %+.0f (baseline %+.0f); %zu errors\n",
              half_growth(busy, rss), half_growth(base, rss), half_growth(busy, nodes), half_growth(base, nodes),
              busy.back().errors);
  std::printf("  %zu agent utterances, %zu tasks; memory grows %.1f nodes per chat (it keeps chats and tasks)\n",
              busy.back().said, busy.back().tasks, nodes_per_chat);
  std::printf("  %s\n", level ? "RSS levels off, nodes bounded by the chats" : "does NOT level off");
  return status;
}

}  // namespace droidlet::cli
