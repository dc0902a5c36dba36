#pragma once
// Internal: how a C++ message (messages.hpp) becomes the C sample idlc generated for its ROS 2
// type and back. Writing borrows the C++ message's buffers (no copy of pixels); reading copies
// into the caller's message, whose vectors keep their capacity from one take to the next.
#include <dds/dds.h>

#include <vector>

#include "droidlet/transport/transport.hpp"
#include "ros2.h"

namespace droidlet::transport::detail {

/// Arrays a borrowed C sample points into while it is written (kept per writer, reused).
struct Scratch {
  std::vector<char*> strings;
  std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms;
};

struct TypeSupport {
  const dds_topic_descriptor_t* descriptor;
  /// Fills the zeroed C sample `c` with pointers into `cpp` (and into `scratch`).
  void (*to_c)(const void* cpp, void* c, Scratch& scratch);
  /// Copies the C sample `c` into `cpp`, reusing its buffers.
  void (*from_c)(const void* c, void* cpp);
};

}  // namespace droidlet::transport::detail
