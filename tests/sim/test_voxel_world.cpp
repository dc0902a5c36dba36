#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/core/error.hpp"
#include "droidlet/sim/voxel_world.hpp"

using namespace droidlet;
using namespace droidlet::sim;
using nlohmann::json;
using V = Eigen::Vector3i;

namespace {
std::string error_of(const json& world) {
  try {
    VoxelWorld::from_json(world);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("the default world: bounds, dirt ground with grass on top, agent at 0 63 0", "[sim][world]") {
  VoxelWorld w = VoxelWorld::from_json(json::object());
  REQUIRE(w.bounds_min() == V(-16, 54, -16));
  REQUIRE(w.bounds_max() == V(15, 85, 15));
  REQUIRE(w.ground_top() == 62);
  REQUIRE(w.block_at({3, 62, -7}) == "grass");
  REQUIRE(w.block_at({3, 61, -7}) == "dirt");
  REQUIRE(w.block_at({-16, 54, 15}) == "dirt");
  REQUIRE(w.block_at({3, 63, -7}) == "air");
  REQUIRE(w.block_at({100, 0, 0}) == "air");  // outside the world
  REQUIRE(w.agent().at == V(0, 63, 0));
  REQUIRE(w.agent().yaw == 0);
  REQUIRE(w.changed_count() == 0);
  REQUIRE(w.blocks_above_ground().empty());
  REQUIRE(w.in_bounds({15, 85, 15}));
  REQUIRE_FALSE(w.in_bounds({16, 85, 15}));
}

TEST_CASE("a world from JSON: ground, blocks, boxes, objects, mobs, players, agent", "[sim][world]") {
  json j = json::parse(R"({
    "bounds": [[-8, 0, -8], [7, 15, 7]],
    "ground": {"top": 3, "block": "stone", "surface": "sand"},
    "blocks": [{"at": [1, 4, 1], "block": "Gold"}, {"from": [2, 4, 2], "to": [3, 5, 2], "block": "red wool"},
               {"at": [0, 3, 5], "block": "air"}],
    "objects": [{"blocks": [{"from": [-3, 4, -3], "to": [-2, 4, -2], "block": "iron"}],
                 "tags": ["cube", "shiny"], "name": "box", "colour": "Light Grey"}],
    "mobs": [{"type": "cow", "at": [5, 4, 5]}, {"type": "sheep", "path": [[0, 4, 0], [1, 4, 0]], "loop": true}],
    "players": [{"name": "speaker", "at": [4, 4, 4], "look_at": [4, 4, 0]}, {"name": "bob", "at": [-4, 4, 4]}],
    "agent": {"at": [0, 4, 0], "yaw": 1.5}
  })");
  VoxelWorld w = VoxelWorld::from_json(j);
  REQUIRE(w.block_at({0, 3, 0}) == "sand");
  REQUIRE(w.block_at({0, 0, 0}) == "stone");
  REQUIRE(w.block_at({1, 4, 1}) == "gold");
  REQUIRE(w.block_at({3, 5, 2}) == "red wool");
  REQUIRE(w.block_at({0, 3, 5}) == "air");
  REQUIRE(w.block_at({-2, 4, -2}) == "iron");
  REQUIRE(w.objects().size() == 1);
  REQUIRE(w.objects()[0].blocks.size() == 4);
  REQUIRE(w.objects()[0].tags == std::vector<std::string>{"cube", "shiny"});
  REQUIRE(w.objects()[0].colour == "light gray");
  REQUIRE(w.objects()[0].centroid().isApprox(Eigen::Vector3d(-2.5, 4, -2.5)));
  REQUIRE(w.mobs().size() == 2);
  REQUIRE(w.mobs()[1].at == V(0, 4, 0));  // a mob without `at` starts at its path's first point
  REQUIRE(w.players().size() == 2);
  REQUIRE(w.player("speaker")->yaw() == Approx(M_PI).margin(1e-9));  // looks towards -z
  REQUIRE(w.player("bob")->yaw() == 0);
  REQUIRE(w.agent().yaw == 1.5);
  // Construction is the start: nothing counts as changed.
  REQUIRE(w.changed_count() == 0);
  REQUIRE(w.blocks_above_ground().size() == 1 + 4 + 4);
}

TEST_CASE("custom bounds without ground: the default ground only where it fits", "[sim][world]") {
  VoxelWorld low = VoxelWorld::from_json(json::parse(R"({"bounds": [[0, 0, 0], [7, 7, 7]], "agent": {"at": [1, 1, 1]}})"));
  REQUIRE(low.block_at({0, 0, 0}) == "air");
  REQUIRE(low.ground_top() == -1);
  VoxelWorld tall = VoxelWorld::from_json(json::parse(R"({"bounds": [[-4, 60, -4], [3, 70, 3]]})"));
  REQUIRE(tall.block_at({0, 62, 0}) == "grass");
  REQUIRE(tall.block_at({0, 60, 0}) == "dirt");
}

TEST_CASE("a player faces its look_at: yaw and pitch", "[sim][world]") {
  Player p{1, "p", {5, 63, 5}, V(5, 63, -8)};
  REQUIRE(std::abs(p.yaw()) == Approx(M_PI));
  p.look_at = V(8, 63, 5);  // +x: yaw +pi/2
  REQUIRE(p.yaw() == Approx(M_PI / 2));
  REQUIRE(p.pitch() == Approx(std::atan2(-1.0, 3.0)));  // eye one cell above the target's level
  REQUIRE(p.eye().isApprox(Eigen::Vector3d(5.5, 64.5, 5.5)));
  p.look_at.reset();
  REQUIRE(p.yaw() == 0);
  REQUIRE(p.pitch() == 0);
}

TEST_CASE("bad world JSON names the path of the problem", "[sim][world]") {
  CHECK_THAT(error_of(json::parse(R"({"blokcs": []})")), Catch::StartsWith("world.blokcs: unknown key"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{}, {}, {}, {"at": [1, 2], "block": "gold"}]})")),
             Catch::StartsWith("world.blocks[0].block: required key is missing"));
  CHECK(error_of(json::parse(R"({"blocks": [{"at": [0,63,1], "block": "gold"}, {"at": [1, 2], "block": "gold"}]})")) ==
        "world.blocks[1].at: expected 3 integers, got [1,2]");
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{"at": [0,63,1], "block": "gold"}, {"at": [1, 2.5, 3], "block": "gold"}]})")),
             Catch::StartsWith("world.blocks[1].at: expected 3 integers"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{"at": [0, 63, 1], "block": "shiny rock"}]})")),
             Catch::StartsWith("world.blocks[0].block: unknown block 'shiny rock'"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{"at": [0, 63, 1], "block": 7}]})")),
             Catch::StartsWith("world.blocks[0].block: expected string, got integer"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{"at": [0, 99, 1], "block": "gold"}]})")),
             Catch::StartsWith("world.blocks[0].at: point [0, 99, 1] is outside the world bounds"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{"from": [0, 63, 1], "block": "gold"}]})")),
             Catch::StartsWith("world.blocks[0]: required key is missing: to"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": [{"at": [0, 63, 1], "from": [0, 63, 1], "to": [0, 63, 1], "block": "gold"}]})")),
             Catch::Contains("not both"));
  CHECK_THAT(error_of(json::parse(R"({"blocks": {"at": [0, 63, 1]}})")),
             Catch::StartsWith("world.blocks: expected array, got object"));
  CHECK_THAT(error_of(json::parse(R"({"bounds": [[0, 0, 0]]})")), Catch::StartsWith("world.bounds: expected two corners"));
  CHECK_THAT(error_of(json::parse(R"({"bounds": [[0, 0, 0], [-1, 5, 5]]})")), Catch::StartsWith("world.bounds: the second corner"));
  CHECK_THAT(error_of(json::parse(R"({"bounds": [[0, 0, 0], [100000, 5, 100000]]})")), Catch::Contains("cells; at most"));
  CHECK_THAT(error_of(json::parse(R"({"ground": {"top": "high"}})")), Catch::StartsWith("world.ground.top: expected integer, got string"));
  CHECK_THAT(error_of(json::parse(R"({"ground": {"top": 85}})")), Catch::StartsWith("world.ground.top: the ground top 85 must be below"));
  CHECK_THAT(error_of(json::parse(R"({"ground": {"surface": "green dirt"}})")), Catch::StartsWith("world.ground.surface: unknown block"));
  CHECK_THAT(error_of(json::parse(R"({"ground": {"depth": 3}})")), Catch::StartsWith("world.ground.depth: unknown key"));
  CHECK_THAT(error_of(json::parse(R"({"objects": [{"tags": ["x"]}]})")), Catch::StartsWith("world.objects[0].blocks: required key is missing"));
  CHECK_THAT(error_of(json::parse(R"({"objects": [{"blocks": [], "tags": ["x"]}]})")), Catch::StartsWith("world.objects[0].blocks: an object needs"));
  CHECK_THAT(error_of(json::parse(R"({"objects": [{"blocks": [{"at": [1, 63, 1], "block": "gold"}], "tags": "x"}]})")),
             Catch::StartsWith("world.objects[0].tags: expected array, got string"));
  CHECK_THAT(error_of(json::parse(R"({"objects": [{"blocks": [{"at": [1, 63, 1], "block": "gold"}], "colour": "shiny"}]})")),
             Catch::StartsWith("world.objects[0].colour: 'shiny' is not a colour"));
  CHECK_THAT(error_of(json::parse(R"({"objects": [{"blocks": [{"at": [1, 63, 1], "block": "gold"}], "size": 3}]})")),
             Catch::StartsWith("world.objects[0].size: unknown key"));
  CHECK_THAT(error_of(json::parse(R"({"mobs": [{"at": [1, 63, 1]}]})")), Catch::StartsWith("world.mobs[0].type: required key is missing"));
  CHECK_THAT(error_of(json::parse(R"({"mobs": [{"type": "cow"}]})")), Catch::StartsWith("world.mobs[0].at: required key is missing"));
  CHECK_THAT(error_of(json::parse(R"({"mobs": [{"type": "cow", "at": [1, 63, 1], "path": [[1, 63, 1], [1, 300, 1]]}]})")),
             Catch::StartsWith("world.mobs[0].path[1]: point [1, 300, 1] is outside"));
  CHECK_THAT(error_of(json::parse(R"({"mobs": [{"type": "cow", "at": [1, 63, 1], "loop": "yes"}]})")),
             Catch::StartsWith("world.mobs[0].loop: expected boolean, got string"));
  CHECK_THAT(error_of(json::parse(R"({"items": [{"item": "gold", "count": 0, "at": [1, 63, 1]}]})")),
             Catch::StartsWith("world.items[0].count: must be at least 1"));
  CHECK_THAT(error_of(json::parse(R"({"items": [{"item": "unobtainium", "at": [1, 63, 1]}]})")),
             Catch::StartsWith("world.items[0].item: 'unobtainium' is not an item"));
  CHECK_THAT(error_of(json::parse(R"({"items": [{"item": "gold"}]})")), Catch::StartsWith("world.items[0].at: required key is missing"));
  CHECK_THAT(error_of(json::parse(R"({"items": {"item": "gold"}})")), Catch::StartsWith("world.items: expected an array"));
  CHECK_THAT(error_of(json::parse(R"({"players": [{"at": [1, 63, 1]}]})")), Catch::StartsWith("world.players[0].name: required key is missing"));
  CHECK_THAT(error_of(json::parse(R"({"players": [{"name": "a"}]})")), Catch::StartsWith("world.players[0].at: required key is missing"));
  CHECK_THAT(error_of(json::parse(R"({"players": [{"name": "a", "at": [1, 63, 1]}, {"name": "a", "at": [2, 63, 1]}]})")),
             Catch::StartsWith("world.players[1].name: a player called 'a' is listed twice"));
  CHECK_THAT(error_of(json::parse(R"({"players": [{"name": "a", "at": [1, 63, 1], "look_at": [1, 63]}]})")),
             Catch::StartsWith("world.players[0].look_at: expected 3 integers"));
  CHECK_THAT(error_of(json::parse(R"({"agent": {"at": [0, 62, 0]}})")),
             Catch::StartsWith("world.agent.at: the agent would stand inside a block (grass)"));
  CHECK_THAT(error_of(json::parse(R"({"agent": {"at": [0, 63, 0], "yaw": "left"}})")),
             Catch::StartsWith("world.agent.yaw: expected number, got string"));
  CHECK_THAT(error_of(json::parse(R"({"agent": {"position": [0, 63, 0]}})")), Catch::StartsWith("world.agent.position: unknown key"));
  CHECK_THAT(error_of(json::parse(R"([1, 2])")), Catch::StartsWith("world: expected object"));
}

