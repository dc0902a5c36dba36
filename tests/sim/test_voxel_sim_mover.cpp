#include <catch2/catch.hpp>

#include <algorithm>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/sim/voxel_world.hpp"

using namespace droidlet;
using namespace droidlet::lowlevel;
using sim::VoxelSimMover;
using V = Eigen::Vector3i;

namespace {
struct Rig {
  std::shared_ptr<sim::VoxelWorld> world = std::make_shared<sim::VoxelWorld>();
  Agent agent;
  std::shared_ptr<VoxelSimMover> mover = std::make_shared<VoxelSimMover>(world);
  // One agent step as the agent runs it: the simulation steps the world, then the body senses.
  Observation observe() {
    mover->simulation()->step();
    return mover->observe(agent.context());
  }
  CommandState poll(MoveHandle h) const { return mover->poll(h); }
};
}  // namespace

TEST_CASE("a move completes at the next world step", "[lowlevel][voxel_mover]") {
  Rig r;
  REQUIRE(r.mover->capabilities().voxel);
  REQUIRE_FALSE(r.mover->capabilities().base);
  auto h = r.mover->step_to({1, 63, 1});
  REQUIRE(r.poll(h).status == CommandStatus::kRunning);
  REQUIRE(r.mover->cell() == V(0, 63, 0));
  r.observe();
  REQUIRE(r.poll(h).status == CommandStatus::kSucceeded);
  REQUIRE(r.mover->cell() == V(1, 63, 1));
  REQUIRE(r.world->steps() == 1);
}

TEST_CASE("moves: one per step, up and down one block, never into a block", "[lowlevel][voxel_mover]") {
  Rig r;
  r.world->set_block({1, 63, 0}, "stone");
  auto into = r.mover->step_to({1, 63, 0});
  auto up = r.mover->step_to({1, 64, 0});
  auto far = r.mover->step_to({3, 64, 0});
  r.observe();
  REQUIRE(r.poll(into).status == CommandStatus::kFailed);
  REQUIRE_THAT(r.poll(into).message, Catch::Contains("the cell holds stone"));
  REQUIRE(r.poll(up).status == CommandStatus::kRunning);  // one move per step
  r.observe();
  REQUIRE(r.poll(up).status == CommandStatus::kSucceeded);
  REQUIRE(r.mover->cell() == V(1, 64, 0));
  r.observe();
  REQUIRE(r.poll(far).status == CommandStatus::kFailed);
  REQUIRE_THAT(r.poll(far).message, Catch::Contains("not a neighbour"));
  auto out = r.mover->step_to({1, 100, 0});
  REQUIRE(r.poll(out).status == CommandStatus::kFailed);
  REQUIRE_THAT(r.poll(out).message, Catch::Contains("outside the world"));
  auto same = r.mover->step_to({1, 64, 0});
  r.observe();
  REQUIRE_THAT(r.poll(same).message, Catch::Contains("not a neighbour"));
  auto down = r.mover->step_to({2, 63, 1});
  r.observe();
  REQUIRE(r.poll(down).status == CommandStatus::kSucceeded);
}

TEST_CASE("place and remove: one block change per step, queued, with legality", "[lowlevel][voxel_mover]") {
  Rig r;
  auto a = r.mover->place_block({2, 63, 2}, "Red Wool");
  auto b = r.mover->place_block({3, 63, 2}, "gold");
  auto c = r.mover->remove_block({2, 62, 5});
  r.observe();
  REQUIRE(r.poll(a).status == CommandStatus::kSucceeded);
  REQUIRE(r.poll(b).status == CommandStatus::kRunning);
  REQUIRE(r.world->block_at({2, 63, 2}) == "red wool");
  REQUIRE(r.world->block_at({3, 63, 2}) == "air");
  r.observe();
  r.observe();
  REQUIRE(r.poll(b).status == CommandStatus::kSucceeded);
  REQUIRE(r.poll(c).status == CommandStatus::kSucceeded);
  REQUIRE(r.world->block_at({2, 62, 5}) == "air");
  REQUIRE(r.world->changed_count() == 3);

  auto onto = r.mover->place_block({2, 63, 2}, "gold");
  r.observe();
  REQUIRE_THAT(r.poll(onto).message, Catch::Contains("already holds red wool"));
  auto air = r.mover->remove_block({5, 70, 5});
  r.observe();
  REQUIRE_THAT(r.poll(air).message, Catch::Contains("there is no block (air)"));
  r.world->set_block({5, 63, 5}, "bedrock");
  auto bed = r.mover->remove_block({5, 63, 5});
  r.observe();
  REQUIRE_THAT(r.poll(bed).message, Catch::Contains("bedrock cannot be removed"));
  auto self = r.mover->place_block({0, 63, 0}, "gold");
  r.observe();
  REQUIRE_THAT(r.poll(self).message, Catch::Contains("the agent stands there"));
  REQUIRE_THAT(r.poll(r.mover->place_block({0, 63, 1}, "plaid wool")).message, Catch::Contains("'plaid' is not a colour"));
  REQUIRE_THAT(r.poll(r.mover->place_block({0, 63, 1}, "air")).message, Catch::Contains("cannot place air"));
  REQUIRE_THAT(r.poll(r.mover->place_block({0, 99, 1}, "gold")).message, Catch::Contains("outside the world"));
  REQUIRE_THAT(r.poll(r.mover->remove_block({0, 99, 1})).message, Catch::Contains("outside the world"));
}

