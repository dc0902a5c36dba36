// `droidlet demo`: the voxel agent in a small world. On a terminal it is an interactive session
// (type a chat, see the agent's replies and a top-down view of the world around it); with input
// piped in it reads one chat per line; with no input it plays a short built-in conversation.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/core/agent.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::cli {
namespace {

std::shared_ptr<sim::VoxelWorld> demo_world() {
  auto doc = nlohmann::json::parse(R"({
    "objects": [
      {"blocks": [{"from": [4, 63, -6], "to": [6, 65, -4], "block": "red wool"}], "name": "cube", "tags": ["cube"], "colour": "red"},
      {"blocks": [{"from": [-6, 63, 3], "to": [-5, 66, 4], "block": "blue wool"}], "name": "tower", "tags": ["tower"], "colour": "blue"}
    ],
    "mobs": [{"type": "cow", "at": [-8, 63, -8], "path": [[-8, 63, -8], [-7, 63, -8], [-6, 63, -8], [-7, 63, -8]], "loop": true}],
    "players": [{"name": "you", "at": [0, 63, 6], "look_at": [0, 62, -2]}],
    "agent": {"at": [0, 63, 0], "yaw": 0}
  })");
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

}  // namespace

int cmd_demo(const std::vector<std::string>& args) {
  if (!args.empty()) return usage_error("demo takes no arguments");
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
