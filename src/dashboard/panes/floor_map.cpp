// Memory map, robot agents: the floor under the memory nodes, as droidlet's dashboard showed its
// SLAM map. Two layers on one grid of kCellM cells: `walls`, the known world rasterised (the
// scene mesh's walls and furniture, the world's obstacles) sent once in the snapshot, and
// `occupancy`, the map the body plans on (free / obstacle / unknown: in camera mode the one it
// built from its depth images, in ground-truth mode the known world), sent as an `occupancy`
// message whenever it changed (at most once every kOccupancyMs).
#include <algorithm>
#include <cmath>
#include <functional>

#include "dashboard/pane.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

namespace {

constexpr double kCellM = 0.1;                      // the map's cell, metres
constexpr double kOccupancyMs = 1000;               // how often the occupancy layer may be resent
constexpr double kBandLow = 0.05, kBandHigh = 1.2;  // heights that block the base (floor excluded)

struct Grid {
  Eigen::Vector2d min;
  int width = 0, height = 0;
  std::string cells;  // row-major along z: '0' unknown, '1' free, '2' obstacle

  Grid(Eigen::Vector2d lo, Eigen::Vector2d hi, char fill)
      : min(lo),
        width(std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / kCellM)))),
        height(std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / kCellM)))),
        cells(static_cast<std::size_t>(width) * height, fill) {}

  void mark(double x, double z, char v) {
    const int cx = static_cast<int>(std::floor((x - min.x()) / kCellM));
    const int cz = static_cast<int>(std::floor((z - min.y()) / kCellM));
    if (cx < 0 || cz < 0 || cx >= width || cz >= height) return;
    char& c = cells[static_cast<std::size_t>(cz) * width + cx];
    c = std::max(c, v);  // obstacle beats free beats unknown
  }

  json to_json() const {
    return {{"min", {min.x(), min.y()}},
            {"cell", kCellM},
            {"width", width},
            {"height", height},
            {"cells", cells}};
  }
};

// The scene's triangles in the band that blocks the base, and the obstacles, on the grid.
Grid walls_of(const sim::RobotWorld& world) {
  Grid g(world.bounds_min(), world.bounds_max(), '0');
  for (const auto& o : world.obstacles())
    for (double x = std::min(o.from.x(), o.to.x()); x <= std::max(o.from.x(), o.to.x());
         x += kCellM / 2)
      for (double z = std::min(o.from.y(), o.to.y()); z <= std::max(o.from.y(), o.to.y());
           z += kCellM / 2)
        g.mark(x, z, '2');
  const geometry::TriangleMesh* mesh = world.scene();
  if (!mesh) return g;
  for (const auto& t : mesh->triangles) {
    const Eigen::Vector3f a = mesh->vertices[t.x()], b = mesh->vertices[t.y()],
                          c = mesh->vertices[t.z()];
    const float lo = std::min({a.y(), b.y(), c.y()}), hi = std::max({a.y(), b.y(), c.y()});
    if (hi < kBandLow || lo > kBandHigh) continue;  // the floor and the ceiling do not block
    // Samples of the triangle no further apart than half a cell.
    const float span = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(span / (kCellM / 2))));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const float u = static_cast<float>(i) / n, v = static_cast<float>(j) / n;
        const Eigen::Vector3f p = a + u * (b - a) + v * (c - a);
        if (p.y() >= kBandLow && p.y() <= kBandHigh) g.mark(p.x(), p.z(), '2');
      }
  }
  return g;
}

// The body's occupancy map on the dashboard's coarser grid.
Grid occupancy_of(const geometry::OccupancyGrid& map, const sim::RobotWorld& world) {
  Grid g(world.bounds_min(), world.bounds_max(), '0');
  const auto& cfg = map.config();
  const double r = cfg.resolution;
  for (int cz = 0; cz < map.height(); ++cz)
    for (int cx = 0; cx < map.width(); ++cx) {
      const double x = cfg.min.x() + (cx + 0.5) * r, z = cfg.min.y() + (cz + 0.5) * r;
      const auto s = map.state_at(x, z);
      if (s != geometry::CellState::kUnknown)
        g.mark(x, z, s == geometry::CellState::kObstacle ? '2' : '1');
    }
  return g;
}

}  // namespace

void install_map_pane(PaneContext& ctx) {
  sim::RobotWorld* world = ctx.robot_world;
  if (!world) return;
  Agent* agent = &ctx.agent;
  DashboardServer* server = &ctx.server;
  auto walls = std::make_shared<json>(walls_of(*world).to_json());
  auto last = std::make_shared<std::size_t>(0);
  auto body_map = [agent]() -> const geometry::OccupancyGrid* {
    auto* mover = dynamic_cast<sim::RobotSimMover*>(agent->mover());
    return mover ? &mover->planning_map() : nullptr;
  };
  ctx.server.add_pump_hook(
      [server, world, body_map, last] {
        if (server->client_count() == 0) return;
        const geometry::OccupancyGrid* map = body_map();
        if (!map) return;
        Grid g = occupancy_of(*map, *world);
        const std::size_t h = std::hash<std::string>{}(g.cells);
        if (h == *last) return;
        *last = h;
        json msg = g.to_json();
        msg["type"] = "occupancy";
        server->broadcast(std::move(msg));
      },
      kOccupancyMs);
  ctx.snapshot_part("floor", [walls, world, body_map, last] {
    json out = {{"walls", *walls},
                {"bounds",
                 {{world->bounds_min().x(), world->bounds_min().y()},
                  {world->bounds_max().x(), world->bounds_max().y()}}}};
    if (const geometry::OccupancyGrid* map = body_map())
      out["occupancy"] = occupancy_of(*map, *world).to_json();
    *last = 0;  // the next change goes to everyone, the new browser included
    return out;
  });
}

}  // namespace droidlet::dashboard
