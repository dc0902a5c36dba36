#include <catch2/catch.hpp>

#include "droidlet/geometry/voxel_path.hpp"
#include "droidlet/sim/voxel_world.hpp"

using namespace droidlet;
using namespace droidlet::geometry;
using V = Eigen::Vector3i;

namespace {
// Every step is to one of the 26 neighbours and through free cells.
void check_legal(const sim::VoxelWorld& w, const VoxelPath& p) {
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    REQUIRE_FALSE(w.solid(p.cells[i]));
    if (i > 0) REQUIRE((p.cells[i] - p.cells[i - 1]).cwiseAbs().maxCoeff() == 1);
  }
}
}  // namespace

TEST_CASE("a straight path in the open is the direct line", "[geometry][path]") {
  sim::VoxelWorld w;
  auto p = find_voxel_path(w, {0, 63, 0}, {5, 63, 0});
  REQUIRE(p.ok());
  REQUIRE(p->cells.front() == V(0, 63, 0));
  REQUIRE(p->cells.back() == V(5, 63, 0));
  REQUIRE(p->cells.size() == 6);
  REQUIRE(p->cost == Approx(5));
  auto diag = find_voxel_path(w, {0, 63, 0}, {3, 66, 3});
  REQUIRE(diag->cells.size() == 4);
  REQUIRE(diag->cost == Approx(3 * std::sqrt(3.0)));
  check_legal(w, *diag);
}

TEST_CASE("the path goes around a wall, never through it", "[geometry][path]") {
  sim::VoxelWorld w;
  // A wall across x = 3 from z = -5 to 5, y 63..66.
  for (int z = -5; z <= 5; ++z)
    for (int y = 63; y <= 66; ++y) w.set_block({3, y, z}, "stone");
  auto p = find_voxel_path(w, {0, 63, 0}, {6, 63, 0});
  REQUIRE(p.ok());
  check_legal(w, *p);
  REQUIRE(p->cells.back() == V(6, 63, 0));
  REQUIRE(p->cost > 6);
}

TEST_CASE("an enclosed goal is unreachable, bounds are respected", "[geometry][path]") {
  sim::VoxelWorld w;
  const V goal(8, 63, 8);
  for (int x = 7; x <= 9; ++x)
    for (int y = 62; y <= 64; ++y)
      for (int z = 7; z <= 9; ++z)
        if (V(x, y, z) != goal) w.set_block({x, y, z}, "stone");
  auto p = find_voxel_path(w, {0, 63, 0}, goal);
  REQUIRE_FALSE(p.ok());
  REQUIRE(p.error().code == ErrorCode::kNotFound);
  REQUIRE_THAT(p.error().message, Catch::Contains("cannot be reached"));
  auto blocked = find_voxel_path(w, {0, 63, 0}, {8, 62, 8});
  REQUIRE_THAT(blocked.error().message, Catch::Contains("holds stone"));
  REQUIRE(find_voxel_path(w, {0, 63, 0}, {0, 200, 0}).error().code == ErrorCode::kInvalidArgument);
  VoxelPathOptions few;
  few.max_expansions = 10;
  REQUIRE(find_voxel_path(w, {0, 63, 0}, goal, few).error().code == ErrorCode::kTimeout);
}

TEST_CASE("a goal tolerance ends the path next to a block", "[geometry][path]") {
  sim::VoxelWorld w;
  w.set_block({6, 63, 0}, "gold");
  VoxelPathOptions o;
  o.goal_tolerance = 1.5;
  auto p = find_voxel_path(w, {0, 63, 0}, {6, 63, 0}, o);
  REQUIRE(p.ok());
  REQUIRE((p->cells.back() - V(6, 63, 0)).cast<double>().norm() <= 1.5);
  auto any = find_voxel_path_to(w, {0, 63, 0}, [](const V& c) { return c.x() == -4; }, {-4, 63, 0});
  REQUIRE(any->cells.back().x() == -4);
  REQUIRE(any->cells.size() == 5);
}
