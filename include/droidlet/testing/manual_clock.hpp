#pragma once
/// @file A clock the test moves by hand, so tests never sleep.

#include "droidlet/core/clock.hpp"

namespace droidlet::testing {

/// Time only moves when the test says so (or by `dt_per_step` each agent step, default 0).
class ManualClock : public Clock {
 public:
  /// A clock at `start` seconds that adds `dt_per_step` at the end of every agent step.
  explicit ManualClock(double start = 0.0, double dt_per_step = 0.0)
      : t_(start), dt_(dt_per_step) {}
  double now() const override { return t_; }
  void on_step() override { t_ += dt_; }
  /// Sets the time.
  void set(double t) noexcept { t_ = t; }
  /// Adds `dt` seconds.
  void advance(double dt) noexcept { t_ += dt; }

 private:
  double t_;
  double dt_;
};

}  // namespace droidlet::testing
