// The Locobot and Habitat-like agent examples (one source, built twice; DROIDLET_HABITAT selects
// the mesh-scene world): run the robot agent on a world JSON file (the `world` object of a scenario
// file) and talks to it. Chats come from `--chat TEXT` arguments, or else from standard input, one
// per line; after each one the agent runs until it is idle again and its replies are printed.
//
//   locobot_agent config/world.json [--speaker NAME] [--max-steps N] [--chat TEXT]...
//   habitat_agent config/world.json ...  (the world may name a `scene` mesh)
#include <droidlet/agents/robot_agent.hpp>
#include <droidlet/runtime/agent.hpp>
#include <droidlet/core/error.hpp>
#include <droidlet/sim/robot_world.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace {

#ifdef DROIDLET_HABITAT
constexpr bool kHabitat = true;
constexpr const char* kName = "habitat";
#else
constexpr bool kHabitat = false;
constexpr const char* kName = "locobot";
#endif
int usage() {
  std::fprintf(stderr, "usage: %s_agent WORLD.json [--speaker NAME] [--max-steps N] [--chat TEXT]...\n", kName);
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  std::string world_path = argv[1], speaker;
  std::uint64_t max_steps = 3000;  // per chat; a run that never gets idle still ends
  std::vector<std::string> chats;
  bool from_args = false;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    if (a == "--speaker") {
      speaker = argv[++i];
    } else if (a == "--max-steps") {
      char* end = nullptr;
      max_steps = std::strtoull(argv[++i], &end, 10);
      if (!end || *end || max_steps == 0) return usage();
    } else if (a == "--chat") {
      chats.push_back(argv[++i]);
      from_args = true;
    } else {
      return usage();
    }
  }
  try {
    std::ifstream in(world_path);
    if (!in) throw droidlet::ConfigError(world_path, "cannot read the world file");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw droidlet::ConfigError(world_path, std::string("invalid JSON: ") + e.what());
    }
    auto dir = std::filesystem::path(world_path).parent_path();
    auto world = std::make_shared<droidlet::sim::RobotWorld>(droidlet::sim::RobotWorld::from_json(j, "world", dir, kHabitat));
    if (speaker.empty()) {
      if (world->humans().empty()) throw droidlet::ConfigError("world.humans", "the world needs a person to talk to the agent");
      speaker = world->humans().front().name;
    }
    droidlet::agents::RobotAgentConfig config;
    config.name = kName;
    droidlet::agents::RobotAgent robot(world, config);
    droidlet::Agent& agent = robot.agent();
    agent.step();  // first perception: in ground-truth mode memory now holds the world
    std::size_t shown = 0;
    auto talk = [&](const std::string& text) {
      agent.push_chat(droidlet::Chat{speaker, text, agent.now(), agent.step_count(), std::nullopt});
      std::uint64_t n = 0;
      do {
        agent.step();
      } while (++n < max_steps && !agent.idle());
      for (; shown < agent.said().size(); ++shown) std::printf("agent: %s\n", agent.said()[shown].text.c_str());
      const auto& a = world->agent();
      std::string held;
      for (const auto& o : world->objects())
        if (a.holding && *a.holding == o.id) held = ", holding " + o.name;
      std::printf("[%s] at (%.2f, %.2f) yaw %.2f%s after %llu steps\n", agent.idle() ? "idle" : "busy", a.base.x, a.base.z,
                  a.base.yaw, held.c_str(), static_cast<unsigned long long>(n));
      std::fflush(stdout);
    };
    if (from_args) {
      for (const auto& c : chats) talk(c);
    } else {
      for (std::string line; std::getline(std::cin, line);)
        if (!line.empty()) talk(line);
    }
  } catch (const droidlet::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
