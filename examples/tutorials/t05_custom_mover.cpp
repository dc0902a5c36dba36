// Tutorial 5: write a body. A LowLevelMover takes commands without blocking, reports their
// state when polled, stops at once, and senses in observe(); check_mover_contract checks it.
#include <droidlet/droidlet.hpp>
#include <droidlet/testing/mover_contract.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

// A wheeled base that drives at most `speed` metres per second of agent time. It keeps its own
// clock from observe(), so commands progress with the agent, not with calls.
class WheelBase : public droidlet::lowlevel::LowLevelMover, public droidlet::lowlevel::BaseFacet {
 public:
  droidlet::lowlevel::BaseFacet* base() override { return this; }

  droidlet::lowlevel::MoveHandle move_absolute(const droidlet::Pose2& target) override {
    return start(target);
  }
  droidlet::lowlevel::MoveHandle move_relative(double forward, double left, double dyaw) override {
    const Eigen::Vector3d d = droidlet::forward_of(pose_.yaw) * forward + droidlet::left_of(pose_.yaw) * left;
    return start({pose_.x + d.x(), pose_.z + d.z(), droidlet::wrap_angle(pose_.yaw + dyaw)});
  }
  droidlet::lowlevel::MoveHandle turn(double dyaw) override { return move_relative(0, 0, dyaw); }
  droidlet::Pose2 base_state() const override { return pose_; }

 protected:
  droidlet::lowlevel::CommandState on_poll(droidlet::lowlevel::MoveHandle h) const override {
    auto it = states_.find(h.id);
    if (it == states_.end()) return {droidlet::lowlevel::CommandStatus::kFailed, "unknown command handle"};
    return it->second;
  }
  void on_stop() override {
    if (active_ && states_[active_].status == droidlet::lowlevel::CommandStatus::kRunning)
      states_[active_] = {droidlet::lowlevel::CommandStatus::kCancelled, "stopped"};
    active_ = 0;
  }
  droidlet::Observation on_observe(droidlet::AgentContext& ctx) override {
    drive(ctx.now() - last_);  // the motors ran since the last look
    last_ = ctx.now();
    droidlet::Observation o;
    o.time = ctx.now();
    o.frame_id = ctx.step();
    droidlet::SelfState self;
    self.position = {pose_.x, 0.0, pose_.z};
    self.yaw = pose_.yaw;
    o.self = self;
    return o;
  }

 private:
  droidlet::lowlevel::MoveHandle start(const droidlet::Pose2& target) {
    on_stop();  // a new command supersedes the running one
    active_ = next_id_++;
    states_[active_] = {droidlet::lowlevel::CommandStatus::kRunning, ""};
    target_ = target;
    return {active_};
  }
  void drive(double seconds) {
    if (!active_) return;
    double budget = kSpeed * seconds;
    const double dx = target_.x - pose_.x, dz = target_.z - pose_.z, dist = std::hypot(dx, dz);
    const double go = std::min(dist, budget);
    if (dist > 1e-12) {
      pose_.x += dx / dist * go;
      pose_.z += dz / dist * go;
    }
    budget -= go;
    const double dyaw = droidlet::wrap_angle(target_.yaw - pose_.yaw);
    pose_.yaw = droidlet::wrap_angle(pose_.yaw + std::clamp(dyaw, -budget, budget));
    if (std::hypot(target_.x - pose_.x, target_.z - pose_.z) < 1e-9 &&
        std::abs(droidlet::wrap_angle(target_.yaw - pose_.yaw)) < 1e-9) {
      states_[active_] = {droidlet::lowlevel::CommandStatus::kSucceeded, ""};
      active_ = 0;
    }
  }

  static constexpr double kSpeed = 1.0;  // metres (or radians) per second
  droidlet::Pose2 pose_;
  droidlet::Pose2 target_;
  double last_ = 0;
  std::uint64_t next_id_ = 1, active_ = 0;
  std::map<std::uint64_t, droidlet::lowlevel::CommandState> states_;
};

int main() {
  droidlet::Agent agent;  // simulated clock, 0.1 s per step
  auto body = std::make_shared<WheelBase>();
  agent.set_mover(body);

  // A task would do this: issue, then poll every step.
  auto h = body->base()->move_relative(2.0, 0, 0);
  int steps = 0;
  while (!body->poll(h).done() && steps < 100) {
    agent.step();
    ++steps;
  }
  std::printf("drove 2 m in %d steps: %s\n", steps, droidlet::lowlevel::to_string(body->poll(h).status));

  // The contract every body keeps; run it in your body's own tests.
  const auto failures = droidlet::testing::check_mover_contract(*body, agent);
  for (const auto& f : failures) std::printf("contract: %s\n", f.c_str());
  std::printf("mover contract: %zu failures\n", failures.size());
  return failures.empty() && body->poll(h).status == droidlet::lowlevel::CommandStatus::kSucceeded ? 0 : 1;
}
