#pragma once
// `droidlet bench NAME`: benchmark programs. Each prints its figures side by side with a
// baseline measured in the same run, and with --json the same figures as one JSON object.
#include <string>
#include <vector>

namespace droidlet::cli {

/// One benchmark: `droidlet bench NAME ARGS...`.
struct Bench {
  const char* name;     ///< what the user types
  const char* summary;  ///< one line for `droidlet bench --list`
  const char* flags;    ///< the flags it takes, for `droidlet bench NAME --help`
  int (*run)(const std::vector<std::string>& args);  ///< exit status
};

/// Every benchmark (the table is in cmd_bench.cpp; each benchmark is a bench_<name>.cpp).
const std::vector<Bench>& benches();

int bench_agent(const std::vector<std::string>& args);
int bench_parser(const std::vector<std::string>& args);
/// `droidlet bench render`: RGB-D + segmentation frames per second (robot worlds).
int bench_render(const std::vector<std::string>& args);
int bench_voxel(const std::vector<std::string>& args);
int bench_perception(const std::vector<std::string>& args);
int bench_memory(const std::vector<std::string>& args);
/// `droidlet bench dashboard`: event → browser latency and the agent loop rate with a browser open.
int bench_dashboard(const std::vector<std::string>& args);
/// `droidlet bench minetest`: the game body's round trip, build time and agent loop rate vs the simulated body.
int bench_minetest(const std::vector<std::string>& args);
/// `droidlet bench soak`: RSS and memory node count over a long run with chats and tasks.
int bench_soak(const std::vector<std::string>& args);

}  // namespace droidlet::cli