TEST_CASE("mobs walk their path one point per step, loop starts over, else they stay", "[sim][world][mobs]") {
  VoxelWorld w;
  const auto cow = w.spawn_mob("cow", {0, 63, 5}, {{1, 63, 5}, {2, 63, 5}, {3, 63, 5}}, false);
  w.spawn_mob("sheep", {0, 63, -5}, {{1, 63, -5}, {2, 63, -5}}, true);
  w.spawn_mob("pig", {4, 63, 4});
  REQUIRE(cow == w.mobs()[0].eid);
  w.step();
  REQUIRE(w.mobs()[0].at == V(1, 63, 5));  // path[0] first
  REQUIRE(w.mobs()[1].at == V(1, 63, -5));
  w.step();
  REQUIRE(w.mobs()[1].at == V(2, 63, -5));
  w.step();
  REQUIRE(w.mobs()[0].at == V(3, 63, 5));
  REQUIRE(w.mobs()[1].at == V(1, 63, -5));  // looped
  for (int i = 0; i < 5; ++i) w.step();
  REQUIRE(w.mobs()[0].at == V(3, 63, 5));  // stays at the end
  REQUIRE(w.mobs()[2].at == V(4, 63, 4));  // no path: stands still
  REQUIRE(w.steps() == 8);
  REQUIRE_THROWS_WITH(w.spawn_mob("cow", {0, 200, 0}), Catch::Contains("outside the world"));
  REQUIRE_THROWS_AS(w.spawn_mob("", {0, 63, 0}), LogicError);
}

