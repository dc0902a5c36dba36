#include <catch2/catch.hpp>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/instances.hpp"
#include "droidlet/sim/renderer.hpp"

using namespace droidlet;

TEST_CASE("instances: a rendered object is found where it stands, with its colour and visible extent") {
  sim::RobotWorld w;
  sim::RobotObject cube;
  cube.name = "cube";
  cube.at = {0.5, 0, 2.5};
  cube.size = {0.4, 0.3, 0.4};
  cube.colour = "blue";
  const auto id = w.add_object(cube);
  sim::Renderer r;
  const auto frame = r.render(w);
  const auto seen = geometry::seen_instances(frame);
  REQUIRE(seen.size() == 1);
  const auto& s = seen[0];
  CHECK(s.id == id);
  CHECK(s.pixels > 1000);
  // Seen from the front: the near face at z = 2.3 and the top face; x and y extents are exact.
  CHECK(s.min.x() == Approx(0.3).margin(0.01));
  CHECK(s.max.x() == Approx(0.7).margin(0.01));
  CHECK(s.min.y() == Approx(0.0).margin(0.01));
  CHECK(s.max.y() == Approx(0.3).margin(0.01));
  CHECK(s.min.z() == Approx(2.3).margin(0.01));
  CHECK(s.bottom_centre().x() == Approx(0.5).margin(0.01));
  CHECK(s.mean_rgb.z() > 2 * s.mean_rgb.x());  // blue
  RgbdFrame no_seg = frame;
  no_seg.segmentation = Image();
  CHECK_THROWS_WITH(geometry::seen_instances(no_seg), Catch::Contains("needs depth and segmentation"));
}
