// Laser dot: bright core with a coloured halo, round, small.
#include "droidlet/perception/laser.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "droidlet/core/config.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::perception {

void LaserPointerDetector::Config::load(ConfigReader& r) {
  r.get("every", every).get("colour", colour).get("min_value", min_value).get("min_saturation", min_saturation);
  r.get("min_radius", min_radius).get("max_radius", max_radius).get("min_circularity", min_circularity).get("who", who);
  if (colour != "red" && colour != "green") throw ConfigError(json_path(r.path(), "colour"), "must be \"red\" or \"green\", got \"" + colour + "\"");
  if (max_radius <= min_radius) throw ConfigError(json_path(r.path(), "max_radius"), "must exceed min_radius");
}

LaserPointerDetector::LaserPointerDetector(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "laser" : args.name, PerceptionModule::Config{config.every}), config_(config) {}

Result<LaserDot> LaserPointerDetector::find(const RgbdFrame& f) const {
  cv::Mat rgb = detail::as_mat(f.rgb, "laser");
  if (f.rgb.channels != 3 || f.rgb.type != PixelType::kU8) throw ParseError("laser: expected an 8-bit RGB image");
  int vmin = static_cast<int>(config_.min_value * 255), smin = static_cast<int>(config_.min_saturation * 255);
  // Cheap pass over the whole frame: bright pixels of the dot's colour (channel minus the other
  // two). The HSV analysis then runs only on small windows around candidate blobs of dot size,
  // which keeps the module at a few milliseconds.
  cv::Mat bright;
  {
    std::vector<cv::Mat> ch;
    cv::split(rgb, ch);
    int main_ch = config_.colour == "red" ? 0 : 1;
    cv::Mat others = main_ch == 0 ? cv::max(ch[1], ch[2]) : cv::max(ch[0], ch[2]);
    cv::Mat excess = ch[main_ch] - others;  // saturating
    bright = (ch[main_ch] >= vmin) & (excess >= 40);
  }
  std::vector<std::vector<cv::Point>> blobs;
  cv::findContours(bright, blobs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  double best_score = -1;
  LaserDot best;
  const cv::Rect frame_rect(0, 0, rgb.cols, rgb.rows);
  for (const auto& blob : blobs) {
    cv::Rect bb = cv::boundingRect(blob);
    if (bb.width > 2 * config_.max_radius + 2 || bb.height > 2 * config_.max_radius + 2) continue;
    cv::Rect win = cv::Rect(bb.x - 6, bb.y - 6, bb.width + 12, bb.height + 12) & frame_rect;
    cv::Mat hsv;
    cv::cvtColor(rgb(win), hsv, cv::COLOR_RGB2HSV);  // hue 0..180
    cv::Mat hue_ok;
    if (config_.colour == "red") {
      cv::Mat a, b;
      cv::inRange(hsv, cv::Scalar(0, smin, vmin), cv::Scalar(12, 255, 255), a);
      cv::inRange(hsv, cv::Scalar(165, smin, vmin), cv::Scalar(180, 255, 255), b);
      hue_ok = a | b;
    } else {
      cv::inRange(hsv, cv::Scalar(40, smin, vmin), cv::Scalar(90, 255, 255), hue_ok);
    }
    if (cv::countNonZero(hue_ok) == 0) continue;  // a white highlight, not a laser
    // The core saturates to white: accept near-white pixels touching the coloured halo.
    cv::Mat white, halo;
    cv::inRange(hsv, cv::Scalar(0, 0, 245), cv::Scalar(180, 80, 255), white);
    cv::dilate(hue_ok, halo, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    cv::Mat mask = hue_ok | (white & halo);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (const auto& c : contours) {
      double area = cv::contourArea(c), perim = cv::arcLength(c, true);
      cv::Point2f centre;
      float radius = 0;
      cv::minEnclosingCircle(c, centre, radius);
      if (radius < config_.min_radius || radius > config_.max_radius) continue;
      double circ = perim > 0 ? 4 * M_PI * area / (perim * perim) : 0;
      if (c.size() >= 5 && circ < config_.min_circularity) continue;
      // Brightness-weighted centroid inside the blob: sub-pixel and robust to the halo's shape.
      cv::Rect r = cv::boundingRect(c) & cv::Rect(0, 0, mask.cols, mask.rows);
      double sw = 0, su = 0, sv = 0;
      for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x) {
          if (!mask.at<std::uint8_t>(y, x)) continue;
          double w = hsv.at<cv::Vec3b>(y, x)[2];
          sw += w, su += w * x, sv += w * y;
        }
      if (sw <= 0) continue;
      double score = circ + sw / (255.0 * std::max(area, 1.0));
      if (score > best_score) {
        best_score = score;
        best.u = win.x + su / sw, best.v = win.y + sv / sw, best.radius = radius;
      }
    }
  }
  if (best_score < 0) return fail(ErrorCode::kNotFound, "no laser dot in the frame");
  if (!f.depth.empty()) {
    Box2 around{best.u - 2, best.v - 2, best.u + 2, best.v + 2};
    if (auto z = detail::median_depth(f.depth, around)) best.world = detail::back_project(f, best.u, best.v, *z);
  }
  return best;
}

PerceptionOutput LaserPointerDetector::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd || ctx.observation.rgbd->rgb.empty()) return out;
  auto dot = find(*ctx.observation.rgbd);
  if (!dot) return out;
  out.extra["laser"] = {{"u", dot.value().u}, {"v", dot.value().v}, {"radius", dot.value().radius}};
  if (dot.value().world) out.attention.push_back({config_.who, *dot.value().world, "laser"});
  return out;
}

}  // namespace droidlet::perception
