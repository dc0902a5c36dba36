#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/minetest/frame.hpp"

using namespace droidlet::minetest;

TEST_CASE("cells and game nodes map one to one, x mirrored", "[minetest]") {
  const Eigen::Vector3i c(3, 63, -5);
  CHECK(to_game_node(c) == Eigen::Vector3i(-3, 63, -5));
  CHECK(from_game_node(to_game_node(c)) == c);
}

TEST_CASE("yaw keeps its value: our forward, mirrored, is the game's look direction", "[minetest]") {
  for (double yaw : {0.0, 0.7, 1.5707963, -2.2, 3.1}) {
    // ours: forward(yaw) = (sin yaw, 0, cos yaw); the game's: (-sin yaw, 0, cos yaw)
    const Eigen::Vector3d ours(std::sin(yaw), 0, std::cos(yaw));
    const Eigen::Vector3d game(-std::sin(yaw), 0, std::cos(yaw));
    CHECK((from_game_position(game) - Eigen::Vector3d(0, 0.5, 0) - ours).norm() < 1e-12);
  }
}

TEST_CASE("a body standing in a cell has its feet on the node below", "[minetest]") {
  const Eigen::Vector3d feet = game_feet_of({2, 63, 4});
  CHECK(feet == Eigen::Vector3d(-2, 62.5, 4));
  CHECK(from_game_position(feet) == Eigen::Vector3d(2, 63, 4));
}

TEST_CASE("points from the bridge are checked", "[minetest]") {
  CHECK(read_game_point(nlohmann::json::array({1, 2.5, 3}), "p") == Eigen::Vector3d(1, 2.5, 3));
  CHECK_THROWS_WITH(read_game_point(nlohmann::json::array({1, 2}), "observe.agent.pos"), Catch::Contains("observe.agent.pos"));
}
