#pragma once
// `droidlet run --body remote`: the scenario's robot body in a child `droidlet robot-server
// --lockstep --body sim` process, reached over DDS (built only with the transport component).
#include <string>

#include "droidlet/scenario/scenario.hpp"

namespace droidlet::cli {

/// Where the child robot-server runs.
struct RemoteRunOptions {
  std::string scenario_file;  ///< the scenario the child loads its world from
  int domain = -1;            ///< DDS domain of agent and child; -1 = one derived from the process id
  double timeout = 10;        ///< seconds one body request may take
};

/// Replaces the robot backends of `backends` with ones whose body is a child robot-server.
void use_remote_robot_body(scenario::BackendRegistry& backends, const RemoteRunOptions& options);

}  // namespace droidlet::cli
