#pragma once
/// @file Injected clocks: the agent never reads wall time directly, so runs are repeatable.

#include <chrono>

namespace droidlet {

/// Source of agent time in seconds since the agent started. Thread-safety: read from the agent
/// thread only.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since the start of the agent.
  virtual double now() const = 0;
  /// Called by the agent at the end of every step ("clock: advance" in the loop).
  virtual void on_step() {}
};

/// Simulated time: every agent step advances it by a fixed `dt` (the scenario clock).
class SimulatedClock : public Clock {
 public:
  /// A clock starting at `start` that advances `dt` seconds per step.
  explicit SimulatedClock(double dt = 0.1, double start = 0.0) : dt_(dt), t_(start) {}
  double now() const override { return t_; }
  void on_step() override { t_ += dt_; }
  /// Seconds added per step.
  double dt() const noexcept { return dt_; }

 private:
  double dt_;
  double t_;
};

/// Wall-clock time from std::chrono::steady_clock, for real robots.
class SteadyClock : public Clock {
 public:
  SteadyClock() : start_(std::chrono::steady_clock::now()) {}
  double now() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace droidlet
