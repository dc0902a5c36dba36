#pragma once
// `droidlet run --body remote`: the scenario's robot body in a child `droidlet robot-server
// --lockstep --body sim` process, reached over DDS (built only with the transport component).
#include <memory>
#include <string>

#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/scenario/scenario.hpp"

namespace droidlet::cli {

/// Where the child robot-server runs.
struct RemoteRunOptions {
  std::string scenario_file;  ///< the scenario the child loads its world from
  int domain = -1;      ///< DDS domain of agent and child; -1 = one derived from the process id
  double timeout = 10;  ///< seconds one body request may take
};

/// Starts a child robot-server on `options.scenario_file` (a scenario or a robot world) and
/// connects to it; throws ConfigError when the child fails to start or serve.
std::unique_ptr<agents::RemoteRobotLink> start_remote_robot(const RemoteRunOptions& options,
                                                            bool habitat);

/// Replaces the robot backends of `backends` with ones whose body is a child robot-server.
void use_remote_robot_body(scenario::BackendRegistry& backends, const RemoteRunOptions& options);

}  // namespace droidlet::cli
