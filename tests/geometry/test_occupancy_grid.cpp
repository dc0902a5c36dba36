#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/geometry/camera.hpp"
#include "droidlet/geometry/occupancy_grid.hpp"

using namespace droidlet::geometry;

namespace {
OccupancyGrid free_grid() {
  OccupancyGridConfig c;
  c.min = {-5, -5};
  c.max = {5, 5};
  OccupancyGrid g(c);
  g.mark_rect({-5, -5}, {5, 5}, CellState::kFree);
  return g;
}
double path_length(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& path) {
  double len = 0;
  Eigen::Vector2d last = start;
  for (const auto& p : path) {
    len += (p - last).norm();
    last = p;
  }
  return len;
}
}  // namespace

TEST_CASE("occupancy_grid: A* goes around a wall and keeps the robot radius from it") {
  OccupancyGrid g = free_grid();
  g.mark_rect({1.0, -3.0}, {1.2, 3.0}, CellState::kObstacle);  // a wall between start and goal
  auto path = g.plan({0, 0}, {3, 0});
  REQUIRE(path.ok());
  CHECK((path->back() - Eigen::Vector2d(3, 0)).norm() < 1e-9);
  // Longer than the straight 3 m: it had to go round an end of the wall.
  CHECK(path_length({0, 0}, *path) > 6.0);
  // Every segment stays out of the dilated wall.
  Eigen::Vector2d last(0, 0);
  for (const auto& p : *path) {
    for (int k = 0; k <= 50; ++k) {
      const Eigen::Vector2d q = last + (p - last) * (k / 50.0);
      CHECK(g.traversable(q.x(), q.y()));
    }
    last = p;
  }
}

TEST_CASE("occupancy_grid: straight paths are shortcut to one segment") {
  OccupancyGrid g = free_grid();
  auto path = g.plan({-2, -2}, {2, 1});
  REQUIRE(path.ok());
  CHECK(path->size() == 1);
}

TEST_CASE("occupancy_grid: a walled-off goal is out of reach, a blocked goal uses the tolerance") {
  OccupancyGrid g = free_grid();
  g.mark_rect({2, -1}, {4, -0.9}, CellState::kObstacle);
  g.mark_rect({2, 0.9}, {4, 1}, CellState::kObstacle);
  g.mark_rect({2, -1}, {2.1, 1}, CellState::kObstacle);
  g.mark_rect({3.9, -1}, {4, 1}, CellState::kObstacle);
  auto r = g.plan({0, 0}, {3, 0});
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == droidlet::ErrorCode::kOutOfReach);
  CHECK_THAT(r.error().message, Catch::Contains("walled off"));
  g.mark_rect({-1.2, -0.5}, {-0.8, 0.5}, CellState::kObstacle);  // goal inside a box
  auto blocked = g.plan({-3, 0}, {-1, 0});
  CHECK_FALSE(blocked.ok());
  auto near = g.plan({-3, 0}, {-1, 0}, 0.8);
  REQUIRE(near.ok());
  CHECK((near->back() - Eigen::Vector2d(-1, 0)).norm() <= 0.8);
}

