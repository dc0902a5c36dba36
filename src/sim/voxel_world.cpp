// VoxelWorld: dense block storage, strict JSON construction, mobs, change tracking, report.
#include "droidlet/sim/voxel_world.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet::sim {

using namespace droidlet::geometry;  // block names
namespace {

constexpr std::size_t kMaxCells = std::size_t{1} << 24;  // 16M cells: far beyond any scenario

std::string point_text(const Eigen::Vector3i& p) {
  return "[" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + "]";
}

// Cells of one {from, to} box and of all listed blocks together: a scenario lists what it
// builds, it does not fill the world (the ground does that).
constexpr std::int64_t kMaxBoxCells = std::int64_t{1} << 18;
constexpr std::size_t kMaxListedBlocks = std::size_t{1} << 20;
// Coordinates beyond this are refused before any arithmetic on them can overflow an int.
constexpr std::int64_t kMaxCoordinate = 1'000'000;

Eigen::Vector3i read_point(const nlohmann::json& v, const std::string& path) {
  bool ok = v.is_array() && v.size() == 3;
  if (ok)
    for (const auto& e : v)
      ok = ok && (e.is_number_integer() || (e.is_number_float() && std::floor(e.get<double>()) == e.get<double>()));
  if (!ok) throw ConfigError(path, "expected 3 integers, got " + v.dump());
  Eigen::Vector3i p;
  for (int i = 0; i < 3; ++i)
    p[i] = static_cast<int>(json_int_in(v[static_cast<std::size_t>(i)], json_path(path, static_cast<std::size_t>(i)),
                                        -kMaxCoordinate, kMaxCoordinate));
  return p;
}

std::string read_block_name(const nlohmann::json& v, const std::string& path) {
  auto name = ConfigReader::convert<std::string>(v, path);
  auto b = parse_block(name);
  if (!b) throw ConfigError(path, b.error().message);
  return b->name();
}

// The world being built, for bounds checks while reading.
struct Builder {
  VoxelWorld& w;
  Eigen::Vector3i point(const nlohmann::json& v, const std::string& path) const {
    Eigen::Vector3i p = read_point(v, path);
    if (!w.in_bounds(p))
      throw ConfigError(path, "point " + point_text(p) + " is outside the world bounds [" +
                                  point_text(w.bounds_min()) + ", " + point_text(w.bounds_max()) + "]");
    return p;
  }
  const nlohmann::json& array(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_array()) throw ConfigError(path, "expected array, got " + json_type_name(v));
    return v;
  }
  // One `blocks` entry: {"at", "block"} or {"from", "to", "block"}.
  std::vector<PlacedBlock> block_entry(const nlohmann::json& v, const std::string& path) const {
    ConfigReader r(v, path);
    const nlohmann::json* at = r.raw("at");
    const nlohmann::json* from = r.raw("from");
    const nlohmann::json* to = r.raw("to");
    const nlohmann::json* block = r.raw("block");
    r.finish();
    if (!block) throw ConfigError(json_path(path, "block"), "required key is missing");
    const std::string name = read_block_name(*block, json_path(path, "block"));
    std::vector<PlacedBlock> out;
    if (at) {
      if (from || to) throw ConfigError(path, "give either `at` or `from` and `to`, not both");
      out.push_back({point(*at, json_path(path, "at")), name});
      return out;
    }
    if (!from || !to)
      throw ConfigError(path, std::string("required key is missing: ") + (from ? "to" : to ? "from" : "at (or from and to)"));
    Eigen::Vector3i a = point(*from, json_path(path, "from")), b = point(*to, json_path(path, "to"));
    Eigen::Vector3i lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    const Eigen::Matrix<std::int64_t, 3, 1> extent = (hi - lo).cast<std::int64_t>() + Eigen::Matrix<std::int64_t, 3, 1>::Ones();
    if (extent.prod() > kMaxBoxCells)
      throw ConfigError(path, "the box holds " + std::to_string(extent.prod()) + " cells; at most " +
                                  std::to_string(kMaxBoxCells) + " per box");
    out.reserve(static_cast<std::size_t>(extent.prod()));
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) out.push_back({{x, y, z}, name});
    return out;
  }
  std::vector<PlacedBlock> blocks(const nlohmann::json& v, const std::string& path) const {
    std::vector<PlacedBlock> out;
    const auto& arr = array(v, path);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      auto part = block_entry(arr[i], json_path(path, i));
      if (out.size() + part.size() > kMaxListedBlocks)
        throw ConfigError(json_path(path, i), "more than " + std::to_string(kMaxListedBlocks) + " blocks listed");
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  }
};

}  // namespace

