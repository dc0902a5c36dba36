// `droidlet bench NAME [ARGS]`: dispatches to the benchmark programs.
#include <cstdio>

#include "cli/bench.hpp"
#include "cli/commands.hpp"

namespace droidlet::cli {

#ifdef DROIDLET_WITH_TRANSPORT
int bench_transport(const std::vector<std::string>& args);  // bench_transport.cpp (transport)
#endif

const char* const kBenchUsage =
    "usage: droidlet bench NAME [ARGS...] [--json]\n"
    "       droidlet bench --list\n"
    "  runs one benchmark and prints its figures beside a baseline measured in the same run;\n"
    "  --list names them; --json prints the figures as JSON.\n";

const std::vector<Bench>& benches() {
  static const std::vector<Bench> kBenches = {
      {"agent", "agent steps per second and the share of each loop phase",
       "[--agent voxel|locobot|habitat] [--steps N] [--json]", bench_agent},
      {"parser", "semantic parser exact match and latency on a JSONL file",
       "[--data FILE] [--format F] [--parser NAME] [--mismatches N] [--json]", bench_parser},
      {"render", "RGB-D + segmentation frames per second at 640x480 (floor world, mesh scene)",
       "[--scene FILE] [--frames N] [--threads N] [--json]", bench_render},
      {"voxel", "voxel world, body, perception and path finding throughput",
       "[--steps N] [--paths N] [--json]", bench_voxel},
      {"perception", "ms per frame per perception module and the agent loop rate with async models",
       "[--seconds S] [--views N] [--loop-hz HZ] [--loop-threads N] [--pose-every N] [--nice N] [--json]", bench_perception},
      {"memory", "memory workload (insert, tag search, nearest, chats, tags, idle step) vs raw SQLite",
       "[--n N] [--seed S] [--json]", bench_memory},
      {"dashboard", "event -> browser latency and agent loop rate with and without a browser",
       "[--steps N] [--runs N] [--probes N] [--settle S] [--browser PATH] [--json]", bench_dashboard},
      {"minetest", "game body round trip, a 1,000-block build and the agent loop rate on a Minetest server vs the simulated body",
       "[--pings N] [--blocks N] [--seconds S] [--step 0.03] [--json]", bench_minetest},
#ifdef DROIDLET_WITH_TRANSPORT
      {"transport", "DDS Twist round trip and 640x480 RGB-D at 30 Hz between processes vs plain sockets",
       "[--n ROUND_TRIPS] [--frames N] [--domain D] [--sensor-qos] [--agent-steps N] [--fragment BYTES] [--socket-buffer BYTES] [--json]", bench_transport},
#endif
      {"soak", "voxel agent with chats and tasks for N steps: RSS and memory nodes over time",
       "[--steps N] [--every N] [--chat-every N] [--check] [--json]", bench_soak},
  };
  return kBenches;
}

int cmd_bench(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--list") {
    std::FILE* out = args.empty() ? stderr : stdout;
    std::fprintf(out, "usage: droidlet bench NAME [ARGS...] [--json]\n\nbenchmarks:\n");
    for (const auto& b : benches()) std::fprintf(out, "  %-12s %s\n", b.name, b.summary);
    return args.empty() ? 2 : 0;
  }
  for (const auto& b : benches()) {
    if (args[0] != b.name) continue;
    // `--help` is answered here, from the table, so that every benchmark answers it alike.
    for (std::size_t i = 1; i < args.size(); ++i)
      if (args[i] == "--help" || args[i] == "-h") {
        std::printf("usage: droidlet bench %s %s\n  %s\n", b.name, b.flags, b.summary);
        return 0;
      }
    return b.run(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  return usage_error("unknown benchmark '" + args[0] + "' (droidlet bench --list)");
}

}  // namespace droidlet::cli