TEST_CASE("change tracking against the start: a restored cell does not count", "[sim][world][changes]") {
  VoxelWorld w;
  w.set_block({1, 63, 1}, "gold", "agent");
  w.set_block({2, 62, 2}, "air", "agent");
  w.set_block({3, 63, 3}, "stone");
  w.set_block({3, 63, 3}, "air");  // restored
  REQUIRE(w.changed_count() == 2);
  auto ch = w.changes();
  REQUIRE(ch.size() == 2);
  REQUIRE(ch[0].at == V(1, 63, 1));
  REQUIRE(ch[0].before == "air");
  REQUIRE(ch[0].after == "gold");
  REQUIRE(ch[1].at == V(2, 62, 2));
  REQUIRE(ch[1].before == "grass");
  REQUIRE(ch[1].after == "air");
  // The log keeps every change in order, with its cause, for observers.
  std::size_t cursor = 0;
  auto log = w.changes_since(cursor);
  REQUIRE(log.size() == 4);
  REQUIRE(log[0].cause == "agent");
  REQUIRE(log[3].before == "stone");
  REQUIRE(w.changes_since(cursor).empty());
  w.set_block({1, 63, 1}, "gold");  // no change: not logged
  REQUIRE(w.changes_since(cursor).empty());
  REQUIRE_THROWS_WITH(w.set_block({0, 99, 0}, "gold"), Catch::Contains("outside the world"));
  REQUIRE_THROWS_WITH(w.set_block({0, 70, 0}, "ruby"), Catch::Contains("'ruby' is not a material"));
}

