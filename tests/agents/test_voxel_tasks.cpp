#include <catch2/catch.hpp>

#include "droidlet/agents/voxel_tasks.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/task/condition.hpp"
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
  // Cells that already hold their block are skipped: nothing is re-sent, and a build that
  // places nothing fails saying why instead of reporting a silent no-op as finished (issue 22).
  const auto sent = r.body->command_names().size();
  auto again = std::make_shared<agents::VoxelEditTask>("build", agents::BlockList{{V(1, 0, 1), "gold"}});
  CHECK(r.run(again) == task::TaskStatus::kFailed);
  CHECK(again->failure() == "there is already gold at (1, 0, 1): nothing to build");
  REQUIRE_FALSE(r.agent.said().empty());
  CHECK(r.agent.said().back().text == again->failure());  // said, not only recorded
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

TEST_CASE("an edit that changes nothing fails with the reason", "[agents][voxel_tasks]") {
  Rig r;
  auto destroy = std::make_shared<agents::VoxelEditTask>("destroy", agents::BlockList{{V(2, 0, 2), "air"}});
  CHECK(r.run(destroy) == task::TaskStatus::kFailed);
  CHECK(destroy->failure() == "there is nothing to destroy at (2, 0, 2)");
  // A build with one new block among blocks already there placed something: it finishes.
  r.body->voxel()->place_block({0, 0, 3}, "gold");
  auto part = std::make_shared<agents::VoxelEditTask>("build", agents::BlockList{{V(0, 0, 3), "gold"}, {V(0, 1, 3), "gold"}});
  CHECK(r.run(part) == task::TaskStatus::kFinished);
  CHECK(part->previous().size() == 1);
}

TEST_CASE("a build claims each cell in the agent's build ledger before placing it", "[agents][voxel_tasks]") {
  Rig r;
  auto ledger = std::make_shared<agents::VoxelBuildLedger>();
  r.agent.provide<agents::VoxelBuildLedger>(ledger);
  auto build = std::make_shared<agents::VoxelEditTask>("build", agents::BlockList{{V(1, 0, 1), "gold"}, {V(1, 1, 1), "gold"}});
  build->set_new_object(true);
  CHECK(r.run(build) == task::TaskStatus::kFinished);
  CHECK(ledger->pending() == 2);  // no memory writer here takes them
  CHECK(ledger->take(V(1, 1, 1)) == build->id());
  CHECK(ledger->take(V(1, 1, 1)) == 0);  // taken once
  // An edit that makes no new object (a fill, a repair) claims nothing.
  auto fill = std::make_shared<agents::VoxelEditTask>("fill", agents::BlockList{{V(2, 0, 1), "dirt"}});
  CHECK(r.run(fill) == task::TaskStatus::kFinished);
  CHECK(ledger->take(V(2, 0, 1)) == 0);
}

TEST_CASE("follow is one task that walks to a moving target and stands by a still one", "[agents][voxel_tasks]") {
  Rig r;
  for (int x = -2; x <= 6; ++x)
    for (int z = -2; z <= 6; ++z) r.body->voxel()->place_block({x, -1, z}, "stone");  // a floor to walk on
  Eigen::Vector3d target(3, 0, 0);
  auto follow = std::make_shared<agents::VoxelFollowTask>([&](AgentContext&) { return std::optional<Eigen::Vector3d>(target); });
  CHECK(follow->name() == "move");
  r.agent.tasks().add(r.agent.context(), follow);
  r.agent.run(30);
  CHECK(r.body->cell() == V(3, 0, 0));
  const auto sent = r.body->command_names().size();
  r.agent.run(300);  // 30 s by a still target: no command, no new task
  CHECK(r.body->command_names().size() == sent);
  CHECK(follow->status() == task::TaskStatus::kRunning);
  target = Eigen::Vector3d(0, 0, 4);  // the target walks off: the agent follows
  r.agent.run(40);
  CHECK(r.body->cell() == V(0, 0, 4));
  CHECK(r.agent.tasks().all().size() == 1);  // never a child move per step
  CHECK(follow->walking_steps() > 0);
  CHECK(follow->walking_steps() < 40);
  // A stop condition ends it like any task's.
  auto stop_now = std::make_shared<agents::VoxelFollowTask>([&](AgentContext&) { return std::optional<Eigen::Vector3d>(target); });
  stop_now->set_stop_condition(task::make_condition([](AgentContext&) { return true; }, "now"));
  r.agent.tasks().add(r.agent.context(), stop_now);
  r.agent.run(3);
  CHECK(task::is_terminal(stop_now->status()));
}
