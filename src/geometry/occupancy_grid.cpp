// Occupancy grid: depth integration as droidlet's map builder, dilation, A* and frontiers.
#include "droidlet/geometry/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>

#include <fmt/format.h>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/camera.hpp"

namespace droidlet::geometry {

OccupancyGrid::OccupancyGrid(OccupancyGridConfig config) : config_(std::move(config)) {
  if (!(config_.resolution > 0)) throw ConfigError("resolution", "must be > 0");
  if (!(config_.max.x() > config_.min.x() && config_.max.y() > config_.min.y()))
    throw ConfigError("bounds", "max must exceed min");
  if (config_.pixel_stride < 1) throw ConfigError("pixel_stride", "must be >= 1");
  width_ = static_cast<int>(std::ceil((config_.max.x() - config_.min.x()) / config_.resolution));
  height_ = static_cast<int>(std::ceil((config_.max.y() - config_.min.y()) / config_.resolution));
  cells_.assign(static_cast<std::size_t>(width_) * height_, CellState::kUnknown);
}

bool OccupancyGrid::cell_of(double x, double z, int& cx, int& cz) const noexcept {
  cx = static_cast<int>(std::floor((x - config_.min.x()) / config_.resolution));
  cz = static_cast<int>(std::floor((z - config_.min.y()) / config_.resolution));
  return cx >= 0 && cz >= 0 && cx < width_ && cz < height_;
}

Eigen::Vector2d OccupancyGrid::centre_of(int cx, int cz) const noexcept {
  return {config_.min.x() + (cx + 0.5) * config_.resolution, config_.min.y() + (cz + 0.5) * config_.resolution};
}

void OccupancyGrid::add_point(const Eigen::Vector3d& p) {
  int cx, cz;
  if (!cell_of(p.x(), p.z(), cx, cz)) return;
  CellState& c = cells_[index(cx, cz)];
  if (p.y() >= config_.obstacle_min_height && p.y() <= config_.obstacle_max_height)
    c = CellState::kObstacle;
  else if (p.y() < config_.obstacle_min_height && c == CellState::kUnknown)
    c = CellState::kFree;
  else if (c == CellState::kUnknown)
    c = CellState::kFree;  // seen from above: something tall but passable below the band
}

std::size_t OccupancyGrid::integrate(const RgbdFrame& frame) {
  if (frame.depth.empty()) return 0;
  if (frame.depth.type != PixelType::kF32 || frame.depth.channels != 1)
    throw ParseError("OccupancyGrid::integrate: depth must be F32 x 1");
  const CameraModel cam(frame.intrinsics, frame.world_from_camera);
  std::size_t used = 0;
  for (int v = config_.pixel_stride / 2; v < frame.depth.height; v += config_.pixel_stride) {
    const float* row = frame.depth.row<float>(v);
    for (int u = config_.pixel_stride / 2; u < frame.depth.width; u += config_.pixel_stride) {
      const double d = row[u];
      if (d <= 0 || d > config_.max_depth) continue;
      add_point(cam.pixel_to_world(u + 0.5, v + 0.5, d));
      ++used;
    }
  }
  return used;
}

void OccupancyGrid::mark_rect(const Eigen::Vector2d& from, const Eigen::Vector2d& to, CellState state) {
  const Eigen::Vector2d lo = from.cwiseMin(to), hi = from.cwiseMax(to);
  int x0, z0, x1, z1;
  cell_of(lo.x(), lo.y(), x0, z0);
  cell_of(hi.x(), hi.y(), x1, z1);
  for (int cz = std::max(0, z0); cz <= std::min(height_ - 1, z1); ++cz)
    for (int cx = std::max(0, x0); cx <= std::min(width_ - 1, x1); ++cx) {
      const Eigen::Vector2d c = centre_of(cx, cz);
      if (c.x() >= lo.x() - 1e-9 && c.x() <= hi.x() + 1e-9 && c.y() >= lo.y() - 1e-9 && c.y() <= hi.y() + 1e-9)
        cells_[index(cx, cz)] = state;
    }
}

void OccupancyGrid::mark_disc(const Eigen::Vector2d& centre, double radius, CellState state) {
  int x0, z0, x1, z1;
  cell_of(centre.x() - radius, centre.y() - radius, x0, z0);
  cell_of(centre.x() + radius, centre.y() + radius, x1, z1);
  for (int cz = std::max(0, z0); cz <= std::min(height_ - 1, z1); ++cz)
    for (int cx = std::max(0, x0); cx <= std::min(width_ - 1, x1); ++cx)
      if ((centre_of(cx, cz) - centre).norm() <= radius) {
        CellState& c = cells_[index(cx, cz)];
        if (state != CellState::kFree || c != CellState::kObstacle) c = state;
      }
}

CellState OccupancyGrid::state_at(double x, double z) const {
  int cx, cz;
  if (!cell_of(x, z, cx, cz)) return CellState::kObstacle;
  return cells_[index(cx, cz)];
}

double OccupancyGrid::explored_fraction() const {
  const auto known = std::count_if(cells_.begin(), cells_.end(), [](CellState c) { return c != CellState::kUnknown; });
  return static_cast<double>(known) / static_cast<double>(cells_.size());
}

std::vector<std::uint8_t> OccupancyGrid::blocked_cells() const {
  std::vector<std::uint8_t> blocked(cells_.size(), 0);
  const int r = static_cast<int>(std::ceil(config_.robot_radius / config_.resolution));
  std::vector<std::pair<int, int>> offsets;
  for (int dz = -r; dz <= r; ++dz)
    for (int dx = -r; dx <= r; ++dx)
      if ((dx * dx + dz * dz) * config_.resolution * config_.resolution <=
          std::pow(config_.robot_radius + 0.5 * config_.resolution, 2))
        offsets.emplace_back(dx, dz);
  for (int cz = 0; cz < height_; ++cz)
    for (int cx = 0; cx < width_; ++cx) {
      const CellState s = cells_[index(cx, cz)];
      const bool obstacle = s == CellState::kObstacle || (!config_.unknown_is_free && s == CellState::kUnknown);
      if (!obstacle) continue;
      for (auto [dx, dz] : offsets) {
        const int x = cx + dx, z = cz + dz;
        if (x >= 0 && z >= 0 && x < width_ && z < height_) blocked[index(x, z)] = 1;
      }
    }
  // The footprint must stay inside the bounds.
  for (int cz = 0; cz < height_; ++cz)
    for (int cx = 0; cx < width_; ++cx)
      if (cx < r || cz < r || cx >= width_ - r || cz >= height_ - r) blocked[index(cx, cz)] = 1;
  return blocked;
}

bool OccupancyGrid::traversable(double x, double z) const {
  int cx, cz;
  if (!cell_of(x, z, cx, cz)) return false;
  const double r = config_.robot_radius;
  if (x - r < config_.min.x() || z - r < config_.min.y() || x + r > config_.max.x() || z + r > config_.max.y())
    return false;
  int x0, z0, x1, z1;
  cell_of(x - r, z - r, x0, z0);
  cell_of(x + r, z + r, x1, z1);
  for (int j = std::max(0, z0); j <= std::min(height_ - 1, z1); ++j)
    for (int i = std::max(0, x0); i <= std::min(width_ - 1, x1); ++i) {
      const CellState s = cells_[index(i, j)];
      const bool obstacle = s == CellState::kObstacle || (!config_.unknown_is_free && s == CellState::kUnknown);
      if (obstacle && (centre_of(i, j) - Eigen::Vector2d(x, z)).norm() <= r + 0.5 * config_.resolution) return false;
    }
  return true;
}

Result<std::vector<Eigen::Vector2d>> OccupancyGrid::plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                                         double goal_tolerance) const {
  int sx, sz, gx, gz;
  if (!cell_of(start.x(), start.y(), sx, sz)) return fail(ErrorCode::kInvalidArgument, "the start is outside the map");
  if (!cell_of(goal.x(), goal.y(), gx, gz))
    return fail(ErrorCode::kOutOfReach, fmt::format("({:.2f}, {:.2f}) is outside the world", goal.x(), goal.y()));
  auto blocked = blocked_cells();
  // The robot may stand in a dilated cell (it got there, or started there); let it leave
  // through cells that are not obstacles themselves.
  if (blocked[index(sx, sz)]) {
    const int r = static_cast<int>(std::ceil(config_.robot_radius / config_.resolution)) + 1;
    for (int dz = -r; dz <= r; ++dz)
      for (int dx = -r; dx <= r; ++dx) {
        const int x = sx + dx, z = sz + dz;
        if (x < 0 || z < 0 || x >= width_ || z >= height_) continue;
        if (cells_[index(x, z)] != CellState::kObstacle && dx * dx + dz * dz <= r * r) blocked[index(x, z)] = 0;
      }
  }
  blocked[index(sx, sz)] = 0;
  const bool goal_free = !blocked[index(gx, gz)];
  if (!goal_free && goal_tolerance <= 0)
    return fail(ErrorCode::kOutOfReach,
                fmt::format("({:.2f}, {:.2f}) is blocked by an obstacle", goal.x(), goal.y()));
  std::vector<int> goals;
  if (goal_free) goals.push_back(index(gx, gz));
  std::vector<std::uint8_t> is_goal(cells_.size(), 0);
  for (int g : goals) is_goal[g] = 1;
  // A* with octile distance to the requested goal cell (admissible for the tolerance set up to
  // the tolerance radius, which is what we want: the nearest usable cell to the goal).
  const auto h = [&](int i) {
    const int dx = std::abs(i % width_ - gx), dz = std::abs(i / width_ - gz);
    return (std::max(dx, dz) + (std::sqrt(2.0) - 1) * std::min(dx, dz));
  };
  std::vector<double> g(cells_.size(), 1e18);
  std::vector<int> parent(cells_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int s = index(sx, sz);
  g[s] = 0;
  open.emplace(h(s), s);
  int reached = -1;
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDz[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    auto [f, i] = open.top();
    open.pop();
    if (f > g[i] + h(i) + 1e-9) continue;
    if (is_goal[i]) {
      reached = i;
      break;
    }
    const int cx = i % width_, cz = i / width_;
    for (int k = 0; k < 8; ++k) {
      const int x = cx + kDx[k], z = cz + kDz[k];
      if (x < 0 || z < 0 || x >= width_ || z >= height_) continue;
      const int j = index(x, z);
      if (blocked[j]) continue;
      if (k >= 4 && (blocked[index(cx + kDx[k], cz)] || blocked[index(cx, cz + kDz[k])])) continue;
      const double ng = g[i] + (k < 4 ? 1.0 : std::sqrt(2.0));
      if (ng < g[j]) {
        g[j] = ng;
        parent[j] = i;
        open.emplace(ng + h(j), j);
      }
    }
  }
  std::optional<Eigen::Vector2d> approach_point;
  if (reached < 0 && goal_tolerance > 0) {
    // The exact goal is blocked or cut off, so the search reached every reachable cell. First
    // choice: the point nearest the goal on the straight line back towards the start ("up to
    // the wall", keeping the heading); the robot's disc must fit there, not just the cell.
    const Eigen::Vector2d back = start - goal;
    const double len = back.norm();
    if (len > 1e-9)
      for (double t = 0; t <= std::min(goal_tolerance, len); t += 0.25 * config_.resolution) {
        const Eigen::Vector2d p = goal + back * (t / len);
        int x, z;
        if (!cell_of(p.x(), p.y(), x, z)) continue;
        const int i = index(x, z);
        if (blocked[i] || g[i] >= 1e17 || !traversable(p.x(), p.y())) continue;
        reached = i;
        approach_point = p;
        break;
      }
  }
  if (reached < 0 && goal_tolerance > 0) {
    // Otherwise the reachable cell nearest to the goal within the tolerance.
    double best = goal_tolerance;
    for (int i = 0; i < static_cast<int>(cells_.size()); ++i) {
      if (g[i] >= 1e17) continue;
      const double d = (centre_of(i % width_, i / width_) - goal).norm();
      if (d <= best) {
        best = d;
        reached = i;
      }
    }
    if (reached >= 0) is_goal[reached] = 1;
  }
  if (reached < 0)
    return fail(ErrorCode::kOutOfReach,
                goal_free ? fmt::format("no path to ({:.2f}, {:.2f}): it is walled off", goal.x(), goal.y())
                          : fmt::format("({:.2f}, {:.2f}) is blocked by an obstacle and nothing within {:.2f} m "
                                        "of it can be reached", goal.x(), goal.y(), goal_tolerance));
  std::vector<int> cells;
  for (int i = reached; i != s && i >= 0; i = parent[i]) cells.push_back(i);
  std::reverse(cells.begin(), cells.end());
  // Shortcut: keep a waypoint only where the straight segment from the last kept one would
  // cross a blocked cell, so the base drives straight lines rather than grid staircases.
  auto line_free = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * config_.resolution))));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      int x, z;
      if (!cell_of(p.x(), p.y(), x, z)) return false;
      if (blocked[index(x, z)] && index(x, z) != s) return false;
    }
    return true;
  };
  std::vector<Eigen::Vector2d> out;
  Eigen::Vector2d last = start;
  const Eigen::Vector2d final_point = reached == index(gx, gz) ? goal
                                     : approach_point          ? *approach_point
                                                               : centre_of(reached % width_, reached / width_);
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 0; k + 1 < cells.size(); ++k) pts.push_back(centre_of(cells[k] % width_, cells[k] / width_));
  pts.push_back(final_point);
  std::size_t k = 0;
  while (k < pts.size()) {
    std::size_t far = k;
    for (std::size_t j = k; j < pts.size(); ++j)
      if (line_free(last, pts[j])) far = j;
    out.push_back(pts[far]);
    last = pts[far];
    k = far + 1;
  }
  return out;
}

