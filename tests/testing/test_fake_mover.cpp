#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/testing/fake_mover.hpp"

using namespace droidlet;
using lowlevel::CommandStatus;

TEST_CASE("the fake body records commands and completes them on the clock", "[testing][fake_mover]") {
  Agent agent;  // dt 0.1
  auto mover = std::make_shared<testing::FakeMover>(testing::FakeMover::Config{0.3, {"grasp"}});
  agent.set_mover(mover);
  auto h = mover->move_absolute({1, 2, 0.5});
  agent.step();  // observe at t=0
  REQUIRE(mover->poll(h).status == CommandStatus::kRunning);
  agent.run(3);  // t = 0.1, 0.2, 0.3
  REQUIRE(mover->poll(h).status == CommandStatus::kSucceeded);
  REQUIRE(mover->base_state().x == 1.0);
  auto g = mover->grasp({0, 0, 1});
  REQUIRE(mover->poll(g).status == CommandStatus::kFailed);
  auto t = mover->turn(1.0);
  mover->stop();
  REQUIRE(mover->poll(t).status == CommandStatus::kCancelled);
  REQUIRE(mover->command_names() == std::vector<std::string>{"move_absolute", "grasp", "turn", "stop"});
  REQUIRE(mover->poll(lowlevel::MoveHandle{12345}).status == CommandStatus::kFailed);
  REQUIRE(mover->capabilities().voxel);
}

TEST_CASE("instant commands take effect at once, voxel blocks are tracked", "[testing][fake_mover]") {
  testing::FakeMover m;
  m.place_block({1, 63, 2}, "gold");
  m.step_to({0, 63, 1});
  REQUIRE(m.blocks().at({1, 63, 2}) == "gold");
  REQUIRE(m.cell() == Eigen::Vector3i(0, 63, 1));
  m.remove_block({1, 63, 2});
  REQUIRE(m.blocks().empty());
  m.move_relative(1, 0, 0);  // forward along +z at yaw 0
  REQUIRE(m.base_state().z == Approx(1.0));
}

TEST_CASE("the fake voxel facet: its own blocks as a view, spawning, items and inventory", "[testing][fake_mover]") {
  testing::FakeMover m;
  auto view = m.voxel_view();
  REQUIRE(view);
  REQUIRE(view->block_at({1, 2, 3}) == "air");
  REQUIRE(m.poll(m.place_block({1, 2, 3}, "gold")).status == CommandStatus::kSucceeded);
  REQUIRE(view->block_at({1, 2, 3}) == "gold");  // the view is live, not a copy
  REQUIRE(m.read_box({0, 0, 0}, {2, 3, 4}).size() == 1);
  REQUIRE(m.poll(m.spawn_mob("cow", {2, 0, 0})).status == CommandStatus::kSucceeded);
  REQUIRE(m.spawned().size() == 1);
  REQUIRE(m.poll(m.spawn_mob("dragon", {2, 0, 0})).message == "spawn_mob: unknown mob type 'dragon'");
  REQUIRE(m.poll(m.pick_up({5, 0, 5})).message == "pick_up: no item stack there");
  m.set_item_stack({5, 0, 5}, "apple", 3);
  REQUIRE(m.poll(m.pick_up({5, 0, 5})).status == CommandStatus::kSucceeded);
  REQUIRE(m.inventory() == std::map<std::string, int>{{"apple", 3}});
  REQUIRE(m.poll(m.drop_item("apple", 5, {6, 0, 6})).status == CommandStatus::kFailed);
  REQUIRE(m.poll(m.drop_item("apple", 2, {6, 0, 6})).status == CommandStatus::kSucceeded);
  REQUIRE(m.inventory() == std::map<std::string, int>{{"apple", 1}});
  REQUIRE(m.poll(m.pick_up({6, 0, 6})).status == CommandStatus::kSucceeded);
  REQUIRE(m.inventory() == std::map<std::string, int>{{"apple", 3}});
}
