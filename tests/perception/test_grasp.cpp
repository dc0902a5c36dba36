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

TEST_CASE("grasp prediction removes the table, finds the bar and closes across it") {
  // Camera 0.8 m above a table looking straight down; a 0.20 x 0.05 m bar, 0.1 m tall, at 30 degrees.
  const int w = 640, h = 480;
  RgbdFrame f;
  f.intrinsics = {550, 550, 320, 240, w, h};
  f.depth = Image::make(w, h, 1, PixelType::kF32);
  const double th = M_PI / 6, bx = 0.05, by = -0.03;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double z = 0.8;
      double X = (x - 320) * 0.7 / 550, Y = (y - 240) * 0.7 / 550;  // at the bar's top
      double a = (X - bx) * std::cos(th) + (Y - by) * std::sin(th), b = -(X - bx) * std::sin(th) + (Y - by) * std::cos(th);
      if (std::abs(a) < 0.10 && std::abs(b) < 0.025) z = 0.7;
      f.depth.at<float>(x, y) = static_cast<float>(z);
    }
  auto g = predict_grasp(f);
  REQUIRE(g.ok());
  const Grasp& v = g.value();
  CHECK(v.camera_point.x() == Approx(bx).margin(0.01));
  CHECK(v.camera_point.y() == Approx(by).margin(0.01));
  CHECK(v.camera_point.z() == Approx(0.7).margin(0.001));
  CHECK(v.height == Approx(0.1).margin(0.01));
  CHECK(v.width == Approx(0.05).margin(0.01));
  double expect = th + M_PI / 2;  // across the long axis
  double diff = std::abs(std::remainder(v.angle - expect, M_PI));
  CHECK(diff < 0.05);
  RgbdFrame flat = f;
  flat.depth = Image::make(w, h, 1, PixelType::kF32);
  perception::detail::as_mat(flat.depth, "t").setTo(0.8f);
  CHECK(predict_grasp(flat).error().code == ErrorCode::kNotFound);
}
