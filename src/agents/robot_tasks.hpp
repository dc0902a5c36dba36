#pragma once
// Helpers of the robot agents' handlers (private to src/agents): body commands as tasks.
#include <Eigen/Core>

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::agents::robot {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A BodyCommandTask called `name` issuing `fn` once.
std::shared_ptr<task::Task> body_task(std::string name, std::function<lowlevel::MoveHandle(lowlevel::LowLevelMover&)> fn);

// A point `gap` metres short of `target` on the way from `from` (where to stand to reach it).
Eigen::Vector3d approach(const Eigen::Vector3d& from, const Eigen::Vector3d& target, double gap);

// A move to a point. `near`: the point is where to stand next to something (an object, a
// person), so a free spot close to it will do; otherwise a point the robot cannot stand on is a
// failure the robot reports (after getting as close as the map allows).
std::shared_ptr<task::Task> move_task(const Eigen::Vector3d& p, bool near = false);

}  // namespace droidlet::agents::robot
