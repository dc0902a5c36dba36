#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/perception/voxel_perception.hpp"
#include "droidlet/sim/voxel_world.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using V = Eigen::Vector3i;

TEST_CASE("holes: connected air below the ground, with the surrounding block as fill", "[perception][holes]") {
  auto w = sim::VoxelWorld::from_json(nlohmann::json::parse(R"({
    "ground": {"top": 62, "block": "dirt", "surface": "dirt"},
    "blocks": [{"from": [8, 62, 10], "to": [9, 62, 11], "block": "air"},
               {"from": [-5, 60, -5], "to": [-5, 62, -5], "block": "air"}]})"));
  auto holes = find_holes(w, {8, 62, 10}, 3);
  REQUIRE(holes.size() == 1);
  REQUIRE(holes[0].cells.size() == 4);
  REQUIRE(holes[0].fill_block == "dirt");
  REQUIRE(holes[0].min == V(8, 62, 10));
  REQUIRE(holes[0].max == V(9, 62, 11));
  REQUIRE(holes[0].centroid().isApprox(Eigen::Vector3d(8.5, 62, 10.5)));
  auto all = find_holes(w, {0, 62, 0}, 16);
  REQUIRE(all.size() == 2);
  REQUIRE(all[0].cells.size() == 3);  // the shaft at -5,-5 is nearer to the origin
  REQUIRE(all[1].cells.size() == 4);
  REQUIRE(find_holes(w, {0, 62, 0}, 2).empty());
  auto o = hole_percept(holes[0]);
  REQUIRE(o.label == "hole");
  REQUIRE(o.tags == std::vector<std::string>{"hole"});
  REQUIRE(o.properties == std::vector<std::string>{"fill:dirt"});
  REQUIRE(o.bounds->min().isApprox(Eigen::Vector3d(8, 62, 10)));
}

TEST_CASE("a hole's fill type is the ground around it", "[perception][holes]") {
  auto w = sim::VoxelWorld::from_json(nlohmann::json::parse(R"({
    "ground": {"top": 62, "block": "stone", "surface": "grass"},
    "blocks": [{"from": [0, 60, 3], "to": [0, 62, 3], "block": "air"}]})"));
  auto holes = find_holes(w, {0, 62, 3}, 2);
  REQUIRE(holes.size() == 1);
  REQUIRE(holes[0].fill_block == "stone");  // 3 deep: stone walls outnumber grass
  w.set_block({0, 60, 3}, "gold");
  w.set_block({0, 61, 3}, "gold");
  w.set_block({0, 62, 3}, "gold");
  REQUIRE(find_holes(w, {0, 62, 3}, 2).empty());  // filled
}

TEST_CASE("attention: the look target, else the first block on the line of sight", "[perception][attention]") {
  sim::VoxelWorld w;
  EntityState p;
  p.kind = "player";
  p.name = "speaker";
  p.position = {0, 63, 0};
  p.look_target = Eigen::Vector3d(4, 63, 4);
  REQUIRE(player_attention(w, p)->isApprox(Eigen::Vector3d(4, 63, 4)));
  p.look_target.reset();
  p.yaw = 0;
  p.pitch = 0;
  REQUIRE_FALSE(player_attention(w, p));  // looking at the horizon
  w.set_block({0, 64, 7}, "gold");
  REQUIRE(player_attention(w, p)->isApprox(Eigen::Vector3d(0, 64, 7)));
  p.pitch = -M_PI / 2;  // straight down
  REQUIRE(player_attention(w, p)->isApprox(Eigen::Vector3d(0, 62, 0)));
}

TEST_CASE("the heuristic module passes changes, entities and self, adds attention and holes", "[perception][voxel]") {
  auto world = std::make_shared<sim::VoxelWorld>();
  world->add_player("speaker", {5, 63, 5}, V(2, 62, 2));
  world->add_player("quiet", {-5, 63, -5});
  world->spawn_mob("cow", {3, 63, -3});
  world->set_block({1, 62, 1}, "air");
  world->mark_start();
  Agent agent;
  sim::VoxelSimMover mover(world);
  mover.remove_block({1, 62, 2});
  mover.simulation()->step();  // the world carries out the command; observe only senses
  Observation obs = mover.observe(agent.context());

  VoxelHeuristicPerception::Config cfg;
  cfg.hole_radius = 4;
  VoxelHeuristicPerception module(ComponentArgs{"voxel/heuristic_perception", "vp", Logger("vp")}, cfg);
  auto out = module.perceive({obs, nullptr, 0.0, 1});
  REQUIRE(out.ok());
  REQUIRE(out->source == "vp");
  REQUIRE(out->voxel_changes.size() == 1);
  REQUIRE(out->voxel_changes[0].cell == V(1, 62, 2));
  REQUIRE(out->entities.size() == 3);
  REQUIRE(out->self);
  REQUIRE(out->attention.size() == 1);  // "quiet" looks at the horizon
  REQUIRE(out->attention[0].who == "speaker");
  REQUIRE(out->attention[0].target.isApprox(Eigen::Vector3d(2, 62, 2)));
  REQUIRE(out->objects.size() == 1);  // the two dug cells form one hole
  REQUIRE(out->objects[0].label == "hole");
  REQUIRE(out->objects[0].position.isApprox(Eigen::Vector3d(1, 62, 1.5)));

  VoxelHeuristicPerception plain;
  auto none = plain.perceive({obs, nullptr, 0.0, 1});
  REQUIRE(none->objects.empty());  // holes are off by default
}