TEST_CASE("stop cancels every queued command", "[lowlevel][voxel_mover]") {
  Rig r;
  auto m1 = r.mover->step_to({1, 63, 0});
  auto m2 = r.mover->step_to({2, 63, 0});
  auto p = r.mover->place_block({4, 63, 4}, "gold");
  r.mover->stop();
  REQUIRE(r.poll(m1).status == CommandStatus::kCancelled);
  REQUIRE(r.poll(m2).status == CommandStatus::kCancelled);
  REQUIRE(r.poll(p).status == CommandStatus::kCancelled);
  REQUIRE(r.mover->queued() == 0);
  r.observe();
  REQUIRE(r.mover->cell() == V(0, 63, 0));
  REQUIRE(r.world->changed_count() == 0);
  REQUIRE(r.poll(MoveHandle{999}).status == CommandStatus::kFailed);
}

TEST_CASE("look, look_at, point_at and hold change the body at the next step", "[lowlevel][voxel_mover]") {
  Rig r;
  auto l = r.mover->look_at({5, 64, 0});
  r.observe();
  REQUIRE(r.poll(l).status == CommandStatus::kSucceeded);
  REQUIRE(r.mover->yaw() == Approx(M_PI / 2));  // +x is a left turn from +z
  REQUIRE(r.mover->pitch() == Approx(0).margin(1e-9));
  r.mover->set_look(0.25, -0.5);
  r.mover->hold("gold");
  r.observe();
  REQUIRE(r.mover->yaw() == Approx(0.25));
  REQUIRE(r.mover->pitch() == Approx(-0.5));
  REQUIRE(r.world->agent().holding == "gold");
  r.mover->point_at({0, 63, -4}, {0, 65, -4});
  r.observe();
  REQUIRE(std::abs(r.mover->yaw()) == Approx(M_PI));
  REQUIRE(r.poll(r.mover->set_look(std::nan(""), 0)).status == CommandStatus::kFailed);
}

TEST_CASE("observe: changes since the last observe, entities, self, the voxel view", "[lowlevel][voxel_mover]") {
  Rig r;
  r.world->add_player("speaker", {5, 63, 5}, V(0, 63, 0));
  r.world->spawn_mob("sheep", {2, 63, 2}, {{3, 63, 2}});
  r.mover->place_block({1, 63, 1}, "gold");
  auto o1 = r.observe();
  REQUIRE(o1.voxel_changes.size() == 1);
  REQUIRE(o1.voxel_changes[0].after == "gold");
  REQUIRE(o1.voxel_changes[0].before == "air");
  REQUIRE(o1.voxel_changes[0].cause == "agent");
  REQUIRE(o1.entities.size() == 2);
  REQUIRE(o1.entities[0].kind == "player");
  REQUIRE(o1.entities[0].look_target->isApprox(Eigen::Vector3d(0, 63, 0)));
  REQUIRE(o1.entities[1].kind == "mob");
  REQUIRE(o1.entities[1].name == "sheep");
  REQUIRE(o1.entities[1].position.isApprox(Eigen::Vector3d(3, 63, 2)));  // stepped
  REQUIRE(o1.self->position.isApprox(Eigen::Vector3d(0, 63, 0)));
  REQUIRE(o1.voxels);
  REQUIRE(o1.voxels->block_at({1, 63, 1}) == "gold");
  auto o2 = r.observe();
  REQUIRE(o2.voxel_changes.empty());
  REQUIRE(o2.frame_id > o1.frame_id);
}

TEST_CASE("say records the agent's chat in the world", "[lowlevel][voxel_mover]") {
  Rig r;
  r.mover->say("hello there");
  REQUIRE(r.world->agent_chats().size() == 1);
  REQUIRE(r.world->agent_chats()[0].text == "hello there");
}

TEST_CASE("observe only senses: the simulation carries out commands and steps the world", "[lowlevel][voxel_mover]") {
  auto world = std::make_shared<sim::VoxelWorld>();
  Agent agent;
  auto simulation = std::make_shared<sim::VoxelSimulation>(world);
  auto mover = std::make_unique<VoxelSimMover>(simulation);
  REQUIRE(simulation->bodies() == 1);
  auto h = mover->step_to({0, 63, 1});
  mover->observe(agent.context());
  REQUIRE(mover->poll(h).status == CommandStatus::kRunning);
  REQUIRE(world->steps() == 0);
  simulation->step();
  REQUIRE(mover->poll(h).status == CommandStatus::kSucceeded);
  REQUIRE(world->steps() == 1);
  mover.reset();  // a body that goes away leaves the world running without it
  REQUIRE(simulation->bodies() == 0);
  simulation->step();
  REQUIRE(world->steps() == 2);
}

