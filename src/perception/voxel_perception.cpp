// Heuristic voxel perception: a pass-through of what the body senses plus two geometric
// computations (lines of sight, holes), all on the shared VoxelView.
#include "droidlet/perception/voxel_perception.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <tuple>

#include "droidlet/core/registry.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/geometry/block_types.hpp"

namespace droidlet::perception {
namespace {

using Key = std::tuple<int, int, int>;
Key key(const Eigen::Vector3i& c) { return {c.x(), c.y(), c.z()}; }

}  // namespace

Eigen::Vector3d Hole::centroid() const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& c : cells) s += c.cast<double>();
  return cells.empty() ? s : Eigen::Vector3d(s / static_cast<double>(cells.size()));
}

std::vector<Hole> find_holes(const VoxelView& view, const Eigen::Vector3i& near, int radius) {
  std::vector<Hole> holes;
  const int top = view.ground_top();
  const Eigen::Vector3i lo = view.bounds_min(), hi = view.bounds_max();
  if (top < lo.y() || radius < 0) return holes;
  // A cell belongs to a hole when it is air at or below the ground top; the search is
  // bounded to the ground layers around `near`.
  auto is_hole_cell = [&](const Eigen::Vector3i& c) { return c.y() <= top && view.in_bounds(c) && !view.solid(c); };
  std::set<Key> seen;
  const Eigen::Vector3i a = (near - Eigen::Vector3i::Constant(radius)).cwiseMax(lo);
  Eigen::Vector3i b = (near + Eigen::Vector3i::Constant(radius)).cwiseMin(hi);
  b.y() = std::min(b.y(), top);
  const Eigen::Vector3i axis[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int x = a.x(); x <= b.x(); ++x)
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const Eigen::Vector3i s(x, y, z);
        if (!is_hole_cell(s) || seen.count(key(s))) continue;
        Hole h;
        std::map<std::string, int> around;
        std::queue<Eigen::Vector3i> q;
        q.push(s);
        seen.insert(key(s));
        while (!q.empty()) {
          const Eigen::Vector3i c = q.front();
          q.pop();
          h.cells.push_back(c);
          for (const auto& d : axis) {
            const Eigen::Vector3i n = c + d;
            if (is_hole_cell(n)) {
              if (seen.insert(key(n)).second) q.push(n);
            } else if (view.solid(n)) {
              ++around[view.block_at(n)];
            }
          }
        }
        std::sort(h.cells.begin(), h.cells.end(),
                  [](const auto& p, const auto& q2) { return key(p) < key(q2); });
        h.min = h.max = h.cells.front();
        for (const auto& c : h.cells) {
          h.min = h.min.cwiseMin(c);
          h.max = h.max.cwiseMax(c);
        }
        h.fill_block = "dirt";
        int best = 0;
        for (const auto& [name, n] : around)
          if (n > best) {
            best = n;
            h.fill_block = name;
          }
        holes.push_back(std::move(h));
      }
  const Eigen::Vector3d p = near.cast<double>();
  std::stable_sort(holes.begin(), holes.end(), [&](const Hole& x, const Hole& y) {
    return (x.centroid() - p).squaredNorm() < (y.centroid() - p).squaredNorm();
  });
  return holes;
}

Eigen::Vector3d BlockObject::centroid() const {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& c : cells) s += c.cast<double>();
  return cells.empty() ? s : Eigen::Vector3d(s / static_cast<double>(cells.size()));
}

std::vector<BlockObject> block_objects_at(const VoxelView& view, const std::vector<Eigen::Vector3i>& seeds,
                                          std::size_t max_cells) {
  std::vector<BlockObject> out;
  std::set<Key> seen;
  const int top = view.ground_top();
  auto member = [&](const Eigen::Vector3i& c) { return c.y() > top && view.solid(c); };
  for (const auto& s : seeds) {
    if (!member(s) || seen.count(key(s))) continue;
    BlockObject o;
    std::queue<Eigen::Vector3i> q;
    q.push(s);
    seen.insert(key(s));
    while (!q.empty() && o.cells.size() < max_cells) {
      const Eigen::Vector3i c = q.front();
      q.pop();
      o.cells.push_back(c);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
            if ((dx || dy || dz) && member(n) && seen.insert(key(n)).second) q.push(n);
          }
    }
    std::sort(o.cells.begin(), o.cells.end(), [](const auto& a, const auto& b) { return key(a) < key(b); });
    o.min = o.max = o.cells.front();
    for (const auto& c : o.cells) {
      o.min = o.min.cwiseMin(c);
      o.max = o.max.cwiseMax(c);
      o.blocks.push_back(view.block_at(c));
    }
    out.push_back(std::move(o));
  }
  return out;
}

