#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/testing/fake_mover.hpp"

using namespace droidlet;
using lowlevel::CommandStatus;
using sim::RobotSimMover;

namespace {
std::shared_ptr<sim::RobotWorld> world_from(const char* text) {
  return std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(nlohmann::json::parse(text)));
}
// Advances the body (and the world) until the command ends; returns the steps taken.
int run(RobotSimMover& m, lowlevel::MoveHandle h, int max_steps = 2000) {
  for (int i = 1; i <= max_steps; ++i) {
    m.advance();
    m.world().step();
    if (m.poll(h).done()) return i;
  }
  return -1;
}
}  // namespace

TEST_CASE("robot_sim_mover: unobstructed relative moves end within 0.01 m and 0.01 rad") {
  auto w = world_from(R"({"agent": {"at": [1, 0, -2], "yaw": 0.4}})");
  RobotSimMover m(w);
  auto h = m.move_relative(2.0, -3.0, 1.2);
  const int steps = run(m, h);
  REQUIRE(m.poll(h).status == CommandStatus::kSucceeded);
  const Eigen::Vector3d target = Eigen::Vector3d(1, 0, -2) + forward_of(0.4) * 2.0 + left_of(0.4) * -3.0;
  CHECK(std::hypot(m.base_state().x - target.x(), m.base_state().z - target.z()) < 0.01);
  CHECK(std::abs(wrap_angle(m.base_state().yaw - wrap_angle(0.4 + 1.2))) < 0.01);
  // Speed limits: 3.6 m at 0.25 m per step needs at least 15 steps.
  CHECK(steps >= 15);
  auto t = m.turn(-2.0);
  CHECK(run(m, t) >= 4);
  CHECK(std::abs(wrap_angle(m.base_state().yaw - wrap_angle(1.6 - 2.0))) < 0.01);
}

TEST_CASE("robot_sim_mover: moving into a wall fails with the reason and stops at the wall") {
  auto w = world_from(R"({"obstacles": [{"from": [-3, 1.5], "to": [3, 1.7]}]})");
  RobotSimMover m(w);
  auto h = m.move_relative(3.0, 0, 0);
  run(m, h);
  CHECK(m.poll(h).status == CommandStatus::kFailed);
  CHECK(m.poll(h).message == "blocked by an obstacle");
  CHECK(m.base_state().z == Approx(1.3).margin(0.011));
}

TEST_CASE("robot_sim_mover: move_absolute plans around an obstacle, unreachable targets fail at once") {
  auto w = world_from(R"({"obstacles": [{"from": [-2, 1.5], "to": [2, 1.8], "height": 1.0}]})");
  RobotSimMover m(w);
  auto h = m.move_absolute({0, 4, 0.5});
  run(m, h);
  REQUIRE(m.poll(h).status == CommandStatus::kSucceeded);
  CHECK(std::hypot(m.base_state().x, m.base_state().z - 4) < 0.01);
  CHECK(std::abs(wrap_angle(m.base_state().yaw - 0.5)) < 0.01);

  auto boxed = world_from(R"({"obstacles": [{"from": [2, 2], "to": [6, 2.2]}, {"from": [2, 5.8], "to": [6, 6]},
                                          {"from": [2, 2], "to": [2.2, 6]}, {"from": [5.8, 2], "to": [6, 6]}]})");
  RobotSimMover m2(boxed);
  auto u = m2.move_absolute({4, 4, 0});
  CHECK(m2.poll(u).status == CommandStatus::kFailed);
  CHECK_THAT(m2.poll(u).message, Catch::StartsWith("cannot get there"));
  auto out = m2.move_absolute({30, 0, 0});
  CHECK_THAT(m2.poll(out).message, Catch::Contains("outside the world"));
}

