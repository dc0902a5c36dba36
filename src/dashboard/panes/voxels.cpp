// 3-D voxel view: the blocks above ground and the holes in the ground once at connect, then only
// the cells that changed (from the world's change log) as `voxels` messages.
#include <algorithm>

#include "dashboard/pane.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

namespace {
// At most this many air cells below the ground's top go into a snapshot (a dug-out world).
constexpr std::size_t kMaxHoles = 20000;
}  // namespace

void install_voxels_pane(PaneContext& ctx) {
  sim::VoxelWorld* world = ctx.voxel_world;
  if (!world) return;
  auto cursor = std::make_shared<std::size_t>(world->change_log().size());
  DashboardServer* server = &ctx.server;
  ctx.server.add_pump_hook([world, cursor, server] {
    if (world->change_log().size() == *cursor) return;
    auto changes = world->changes_since(*cursor);
    if (server->client_count() == 0 || changes.empty()) return;
    json blocks = json::array();
    for (const auto& c : changes) blocks.push_back({c.cell.x(), c.cell.y(), c.cell.z(), c.after});
    json msg = {{"type", "voxels"}};
    msg["blocks"] = std::move(blocks);
    server->broadcast(std::move(msg));
  }, kBulkUpdateMs);
  ctx.snapshot_part("voxels", [world] {
    json blocks = json::array();
    for (const auto& b : world->blocks_above_ground()) blocks.push_back({b.at.x(), b.at.y(), b.at.z(), b.block});
    // Air at or below the ground's top (dug holes): the view draws the ground with these open.
    json holes = json::array();
    const auto lo = world->bounds_min(), hi = world->bounds_max();
    for (int y = std::max(lo.y(), world->ground_top() - 8); y <= std::min(hi.y(), world->ground_top()); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        for (int z = lo.z(); z <= hi.z(); ++z)
          if (!world->solid({x, y, z}) && holes.size() < kMaxHoles) holes.push_back({x, y, z});
    return json{{"ground", world->ground_top()},
                {"holes", holes},
                {"min", {world->bounds_min().x(), world->bounds_min().y(), world->bounds_min().z()}},
                {"max", {world->bounds_max().x(), world->bounds_max().y(), world->bounds_max().z()}},
                {"blocks", blocks}};
  });
}

}  // namespace droidlet::dashboard