TEST_CASE("report_json is the report's world object", "[sim][world][report]") {
  json j = json::parse(R"({
    "blocks": [{"at": [4, 63, 4], "block": "planks"}],
    "mobs": [{"type": "sheep", "at": [2, 63, 2]}],
    "players": [{"name": "speaker", "at": [5, 63, 5], "look_at": [0, 63, 0]}],
    "agent": {"at": [0, 63, 0], "yaw": 0}
  })");
  VoxelWorld w = VoxelWorld::from_json(j);
  w.set_block({1, 63, 0}, "red wool", "agent");
  w.set_block({4, 63, 4}, "air", "agent");
  w.set_block({0, 62, 3}, "air", "agent");
  w.agent().at = {0, 64, 1};
  w.agent().yaw = 0.5;
  w.spawn_mob("cow", {-3, 63, 0});
  const json expected = json::parse(R"({
    "agent": {"at": [0, 64, 1], "yaw": 0.5, "pitch": 0.0, "inventory": {}},
    "players": [{"name": "speaker", "at": [5, 63, 5]}],
    "mobs": [{"type": "sheep", "at": [2, 63, 2]}, {"type": "cow", "at": [-3, 63, 0]}],
    "items": [],
    "blocks": [{"at": [1, 63, 0], "block": "red wool"}],
    "changes": [{"at": [0, 62, 3], "before": "grass", "after": "air"},
                {"at": [1, 63, 0], "before": "air", "after": "red wool"},
                {"at": [4, 63, 4], "before": "planks", "after": "air"}]
  })");
  REQUIRE(w.report_json() == expected);
}

TEST_CASE("the agent's chats are recorded with the world step", "[sim][world]") {
  VoxelWorld w;
  w.step();
  w.add_agent_chat("hello");
  REQUIRE(w.agent_chats().size() == 1);
  REQUIRE(w.agent_chats()[0].step == 1);
  REQUIRE(w.agent_chats()[0].text == "hello");
}

