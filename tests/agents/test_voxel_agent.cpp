#include <catch2/catch.hpp>

#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/task/task_scheduler.hpp"

using namespace droidlet;
using nlohmann::json;

namespace {
std::shared_ptr<sim::VoxelWorld> flat_world() {
  json w = {{"ground", {{"top", 62}, {"block", "dirt"}, {"surface", "grass"}}},
            {"players", {{{"name", "speaker"}, {"at", {5, 63, 5}}, {"look_at", {0, 62, 0}}}}},
            {"agent", {{"at", {0, 63, -4}}, {"yaw", 0}}}};
  return std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(w));
}

void command(agents::VoxelAgent& a, const std::string& text, json lf) {
  Chat c;
  c.speaker = "speaker";
  c.text = text;
  c.logical_form = std::move(lf);
  a.agent().push_chat(std::move(c));
}

const json kFollowMe = json::parse(
    R"({"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "MOVE",
  "location": {"reference_object": {"special_reference": "SPEAKER"}}, "stop_condition": {"condition_type": "NEVER"}}]})");
}  // namespace

// Issue 22: "follow me" next to a still player added about one memory node per step (a task and
// its mirror for every child move) without bound, 25 → 335 nodes in 30 s.
TEST_CASE("a 30 s follow next to a still player keeps memory and the task list flat",
          "[agents][voxel_agent]") {
  agents::VoxelAgent a(flat_world(), {});
  command(a, "follow me", kFollowMe);
  a.agent().run(60);  // walk over to the speaker
  const auto nodes = a.memory().node_count();
  const auto tasks = a.agent().tasks().all().size();
  a.agent().run(300);  // 30 s of simulated time
  CHECK(a.memory().node_count() == nodes);
  CHECK(a.agent().tasks().all().size() == tasks);
  CHECK(tasks == 1);
  CHECK_FALSE(a.agent().idle());  // still following
  // The player walks away: the same one task follows.
  a.world().move_player("speaker", {-6, 63, 8});
  a.agent().run(120);
  const Eigen::Vector3i at = a.world().agent().at;
  CHECK((at - Eigen::Vector3i(-6, 63, 8)).cast<double>().norm() <= 1.5);
  CHECK(a.agent().tasks().all().size() == 1);
}

// Issue 16: droidlet's maybe_run_slow_defaults. Off by default (a scenario's agent never acts on
// its own); when on, an idle spell of `after_seconds` starts one behaviour through its handler.
TEST_CASE("idle behaviours run only when configured, after the idle time",
          "[agents][voxel_agent][idle]") {
  SECTION("off by default: 10 idle seconds change nothing") {
    auto world = flat_world();
    agents::VoxelAgent a(world, {});
    a.agent().run(100);
    CHECK(world->blocks_above_ground().empty());
    CHECK(a.agent().tasks().all().empty());
  }
  SECTION("build_random_shape builds in front of the agent once idle") {
    auto world = flat_world();
    agents::VoxelAgentConfig c;
    c.idle.enabled = true;
    c.idle.after_seconds = 2;
    c.idle.behaviours = {"build_random_shape"};
    agents::VoxelAgent a(world, c);
    a.agent().run(15);  // 1.5 s: not yet
    CHECK(world->blocks_above_ground().empty());
    a.agent().run(400);
    CHECK(world->blocks_above_ground().size() >= 3);
    bool built = false;
    for (const auto* t : a.agent().tasks().all()) built = built || t->name() == "build";
    CHECK(built);
  }
  SECTION("come_to_player walks to the nearest player") {
    auto world = flat_world();
    agents::VoxelAgentConfig c;
    c.idle.enabled = true;
    c.idle.after_seconds = 1;
    c.idle.behaviours = {"come_to_player"};
    agents::VoxelAgent a(world, c);
    a.agent().run(150);
    Eigen::Vector3d at = a.memory().get_node(a.memory().self_id())->position.value();
    CHECK((at - Eigen::Vector3d(5, 63, 5)).norm() <= 3.0);
  }
  SECTION("an unknown behaviour is refused by path") {
    json cfg = {{"idle", {{"enabled", true}, {"behaviours", {"come_to_player", "fly_away"}}}}};
    CHECK_THROWS_WITH(
        load_config<agents::VoxelAgentConfig>(cfg, ""),
        Catch::Contains("idle.behaviours") && Catch::Contains("unknown idle behaviour 'fly_away'"));
  }
}
