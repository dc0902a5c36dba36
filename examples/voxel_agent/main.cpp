// The voxel-world example agent: reads a config (agent options + world), then takes one chat
// per line from standard input and prints the agent's replies.
//   voxel_agent [config.json] < chats.txt
#include <droidlet/agents/voxel_agent.hpp>
#include <droidlet/runtime/agent.hpp>
#include <droidlet/core/config.hpp>
#include <droidlet/sim/voxel_world.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  using nlohmann::json;
  json config = json::object();
  if (argc > 1) {
    std::ifstream in(argv[1]);
    if (!in) {
      std::fprintf(stderr, "voxel_agent: cannot read %s\n", argv[1]);
      return 2;
    }
    try {
      config = json::parse(in);
    } catch (const json::parse_error& e) {
      std::fprintf(stderr, "voxel_agent: %s is not JSON: %s\n", argv[1], e.what());
      return 2;
    }
  }
  try {
    droidlet::ConfigReader r(config, "");
    droidlet::agents::VoxelAgentConfig agent_config;
    if (const auto* a = r.raw("agent")) agent_config = droidlet::load_config<droidlet::agents::VoxelAgentConfig>(*a, "agent");
    json world_json = json::object();
    if (const auto* w = r.raw("world")) world_json = *w;
    r.finish();
    auto world = std::make_shared<droidlet::sim::VoxelWorld>(droidlet::sim::VoxelWorld::from_json(world_json, "world"));
    droidlet::agents::VoxelAgent voxel(world, agent_config);
    if (world->players().empty()) {
      std::fprintf(stderr, "voxel_agent: world.players: the world needs a player to talk to the agent\n");
      return 2;
    }
    const std::string speaker = world->players().front().name;
    droidlet::Agent& agent = voxel.agent();
    std::string line;
    while (std::getline(std::cin, line)) {
      if (line.empty()) continue;
      std::size_t said = agent.said().size();
      agent.push_chat(droidlet::Chat{speaker, line, 0, 0, std::nullopt});
      agent.step();  // the chat is taken before waiting for the agent to settle
      agent.run_until([&](const droidlet::Agent& a) {
        return a.idle() || a.controller()->awaiting_response_from(speaker);
      }, 3000);
      std::printf("%s> %s\n", speaker.c_str(), line.c_str());
      for (std::size_t i = said; i < agent.said().size(); ++i) std::printf("agent> %s\n", agent.said()[i].text.c_str());
    }
    std::printf("%zu cells changed in %llu steps\n", world->changed_count(),
                static_cast<unsigned long long>(agent.step_count()));
  } catch (const droidlet::ConfigError& e) {
    std::fprintf(stderr, "voxel_agent: %s\n", e.what());
    return 2;
  }
  return 0;
}