TEST_CASE("robot_sim_mover: grasp fails out of reach or for non-graspable objects, then carries and drops") {
  auto w = world_from(R"({"objects": [{"name": "toy", "at": [0, 0, 1.5], "size": [0.2, 0.2, 0.2], "graspable": true},
                                     {"name": "sofa", "at": [-1, 0, 0], "size": [0.6, 0.6, 0.6]}]})");
  RobotSimMover m(w);
  auto g = m.grasp({0, 0.1, 1.5});
  run(m, g);
  CHECK(m.poll(g).status == CommandStatus::kFailed);
  CHECK_THAT(m.poll(g).message, Catch::Contains("toy is out of reach"));
  auto s = m.grasp({-1, 0.3, 0});
  run(m, s);
  CHECK(m.poll(s).message == "the sofa cannot be picked up");
  auto mv = m.move_relative(0.9, 0, 0);
  run(m, mv);
  REQUIRE(m.poll(mv).status == CommandStatus::kSucceeded);
  auto g2 = m.grasp({0, 0.1, 1.5});
  run(m, g2);
  REQUIRE(m.poll(g2).status == CommandStatus::kSucceeded);
  CHECK(m.holding() == "toy");
  auto far = m.move_absolute({3, 3, 0});
  run(m, far);
  REQUIRE(m.poll(far).status == CommandStatus::kSucceeded);
  CHECK(std::hypot(w->object("toy")->at.x() - 3, w->object("toy")->at.z() - 3) < 0.5);
  auto d = m.drop();
  run(m, d);
  CHECK(m.poll(d).status == CommandStatus::kSucceeded);
  CHECK(m.holding().empty());
  CHECK(w->object("toy")->at.y() == 0);
}

TEST_CASE("robot_sim_mover: look_at points the camera, stop cancels, observe reports self and humans") {
  auto w = world_from(R"({"humans": [{"name": "ann", "at": [0, 0, -3], "look_at": [1, 0, 0]}]})");
  RobotSimMover m(w);
  auto l = m.look_at({2, 0.6, 2});
  run(m, l);
  REQUIRE(m.poll(l).status == CommandStatus::kSucceeded);
  CHECK(m.pan() == Approx(M_PI / 4));
  CHECK(m.tilt() == Approx(0).margin(1e-12));
  auto behind = m.look_at({0, 0.6, -3});  // beyond the pan range: the base turns
  run(m, behind);
  CHECK(m.poll(behind).status == CommandStatus::kSucceeded);
  CHECK(std::abs(wrap_angle(m.base_state().yaw + m.pan() - M_PI)) < 1e-6);

  auto mv = m.move_relative(5, 0, 0);
  m.advance();
  m.stop();
  CHECK(m.poll(mv).status == CommandStatus::kCancelled);
  const Pose2 before = m.base_state();
  m.advance();
  CHECK(m.base_state().x == before.x);

  Agent agent;
  auto mover = std::make_shared<RobotSimMover>(w);
  agent.set_mover(mover);
  const Observation obs = mover->observe(agent.context());
  REQUIRE(obs.self);
  REQUIRE(obs.entities.size() == 1);
  CHECK(obs.entities[0].name == "ann");
  CHECK(obs.entities[0].look_target->isApprox(Eigen::Vector3d(1, 0, 0)));
  CHECK_FALSE(obs.rgbd);  // ground truth: no images unless asked
  CHECK(obs.extra["perception"] == "ground_truth");
}

TEST_CASE("robot_sim_mover: camera mode renders frames and explore maps unseen space") {
  auto w = world_from(R"({"bounds": [[-3, -3], [3, 3]], "perception": "camera",
                        "obstacles": [{"from": [1, -1], "to": [1.5, 1], "height": 0.5}]})");
  RobotSimMover::Config c;
  c.map_resolution = 0.1;
  c.image_width = 160;
  c.image_height = 120;
  RobotSimMover m(w, c);
  CHECK(m.map().explored_fraction() < 0.05);
  auto f = m.get_rgb_depth();
  REQUIRE(f);
  CHECK(f->rgb.width == 160);
  CHECK(f->segmentation.height == 120);
  CHECK(RobotSimMover(w).get_rgb_depth()->rgb.width == 640);  // the default size
  auto e = m.explore();
  for (int i = 0; i < 600 && !m.poll(e).done(); ++i) {
    m.advance();
    (void)m.get_rgb_depth();
  }
  CHECK(m.poll(e).status == CommandStatus::kSucceeded);
  CHECK(m.map().explored_fraction() > 0.6);
  CHECK(m.map().state_at(1.05, 0) == geometry::CellState::kObstacle);
}

