#include <catch2/catch.hpp>

#include "droidlet/perception/gestures.hpp"
#include "droidlet/perception/pose.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
using Keypoints = Eigen::Matrix<float, 17, 3>;

// A person standing upright facing the camera, 100 px shoulders, arms hanging (pixels, y down).
// The person's left side is on the image's right.
Keypoints standing() {
  Keypoints k = Keypoints::Zero();
  auto set = [&](int i, float x, float y) { k.row(i) << x, y, 0.9f; };
  set(kNose, 300, 100);
  set(kLeftShoulder, 350, 160), set(kRightShoulder, 250, 160);
  set(kLeftElbow, 360, 240), set(kRightElbow, 240, 240);
  set(kLeftWrist, 365, 315), set(kRightWrist, 235, 315);
  set(kLeftHip, 335, 310), set(kRightHip, 265, 310);
  set(kLeftKnee, 335, 420), set(kRightKnee, 265, 420);
  set(kLeftAnkle, 335, 520), set(kRightAnkle, 265, 520);
  return k;
}
}  // namespace

TEST_CASE("arms hanging: no wave, no point") {
  const auto g = read_gestures(standing());
  CHECK_FALSE(g.waving);
  CHECK_FALSE(g.pointing);
}

TEST_CASE("a hand above its shoulder is waving, with the arm named, both hands are 'both'") {
  auto k = standing();
  k.row(kRightElbow) << 220, 130, 0.9f;
  k.row(kRightWrist) << 215, 60, 0.9f;
  auto g = read_gestures(k);
  CHECK(g.waving);
  CHECK(g.waving_arm == "right");
  CHECK_FALSE(g.pointing);  // a raised arm is a wave, not a point
  k.row(kLeftElbow) << 380, 130, 0.9f;
  k.row(kLeftWrist) << 385, 60, 0.9f;
  g = read_gestures(k);
  CHECK(g.waving_arm == "both");
  SECTION("a wrist just at shoulder height is not a wave") {
    auto h = standing();
    h.row(kRightWrist) << 150, 158, 0.9f;
    CHECK_FALSE(read_gestures(h).waving);
  }
}

TEST_CASE("a straight arm held out sideways is pointing, towards its side of the image") {
  auto k = standing();
  k.row(kLeftElbow) << 430, 165, 0.9f;
  k.row(kLeftWrist) << 510, 170, 0.9f;
  const auto g = read_gestures(k);
  REQUIRE(g.pointing);
  CHECK(g.pointing->arm == "left");
  CHECK(g.pointing->image_direction.x() > 0.95);  // the person's left is the image's right
  CHECK_FALSE(g.waving);
  SECTION("a bent arm (hand on the hip) does not point") {
    auto b = standing();
    b.row(kLeftElbow) << 420, 240, 0.9f;
    b.row(kLeftWrist) << 340, 300, 0.9f;
    CHECK_FALSE(read_gestures(b).pointing);
  }
  SECTION("an arm pointing down along the body does not point") {
    CHECK_FALSE(read_gestures(standing()).pointing);
  }
}

TEST_CASE("unseen joints give no gesture, never a guess") {
  auto k = standing();
  k(kRightWrist, 2) = 0.05f;
  k(kRightWrist, 0) = 215, k(kRightWrist, 1) = 60;  // raised, but not seen
  CHECK_FALSE(read_gestures(k).waving);
  auto no_shoulders = standing();
  no_shoulders(kLeftShoulder, 2) = no_shoulders(kRightShoulder, 2) = 0.0f;
  no_shoulders.row(kLeftWrist) << 385, 60, 0.9f;
  CHECK_FALSE(read_gestures(no_shoulders).waving);
}

TEST_CASE("a pointing ray is lifted with depth and the camera pose") {
  auto k = standing();
  k.row(kLeftElbow) << 430, 165, 0.9f;
  k.row(kLeftWrist) << 510, 170, 0.9f;
  const auto g = read_gestures(k);
  REQUIRE(g.pointing);
  RgbdFrame f;
  f.intrinsics = {500, 500, 320, 240, 640, 480};
  f.depth = Image::make(640, 480, 1, PixelType::kF32);
  auto* d = reinterpret_cast<float*>(f.depth.data->data());
  std::fill(d, d + 640 * 480, 2.0f);  // a flat person 2 m ahead
  const auto ray = pointing_ray(k, *g.pointing, f);
  REQUIRE(ray);
  // The camera looks along +z with x to the image's right: the arm points along +x.
  CHECK(ray->direction.x() > 0.95);
  CHECK(ray->from.z() == Approx(2.0).margin(0.01));
  RgbdFrame no_depth;
  CHECK_FALSE(pointing_ray(k, *g.pointing, no_depth));
}

// Real pixels: MoveNet on darknet's person photo (arms down; her left wrist is scored below 0.3,
// so it counts as unseen) shows no gesture; the same real keypoints with her right arm moved
// above the shoulder, or held out straight, do. The launcher provides no photo of a raised arm,
// so the positive cases are real keypoints edited, not real pixels.
TEST_CASE("gestures on MoveNet's keypoints of darknet's person photo") {
  REQUIRE_PHOTO(path, "person.jpg");
  REQUIRE_MODEL("movenet_lightning");
  MoveNetPose pose(test_support::no_args(), MoveNetPose::Config{});
  auto r = pose.estimate(perception::detail::read_image(path));
  REQUIRE(r.ok());
  auto k = r.value().keypoints;
  for (int i : {kLeftShoulder, kRightShoulder}) {  // the torso the gestures are read against
    INFO("keypoint " << i << " score " << k(i, 2));
    REQUIRE(k(i, 2) >= 0.3f);
  }
  const auto g = read_gestures(k);
  CHECK_FALSE(g.waving);
  CHECK_FALSE(g.pointing);
  auto xy = [](const Keypoints& m, int i) { return Eigen::Vector2f(m(i, 0), m(i, 1)); };
  // A moved joint is given a confident score (MoveNet's right elbow here scores just under 0.3).
  auto set_xy = [](Keypoints& m, int i, const Eigen::Vector2f& v) {
    m(i, 0) = v.x(), m(i, 1) = v.y(), m(i, 2) = 0.9f;
  };
  // Her right wrist lifted to a forearm's length above her right shoulder.
  const Eigen::Vector2f rs = xy(k, kRightShoulder);
  const float forearm = (xy(k, kRightWrist) - xy(k, kRightElbow)).norm();
  auto raised = k;
  set_xy(raised, kRightElbow, rs + Eigen::Vector2f(-0.3f * forearm, -0.8f * forearm));
  set_xy(raised, kRightWrist, rs + Eigen::Vector2f(-0.4f * forearm, -1.8f * forearm));
  CHECK(read_gestures(raised).waving);
  CHECK(read_gestures(raised).waving_arm == "right");
  // Her right arm straight out to her right (the image's left), at shoulder height.
  const float arm = (xy(k, kRightWrist) - rs).norm();
  auto out = k;
  set_xy(out, kRightElbow, rs + Eigen::Vector2f(-0.5f * arm, 0.05f * arm));
  set_xy(out, kRightWrist, rs + Eigen::Vector2f(-arm, 0.1f * arm));
  const auto p = read_gestures(out);
  REQUIRE(p.pointing);
  CHECK(p.pointing->arm == "right");
  CHECK(p.pointing->image_direction.x() < -0.9);
}
