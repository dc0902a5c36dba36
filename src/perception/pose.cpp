// MoveNet Lightning decoding: centre peak, regressed keypoints, re-picked on the heat maps.
#include "droidlet/perception/pose.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/zoo.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::perception {

void MoveNetPose::Config::load(ConfigReader& r) {
  r.get("every", every).get("model", model).get("model_path", model_path).get("min_person_score", min_person_score);
  if (min_person_score < 0 || min_person_score >= 1) throw ConfigError(json_path(r.path(), "min_person_score"), "must be in [0, 1)");
}

struct MoveNetPose::Impl {
  Config config;
  cv::dnn::Net net;
  std::vector<std::string> outputs;
};

MoveNetPose::MoveNetPose(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "pose" : args.name, PerceptionModule::Config{config.every}),
      impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  std::string path = config.model_path.empty() ? ModelZoo::standard().path(config.model).string() : config.model_path;
  impl_->net = detail::read_net(path);
  impl_->outputs = impl_->net.getUnconnectedOutLayersNames();
  if (impl_->outputs.size() != 4) throw Error("pose: expected 4 MoveNet outputs in " + path);
}

MoveNetPose::~MoveNetPose() = default;

Result<HumanPosePercept> MoveNetPose::estimate(const Image& rgb) {
  if (rgb.type != PixelType::kU8 || rgb.channels != 3) throw ParseError("pose: expected an 8-bit RGB image");
  cv::Mat src = detail::as_mat(rgb, "pose");
  int side = std::max(src.cols, src.rows);
  int px = (side - src.cols) / 2, py = (side - src.rows) / 2;
  cv::Mat square(side, side, CV_8UC3, cv::Scalar(0, 0, 0));
  src.copyTo(square(cv::Rect(px, py, src.cols, src.rows)));
  impl_->net.setInput(cv::dnn::blobFromImage(square, 1.0, cv::Size(192, 192), cv::Scalar(), false, false));
  std::vector<cv::Mat> outs;
  impl_->net.forward(outs, impl_->outputs);
  const cv::Mat *centre = nullptr, *heat = nullptr, *reg = nullptr, *off = nullptr;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    int c = outs[i].size[1];
    if (c == 1) centre = &outs[i];
    else if (c == 17) heat = &outs[i];
    else if (c == 34) (impl_->outputs[i].find("regress") != std::string::npos ? reg : off) = &outs[i];
  }
  if (!centre || !heat || !reg || !off) throw Error("pose: unexpected MoveNet output shapes");
  const int g = centre->size[2], plane = g * g;
  const float* cp = centre->ptr<float>();
  const float* hp = heat->ptr<float>();
  const float* rp = reg->ptr<float>();
  const float* op = off->ptr<float>();
  // The person nearest the image centre wins ties between people.
  int best = 0;
  double best_s = -1;
  for (int y = 0; y < g; ++y)
    for (int x = 0; x < g; ++x) {
      double d = std::hypot(y - (g - 1) / 2.0, x - (g - 1) / 2.0);
      double s = cp[y * g + x] / (d + 1.8);
      if (s > best_s) best_s = s, best = y * g + x;
    }
  int cy = best / g, cx = best % g;
  HumanPosePercept pose;
  double mean = 0, scale = static_cast<double>(side) / g;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (int k = 0; k < 17; ++k) {
    double ry = cy + rp[(2 * k) * plane + best], rx = cx + rp[(2 * k + 1) * plane + best];
    int ky = 0, kx = 0;
    double ks = -1;
    const float* h = hp + k * plane;
    for (int y = 0; y < g; ++y)
      for (int x = 0; x < g; ++x) {
        double s = h[y * g + x] / (std::hypot(y - ry, x - rx) + 1.8);
        if (s > ks) ks = s, ky = y, kx = x;
      }
    int i = ky * g + kx;
    double fy = ky + op[(2 * k) * plane + i], fx = kx + op[(2 * k + 1) * plane + i];
    float score = h[i];
    double ix = fx * scale - px, iy = fy * scale - py;
    pose.keypoints(k, 0) = static_cast<float>(ix);
    pose.keypoints(k, 1) = static_cast<float>(iy);
    pose.keypoints(k, 2) = score;
    mean += score / 17;
    if (score > 0.2) x0 = std::min(x0, ix), y0 = std::min(y0, iy), x1 = std::max(x1, ix), y1 = std::max(y1, iy);
  }
  if (mean < impl_->config.min_person_score)
    return fail(ErrorCode::kNotFound, "no person (mean keypoint score " + std::to_string(mean) + ")");
  if (x1 > x0) pose.box = Box2{x0, y0, x1, y1};
  return pose;
}

PerceptionOutput MoveNetPose::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd || ctx.observation.rgbd->rgb.empty()) return out;
  auto r = estimate(ctx.observation.rgbd->rgb);
  if (!r) return out;
  HumanPosePercept p = r.value();
  const auto& f = *ctx.observation.rgbd;
  if (p.box && !f.depth.empty()) {
    if (auto z = detail::median_depth(f.depth, *p.box))
      p.position = detail::back_project(f, 0.5 * (p.box->x0 + p.box->x1), p.box->y1, *z);
  }
  out.poses.push_back(std::move(p));
  return out;
}

}  // namespace droidlet::perception
