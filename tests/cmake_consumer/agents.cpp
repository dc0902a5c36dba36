// A user's program on droidlet::agents: the voxel example agent in a default world answers a chat.
#include <cstdio>
#include <droidlet/agents/voxel_agent.hpp>
#include <droidlet/runtime/agent.hpp>
#include <droidlet/sim/voxel_world.hpp>

int main() {
  using namespace droidlet;
  auto world =
      std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(nlohmann::json::parse(R"({
    "players": [{"name": "you", "at": [2, 63, 2]}]})")));
  agents::VoxelAgent voxel(world);
  Agent& agent = voxel.agent();
  agent.push_chat(Chat{"you", "hello", 0, 0, std::nullopt});
  agent.run(5);
  bool ok = !agent.said().empty();
  std::printf("%s (agent said: %s)\n", ok ? "consumer ok" : "consumer FAILED",
              ok ? agent.said().front().text.c_str() : "nothing");
  return ok ? 0 : 1;
}
