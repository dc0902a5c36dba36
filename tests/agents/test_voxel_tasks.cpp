#include <catch2/catch.hpp>

#include "droidlet/agents/voxel_tasks.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/fake_mover.hpp"

using namespace droidlet;
using V = Eigen::Vector3i;

// The voxel tasks reach the world only through the body's facet: they run unchanged on the
// fake body, which is no simulator.
namespace {
struct Rig {
  Agent agent;
  std::shared_ptr<testing::FakeMover> body = std::make_shared<testing::FakeMover>();
  Rig() { agent.set_mover(body); }
  task::TaskStatus run(std::shared_ptr<task::Task> t, int steps = 50) {
    agent.tasks().add(agent.context(), t);
    agent.run_until([&](const Agent&) { return task::is_terminal(t->status()); }, steps);
    return t->status();
  }
};
}  // namespace

TEST_CASE("build and destroy edit blocks through the facet and read them from its view", "[agents][voxel_tasks]") {
  Rig r;
  auto build = std::make_shared<agents::VoxelEditTask>("build", agents::BlockList{{V(1, 0, 1), "gold"}, {V(1, 1, 1), "gold"}});
  CHECK(r.run(build) == task::TaskStatus::kFinished);
  CHECK(r.body->voxel_view()->block_at({1, 1, 1}) == "gold");
  CHECK(build->previous().size() == 2);
  // Cells that already hold their block are skipped: nothing is re-sent.
  const auto sent = r.body->command_names().size();
  auto again = std::make_shared<agents::VoxelEditTask>("build", agents::BlockList{{V(1, 0, 1), "gold"}});
  CHECK(r.run(again) == task::TaskStatus::kFinished);
  CHECK(r.body->command_names().size() == sent);
  auto destroy = std::make_shared<agents::VoxelEditTask>("destroy", agents::BlockList{{V(1, 0, 1), "air"}, {V(1, 1, 1), "air"}});
  CHECK(r.run(destroy) == task::TaskStatus::kFinished);
  CHECK(r.body->blocks().empty());
}

TEST_CASE("move walks a path the body's view allows", "[agents][voxel_tasks]") {
  Rig r;
  for (int y = -1; y <= 2; ++y) r.body->voxel()->place_block({1, y, 0}, "stone");  // a wall in the way
  auto move = std::make_shared<agents::VoxelMoveTask>(Eigen::Vector3d(3, 0, 0), 0.0);
  CHECK(r.run(move) == task::TaskStatus::kFinished);
  CHECK(r.body->cell() == V(3, 0, 0));
  for (const auto& c : r.body->commands())
    if (c.name == "step_to") CHECK(c.args["cell"] != nlohmann::json({1, 0, 0}));  // never into the wall
}

TEST_CASE("spawn goes through the body's spawn_mob, one at a time", "[agents][voxel_tasks]") {
  Rig r;
  auto spawn = std::make_shared<agents::VoxelSpawnTask>("pig", 3, V(0, 0, 5));
  CHECK(r.run(spawn) == task::TaskStatus::kFinished);
  REQUIRE(r.body->spawned().size() == 3);
  CHECK(r.body->spawned()[0].first == "pig");
  CHECK(r.body->spawned()[0].second == V(0, 0, 5));
  CHECK(r.body->spawned()[1].second != r.body->spawned()[0].second);  // spread around the point
  // A type the body cannot spawn fails the task with the body's answer in mind.
  auto dragon = std::make_shared<agents::VoxelSpawnTask>("dragon", 1, V(0, 0, 5));
  CHECK(r.run(dragon) == task::TaskStatus::kFailed);
  CHECK(dragon->failure() == "I couldn't spawn a dragon");
}

TEST_CASE("a timed body: spawning waits for the body to report each one", "[agents][voxel_tasks]") {
  Agent agent;  // dt 0.1
  auto body = std::make_shared<testing::FakeMover>(testing::FakeMover::Config{0.3, {}});
  agent.set_mover(body);
  auto spawn = std::make_shared<agents::VoxelSpawnTask>("cow", 2, V(0, 0, 0));
  agent.tasks().add(agent.context(), spawn);
  agent.run(3);
  CHECK(body->spawned().empty());
  CHECK(body->command_names() == std::vector<std::string>{"spawn_mob"});  // the next waits
  agent.run_until([&](const Agent&) { return task::is_terminal(spawn->status()); }, 40);
  CHECK(spawn->status() == task::TaskStatus::kFinished);
  CHECK(body->spawned().size() == 2);
}
