// Grasp prediction: RANSAC support plane, height mask, thickest point, PCA axis.
#include "droidlet/perception/grasp.hpp"

#include <opencv2/imgproc.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "droidlet/core/config.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::perception {

void GraspConfig::load(ConfigReader& r) {
  r.get("plane_tolerance", plane_tolerance).get("min_height", min_height).get("ransac_iterations", ransac_iterations);
  r.get("sample_step", sample_step).get("min_object_pixels", min_object_pixels).get("seed", seed);
  if (plane_tolerance <= 0) throw ConfigError(json_path(r.path(), "plane_tolerance"), "must be positive");
  if (sample_step < 1) throw ConfigError(json_path(r.path(), "sample_step"), "must be at least 1");
  if (ransac_iterations < 1) throw ConfigError(json_path(r.path(), "ransac_iterations"), "must be at least 1");
}

Result<Grasp> predict_grasp(const RgbdFrame& f, const GraspConfig& c) {
  const Image& depth = f.depth;
  if (depth.empty()) return fail(ErrorCode::kInvalidArgument, "grasp: the frame has no depth");
  if (depth.type != PixelType::kF32 || depth.channels != 1) throw ParseError("grasp: depth must be F32 x 1");
  const auto& k = f.intrinsics;
  if (k.fx <= 0 || k.fy <= 0) throw ParseError("grasp: intrinsics fx, fy must be positive");
  auto cam = [&](int x, int y, float z) { return Eigen::Vector3d((x - k.cx) * z / k.fx, (y - k.cy) * z / k.fy, z); };
  std::vector<Eigen::Vector3d> pts;
  for (int y = 0; y < depth.height; y += c.sample_step)
    for (int x = 0; x < depth.width; x += c.sample_step)
      if (float z = depth.at<float>(x, y); z > 0) pts.push_back(cam(x, y, z));
  if (pts.size() < 3) return fail(ErrorCode::kNotFound, "grasp: too few depth readings");
  std::mt19937_64 rng(c.seed);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0;
  std::size_t best_in = 0;
  for (int it = 0; it < c.ransac_iterations; ++it) {
    const auto &a = pts[pick(rng)], &b = pts[pick(rng)], &d = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(d - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.z() > 0) n = -n;  // normal towards the camera
    double off = -n.dot(a);
    std::size_t in = 0;
    for (const auto& p : pts) in += std::abs(n.dot(p) + off) < c.plane_tolerance;
    if (in > best_in) best_in = in, best_n = n, best_d = off;
  }
  if (best_in < pts.size() / 5) return fail(ErrorCode::kNotFound, "grasp: no support plane found");
  // Object pixels: standing above the plane (towards the camera).
  cv::Mat mask(depth.height, depth.width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < depth.height; ++y)
    for (int x = 0; x < depth.width; ++x)
      if (float z = depth.at<float>(x, y); z > 0 && best_n.dot(cam(x, y, z)) + best_d > c.min_height) mask.at<std::uint8_t>(y, x) = 255;
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  cv::Mat labels, stats, centroids;
  int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  int best = -1, best_area = 0;
  for (int i = 1; i < n; ++i)
    if (int a = stats.at<int>(i, cv::CC_STAT_AREA); a > best_area) best_area = a, best = i;
  if (best < 0 || best_area < c.min_object_pixels) return fail(ErrorCode::kNotFound, "grasp: no object on the support plane");
  cv::Mat obj = labels == best;
  // PCA of the object's pixels: jaws close across the long axis.
  double mu = 0, mv = 0;
  std::vector<cv::Point> px;
  cv::findNonZero(obj, px);
  for (const auto& p : px) mu += p.x, mv += p.y;
  mu /= px.size(), mv /= px.size();
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& p : px) sxx += (p.x - mu) * (p.x - mu), syy += (p.y - mv) * (p.y - mv), sxy += (p.x - mu) * (p.y - mv);
  // Thick interior points are stable places for the jaws; of those, the one nearest the
  // centroid (a bar's ridge is all equally thick).
  cv::Mat dist;
  cv::distanceTransform(obj, dist, cv::DIST_L2, 5);
  double dmax = 0;
  cv::minMaxLoc(dist, nullptr, &dmax);
  cv::Point at;
  double best_c = 1e18;
  for (const auto& p : px)
    if (dist.at<float>(p.y, p.x) >= 0.9 * dmax)
      if (double c2 = (p.x - mu) * (p.x - mu) + (p.y - mv) * (p.y - mv); c2 < best_c) best_c = c2, at = p;
  double major = 0.5 * std::atan2(2 * sxy, sxx - syy);
  double close = std::fmod(major + M_PI / 2 + 2 * M_PI, M_PI);
  // Width: walk along the closing direction through the grasp point until leaving the mask.
  auto extent = [&](double dir) {
    double t = 0;
    for (; t < 2000; t += 0.5) {
      int x = static_cast<int>(std::lround(at.x + dir * t * std::cos(close))), y = static_cast<int>(std::lround(at.y + dir * t * std::sin(close)));
      if (x < 0 || y < 0 || x >= obj.cols || y >= obj.rows || !obj.at<std::uint8_t>(y, x)) break;
    }
    return t;
  };
  double width_px = extent(1) + extent(-1);
  float z = depth.at<float>(at.x, at.y);
  Grasp g;
  g.u = at.x, g.v = at.y, g.angle = close;
  g.camera_point = cam(at.x, at.y, z);
  g.position = f.world_from_camera * g.camera_point;
  g.width = width_px * z / k.fx;
  g.height = best_n.dot(g.camera_point) + best_d;
  g.object_pixels = best_area;
  return g;
}

void GraspModule::Config::load(ConfigReader& r) {
  r.get("every", every);
  grasp.load(r);
}

GraspModule::GraspModule(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "grasp" : args.name, PerceptionModule::Config{config.every}), config_(config) {}

PerceptionOutput GraspModule::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd) return out;
  auto g = predict_grasp(*ctx.observation.rgbd, config_.grasp);
  if (!g) return out;
  const Grasp& v = g.value();
  out.extra["grasp"] = {{"u", v.u}, {"v", v.v}, {"angle", v.angle}, {"width", v.width},
                        {"position", {v.position.x(), v.position.y(), v.position.z()}}, {"height", v.height}};
  return out;
}

}  // namespace droidlet::perception