ObjectPercept block_object_percept(const BlockObject& object) {
  ObjectPercept o;
  o.label = "block_object";
  o.position = object.centroid();
  o.bounds = Eigen::AlignedBox3d(object.min.cast<double>(), object.max.cast<double>());
  std::map<std::string, int> colours;
  for (const auto& b : object.blocks) {
    const std::string c = geometry::colour_of(b);
    if (!c.empty()) ++colours[c];
  }
  int best = 0;
  for (const auto& [c, n] : colours)
    if (n > best) {
      best = n;
      o.colour = c;
    }
  return o;
}

ObjectPercept hole_percept(const Hole& hole) {
  ObjectPercept o;
  o.label = "hole";
  o.position = hole.centroid();
  o.bounds = Eigen::AlignedBox3d(hole.min.cast<double>(), hole.max.cast<double>());
  o.tags = {"hole"};
  o.properties = {"fill:" + hole.fill_block};
  return o;
}

std::optional<Eigen::Vector3d> player_attention(const VoxelView& view, const EntityState& player, double max_distance) {
  if (player.look_target) return player.look_target;
  const Eigen::Vector3d eye = player.position + Eigen::Vector3d(0.5, 1.5, 0.5);
  const Eigen::Vector3d dir = forward_of(player.yaw) * std::cos(player.pitch) + Eigen::Vector3d(0, std::sin(player.pitch), 0);
  if (auto hit = view.first_solid_on_ray(eye, dir, max_distance)) return hit->cast<double>();
  return std::nullopt;
}

void VoxelHeuristicPerception::Config::load(ConfigReader& r) {
  base.load(r);
  r.get("hole_radius", hole_radius).get("sight_distance", sight_distance).get("block_objects", block_objects);
  if (hole_radius < 0) throw ConfigError(json_path(r.path(), "hole_radius"), "must be >= 0");
  if (!(sight_distance > 0)) throw ConfigError(json_path(r.path(), "sight_distance"), "must be > 0");
}

VoxelHeuristicPerception::VoxelHeuristicPerception()
    : PerceptionModule("voxel/heuristic_perception", Config{}.base) {}

VoxelHeuristicPerception::VoxelHeuristicPerception(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "voxel/heuristic_perception" : args.name, config.base),
      config_(config) {}

PerceptionOutput VoxelHeuristicPerception::on_perceive(const PerceptionContext& ctx) {
  const Observation& obs = ctx.observation;
  PerceptionOutput out;
  out.frame_id = obs.frame_id;
  out.voxel_changes = obs.voxel_changes;
  out.entities = obs.entities;
  out.self = obs.self;
  if (!obs.voxels) return out;
  for (const auto& e : obs.entities) {
    if (e.kind != "player") continue;
    if (auto t = player_attention(*obs.voxels, e, config_.sight_distance)) out.attention.push_back({e.name, *t, "look"});
  }
  if (config_.block_objects && !obs.voxel_changes.empty()) {
    std::vector<Eigen::Vector3i> seeds;
    for (const auto& c : obs.voxel_changes) {
      seeds.push_back(c.cell);
      // A removed block may have split an object: its neighbours seed the pieces.
      if (c.after == "air")
        for (int a = 0; a < 3; ++a)
          for (int sgn : {-1, 1}) {
            Eigen::Vector3i n = c.cell;
            n[a] += sgn;
            seeds.push_back(n);
          }
    }
    nlohmann::json list = nlohmann::json::array();
    for (const auto& bo : block_objects_at(*obs.voxels, seeds)) {
      out.objects.push_back(block_object_percept(bo));
      nlohmann::json cells = nlohmann::json::array();
      for (const auto& c : bo.cells) cells.push_back({c.x(), c.y(), c.z()});
      list.push_back({{"cells", cells}, {"blocks", bo.blocks}});
    }
    if (!list.empty()) out.extra["block_objects"] = list;
  }
  if (config_.hole_radius > 0 && obs.self) {
    const Eigen::Vector3d p = obs.self->position;
    const Eigen::Vector3i near(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())),
                               static_cast<int>(std::lround(p.z())));
    for (const auto& h : find_holes(*obs.voxels, near, config_.hole_radius)) out.objects.push_back(hole_percept(h));
  }
  return out;
}

void register_voxel_perception(ComponentRegistry& registry) {
  registry.of<PerceptionModule>("perception module")
      .add<VoxelHeuristicPerception>("voxel/heuristic_perception",
                                     "Voxel block changes, entities, own pose, player attention and holes",
                                     {"heuristic", "voxel"});
}

}  // namespace droidlet::perception
