// 3-D A* with dense per-call tables over the world's bounds (a 32^3 world is 32k cells), an
// admissible octile-style heuristic and a binary heap with lazy deletion.
#include "droidlet/geometry/voxel_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>

namespace droidlet::geometry {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kSqrt3 = 1.7320508075688772;

// Exact cost of the cheapest 26-connected move sequence in free space.
double octile(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  int d[3] = {std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(d, d + 3);
  return (kSqrt3 - kSqrt2) * d[0] + (kSqrt2 - 1) * d[1] + d[2];
}

struct Node {
  double f;
  double g;
  std::uint32_t index;
  // Equal f: the deeper node first, which cuts the plateau of ties open space produces.
  bool operator>(const Node& o) const { return f > o.f || (f == o.f && g < o.g); }
};

struct Offsets {
  Eigen::Vector3i d[26];
  double cost[26];
  Offsets() {
    int n = 0;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          const int k = std::abs(x) + std::abs(y) + std::abs(z);
          if (k == 0) continue;
          d[n] = {x, y, z};
          cost[n++] = k == 1 ? 1.0 : k == 2 ? kSqrt2 : kSqrt3;
        }
  }
};

Result<VoxelPath> search(const VoxelView& view, const Eigen::Vector3i& start,
                         const std::function<bool(const Eigen::Vector3i&)>& is_goal, const Eigen::Vector3i& hint,
                         const VoxelPathOptions& options) {
  if (!view.in_bounds(start)) return fail(ErrorCode::kInvalidArgument, "the start is outside the world");
  static const Offsets kOff;
  const Eigen::Vector3i lo = view.bounds_min(), hi = view.bounds_max();
  const Eigen::Vector3i dims = hi - lo + Eigen::Vector3i::Ones();
  const std::size_t volume = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  auto index = [&](const Eigen::Vector3i& c) {
    return static_cast<std::uint32_t>((static_cast<std::size_t>(c.y() - lo.y()) * dims.z() + (c.z() - lo.z())) * dims.x() +
                                      (c.x() - lo.x()));
  };
  auto cell = [&](std::uint32_t i) {
    const int x = static_cast<int>(i % dims.x());
    const std::uint32_t r = i / dims.x();
    return Eigen::Vector3i(lo.x() + x, lo.y() + static_cast<int>(r / dims.z()), lo.z() + static_cast<int>(r % dims.z()));
  };
  // Per-thread tables stamped with a generation so they need no clearing between calls.
  thread_local std::vector<double> g;
  thread_local std::vector<std::uint32_t> parent, stamp;
  thread_local std::uint32_t generation = 0;
  if (g.size() < volume) {
    g.assign(volume, 0);
    parent.assign(volume, 0);
    stamp.assign(volume, 0);
  }
  if (++generation == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    generation = 1;
  }
  const std::uint32_t closed_mark = 0x80000000u;  // high bit of stamp = closed
  const std::uint32_t gen = generation & 0x7fffffffu;
  auto seen = [&](std::uint32_t i) { return (stamp[i] & 0x7fffffffu) == gen; };

  std::vector<Node> storage;
  storage.reserve(1024);
  std::priority_queue<Node, std::vector<Node>, std::greater<>> open(std::greater<>{}, std::move(storage));
  const std::uint32_t s = index(start);
  g[s] = 0;
  parent[s] = s;
  stamp[s] = gen;
  open.push({octile(start, hint), 0.0, s});
  std::size_t expanded = 0;
  while (!open.empty()) {
    const Node n = open.top();
    open.pop();
    if (stamp[n.index] & closed_mark) continue;
    stamp[n.index] |= closed_mark;
    const Eigen::Vector3i c = cell(n.index);
    if (is_goal(c)) {
      VoxelPath path;
      path.cost = g[n.index];
      path.expanded = expanded;
      for (std::uint32_t i = n.index;; i = parent[i]) {
        path.cells.push_back(cell(i));
        if (i == s) break;
      }
      std::reverse(path.cells.begin(), path.cells.end());
      return path;
    }
    if (++expanded > options.max_expansions)
      return fail(ErrorCode::kTimeout, "path search gave up after " + std::to_string(options.max_expansions) +
                                           " expanded cells");
    for (int k = 0; k < 26; ++k) {
      const Eigen::Vector3i nb = c + kOff.d[k];
      if ((nb.array() < lo.array()).any() || (nb.array() > hi.array()).any() || view.solid(nb)) continue;
      const std::uint32_t j = index(nb);
      const double ng = g[n.index] + kOff.cost[k];
      if (seen(j)) {
        if ((stamp[j] & closed_mark) || ng >= g[j] - 1e-12) continue;
      }
      stamp[j] = gen;
      g[j] = ng;
      parent[j] = n.index;
      open.push({ng + octile(nb, hint), ng, j});
    }
  }
  return fail(ErrorCode::kNotFound, "no path: the goal cannot be reached from the start");
}

}  // namespace

Result<VoxelPath> find_voxel_path(const VoxelView& view, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                                  const VoxelPathOptions& options) {
  if (!view.in_bounds(goal)) return fail(ErrorCode::kInvalidArgument, "the goal is outside the world");
  const double tol2 = options.goal_tolerance * options.goal_tolerance;
  if (tol2 == 0 && view.solid(goal))
    return fail(ErrorCode::kNotFound, "no path: the goal cell holds " + view.block_at(goal));
  return search(
      view, start,
      [&](const Eigen::Vector3i& c) { return (c - goal).cast<double>().squaredNorm() <= tol2 + 1e-9; }, goal,
      options);
}

Result<VoxelPath> find_voxel_path_to(const VoxelView& view, const Eigen::Vector3i& start,
                                     const std::function<bool(const Eigen::Vector3i&)>& is_goal,
                                     const Eigen::Vector3i& hint, const VoxelPathOptions& options) {
  return search(view, start, is_goal, hint, options);
}

}  // namespace droidlet::geometry