TEST_CASE("occupancy_grid: depth integration marks obstacles in the 5-70 cm band only") {
  OccupancyGridConfig c;
  c.min = {-5, -5};
  c.max = {5, 5};
  c.pixel_stride = 1;
  OccupancyGrid g(c);
  g.add_point({1, 0.01, 1});  // floor
  g.add_point({2, 0.3, 2});   // obstacle
  g.add_point({3, 1.5, 3});   // above the band: the base passes under
  CHECK(g.state_at(1, 1) == CellState::kFree);
  CHECK(g.state_at(2, 2) == CellState::kObstacle);
  CHECK(g.state_at(3, 3) != CellState::kObstacle);
  CHECK(g.state_at(-4, -4) == CellState::kUnknown);
  CHECK(g.state_at(9, 9) == CellState::kObstacle);  // outside

  // A synthetic depth image of a floor seen by the robot camera tilted down.
  const CameraModel cam = CameraModel::for_robot({0, 0, 0}, 0, -0.6);
  droidlet::RgbdFrame f;
  f.intrinsics = cam.intrinsics();
  f.world_from_camera = cam.world_from_camera();
  f.depth = droidlet::Image::make(f.intrinsics.width, f.intrinsics.height, 1, droidlet::PixelType::kF32);
  for (int v = 0; v < f.depth.height; ++v)
    for (int u = 0; u < f.depth.width; ++u) {
      const Eigen::Vector3d d = cam.ray_direction(u + 0.5, v + 0.5);
      if (d.y() < 0) f.depth.at<float>(u, v) = static_cast<float>(-0.6 / d.y());
    }
  OccupancyGrid g2(c);
  CHECK(g2.integrate(f) > 1000);
  CHECK(g2.state_at(0, 1.0) == CellState::kFree);
  CHECK(g2.state_at(0, -1.0) == CellState::kUnknown);  // behind the camera
}

TEST_CASE("occupancy_grid: frontiers lie between free and unknown space") {
  OccupancyGridConfig c;
  c.min = {-5, -5};
  c.max = {5, 5};
  OccupancyGrid g(c);
  g.mark_rect({-1, -1}, {1, 1}, CellState::kFree);
  auto f = g.nearest_frontier({0, 0});
  REQUIRE(f);
  CHECK(std::max(std::abs(f->x()), std::abs(f->y())) > 0.85);
  g.mark_rect({-5, -5}, {5, 5}, CellState::kFree);
  CHECK_FALSE(g.nearest_frontier({0, 0}));
  CHECK(g.explored_fraction() == Approx(1.0));
}

TEST_CASE("occupancy_grid: a goal in a wall ends on the near side within a small tolerance, or fails") {
  // Two rooms as in the habitat apartment: a north wall at z = 2.9 and an inner wall at x = 0
  // with a doorway at z in [0.5, 1.5]. The robot stands in the east room.
  OccupancyGrid g = free_grid();
  g.mark_rect({-5, 2.9}, {5, 3.0}, CellState::kObstacle);
  g.mark_rect({-0.05, -5}, {0.05, 0.5}, CellState::kObstacle);
  g.mark_rect({-0.05, 1.5}, {0.05, 2.9}, CellState::kObstacle);
  const Eigen::Vector2d start(2, 0.8);
  const double tolerance = 0.2 + 0.05;  // the robot radius and a cell
  // 0.1 m inside the dilated wall: the path ends just in front of it, straight ahead.
  auto up = g.plan(start, {2, 2.8}, tolerance);
  REQUIRE(up.ok());
  CHECK(up->size() == 1);
  CHECK((up->back() - Eigen::Vector2d(2, 2.8)).norm() <= tolerance);
  CHECK(up->back().y() <= 2.9 - 0.2);
  CHECK(std::abs(up->back().x() - 2) <= 0.05);
  CHECK(g.traversable(up->back().x(), up->back().y()));
  // In the middle of the inner wall: the nearest free cells lie 0.3 m away on either side, and
  // the one on the far side would be a drive through the doorway. Too far: a failure that says
  // why, rather than a long trip to somewhere else.
  auto in_wall = g.plan(start, {0, 2}, tolerance);
  REQUIRE_FALSE(in_wall.ok());
  CHECK(in_wall.error().code == droidlet::ErrorCode::kOutOfReach);
  CHECK_THAT(in_wall.error().message, Catch::Contains("(0.00, 2.00) is blocked by an obstacle") &&
                                          Catch::Contains("nothing within 0.25 m"));
  // With the generous tolerance of "go next to it", the nearest reachable cell is used.
  auto near = g.plan(start, {0, 2}, 1.0);
  REQUIRE(near.ok());
  CHECK((near->back() - Eigen::Vector2d(0, 2)).norm() <= 0.35);
}
