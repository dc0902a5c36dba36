// 3-D voxel view: the blocks above ground once at connect, then only the cells that changed
// (from the world's change log) as `voxels` messages.
#include "dashboard/pane.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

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
    return json{{"ground", world->ground_top()},
                {"min", {world->bounds_min().x(), world->bounds_min().y(), world->bounds_min().z()}},
                {"max", {world->bounds_max().x(), world->bounds_max().y(), world->bounds_max().z()}},
                {"blocks", blocks}};
  });
}

}  // namespace droidlet::dashboard