TEST_CASE("robot_sim_mover: in camera mode move_absolute maps the wall it sees and gets round it") {
  auto w = world_from(R"({"bounds": [[-4, -4], [4, 6]], "perception": "camera",
                          "obstacles": [{"from": [-2, 1.5], "to": [2, 1.8], "height": 1.0}]})");
  RobotSimMover::Config c;
  c.image_width = 160;  // small images keep the test quick; the geometry is the same
  c.image_height = 120;
  auto mover = std::make_shared<RobotSimMover>(w, c);
  Agent agent;
  agent.set_mover(mover);
  auto h = mover->move_absolute({0, 4, 0});
  int steps = 0;
  for (; steps < 600 && !mover->poll(h).done(); ++steps) {
    mover->simulation()->step();  // the world steps itself; observe only senses
    const Observation obs = mover->observe(agent.context());
    REQUIRE(obs.rgbd);
    REQUIRE(w->base_free(w->agent().base.x, w->agent().base.z));
  }
  CHECK(mover->poll(h).status == CommandStatus::kSucceeded);
  CHECK(std::hypot(mover->base_state().x, mover->base_state().z - 4) < 0.01);
  CHECK(mover->map().state_at(0, 1.6) == geometry::CellState::kObstacle);
}

TEST_CASE("robot_sim_mover: in the apartment scene the base plans through the doorway") {
  const std::filesystem::path dir = std::filesystem::path(DROIDLET_SOURCE_DIR) / "tests" / "data";
  auto w = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(
      nlohmann::json::parse(R"({"bounds": [[-4, -3], [4, 3]], "scene": "apartment.obj",
                                "agent": {"at": [2, 0, -0.5]}})"),
      "world", dir, true));
  RobotSimMover m(w);
  // The inner wall at x = 0 is a known obstacle; the doorway (z in [0.5, 1.5]) is free.
  CHECK_FALSE(m.planning_map().traversable(0, -1));
  CHECK_FALSE(m.planning_map().traversable(2, -1.2));  // the table
  CHECK(m.planning_map().traversable(0, 1));
  auto h = m.move_absolute({-2, 1.0, std::nan("")});
  bool crossed_at_door = false;
  for (int i = 0; i < 400 && !m.poll(h).done(); ++i) {
    const double x_before = m.base_state().x;
    m.advance();
    w->step();
    if (x_before > 0 && m.base_state().x <= 0) crossed_at_door = m.base_state().z > 0.5 && m.base_state().z < 1.5;
  }
  INFO(m.poll(h).message);
  REQUIRE(m.poll(h).status == CommandStatus::kSucceeded);
  CHECK(crossed_at_door);
  CHECK(std::hypot(m.base_state().x + 2, m.base_state().z - 1) < 0.01);
  // "Go to the sofa" (a goal inside it, as near as possible) ends next to it.
  auto sofa = m.move_near({-2.5, -2.2, 0});
  for (int i = 0; i < 400 && !m.poll(sofa).done(); ++i) {
    m.advance();
    w->step();
  }
  INFO(m.poll(sofa).message);
  CHECK(m.poll(sofa).status == CommandStatus::kSucceeded);
  CHECK(std::hypot(m.base_state().x + 2.5, m.base_state().z + 2.2) < 1.5);
}

