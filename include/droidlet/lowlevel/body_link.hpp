#pragma once
/// @file What a body behind a link that can drop (a robot over the network) tells the agent
/// about that link. Bodies that have one implement it beside LowLevelMover; the robot agents
/// look for it, and when it goes down they stop, pause their tasks and say why.

#include <string>

namespace droidlet::lowlevel {

/// The state of the link to a body in another process or on another machine.
class BodyLink {
 public:
  virtual ~BodyLink() = default;
  /// True while the body can be commanded; false from the moment its loss is known (set from
  /// a transport thread, so the next agent step sees it).
  virtual bool link_up() const = 0;
  /// Why the link is down, in words for the user ("" while it is up).
  virtual std::string link_down_reason() const = 0;
};

}  // namespace droidlet::lowlevel