std::optional<Eigen::Vector2d> OccupancyGrid::nearest_frontier(const Eigen::Vector2d& from) const {
  int sx, sz;
  if (!cell_of(from.x(), from.y(), sx, sz)) return std::nullopt;
  auto blocked = blocked_cells();
  blocked[index(sx, sz)] = 0;
  std::vector<std::uint8_t> seen(cells_.size(), 0);
  std::queue<int> q;
  q.push(index(sx, sz));
  seen[index(sx, sz)] = 1;
  const double min_dist = 3 * config_.robot_radius;  // a frontier at the robot's feet teaches nothing
  while (!q.empty()) {
    const int i = q.front();
    q.pop();
    const int cx = i % width_, cz = i / width_;
    if (cells_[i] == CellState::kFree && (centre_of(cx, cz) - from).norm() >= min_dist) {
      for (int k = 0; k < 4; ++k) {
        const int x = cx + (k == 0) - (k == 1), z = cz + (k == 2) - (k == 3);
        if (x >= 0 && z >= 0 && x < width_ && z < height_ && cells_[index(x, z)] == CellState::kUnknown)
          return centre_of(cx, cz);
      }
    }
    for (int k = 0; k < 4; ++k) {
      const int x = cx + (k == 0) - (k == 1), z = cz + (k == 2) - (k == 3);
      if (x < 0 || z < 0 || x >= width_ || z >= height_) continue;
      const int j = index(x, z);
      if (seen[j] || blocked[j]) continue;
      seen[j] = 1;
      q.push(j);
    }
  }
  return std::nullopt;
}

}  // namespace droidlet::geometry
