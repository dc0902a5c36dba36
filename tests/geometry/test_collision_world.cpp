#include <catch2/catch.hpp>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/collision_world.hpp"

using namespace droidlet::geometry;

TEST_CASE("collision_world: a disc touches a box only when it overlaps it") {
  CollisionWorld w;
  w.set_box(7, {{1, 0, -1}, {2, 1, 1}});
  CHECK_FALSE(w.disc_collision(0, 0, 0.2));
  CHECK_FALSE(w.disc_collision(0.75, 0, 0.2));   // 5 cm gap
  CHECK(w.disc_collision(0.85, 0, 0.2) == 7);    // 5 cm overlap
  CHECK(w.disc_collision(1.5, 0, 0.2) == 7);     // inside
  CHECK_FALSE(w.disc_collision(1.5, 1.25, 0.2)); // past the end in z
}

TEST_CASE("collision_world: disabled and removed bodies do not block, low floor slabs never do") {
  CollisionWorld w;
  w.set_box(1, {{-0.5, 0, -0.5}, {0.5, 0.5, 0.5}});
  w.set_box(2, {{-5, -0.1, -5}, {5, 0.0, 5}});  // a floor slab under everything
  CHECK(w.disc_collision(0, 0, 0.2) == 1);
  w.set_enabled(1, false);
  CHECK_FALSE(w.disc_collision(0, 0, 0.2));
  w.set_enabled(1, true);
  w.remove(1);
  CHECK_FALSE(w.disc_collision(0, 0, 0.2));
  CHECK(w.size() == 1);
  CHECK_THROWS_WITH(w.set_box(3, {{0, 0, 0}, {0, 1, 1}}), Catch::Contains("empty box"));
}

TEST_CASE("collision_world: mesh triangles block the disc") {
  TriangleMesh wall;  // a vertical wall in the plane x = 1, z in [-2, 2], 2 m high
  wall.vertices = {{1, 0, -2}, {1, 0, 2}, {1, 2, 2}, {1, 2, -2}};
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  wall.colours = {{1, 1, 1}, {1, 1, 1}};
  wall.parts = {0, 0};
  wall.part_names = {"wall"};
  CollisionWorld w;
  w.set_mesh(-1, wall);
  CHECK(w.disc_collision(0.9, 0, 0.2) == -1);
  CHECK_FALSE(w.disc_collision(0.7, 0, 0.2));
  CHECK_FALSE(w.disc_collision(0.9, 2.5, 0.2));
}
