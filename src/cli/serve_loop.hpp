#pragma once
// The real-time loop of `serve` and `demo`: one app step per period, until a signal or a limit.
#include <cstdint>
#include <functional>

#include "droidlet/dashboard/dashboard_app.hpp"

namespace droidlet::cli {

/// Starts `app`, prints `dashboard: URL`, steps at `rate` steps/s until SIGINT/SIGTERM,
/// `max_steps` (0 = none), `max_seconds` (0 = none) or `before_step` returning false.
int run_dashboard_loop(dashboard::DashboardApp& app, double rate, std::uint64_t max_steps, double max_seconds,
                       const std::function<bool()>& before_step);

}  // namespace droidlet::cli
