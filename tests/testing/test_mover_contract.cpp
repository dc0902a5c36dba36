#include <catch2/catch.hpp>

#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "droidlet/testing/mover_contract.hpp"

using namespace droidlet;
using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::MoveHandle;

namespace {
std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// A base that breaks the contract the way real bodies do: every command reuses handle 1, a
// handle it never gave reads "succeeded", and stop() does nothing.
class CarelessBase : public lowlevel::LowLevelMover, public lowlevel::BaseFacet {
 public:
  lowlevel::BaseFacet* base() override { return this; }
  MoveHandle move_absolute(const Pose2&) override { return start(); }
  MoveHandle move_relative(double, double, double) override { return start(); }
  MoveHandle turn(double) override { return start(); }
  Pose2 base_state() const override { return pose_; }

 protected:
  CommandState on_poll(MoveHandle) const override { return {left_ > 0 ? CommandStatus::kRunning : CommandStatus::kSucceeded, ""}; }
  void on_stop() override {}
  Observation on_observe(AgentContext& ctx) override {
    if (left_ > 0) {
      --left_;
      pose_.x += 0.1;
    }
    Observation o;
    o.time = ctx.now();
    return o;
  }

 private:
  MoveHandle start() {
    left_ = 20;
    return MoveHandle{1};
  }
  int left_ = 0;
  Pose2 pose_;
};
}  // namespace

TEST_CASE("the fake body keeps the mover contract, instant and timed", "[testing][mover_contract]") {
  for (double seconds : {0.0, 0.5}) {
    Agent agent;
    auto mover = std::make_shared<testing::FakeMover>(testing::FakeMover::Config{seconds, {}});
    agent.set_mover(mover);
    auto failures = testing::check_mover_contract(*mover, agent);
    INFO("command_seconds " << seconds << "\n" << joined(failures));
    CHECK(failures.empty());
    CHECK(mover->command_names().size() >= 6);  // it did drive every facet
  }
}

TEST_CASE("the simulated voxel body keeps the mover contract", "[testing][mover_contract]") {
  auto world = std::make_shared<sim::VoxelWorld>();
  auto simulation = std::make_shared<sim::VoxelSimulation>(world);
  auto mover = std::make_shared<sim::VoxelSimMover>(simulation);
  Agent agent;
  agent.set_mover(mover);
  agent.add_world_step("world", [simulation] { simulation->step(); });
  auto failures = testing::check_mover_contract(*mover, agent);
  INFO(joined(failures));
  CHECK(failures.empty());
  CHECK(world->mobs().size() == 1);  // spawn_mob was exercised through the facet
  CHECK(world->steps() == agent.step_count());  // the world stepped once per agent step, not per observe
}

TEST_CASE("the simulated robot body keeps the mover contract", "[testing][mover_contract]") {
  auto world = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(nlohmann::json::object()));
  sim::RobotSimMover::Config config;
  config.image_width = 64;
  config.image_height = 48;
  auto mover = std::make_shared<sim::RobotSimMover>(world, config);
  Agent agent;
  agent.set_mover(mover);
  agent.add_world_step("world", [s = mover->simulation()] { s->step(); });
  auto failures = testing::check_mover_contract(*mover, agent);
  INFO(joined(failures));
  CHECK(failures.empty());
}

TEST_CASE("the contract check catches reused handles, bad polls and a stop that stops nothing", "[testing][mover_contract]") {
  Agent agent;
  auto mover = std::make_shared<CarelessBase>();
  agent.set_mover(mover);
  auto failures = testing::check_mover_contract(*mover, agent);
  const std::string all = joined(failures);
  INFO(all);
  CHECK_THAT(all, Catch::Contains("reads succeeded, not failed"));
  CHECK_THAT(all, Catch::Contains("was already returned for another command"));
  CHECK_THAT(all, Catch::Contains("still running one step after stop()"));
  CHECK_THAT(all, Catch::Contains("kept moving after stop()"));
  // It must be the agent's body.
  Agent other;
  CHECK_THROWS_WITH(testing::check_mover_contract(*mover, other), Catch::Contains("must be the agent's body"));
}
