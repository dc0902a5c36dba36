#pragma once
// What a pane's C++ side gets to register its routes, message handlers, snapshot part and
// per-step work. One file per pane (src/dashboard/panes/<name>.cpp), listed in panes.cpp's table.
#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "droidlet/dashboard/dashboard_server.hpp"

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
namespace sim {
class VoxelWorld;
class RobotWorld;
}  // namespace sim
namespace dialogue {
class DialogueManager;
}
namespace memory {
class Memory;
}
}  // namespace droidlet

namespace droidlet::dashboard {

/// Everything a pane may hook into; valid for the app's lifetime.
struct PaneContext {
  DashboardServer& server;  ///< routes, message handlers, broadcast, pump hooks
  Agent& agent;             ///< the agent (agent thread only)
  std::string agent_kind;   ///< "voxel", "locobot", "habitat"
  sim::VoxelWorld* voxel_world = nullptr;  ///< set for the voxel agent
  sim::RobotWorld* robot_world = nullptr;  ///< set for robot agents
  dialogue::DialogueManager* dialogue = nullptr;  ///< the agent's dialogue manager
  /// Parts of the `hello` snapshot by key; each runs on the agent thread at connect.
  std::map<std::string, std::function<nlohmann::json()>>* snapshot = nullptr;
  /// Adds a snapshot part.
  void snapshot_part(const std::string& key, std::function<nlohmann::json()> fn) { (*snapshot)[key] = std::move(fn); }
};

/// One pane's C++ side.
struct PaneEntry {
  const char* name;               ///< pane id, as its JS module's `id`
  void (*install)(PaneContext&);  ///< registers everything the pane needs
};

/// How often bulk updates (memory rows, blocks) reach the browser at most, in wall ms: often
/// enough to look live, rarely enough that a flat-out agent loop does not feed a browser per step.
inline constexpr double kBulkUpdateMs = 100;
/// How often the camera pane renders and sends a frame at most, in wall ms.
inline constexpr double kFrameUpdateMs = 100;

/// Every pane with a C++ side (panes/panes.cpp).
const std::vector<PaneEntry>& pane_table();

/// A memory node as the browser sees it: id, kind, name, position, tags, ... ; null when absent.
nlohmann::json node_row(const memory::Memory& memory, std::int64_t id);

}  // namespace droidlet::dashboard
