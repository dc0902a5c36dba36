// Gestures from keypoints: geometry of shoulders, elbows and wrists relative to the torso.
#include "droidlet/perception/gestures.hpp"

#include <algorithm>
#include <cmath>

#include "cv_util.hpp"

namespace droidlet::perception {

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Kp {
  const Eigen::Matrix<float, 17, 3>& k;
  double min_score;
  bool seen(int i) const { return k(i, 2) >= min_score; }
  Eigen::Vector2d at(int i) const { return {k(i, 0), k(i, 1)}; }
};

double angle_deg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double n = a.norm() * b.norm();
  if (n <= 0) return 0;
  return std::acos(std::clamp(a.dot(b) / n, -1.0, 1.0)) * 180 / kPi;
}
}  // namespace

Gestures read_gestures(const Eigen::Matrix<float, 17, 3>& keypoints, const GestureConfig& c) {
  Gestures g;
  const Kp kp{keypoints, c.min_score};
  if (!kp.seen(kLeftShoulder) || !kp.seen(kRightShoulder))
    return g;  // no torso, no frame of reference
  const Eigen::Vector2d ls = kp.at(kLeftShoulder), rs = kp.at(kRightShoulder),
                        mid = 0.5 * (ls + rs);
  // The torso's downward axis and its height: hips when seen, else 1.5 shoulder widths straight
  // down in the image (a person cut at the waist by the frame still has a torso).
  double shoulder_width = (ls - rs).norm();
  Eigen::Vector2d down(0, 1);
  double torso = 1.5 * shoulder_width;
  if (kp.seen(kLeftHip) && kp.seen(kRightHip)) {
    const Eigen::Vector2d hips = 0.5 * (kp.at(kLeftHip) + kp.at(kRightHip));
    if ((hips - mid).norm() > 1e-6) down = (hips - mid).normalized(), torso = (hips - mid).norm();
  }
  if (torso < 1e-6) return g;
  struct Arm {
    const char* name;
    int shoulder, elbow, wrist;
  };
  const Arm arms[2] = {{"left", kLeftShoulder, kLeftElbow, kLeftWrist},
                       {"right", kRightShoulder, kRightElbow, kRightWrist}};
  bool raised[2] = {false, false};
  for (int a = 0; a < 2; ++a) {
    const Arm& arm = arms[a];
    if (!kp.seen(arm.wrist)) continue;
    const Eigen::Vector2d s = kp.at(arm.shoulder), w = kp.at(arm.wrist);
    // Height along the torso axis: negative is above the shoulder.
    raised[a] = (w - s).dot(down) < -c.raised_margin * torso;
  }
  if (raised[0] || raised[1]) {
    g.waving = true;
    g.waving_arm = raised[0] && raised[1] ? "both" : raised[0] ? "left" : "right";
  }
  // Pointing: the straighter of the arms that are straight, held away from the body and not
  // raised (a raised arm is a wave).
  double best_away = -1;
  for (int a = 0; a < 2; ++a) {
    const Arm& arm = arms[a];
    if (raised[a] || !kp.seen(arm.elbow) || !kp.seen(arm.wrist)) continue;
    const Eigen::Vector2d s = kp.at(arm.shoulder), e = kp.at(arm.elbow), w = kp.at(arm.wrist);
    const double elbow = angle_deg(s - e, w - e);
    const double away = angle_deg(w - s, down);
    // A short arm in the image points at or away from the camera: no direction to read.
    const bool long_enough = (w - s).norm() > 0.6 * torso;
    if (elbow < c.straight_elbow_deg || away < c.away_from_body_deg || !long_enough) continue;
    if (away > best_away) {
      best_away = away;
      g.pointing = Pointing{arm.name, (w - s).normalized(), w};
    }
  }
  return g;
}

std::optional<PointingRay> pointing_ray(const Eigen::Matrix<float, 17, 3>& keypoints,
                                        const Pointing& p, const RgbdFrame& frame) {
  if (frame.depth.empty()) return std::nullopt;
  const int shoulder = p.arm == "left" ? kLeftShoulder : kRightShoulder;
  const int wrist = p.arm == "left" ? kLeftWrist : kRightWrist;
  auto lift = [&](int i) -> std::optional<Eigen::Vector3d> {
    const double u = keypoints(i, 0), v = keypoints(i, 1);
    const Box2 around{u - 3, v - 3, u + 3, v + 3};
    if (auto z = detail::median_depth(frame.depth, around))
      return detail::back_project(frame, u, v, *z);
    return std::nullopt;
  };
  const auto s = lift(shoulder), w = lift(wrist);
  if (!s || !w || (*w - *s).norm() < 1e-3) return std::nullopt;
  return PointingRay{*w, (*w - *s).normalized()};
}

}  // namespace droidlet::perception
