#pragma once
// Synthetic RGB-D frames of the perception tests: a y-up camera, textured noise, a laser dot.
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>

#include "droidlet/perception/perception.hpp"
#include "perception/cv_util.hpp"

namespace test_support {
using namespace droidlet;
using namespace droidlet::perception;

// World y up: a camera whose image y (down) maps to world -y and looks along world -z.
inline Eigen::Isometry3d y_up_pose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.5, 1.2, 0);
  return p;
}

inline RgbdFrame blank_frame(int w, int h, std::uint32_t seed) {
  RgbdFrame f;
  f.rgb = Image::make(w, h, 3, PixelType::kU8);
  cv::Mat m = perception::detail::as_mat(f.rgb, "test");
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, cv::Scalar(60, 60, 60), cv::Scalar(140, 140, 140));
  cv::GaussianBlur(m, m, {5, 5}, 0);
  f.depth = Image::make(w, h, 1, PixelType::kF32);
  perception::detail::as_mat(f.depth, "test").setTo(2.0f);
  f.intrinsics = {500, 500, w / 2.0, h / 2.0, w, h};
  f.world_from_camera = y_up_pose();
  return f;
}

// A laser dot: white core, red halo fading out, centred at sub-pixel (u, v).
inline void draw_dot(RgbdFrame& f, double u, double v) {
  cv::Mat m = perception::detail::as_mat(f.rgb, "test");
  for (int y = static_cast<int>(v) - 8; y <= v + 8; ++y)
    for (int x = static_cast<int>(u) - 8; x <= u + 8; ++x) {
      if (x < 0 || y < 0 || x >= m.cols || y >= m.rows) continue;
      double d = std::hypot(x - u, y - v);
      cv::Vec3b& p = m.at<cv::Vec3b>(y, x);
      if (d < 1.8) p = {255, 255, 255};
      else if (d < 3.5) p = {255, 70, 70};
      else if (d < 5) {
        double a = (5 - d) / 1.5;
        p = cv::Vec3b(cv::saturate_cast<uchar>(a * 255 + (1 - a) * p[0]), cv::saturate_cast<uchar>(a * 70 + (1 - a) * p[1]),
                      cv::saturate_cast<uchar>(a * 70 + (1 - a) * p[2]));
      }
    }
}

}  // namespace test_support