TEST_CASE("robot_sim_mover: move_absolute into a wall stops in front of it and fails saying why") {
  const std::filesystem::path dir = std::filesystem::path(DROIDLET_SOURCE_DIR) / "tests" / "data";
  auto w = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(
      nlohmann::json::parse(R"({"bounds": [[-4, -3], [4, 3]], "scene": "apartment.obj",
                                "agent": {"at": [2, 0, 0.8]}})"),
      "world", dir, true));
  RobotSimMover m(w);
  // 2 m ahead is z = 2.8, inside the north wall's footprint margin (the wall starts at 2.9).
  auto h = m.move_absolute({2, 2.8, std::nan("")});
  const int steps = run(m, h, 100);
  REQUIRE(steps > 0);
  CHECK(m.poll(h).status == CommandStatus::kFailed);
  CHECK_THAT(m.poll(h).message, Catch::StartsWith("stopped 0.1") && Catch::Contains("short of (2.00, 2.80)") &&
                                    Catch::Contains("a wall of the scene is in the way"));
  CHECK(m.base_state().x == Approx(2).margin(0.05));
  CHECK(m.base_state().z > 2.6);
  CHECK(m.base_state().z <= 2.7 + 1e-9);
  // Inside the inner wall (x = 0): nothing free within the radius and a cell, so it fails at
  // once instead of driving through the doorway to the nearest free cell on the far side.
  const auto before = m.base_state();
  auto deep = m.move_absolute({0, 2, std::nan("")});
  CHECK(m.poll(deep).status == CommandStatus::kFailed);
  CHECK_THAT(m.poll(deep).message, Catch::StartsWith("cannot get there: (0.00, 2.00) is blocked by an obstacle"));
  run(m, deep, 5);
  CHECK(m.base_state().x == before.x);
  CHECK(m.base_state().z == before.z);
}

TEST_CASE("robot_sim_mover: command options slow a move down or give up after a time") {
  auto w = world_from(R"({"agent": {"at": [0, 0, 0], "yaw": 0}})");
  RobotSimMover fast(w);
  const int full = run(fast, fast.move_absolute({0, 3, 0}));
  auto w2 = world_from(R"({"agent": {"at": [0, 0, 0], "yaw": 0}})");
  RobotSimMover slow(w2);
  lowlevel::CommandOptions half;
  half.speed = 0.5;
  auto h = slow.move_absolute({0, 3, 0}, half);
  const int steps = run(slow, h);
  REQUIRE(slow.poll(h).status == CommandStatus::kSucceeded);
  CHECK(steps >= 2 * full - 2);  // half the top speed: about twice the steps
  CHECK(std::hypot(slow.base_state().x, slow.base_state().z - 3) < 0.01);
  // A timeout is agent time: the simulation stepped by the agent, which observes the clock.
  auto w3 = world_from(R"({"agent": {"at": [0, 0, 0], "yaw": 0}})");
  auto body = std::make_shared<RobotSimMover>(w3);
  Agent agent;  // dt 0.1
  agent.set_mover(body);
  agent.add_world_step("world", [s = body->simulation()] { s->step(); });
  lowlevel::CommandOptions brief;
  brief.timeout = 0.5;
  lowlevel::BaseFacet& base = *body;  // the facet as tasks see it
  auto t = base.move_absolute({0, 8, 0}, brief);
  agent.run(20);
  CHECK(body->poll(t).status == CommandStatus::kFailed);
  CHECK(body->poll(t).message == "timed out after 0.5 s");
  CHECK(body->base_state().z < 8);
  lowlevel::CommandOptions bad;
  bad.speed = 0;
  CHECK(body->poll(body->move_absolute({0, 1, 0}, bad)).status == CommandStatus::kFailed);
  // A body that ignores options (the facet's default) just moves.
  testing::FakeMover fake;
  CHECK(fake.poll(static_cast<lowlevel::BaseFacet&>(fake).move_absolute({1, 1, 0}, brief)).status == CommandStatus::kSucceeded);
}
