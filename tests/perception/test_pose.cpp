#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "droidlet/perception/pose.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

TEST_CASE("MoveNet keypoints fall inside the person's box on darknet's person photo") {
  REQUIRE_PHOTO(path, "person.jpg");
  REQUIRE_MODEL("movenet_lightning");
  MoveNetPose pose(test_support::no_args(), MoveNetPose::Config{});
  auto r = pose.estimate(perception::detail::read_image(path));
  REQUIRE(r.ok());
  const auto& k = r.value().keypoints;
  // The person's box, drawn by hand on the 640x424 photo (with a margin of a few pixels).
  Box2 person{180, 90, 285, 385};
  int inside = 0, confident = 0;
  for (int i = 0; i < 17; ++i) {
    if (k(i, 2) < 0.2) continue;
    ++confident;
    INFO("keypoint " << i << " at " << k(i, 0) << "," << k(i, 1));
    bool in = k(i, 0) >= person.x0 && k(i, 0) <= person.x1 && k(i, 1) >= person.y0 && k(i, 1) <= person.y1;
    CHECK(in);
    inside += in;
  }
  CHECK(confident >= 12);
  CHECK(inside == confident);
}
