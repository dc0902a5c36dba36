#pragma once
/// @file An example agent (voxel, locobot, habitat) with its simulated world and a dashboard
/// server showing it: what `droidlet serve`, `droidlet demo` and `droidlet bench dashboard` run.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "droidlet/dashboard/dashboard_server.hpp"

namespace droidlet::lowlevel {
class LowLevelMover;
}

namespace droidlet::dashboard {

/// Which agent to show and how.
struct DashboardAppOptions {
  std::string agent = "voxel";  ///< "voxel" | "locobot" | "habitat"
  std::string scenario;         ///< scenario file whose world (seed, dt) is used; "" = a built-in world
  /// The voxel agent's body when it is not the simulated one (a game server's), given the start
  /// world; the world then only seeds memory and the panes that draw it.
  std::function<std::unique_ptr<lowlevel::LowLevelMover>(const nlohmann::json& world)> voxel_body;
};

/// The voxel world `serve` and `demo` start in when no scenario is given: a red cube, a blue
/// tower, a cow on a path and the player "you" (world JSON as in the scenario spec).
nlohmann::json default_voxel_world();

/// Where the habitat agent's default apartment scene (apartment.obj) is: $DROIDLET_SCENE_DIR, else
/// the install tree's <datadir>/droidlet/scenes (found from the installed library or program, so
/// a moved prefix still finds it), else the source tree it was built from. Throws ConfigError
/// naming the folders tried and the fixes when none holds it.
std::filesystem::path default_scene_dir();

/// The agent kinds DashboardApp builds.
std::vector<std::string> dashboard_agent_kinds();

/// An agent, its world and a dashboard server with every built-in pane and the extensions.
class DashboardApp {
 public:
  /// Builds the agent and the server (not started); throws ConfigError for an unknown agent
  /// kind, an unreadable scenario, or a scenario for another agent kind.
  DashboardApp(DashboardAppOptions options, DashboardConfig config);
  ~DashboardApp();
  DashboardApp(const DashboardApp&) = delete;
  DashboardApp& operator=(const DashboardApp&) = delete;

  /// Starts the server.
  void start();
  /// Stops the server.
  void stop();
  /// One agent step, then the browser work (queued requests, events) of that step; while the
  /// browser's `clock` message holds the agent, only the browser work (and asked-for steps).
  void step();
  /// The agent.
  Agent& agent();
  /// The server.
  DashboardServer& server();
  /// "voxel", "locobot" or "habitat".
  const std::string& agent_kind() const;
  /// The page's address once started (`http://HOST:PORT/`, with `?token=` when one is set).
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::dashboard
