#pragma once
/// @file A body that can explore on its own (frontier exploration on its map): what SCOUT asks
/// of a robot, whether its body is in this process or behind a robot-server.

#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet::lowlevel {

/// Exploration, beside the facets of LowLevelMover (the body implements both).
class Explorer {
 public:
  virtual ~Explorer() = default;
  /// Drives to unseen space until none is reachable; the handle succeeds then, fails on a
  /// timeout or when the body cannot move.
  virtual MoveHandle explore() = 0;
};

}  // namespace droidlet::lowlevel