TEST_CASE("players move and turn, unknown players are errors", "[sim][world]") {
  VoxelWorld w;
  w.add_player("speaker", {5, 63, 5});
  w.move_player("speaker", {1, 63, 1});
  w.set_player_look("speaker", {1, 63, 9});
  REQUIRE(w.player("speaker")->at == V(1, 63, 1));
  REQUIRE(w.player("speaker")->yaw() == Approx(0).margin(1e-12));
  REQUIRE_THROWS_AS(w.move_player("nobody", {0, 63, 0}), NotFoundError);
  REQUIRE_THROWS_AS(w.add_player("speaker", {0, 63, 0}), LogicError);
}

TEST_CASE("a ray finds the first block on a line of sight", "[sim][world]") {
  VoxelWorld w;
  w.set_block({0, 64, 6}, "gold");
  auto hit = w.first_block_on_ray({0.5, 64.5, 0.5}, {0, 0, 1});
  REQUIRE(hit);
  REQUIRE(*hit == V(0, 64, 6));
  auto down = w.first_block_on_ray({0.5, 64.5, 0.5}, {0, -1, 0});
  REQUIRE(*down == V(0, 62, 0));
  REQUIRE_FALSE(w.first_block_on_ray({0.5, 64.5, 0.5}, {0, 1, 0}));
  REQUIRE_FALSE(w.first_block_on_ray({0.5, 64.5, 0.5}, {0, 0, 1}, 3.0));
}

#include <cstdlib>
#include <filesystem>
#include <fstream>

TEST_CASE("every shared voxel scenario world loads and starts unchanged", "[sim][world][scenarios]") {
  const char* shared = std::getenv("DROIDLET_SHARED_DIR");
  if (!shared) {
    FAIL("DROIDLET_SHARED_DIR is not set: export it to the shared project data (./droidlet test sets it, default ../shared beside the checkout)");
  }
  const std::filesystem::path dir = std::filesystem::path(shared) / "scenarios" / "voxel";
  if (!std::filesystem::is_directory(dir))
    FAIL(dir.string() + " is missing: DROIDLET_SHARED_DIR does not point at the shared project data");
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json" || name.find(".expect.") != std::string::npos) continue;
    INFO(name);
    std::ifstream in(entry.path());
    const json scenario = json::parse(in);
    VoxelWorld w = VoxelWorld::from_json(scenario.value("world", json::object()));
    const json report = w.report_json();
    REQUIRE(report["changes"].empty());
    REQUIRE(report["players"].size() == w.players().size());
    REQUIRE_FALSE(w.players().empty());
    // Every known object's blocks are in place.
    for (const auto& o : w.objects())
      for (const auto& b : o.blocks) REQUIRE(w.block_at(b.at) == b.block);
    ++loaded;
  }
  REQUIRE(loaded > 0);
}

TEST_CASE("read_cell checks shape and bounds of event points", "[sim][world]") {
  VoxelWorld w;
  REQUIRE(read_cell(json::parse("[1, 63, 2]"), "events[0].look_at", &w) == V(1, 63, 2));
  REQUIRE_THROWS_WITH(read_cell(json::parse("[1, 63]"), "events[0].look_at", &w),
                      "events[0].look_at: expected 3 integers, got [1,63]");
  REQUIRE_THROWS_WITH(read_cell(json::parse("[1, 630, 2]"), "events[2].move_to", &w),
                      Catch::StartsWith("events[2].move_to: point [1, 630, 2] is outside the world bounds"));
  REQUIRE(read_cell(json::parse("[1, 630, 2]"), "p") == V(1, 630, 2));  // no world: no bounds check
}

TEST_CASE("top_down_view draws the agent, players, mobs, blocks and holes", "[sim][world]") {
  VoxelWorld w;
  w.add_player("speaker", {1, 63, 0});
  w.spawn_mob("cow", {-1, 63, 0});
  w.set_block({0, 63, 1}, "gold");
  w.set_block({1, 64, 1}, "red wool");
  w.set_block({-1, 62, 1}, "air");
  const std::string view = top_down_view(w, {0, 63, 0}, 1);
  REQUIRE(view.substr(0, 12) == "...\nmAP\n_gW\n");
  REQUIRE_THAT(view, Catch::Contains("A agent"));
}

TEST_CASE("bad bounds in code are logic errors", "[sim][world]") {
  REQUIRE_THROWS_WITH(VoxelWorld({0, 0, 0}, {-1, 5, 5}), Catch::Contains("is below min"));
  REQUIRE_THROWS_WITH(VoxelWorld({0, 0, 0}, {4095, 4095, 4095}), Catch::Contains("cells; at most"));
  VoxelWorld tiny({0, 0, 0}, {1, 1, 1});
  REQUIRE(tiny.ground_top() == -1);
  REQUIRE_FALSE(tiny.solid({0, 0, 0}));
}
