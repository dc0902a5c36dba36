// Hungarian assignment, SORT tracker and the tracking wrapper module.
#include "droidlet/perception/tracking.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <limits>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/perception.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::perception {

std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost_in) {
  const int rows = static_cast<int>(cost_in.rows()), cols = static_cast<int>(cost_in.cols());
  std::vector<int> out(rows, -1);
  if (rows == 0 || cols == 0) return out;
  // Potentials method on an n x m matrix with n <= m (transpose when needed).
  bool transposed = rows > cols;
  Eigen::MatrixXd a = transposed ? Eigen::MatrixXd(cost_in.transpose()) : cost_in;
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      int i0 = p[j0], j1 = 0;
      double delta = inf;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) u[p[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  for (int j = 1; j <= m; ++j)
    if (p[j]) {
      if (transposed) out[j - 1] = p[j] - 1;
      else out[p[j] - 1] = j - 1;
    }
  return out;
}

// ---------------------------------------------------------------------------------------------
void SortTracker::Config::load(ConfigReader& r) {
  r.get("iou_threshold", iou_threshold).get("max_age", max_age).get("min_hits", min_hits);
  if (iou_threshold < 0 || iou_threshold > 1) throw ConfigError(json_path(r.path(), "iou_threshold"), "must be in [0, 1]");
  if (max_age < 0) throw ConfigError(json_path(r.path(), "max_age"), "must not be negative");
}

namespace {
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

Eigen::Vector4d to_z(const Box2& b) {
  double w = std::max(b.width(), 1e-3), h = std::max(b.height(), 1e-3);
  return {b.x0 + w / 2, b.y0 + h / 2, w * h, w / h};
}
Box2 to_box(const Vec7& x) {
  double s = std::max(x(2), 1e-6), w = std::sqrt(s * x(3)), h = s / std::max(w, 1e-6);
  return {x(0) - w / 2, x(1) - h / 2, x(0) + w / 2, x(1) + h / 2};
}

struct KalmanTrack {
  Track t;
  Vec7 x;
  Mat7 P;
};
}  // namespace

struct SortTracker::Impl {
  Config config;
  std::vector<KalmanTrack> tracks;
  std::int64_t next_id = 1;
  Mat7 F = Mat7::Identity(), Q = Mat7::Identity();
  Eigen::Matrix<double, 4, 7> H = Eigen::Matrix<double, 4, 7>::Zero();
  Eigen::Matrix4d R = Eigen::Matrix4d::Identity();
  Impl() {
    for (int i = 0; i < 3; ++i) F(i, i + 4) = 1;  // position += velocity
    for (int i = 0; i < 4; ++i) H(i, i) = 1;
    R(2, 2) = R(3, 3) = 10;  // area and aspect are noisier than the centre
    Q.bottomRightCorner<3, 3>() *= 0.01;
    Q(6, 6) *= 0.01;
  }
};

SortTracker::SortTracker() : SortTracker(Config{}) {}
SortTracker::SortTracker(Config config) : impl_(std::make_unique<Impl>()) { impl_->config = config; }
SortTracker::~SortTracker() = default;
SortTracker::SortTracker(SortTracker&&) noexcept = default;
SortTracker& SortTracker::operator=(SortTracker&&) noexcept = default;

std::vector<std::int64_t> SortTracker::update(const std::vector<Box2>& dets) {
  auto& m = *impl_;
  for (auto& k : m.tracks) {  // predict
    if (k.x(2) + k.x(6) <= 0) k.x(6) = 0;
    k.x = m.F * k.x;
    k.P = m.F * k.P * m.F.transpose() + m.Q;
    ++k.t.age;
    ++k.t.time_since_update;
    k.t.box = to_box(k.x);
  }
  std::vector<std::int64_t> ids(dets.size(), -1);
  std::vector<int> det_track(dets.size(), -1);
  if (!dets.empty() && !m.tracks.empty()) {
    Eigen::MatrixXd cost(dets.size(), m.tracks.size());
    for (std::size_t d = 0; d < dets.size(); ++d)
      for (std::size_t t = 0; t < m.tracks.size(); ++t) cost(d, t) = 1.0 - detail::iou(dets[d], m.tracks[t].t.box);
    auto a = assign_min_cost(cost);
    for (std::size_t d = 0; d < dets.size(); ++d)
      if (a[d] >= 0 && 1.0 - cost(d, a[d]) >= m.config.iou_threshold) det_track[d] = a[d];
  }
  for (std::size_t d = 0; d < dets.size(); ++d) {
    if (det_track[d] >= 0) {  // correct
      auto& k = m.tracks[det_track[d]];
      Eigen::Vector4d y = to_z(dets[d]) - m.H * k.x;
      Eigen::Matrix4d S = m.H * k.P * m.H.transpose() + m.R;
      Eigen::Matrix<double, 7, 4> K = k.P * m.H.transpose() * S.inverse();
      k.x += K * y;
      k.P = (Mat7::Identity() - K * m.H) * k.P;
      k.t.box = to_box(k.x);
      ++k.t.hits;
      k.t.time_since_update = 0;
    } else {
      KalmanTrack k;
      k.x.setZero();
      k.x.head<4>() = to_z(dets[d]);
      k.P = Mat7::Identity() * 10;
      k.P.bottomRightCorner<3, 3>() *= 1000;  // unknown velocity
      k.t.id = m.next_id++;
      k.t.box = dets[d];
      k.t.hits = 1;
      m.tracks.push_back(k);
      det_track[d] = static_cast<int>(m.tracks.size() - 1);
    }
    const auto& t = m.tracks[det_track[d]].t;
    if (t.hits >= m.config.min_hits) ids[d] = t.id;
  }
  std::erase_if(m.tracks, [&](const KalmanTrack& k) { return k.t.time_since_update > m.config.max_age; });
  return ids;
}

std::vector<Track> SortTracker::tracks() const {
  std::vector<Track> out;
  for (const auto& k : impl_->tracks) out.push_back(k.t);
  return out;
}

// ---------------------------------------------------------------------------------------------
std::unique_ptr<PerceptionModule> make_inner_module(const nlohmann::json& spec, const ComponentArgs& args,
                                                    const std::string& path) {
  ConfigReader r(spec, path);
  std::string type;
  nlohmann::json config = nlohmann::json::object();
  r.require("type", type).get("config", config);
  r.finish();
  // The registry and substitutions the wrapper was built with, never a global table: a user's
  // module can be wrapped, and a substitution reaches the inner module as it reaches the outer.
  if (!args.registry)
    throw ConfigError(json_path(path, "type"),
                      "cannot build the inner module: ComponentArgs::registry is not set (build " +
                          (args.type.empty() ? std::string("the wrapper") : args.type) +
                          " through Agent::from_json, or set args.registry)");
  type = substitute_type(args.substitutions, type);
  ComponentArgs inner = args;
  inner.type = type;
  inner.name = args.name + "." + type.substr(type.find('/') + 1);
  inner.json_path = json_path(path, "config");
  if (!args.registry->has<PerceptionModule>())
    throw ConfigError(json_path(path, "type"), "unknown perception module type '" + type +
                                                   "'; no perception module types are registered");
  return args.registry->of<PerceptionModule>().create(type, inner, config, json_path(path, "type"));
}

void TrackedModule::Config::load(ConfigReader& r) {
  r.get("every", every).require("inner", inner);
  if (const auto* t = r.raw("tracker")) tracker = load_config<SortTracker::Config>(*t, json_path(r.path(), "tracker"));
}

TrackedModule::TrackedModule(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "tracked" : args.name, PerceptionModule::Config{config.every}),
      inner_(make_inner_module(config.inner, args, json_path(args.json_path, "inner"))),
      tracker_(config.tracker) {}

TrackedModule::TrackedModule(std::string name, std::unique_ptr<PerceptionModule> inner, SortTracker::Config tracker)
    : PerceptionModule(std::move(name)), inner_(std::move(inner)), tracker_(tracker) {
  if (!inner_) throw LogicError("tracked module: inner module is null");
}

PerceptionOutput TrackedModule::on_perceive(const PerceptionContext& ctx) {
  auto r = inner_->perceive(ctx);
  if (!r) throw Error(inner_->name() + ": " + r.error().message);
  PerceptionOutput out = std::move(r.value());
  std::vector<Box2> boxes;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < out.objects.size(); ++i)
    if (out.objects[i].box) boxes.push_back(*out.objects[i].box), index.push_back(i);
  auto ids = tracker_.update(boxes);
  for (std::size_t i = 0; i < ids.size(); ++i) out.objects[index[i]].track_id = ids[i];
  out.source = name();
  return out;
}

}  // namespace droidlet::perception