Eigen::Vector3d WorldObject::centroid() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& b : blocks) sum += b.at.cast<double>();
  return blocks.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(blocks.size()));
}

double Player::yaw() const {
  if (!look_at) return 0;
  const Eigen::Vector3i d = *look_at - at;
  if (d.x() == 0 && d.z() == 0) return 0;
  return yaw_towards(d.x(), d.z());
}

double Player::pitch() const {
  if (!look_at) return 0;
  const Eigen::Vector3d d = look_at->cast<double>() + Eigen::Vector3d::Constant(0.5) - eye();
  return std::atan2(d.y(), std::hypot(d.x(), d.z()));
}

Eigen::Vector3i read_cell(const nlohmann::json& value, const std::string& path, const VoxelView* world) {
  const Eigen::Vector3i p = read_point(value, path);
  if (world && !world->in_bounds(p))
    throw ConfigError(path, "point " + point_text(p) + " is outside the world bounds [" +
                                point_text(world->bounds_min()) + ", " + point_text(world->bounds_max()) + "]");
  return p;
}

std::string top_down_view(const VoxelWorld& world, const Eigen::Vector3i& centre, int radius) {
  std::string out;
  const int top = world.ground_top();
  auto column = [&](int x, int z) -> char {
    if (world.agent().at.x() == x && world.agent().at.z() == z) return 'A';
    for (const auto& p : world.players())
      if (p.at.x() == x && p.at.z() == z) return 'P';
    for (const auto& m : world.mobs())
      if (m.at.x() == x && m.at.z() == z) return 'm';
    for (int y = world.bounds_max().y(); y > top; --y) {
      const BlockId id = world.id_at({x, y, z});
      if (id == kAirId) continue;
      const char c = material_of(id)[0];
      return id % kColourSlots ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    }
    if (top >= world.bounds_min().y() && !world.solid({x, top, z})) return '_';
    return '.';
  };
  for (int z = centre.z() - radius; z <= centre.z() + radius; ++z) {
    for (int x = centre.x() - radius; x <= centre.x() + radius; ++x)
      out += world.in_bounds({x, centre.y(), z}) ? column(x, z) : ' ';
    out += '\n';
  }
  out += "A agent, P player, m mob, letters: top block (upper case: coloured), . ground, _ dug\n";
  return out;
}