TEST_CASE("voxel/heuristic_perception is registered with strict config", "[perception][voxel]") {
  auto reg = ComponentRegistry::with_builtins();
  register_components(reg);
  REQUIRE(reg.of<PerceptionModule>().contains("voxel/heuristic_perception"));
  auto agent = Agent::from_json(reg, nlohmann::json::parse(R"({
    "perception": [{"type": "voxel/heuristic_perception", "config": {"hole_radius": 3, "every": 2}}]})"));
  REQUIRE(agent);
  REQUIRE_THROWS_WITH(Agent::from_json(reg, nlohmann::json::parse(R"({
    "perception": [{"type": "voxel/heuristic_perception", "config": {"hole_radius": -1}}]})")),
                      Catch::Contains("hole_radius: must be >= 0"));
}

TEST_CASE("block objects: connected blocks above the ground, found from seeds", "[perception][block_objects]") {
  sim::VoxelWorld w;
  for (int x = 2; x <= 3; ++x) w.set_block({x, 63, 2}, "red wool");
  w.set_block({4, 64, 3}, "red wool");  // touches diagonally: same object
  w.set_block({4, 65, 3}, "gold");
  w.set_block({-5, 63, -5}, "stone");  // separate
  auto objs = block_objects_at(w, {{2, 63, 2}, {3, 63, 2}, {-5, 63, -5}, {0, 70, 0}, {0, 62, 0}});
  REQUIRE(objs.size() == 2);
  REQUIRE(objs[0].cells.size() == 4);
  REQUIRE(objs[0].min == V(2, 63, 2));
  REQUIRE(objs[0].max == V(4, 65, 3));
  REQUIRE(objs[1].cells.size() == 1);
  auto p = block_object_percept(objs[0]);
  REQUIRE(p.label == "block_object");
  REQUIRE(p.colour == "red");
  REQUIRE(p.position.isApprox(Eigen::Vector3d(3.25, 63.75, 2.5)));
  REQUIRE(block_objects_at(w, {{2, 63, 2}}, 2)[0].cells.size() == 2);  // capped
}

TEST_CASE("the module reports block objects touched by this step's changes", "[perception][block_objects]") {
  auto world = std::make_shared<sim::VoxelWorld>();
  world->set_block({1, 63, 1}, "gold");
  world->set_block({1, 63, 2}, "gold");
  world->set_block({1, 63, 3}, "gold");
  world->mark_start();
  Agent agent;
  sim::VoxelSimMover mover(world);
  VoxelHeuristicPerception::Config cfg;
  cfg.block_objects = true;
  VoxelHeuristicPerception module(ComponentArgs{"voxel/heuristic_perception", "vp", Logger("vp")}, cfg);
  VoxelHeuristicPerception plain;  // off by default
  mover.place_block({1, 64, 1}, "iron");
  mover.simulation()->step();  // the world carries out the command; observe only senses
  const Observation first = mover.observe(agent.context());
  REQUIRE(plain.perceive({first, nullptr, 0.0, 1})->objects.empty());
  auto out = module.perceive({first, nullptr, 0.0, 1});
  REQUIRE(out->objects.size() == 1);
  REQUIRE(out->extra["block_objects"][0]["cells"].size() == 4);
  // Removing the middle block splits the row: both pieces are reported.
  mover.remove_block({1, 63, 2});
  mover.simulation()->step();
  auto split = module.perceive({mover.observe(agent.context()), nullptr, 0.0, 2});
  REQUIRE(world->block_at({1, 63, 2}) == "air");
  REQUIRE(split->objects.size() == 2);
  REQUIRE(split->extra["block_objects"][0]["cells"].size() == 2);
  REQUIRE(split->extra["block_objects"][1]["cells"].size() == 1);
  // Nothing changed: nothing reported.
  mover.simulation()->step();
  auto quiet = module.perceive({mover.observe(agent.context()), nullptr, 0.0, 3});
  REQUIRE(quiet->objects.empty());
}