TEST_CASE("the voxel facet's view is the shared world, spawning goes through the body", "[lowlevel][voxel_mover]") {
  Rig r;
  auto view = r.mover->voxel_view();
  REQUIRE(view.get() == static_cast<const VoxelView*>(r.world.get()));
  r.world->set_block({2, 63, 2}, "gold");
  auto box = r.mover->read_box({3, 64, 3}, {1, 62, 1});  // corners in any order
  REQUIRE(std::count_if(box.begin(), box.end(), [](const auto& b) { return b.second == "gold"; }) == 1);
  const auto types = r.mover->mob_types();
  REQUIRE(std::find(types.begin(), types.end(), "cow") != types.end());
  auto h = r.mover->spawn_mob("cow", {4, 63, 4});
  REQUIRE(h.valid());
  REQUIRE(r.poll(h).status == CommandStatus::kSucceeded);
  REQUIRE(r.world->mobs().size() == 1);
  REQUIRE(r.world->mobs()[0].at == V(4, 63, 4));
  REQUIRE(r.poll(r.mover->spawn_mob("dragon", {4, 63, 4})).message == "spawn_mob: unknown mob type 'dragon'");
  REQUIRE(r.poll(r.mover->spawn_mob("cow", {400, 63, 4})).status == CommandStatus::kFailed);
  REQUIRE(r.world->mobs().size() == 1);
  REQUIRE(r.mover->inventory().empty());
}

// Issue 16: item stacks on the ground go into the inventory and back, within reach.
TEST_CASE("pick_up and drop_item move item stacks, within reach, with reasons", "[lowlevel][voxel_mover][items]") {
  Rig r;
  r.world->add_item("gold", 3, {1, 63, 1});
  r.world->add_item("gold", 2, {1, 63, 1});  // merged into one stack
  r.world->add_item("red wool", 1, {9, 63, 9});
  REQUIRE(r.world->items().size() == 2);
  REQUIRE(r.world->items()[0].count == 5);
  auto far = r.mover->pick_up({9, 63, 9});
  auto none = r.mover->pick_up({2, 63, 0});
  auto got = r.mover->pick_up({1, 63, 1});
  r.observe();
  REQUIRE(r.poll(far).status == CommandStatus::kFailed);
  REQUIRE(r.poll(far).message == "pick_up [9, 63, 9]: farther than 2 cells from the agent at [0, 63, 0]");
  REQUIRE(r.poll(none).message == "pick_up [2, 63, 0]: no item lies there");
  REQUIRE(r.poll(got).status == CommandStatus::kSucceeded);
  REQUIRE(r.mover->inventory() == std::map<std::string, int>{{"gold", 5}});
  REQUIRE(r.world->items().size() == 1);

  auto too_many = r.mover->drop_item("gold", 6, {0, 63, 1});
  auto not_carried = r.mover->drop_item("diamond", 1, {0, 63, 1});
  auto two = r.mover->drop_item("gold", 2, {0, 62, 1});  // into the ground: lands on it
  r.observe();
  REQUIRE(r.poll(too_many).message == "drop_item: the agent carries only 5 gold");
  REQUIRE(r.poll(not_carried).message == "drop_item: the agent carries no diamond");
  REQUIRE(r.poll(two).status == CommandStatus::kSucceeded);
  REQUIRE(r.mover->inventory() == std::map<std::string, int>{{"gold", 3}});
  REQUIRE(r.world->items().back().at == V(0, 63, 1));
  REQUIRE(r.world->items().back().count == 2);
  auto rest = r.mover->drop_item("gold", 0, {1, 63, 0});  // 0: all of it
  r.observe();
  REQUIRE(r.poll(rest).status == CommandStatus::kSucceeded);
  REQUIRE(r.mover->inventory().empty());
  const auto rep = r.world->report_json();
  REQUIRE(rep["items"].size() == 3);
  REQUIRE(rep["agent"]["inventory"].empty());
}

TEST_CASE("voxel/sim_mover is registered and builds its world from config", "[lowlevel][voxel_mover]") {
  auto reg = ComponentRegistry::with_builtins();
  sim::register_components(reg);
  REQUIRE(reg.of<LowLevelMover>().contains("voxel/sim_mover"));
  auto agent = Agent::from_json(reg, nlohmann::json::parse(R"({
    "mover": {"type": "voxel/sim_mover", "config": {"world": {"agent": {"at": [3, 63, 3]}}}}})"));
  REQUIRE(agent->mover()->voxel()->cell() == V(3, 63, 3));
  agent->mover()->voxel()->step_to({3, 64, 3});
  agent->step();  // the body handed its world's step to the assembly
  REQUIRE(agent->mover()->voxel()->cell() == V(3, 64, 3));
  REQUIRE_THROWS_WITH(
      Agent::from_json(reg, nlohmann::json::parse(R"({
        "mover": {"type": "voxel/sim_mover", "config": {"world": {"blocks": [{"at": [1, 2], "block": "gold"}]}}}})")),
      Catch::Contains("mover.config.world.blocks[0].at: expected 3 integers"));
}
