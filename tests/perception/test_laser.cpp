#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <future>
#include <random>

#include "droidlet/perception/perception.hpp"
#include "frames.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using namespace test_support;

TEST_CASE("the laser dot is found within 3 px in rendered frames, with distractors") {
  LaserPointerDetector det(test_support::no_args(), LaserPointerDetector::Config{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(40, 600), uy(40, 440);
  int found = 0;
  for (int i = 0; i < 12; ++i) {
    RgbdFrame f = blank_frame(640, 480, 100 + i);
    cv::Mat m = perception::detail::as_mat(f.rgb, "test");
    cv::rectangle(m, {20, 20, 120, 80}, cv::Scalar(230, 30, 30), cv::FILLED);       // a red box
    cv::circle(m, {560, 400}, 30, cv::Scalar(255, 255, 255), cv::FILLED);           // a lamp
    double u = ux(rng), v = uy(rng);
    if (std::hypot(u - 560, v - 400) < 45 || (u < 150 && v < 110)) u = 320, v = 240;
    draw_dot(f, u, v);
    auto dot = det.find(f);
    INFO("frame " << i << " dot at " << u << "," << v);
    REQUIRE(dot.ok());
    CHECK(std::hypot(dot.value().u - u, dot.value().v - v) <= 3.0);
    REQUIRE(dot.value().world);
    Eigen::Vector3d expect = perception::detail::back_project(f, u, v, 2.0);
    CHECK((*dot.value().world - expect).norm() < 0.02);
    ++found;
  }
  CHECK(found == 12);
  RgbdFrame empty = blank_frame(640, 480, 5);
  CHECK(det.find(empty).error().code == ErrorCode::kNotFound);
}

TEST_CASE("the laser module credits the attention to the configured person") {
  auto c = load_config<LaserPointerDetector::Config>(nlohmann::json{{"who", "alice"}}, "laser");
  LaserPointerDetector det(test_support::no_args(), c);
  Observation obs;
  obs.frame_id = 4;
  obs.rgbd = blank_frame(320, 240, 1);
  draw_dot(*obs.rgbd, 100.3, 80.6);
  auto out = det.perceive({obs});
  REQUIRE(out.ok());
  REQUIRE(out.value().attention.size() == 1);
  CHECK(out.value().attention[0].who == "alice");
  CHECK(out.value().attention[0].how == "laser");
  CHECK_THROWS_WITH(load_config<LaserPointerDetector::Config>(nlohmann::json{{"colour", "blue"}}, "p"), Catch::Contains("p.colour"));
}