nlohmann::json to_json_point(const Eigen::Vector3i& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

VoxelWorld::VoxelWorld() : VoxelWorld({-16, 54, -16}, {15, 85, 15}) { set_ground(62, "dirt", "grass"); }

VoxelWorld::VoxelWorld(const Eigen::Vector3i& min, const Eigen::Vector3i& max) : min_(min), max_(max) {
  if ((max.array() < min.array()).any())
    throw LogicError("VoxelWorld: bounds max " + point_text(max) + " is below min " + point_text(min));
  dims_ = max - min + Eigen::Vector3i::Ones();
  const double volume = static_cast<double>(dims_.x()) * dims_.y() * dims_.z();
  if (volume > static_cast<double>(kMaxCells))
    throw LogicError("VoxelWorld: bounds hold " + std::to_string(static_cast<long long>(volume)) +
                     " cells; at most " + std::to_string(kMaxCells) + " are allowed");
  cells_.assign(static_cast<std::size_t>(volume), kAirId);
  start_ = cells_;
  ground_top_ = min.y() - 1;
}

void VoxelWorld::set_ground(int top, const std::string& block, const std::string& surface) {
  const BlockId fill = block_id(block), surf = block_id(surface);
  ground_top_ = top;
  for (int y = min_.y(); y <= std::min(top, max_.y()); ++y)
    for (int z = min_.z(); z <= max_.z(); ++z)
      for (int x = min_.x(); x <= max_.x(); ++x) {
        const std::size_t i = index({x, y, z});
        cells_[i] = start_[i] = (y == top ? surf : fill);
      }
}

std::string VoxelWorld::block_at(const Eigen::Vector3i& cell) const { return block_name(id_at(cell)); }

void VoxelWorld::set_block(const Eigen::Vector3i& cell, const std::string& block, const std::string& cause) {
  set_block_id(cell, block_id(block), cause);
}

void VoxelWorld::set_block_id(const Eigen::Vector3i& cell, BlockId id, const std::string& cause) {
  if (!in_bounds_fast(cell))
    throw LogicError("VoxelWorld::set_block: cell " + point_text(cell) + " is outside the world");
  block_name(id);  // validates the id
  const std::size_t i = index(cell);
  if (cells_[i] == id) return;
  log_.push_back({cell, block_name(cells_[i]), block_name(id), cause});
  cells_[i] = id;
  dirty_.insert(i);
}

void VoxelWorld::mark_start() {
  start_ = cells_;
  dirty_.clear();
  log_.clear();
  agent_start_ = agent_.at;
}

void VoxelWorld::add_object(WorldObject object) {
  for (auto& b : object.blocks) {
    b.block = canonical_block(b.block);
    set_block(b.at, b.block);
  }
  objects_.push_back(std::move(object));
}

std::int64_t VoxelWorld::spawn_mob(const std::string& type, const Eigen::Vector3i& at,
                                   std::vector<Eigen::Vector3i> path, bool loop) {
  if (type.empty()) throw LogicError("VoxelWorld::spawn_mob: empty mob type");
  if (!in_bounds(at)) throw LogicError("VoxelWorld::spawn_mob: " + point_text(at) + " is outside the world");
  for (const auto& p : path)
    if (!in_bounds(p)) throw LogicError("VoxelWorld::spawn_mob: path point " + point_text(p) + " is outside the world");
  Mob m;
  m.eid = next_eid_++;
  m.type = type;
  m.at = at;
  m.path = std::move(path);
  m.loop = loop;
  mobs_.push_back(std::move(m));
  return mobs_.back().eid;
}

std::int64_t VoxelWorld::add_player(const std::string& name, const Eigen::Vector3i& at,
                                    std::optional<Eigen::Vector3i> look_at) {
  if (player(name)) throw LogicError("VoxelWorld::add_player: a player called '" + name + "' exists");
  players_.push_back({next_eid_++, name, at, look_at});
  return players_.back().eid;
}

const Player* VoxelWorld::player(const std::string& name) const {
  for (const auto& p : players_)
    if (p.name == name) return &p;
  return nullptr;
}

void VoxelWorld::move_player(const std::string& name, const Eigen::Vector3i& at) {
  auto* p = const_cast<Player*>(player(name));
  if (!p) throw NotFoundError("no player called '" + name + "'");
  p->at = at;
}

void VoxelWorld::set_player_look(const std::string& name, const Eigen::Vector3i& target) {
  auto* p = const_cast<Player*>(player(name));
  if (!p) throw NotFoundError("no player called '" + name + "'");
  p->look_at = target;
}

void VoxelWorld::step() {
  ++steps_;
  for (auto& m : mobs_) {
    if (m.path.empty()) continue;
    if (m.next >= m.path.size()) {
      if (!m.loop) continue;
      m.next = 0;
    }
    m.at = m.path[m.next++];
  }
}

Eigen::Vector3i VoxelWorld::cell_of(std::size_t i) const {
  const int x = static_cast<int>(i % static_cast<std::size_t>(dims_.x()));
  const std::size_t rest = i / static_cast<std::size_t>(dims_.x());
  const int z = static_cast<int>(rest % static_cast<std::size_t>(dims_.z()));
  const int y = static_cast<int>(rest / static_cast<std::size_t>(dims_.z()));
  return min_ + Eigen::Vector3i(x, y, z);
}

std::vector<CellChange> VoxelWorld::changes() const {
  std::vector<std::size_t> idx;
  for (std::size_t i : dirty_)
    if (cells_[i] != start_[i]) idx.push_back(i);
  std::vector<CellChange> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back({cell_of(i), block_name(start_[i]), block_name(cells_[i])});
  std::sort(out.begin(), out.end(), [](const CellChange& a, const CellChange& b) {
    return std::tie(a.at.x(), a.at.y(), a.at.z()) < std::tie(b.at.x(), b.at.y(), b.at.z());
  });
  return out;
}

std::size_t VoxelWorld::changed_count() const {
  std::size_t n = 0;
  for (std::size_t i : dirty_) n += cells_[i] != start_[i];
  return n;
}

std::vector<VoxelChange> VoxelWorld::changes_since(std::size_t& cursor) const {
  if (cursor > log_.size()) cursor = log_.size();
  std::vector<VoxelChange> out(log_.begin() + static_cast<std::ptrdiff_t>(cursor), log_.end());
  cursor = log_.size();
  return out;
}

std::optional<Eigen::Vector3i> VoxelWorld::first_block_on_ray(const Eigen::Vector3d& from,
                                                               const Eigen::Vector3d& direction,
                                                               double max_distance) const {
  return first_solid_on_ray(from, direction, max_distance);
}

std::vector<PlacedBlock> VoxelWorld::blocks_above_ground() const {
  std::vector<PlacedBlock> out;
  const int y0 = std::max(ground_top_ + 1, min_.y());
  for (int x = min_.x(); x <= max_.x(); ++x)
    for (int y = y0; y <= max_.y(); ++y)
      for (int z = min_.z(); z <= max_.z(); ++z) {
        const BlockId id = cells_[index({x, y, z})];
        if (id != kAirId) out.push_back({{x, y, z}, block_name(id)});
      }
  return out;
}

std::int64_t VoxelWorld::add_item(const std::string& item, int count, const Eigen::Vector3i& cell) {
  auto b = geometry::parse_block(item);
  if (!b || b->id == geometry::kAirId) throw ConfigError("item", "'" + item + "' is not an item (a block name other than air)");
  if (count < 1) throw ConfigError("count", "must be at least 1, got " + std::to_string(count));
  if (!in_bounds(cell)) throw ConfigError("at", point_text(cell) + " is outside the world");
  for (auto& st : items_)
    if (st.at == cell && st.item == b->name()) {
      st.count += count;
      return st.eid;
    }
  items_.push_back({next_eid_++, b->name(), count, cell});
  return items_.back().eid;
}

std::optional<ItemStack> VoxelWorld::take_item(const Eigen::Vector3i& cell) {
  for (auto it = items_.begin(); it != items_.end(); ++it)
    if (it->at == cell) {
      ItemStack st = *it;
      items_.erase(it);
      return st;
    }
  return std::nullopt;
}

nlohmann::json VoxelWorld::report_json() const {
  using nlohmann::json;
  json players = json::array(), mobs = json::array(), blocks = json::array(), changes_j = json::array();
  json items = json::array(), inventory = json::object();
  for (const auto& st : items_) items.push_back({{"item", st.item}, {"count", st.count}, {"at", to_json_point(st.at)}});
  for (const auto& [name, n] : agent_.inventory) inventory[name] = n;
  for (const auto& p : players_) players.push_back({{"name", p.name}, {"at", to_json_point(p.at)}});
  for (const auto& m : mobs_) mobs.push_back({{"type", m.type}, {"at", to_json_point(m.at)}});
  for (const auto& b : blocks_above_ground()) blocks.push_back({{"at", to_json_point(b.at)}, {"block", b.block}});
  for (const auto& c : changes())
    changes_j.push_back({{"at", to_json_point(c.at)}, {"before", c.before}, {"after", c.after}});
  return {{"agent", {{"at", to_json_point(agent_.at)}, {"yaw", agent_.yaw}, {"pitch", agent_.pitch}, {"inventory", inventory}}},
          {"players", players},
          {"mobs", mobs},
          {"items", items},
          {"blocks", blocks},
          {"changes", changes_j}};
}

VoxelWorld VoxelWorld::from_json(const nlohmann::json& world, const std::string& path) {
  ConfigReader top(world, path);
  // Take every known key first so that a typo is reported before anything else.
  const nlohmann::json* bounds_j = top.raw("bounds");
  const nlohmann::json* ground_j = top.raw("ground");
  const nlohmann::json* blocks_j = top.raw("blocks");
  const nlohmann::json* objects_j = top.raw("objects");
  const nlohmann::json* mobs_j = top.raw("mobs");
  const nlohmann::json* items_j = top.raw("items");
  const nlohmann::json* players_j = top.raw("players");
  const nlohmann::json* agent_j = top.raw("agent");
  top.finish();
  Eigen::Vector3i lo{-16, 54, -16}, hi{15, 85, 15};
  if (const auto* b = bounds_j) {
    const std::string bp = json_path(path, "bounds");
    if (!b->is_array() || b->size() != 2)
      throw ConfigError(bp, "expected two corners [[x, y, z], [x, y, z]], got " + b->dump());
    lo = read_point((*b)[0], json_path(bp, 0));
    hi = read_point((*b)[1], json_path(bp, 1));
    if ((hi.array() < lo.array()).any())
      throw ConfigError(bp, "the second corner " + point_text(hi) + " must not be below the first " + point_text(lo));
    const double volume = (hi - lo + Eigen::Vector3i::Ones()).cast<double>().prod();
    if (volume > static_cast<double>(kMaxCells))
      throw ConfigError(bp, "the world would hold " + std::to_string(static_cast<long long>(volume)) +
                                " cells; at most " + std::to_string(kMaxCells) + " are allowed");
  }
  VoxelWorld w(lo, hi);
  Builder in{w};

  // Ground.
  int top_y = 62;
  std::string fill = "dirt", surface = "grass";
  if (const auto* g = ground_j) {
    const std::string gp = json_path(path, "ground");
    ConfigReader r(*g, gp);
    // Read as a 64-bit value first: 2^31 must be refused, not wrap into a world without ground.
    if (const auto* t = r.raw("top"))
      top_y = static_cast<int>(json_int_in(*t, json_path(gp, "top"), -kMaxCoordinate, kMaxCoordinate));
    if (const auto* v = r.raw("block")) fill = read_block_name(*v, json_path(gp, "block"));
    if (const auto* v = r.raw("surface")) surface = read_block_name(*v, json_path(gp, "surface"));
    r.finish();
    if (top_y >= hi.y())
      throw ConfigError(json_path(gp, "top"), "the ground top " + std::to_string(top_y) +
                                                  " must be below the top of the world (" + std::to_string(hi.y()) + ")");
  }
  // Custom bounds without a ground section: the default ground only where it fits.
  if (!ground_j && top_y >= hi.y()) top_y = lo.y() - 1;
  w.set_ground(top_y, fill, surface);

  if (const auto* b = blocks_j)
    for (const auto& pb : in.blocks(*b, json_path(path, "blocks"))) w.set_block(pb.at, pb.block);

  if (const auto* objs = objects_j) {
    const std::string op = json_path(path, "objects");
    const auto& arr = in.array(*objs, op);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string p = json_path(op, i);
      ConfigReader r(arr[i], p);
      WorldObject o;
      const nlohmann::json* blocks = r.raw("blocks");
      r.get("tags", o.tags).get("name", o.name).get("colour", o.colour);
      r.finish();
      if (!blocks) throw ConfigError(json_path(p, "blocks"), "required key is missing");
      o.blocks = in.blocks(*blocks, json_path(p, "blocks"));
      if (o.blocks.empty()) throw ConfigError(json_path(p, "blocks"), "an object needs at least one block");
      if (!o.colour.empty()) {
        if (!is_colour(o.colour))
          throw ConfigError(json_path(p, "colour"), "'" + o.colour + "' is not a colour");
        o.colour = normalise_block_name(o.colour);
      }
      w.add_object(std::move(o));
    }
  }

  if (const auto* mobs = mobs_j) {
    const std::string mp = json_path(path, "mobs");
    const auto& arr = in.array(*mobs, mp);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string p = json_path(mp, i);
      ConfigReader r(arr[i], p);
      std::string type;
      bool loop = false;
      r.require("type", type).get("loop", loop);
      const nlohmann::json* at = r.raw("at");
      const nlohmann::json* pathj = r.raw("path");
      r.finish();
      if (type.empty()) throw ConfigError(json_path(p, "type"), "must not be empty");
      std::vector<Eigen::Vector3i> pts;
      if (pathj) {
        const std::string pp = json_path(p, "path");
        const auto& pa = in.array(*pathj, pp);
        for (std::size_t k = 0; k < pa.size(); ++k) pts.push_back(in.point(pa[k], json_path(pp, k)));
      }
      if (!at && pts.empty()) throw ConfigError(json_path(p, "at"), "required key is missing");
      const Eigen::Vector3i start = at ? in.point(*at, json_path(p, "at")) : pts.front();
      w.spawn_mob(type, start, std::move(pts), loop);
    }
  }

  if (const auto* players = players_j) {
    const std::string pp = json_path(path, "players");
    const auto& arr = in.array(*players, pp);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string p = json_path(pp, i);
      ConfigReader r(arr[i], p);
      std::string name;
      r.require("name", name);
      const nlohmann::json* at = r.raw("at");
      const nlohmann::json* look = r.raw("look_at");
      r.finish();
      if (name.empty()) throw ConfigError(json_path(p, "name"), "must not be empty");
      if (w.player(name)) throw ConfigError(json_path(p, "name"), "a player called '" + name + "' is listed twice");
      if (!at) throw ConfigError(json_path(p, "at"), "required key is missing");
      std::optional<Eigen::Vector3i> look_at;
      if (look) look_at = in.point(*look, json_path(p, "look_at"));
      w.add_player(name, in.point(*at, json_path(p, "at")), look_at);
    }
  }

  if (const auto* items = items_j) {
    const std::string ip = json_path(path, "items");
    if (!items->is_array()) throw ConfigError(ip, "expected an array of {item, count, at}");
    for (std::size_t i = 0; i < items->size(); ++i) {
      const std::string p = json_path(ip, i);
      ConfigReader r((*items)[i], p);
      std::string item;
      int count = 1;
      r.get("item", item).get("count", count);
      const nlohmann::json* at = r.raw("at");
      r.finish();
      if (!at) throw ConfigError(json_path(p, "at"), "required key is missing");
      const Eigen::Vector3i cell = in.point(*at, json_path(p, "at"));
      try {
        w.add_item(item, count, cell);
      } catch (const ConfigError& e) {
        const std::string m = e.what();
        throw ConfigError(json_path(p, e.path()), m.substr(std::min(m.size(), e.path().size() + 2)));
      }
    }
  }

  if (const auto* a = agent_j) {
    const std::string ap = json_path(path, "agent");
    ConfigReader r(*a, ap);
    const nlohmann::json* at = r.raw("at");
    r.get("yaw", w.agent_.yaw).get("pitch", w.agent_.pitch).get("holding", w.agent_.holding);
    r.finish();
    if (at) w.agent_.at = in.point(*at, json_path(ap, "at"));
    if (w.solid(w.agent_.at))
      throw ConfigError(json_path(ap, "at"), "the agent would stand inside a block (" + w.block_at(w.agent_.at) + ")");
  } else if (!w.in_bounds(w.agent_.at) || w.solid(w.agent_.at)) {
    throw ConfigError(json_path(path, "agent"), "the default agent cell " + point_text(w.agent_.at) +
                                                    " is outside the world or inside a block; give agent.at");
  }
  w.mark_start();
  return w;
}

}  // namespace droidlet::sim
