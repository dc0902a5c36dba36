// Shapes as predicates over small boxes; hollow versions are a solid minus its erosion, so a
// shell never has holes whatever the radius. Every result is shifted so its box starts at 0.
#include "droidlet/geometry/shapes.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/geometry/block_types.hpp"

namespace droidlet::geometry {
namespace {

constexpr int kMaxDim = 128;  // larger than any world; guards against runaway sizes

void check_dim(const char* shape, const char* what, int v, int min = 1) {
  if (v < min || v > kMaxDim)
    throw LogicError(std::string(shape) + ": " + what + " must be between " + std::to_string(min) + " and " +
                     std::to_string(kMaxDim) + ", got " + std::to_string(v));
}

// A dense occupancy grid over [lo, hi].
struct Grid {
  Eigen::Vector3i lo, hi, dims;
  std::vector<char> on;
  Grid(const Eigen::Vector3i& l, const Eigen::Vector3i& h) : lo(l), hi(h), dims(h - l + Eigen::Vector3i::Ones()) {
    on.assign(static_cast<std::size_t>(dims.prod()), 0);
  }
  bool inside(const Eigen::Vector3i& c) const { return (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all(); }
  std::size_t idx(const Eigen::Vector3i& c) const {
    const Eigen::Vector3i d = c - lo;
    return (static_cast<std::size_t>(d.y()) * dims.z() + d.z()) * dims.x() + d.x();
  }
  bool get(const Eigen::Vector3i& c) const { return inside(c) && on[idx(c)]; }
  template <class F>
  void fill(F&& pred) {
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int x = lo.x(); x <= hi.x(); ++x) on[idx({x, y, z})] = pred(Eigen::Vector3i(x, y, z)) ? 1 : 0;
  }
  // Cells whose every neighbour (along the axes `axes` marks) within `t` steps is on.
  Grid eroded(int t, const Eigen::Vector3i& axes) const {
    Grid g = *this;
    for (int k = 0; k < t; ++k) {
      Grid next = g;
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z)
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const Eigen::Vector3i c(x, y, z);
            if (!g.get(c)) continue;
            for (int a = 0; a < 3 && next.on[idx(c)]; ++a) {
              if (!axes[a]) continue;
              Eigen::Vector3i e = Eigen::Vector3i::Zero();
              e[a] = 1;
              if (!g.get(c + e) || !g.get(c - e)) next.on[idx(c)] = 0;
            }
          }
      g = std::move(next);
    }
    return g;
  }
  std::vector<ShapeBlock> blocks(const std::string& block, const Grid* minus = nullptr) const {
    std::vector<ShapeBlock> out;
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          if (on[idx(c)] && !(minus && minus->get(c))) out.push_back({c, block});
        }
    return out;
  }
};

// Shifts blocks so their box starts at (0, 0, 0).
std::vector<ShapeBlock> normalised(std::vector<ShapeBlock> b) {
  if (b.empty()) return b;
  Eigen::Vector3i lo = b.front().offset;
  for (const auto& x : b) lo = lo.cwiseMin(x.offset);
  for (auto& x : b) x.offset -= lo;
  return b;
}

// Maps plane coordinates (u across, v up/along, w thickness) into a 3-D offset.
Eigen::Vector3i in_plane(Orientation o, int u, int v, int w) {
  switch (o) {
    case Orientation::kXY: return {u, v, w};
    case Orientation::kYZ: return {w, v, u};
    case Orientation::kXZ: return {u, w, v};
  }
  return {u, v, w};
}

Eigen::Vector3i plane_axes(Orientation o) {
  switch (o) {
    case Orientation::kXY: return {1, 1, 0};
    case Orientation::kYZ: return {0, 1, 1};
    case Orientation::kXZ: return {1, 0, 1};
  }
  return {1, 1, 0};
}

// A flat shape from a 2-D predicate over [lo, hi]^2, extruded `thickness` cells.
std::vector<ShapeBlock> planar(int lo, int hi, int thickness, Orientation o, const std::string& block,
                               const std::function<bool(int, int)>& pred) {
  std::vector<ShapeBlock> out;
  for (int v = lo; v <= hi; ++v)
    for (int u = lo; u <= hi; ++u)
      if (pred(u, v))
        for (int w = 0; w < thickness; ++w) out.push_back({in_plane(o, u, v, w), block});
  return normalised(std::move(out));
}

std::string key_of(const std::string& name) {
  std::string k;
  for (char c : name) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '_' || c == '-') continue;
    k += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return k;
}

}  // namespace

Result<Orientation> parse_orientation(const std::string& text) {
  const std::string k = key_of(text);
  if (k.empty() || k == "xy" || k == "yx" || k == "vertical" || k == "upright") return Orientation::kXY;
  if (k == "yz" || k == "zy") return Orientation::kYZ;
  if (k == "xz" || k == "zx" || k == "horizontal" || k == "flat") return Orientation::kXZ;
  return fail(ErrorCode::kInvalidArgument, "unknown orientation '" + text + "' (use xy, yz or xz)");
}

std::vector<ShapeBlock> cube(int size, const std::string& block) { return cuboid(size, size, size, block); }

std::vector<ShapeBlock> cuboid(int width, int height, int length, const std::string& block) {
  check_dim("cuboid", "width", width);
  check_dim("cuboid", "height", height);
  check_dim("cuboid", "length", length);
  const std::string b = geometry::canonical_block(block);
  std::vector<ShapeBlock> out;
  out.reserve(static_cast<std::size_t>(width) * height * length);
  for (int y = 0; y < height; ++y)
    for (int z = 0; z < length; ++z)
      for (int x = 0; x < width; ++x) out.push_back({{x, y, z}, b});
  return out;
}

std::vector<ShapeBlock> sphere(int radius, const std::string& block) { return ellipsoid(radius, radius, radius, block); }

std::vector<ShapeBlock> ellipsoid(int rx, int ry, int rz, const std::string& block) {
  check_dim("ellipsoid", "radius", rx);
  check_dim("ellipsoid", "radius", ry);
  check_dim("ellipsoid", "radius", rz);
  const std::string b = geometry::canonical_block(block);
  Grid g({-rx, -ry, -rz}, {rx, ry, rz});
  g.fill([&](const Eigen::Vector3i& c) {
    const double x = double(c.x()) / rx, y = double(c.y()) / ry, z = double(c.z()) / rz;
    return x * x + y * y + z * z <= 1.0 + 1e-9;
  });
  return normalised(g.blocks(b));
}

std::vector<ShapeBlock> hollow_cube(int size, int thickness, const std::string& block) {
  check_dim("hollow cube", "size", size);
  check_dim("hollow cube", "thickness", thickness);
  const std::string b = geometry::canonical_block(block);
  std::vector<ShapeBlock> out;
  for (int y = 0; y < size; ++y)
    for (int z = 0; z < size; ++z)
      for (int x = 0; x < size; ++x) {
        const int edge = std::min({x, y, z, size - 1 - x, size - 1 - y, size - 1 - z});
        if (edge < thickness) out.push_back({{x, y, z}, b});
      }
  return out;
}

std::vector<ShapeBlock> hollow_sphere(int radius, int thickness, const std::string& block) {
  check_dim("hollow sphere", "radius", radius);
  check_dim("hollow sphere", "thickness", thickness);
  const std::string b = geometry::canonical_block(block);
  Grid g({-radius, -radius, -radius}, {radius, radius, radius});
  const double r2 = double(radius) * radius + 1e-9;
  g.fill([&](const Eigen::Vector3i& c) { return c.cast<double>().squaredNorm() <= r2; });
  const Grid inner = g.eroded(thickness, {1, 1, 1});
  return normalised(g.blocks(b, &inner));
}

std::vector<ShapeBlock> square(int size, Orientation o, const std::string& block) {
  check_dim("square", "size", size);
  return planar(0, size - 1, 1, o, geometry::canonical_block(block), [](int, int) { return true; });
}

std::vector<ShapeBlock> disk(int radius, Orientation o, const std::string& block) {
  check_dim("disk", "radius", radius);
  const double r2 = double(radius) * radius + 1e-9;
  return planar(-radius, radius, 1, o, geometry::canonical_block(block),
                [&](int u, int v) { return double(u) * u + double(v) * v <= r2; });
}

std::vector<ShapeBlock> circle(int radius, int thickness, Orientation o, const std::string& block) {
  check_dim("circle", "radius", radius);
  check_dim("circle", "thickness", thickness);
  const std::string b = geometry::canonical_block(block);
  Grid g(in_plane(o, -radius, -radius, 0), in_plane(o, radius, radius, 0));
  const double r2 = double(radius) * radius + 1e-9;
  g.fill([&](const Eigen::Vector3i& c) { return c.cast<double>().squaredNorm() <= r2; });
  const Grid inner = g.eroded(thickness, plane_axes(o));
  return normalised(g.blocks(b, &inner));
}

std::vector<ShapeBlock> triangle(int size, int thickness, Orientation o, const std::string& block) {
  check_dim("triangle", "size", size);
  check_dim("triangle", "thickness", thickness);
  // Row v spans [v, size-1-v]: a base of `size` cells narrowing by one on each side per row.
  return planar(0, size - 1, thickness, o, geometry::canonical_block(block),
                [&](int u, int v) { return u >= v && u <= size - 1 - v; });
}

std::vector<ShapeBlock> wall(int height, int length, int thickness, Orientation o, const std::string& block) {
  check_dim("wall", "height", height);
  check_dim("wall", "length", length);
  check_dim("wall", "thickness", thickness);
  if (o == Orientation::kXZ) throw LogicError("wall: a wall stands upright; use orientation xy or yz");
  const std::string b = geometry::canonical_block(block);
  std::vector<ShapeBlock> out;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < length; ++u)
      for (int w = 0; w < thickness; ++w) out.push_back({in_plane(o, u, v, w), b});
  return out;
}

std::vector<ShapeBlock> tower(int height, int base, const std::string& block) {
  check_dim("tower", "height", height);
  check_dim("tower", "base", base);
  return cuboid(base, height, base, block);
}

std::vector<ShapeBlock> pyramid(int base, const std::string& block) {
  check_dim("pyramid", "base", base);
  const std::string b = geometry::canonical_block(block);
  std::vector<ShapeBlock> out;
  for (int y = 0; 2 * y < base; ++y)
    for (int z = y; z < base - y; ++z)
      for (int x = y; x < base - y; ++x) out.push_back({{x, y, z}, b});
  return out;
}

std::vector<ShapeBlock> arch(int size, int distance, Orientation o, const std::string& block) {
  check_dim("arch", "size", size);
  check_dim("arch", "distance", distance);
  if (o == Orientation::kXZ) throw LogicError("arch: an arch stands upright; use orientation xy or yz");
  const std::string b = geometry::canonical_block(block);
  std::vector<ShapeBlock> out;
  const int span = distance + 2;
  for (int v = 0; v < size; ++v) {
    out.push_back({in_plane(o, 0, v, 0), b});
    out.push_back({in_plane(o, span - 1, v, 0), b});
  }
  for (int u = 0; u < span; ++u) out.push_back({in_plane(o, u, size, 0), b});
  return out;
}

std::vector<ShapeBlock> dome(int radius, int thickness, const std::string& block) {
  check_dim("dome", "radius", radius);
  check_dim("dome", "thickness", thickness);
  std::vector<ShapeBlock> shell = hollow_sphere(radius, thickness, block);
  // hollow_sphere's offsets start at 0, so the centre layer is y == radius.
  std::vector<ShapeBlock> out;
  for (auto& s : shell)
    if (s.offset.y() >= radius) out.push_back(s);
  return normalised(std::move(out));
}

// --- Schematic

Schematic::Schematic(std::vector<ShapeBlock> blocks, const Eigen::Vector3i& origin)
    : blocks_(std::move(blocks)), origin_(origin) {}

Schematic Schematic::from_cells(const std::vector<std::pair<Eigen::Vector3i, std::string>>& cells) {
  if (cells.empty()) return {};
  Eigen::Vector3i lo = cells.front().first;
  for (const auto& c : cells) lo = lo.cwiseMin(c.first);
  std::vector<ShapeBlock> b;
  b.reserve(cells.size());
  for (const auto& c : cells) b.push_back({c.first - lo, geometry::canonical_block(c.second)});
  return Schematic(std::move(b), lo);
}

Eigen::Vector3i Schematic::bbox_min() const {
  if (blocks_.empty()) return origin_;
  Eigen::Vector3i lo = blocks_.front().offset;
  for (const auto& b : blocks_) lo = lo.cwiseMin(b.offset);
  return origin_ + lo;
}

Eigen::Vector3i Schematic::bbox_max() const {
  if (blocks_.empty()) return origin_;
  Eigen::Vector3i hi = blocks_.front().offset;
  for (const auto& b : blocks_) hi = hi.cwiseMax(b.offset);
  return origin_ + hi;
}

Eigen::Vector3i Schematic::dims() const {
  if (blocks_.empty()) return Eigen::Vector3i::Zero();
  return bbox_max() - bbox_min() + Eigen::Vector3i::Ones();
}

Schematic Schematic::translated(const Eigen::Vector3i& delta) const { return Schematic(blocks_, origin_ + delta); }

Schematic Schematic::placed_at(const Eigen::Vector3i& origin) const { return Schematic(blocks_, origin); }

Schematic Schematic::with_block(const std::string& block) const {
  const std::string b = geometry::canonical_block(block);
  std::vector<ShapeBlock> out = blocks_;
  for (auto& x : out) x.block = b;
  return Schematic(std::move(out), origin_);
}

std::vector<std::pair<Eigen::Vector3i, std::string>> Schematic::world_blocks() const {
  std::vector<std::pair<Eigen::Vector3i, std::string>> out;
  out.reserve(blocks_.size());
  for (const auto& b : blocks_) out.emplace_back(origin_ + b.offset, b.block);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.y(), a.first.z(), a.first.x()) < std::tie(b.first.y(), b.first.z(), b.first.x());
  });
  return out;
}

nlohmann::json Schematic::to_json() const {
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& b : blocks_)
    blocks.push_back({{"offset", {b.offset.x(), b.offset.y(), b.offset.z()}}, {"block", b.block}});
  return {{"origin", {origin_.x(), origin_.y(), origin_.z()}}, {"blocks", blocks}};
}

Schematic Schematic::from_json(const nlohmann::json& j, const std::string& path) {
  ConfigReader r(j, path);
  std::vector<int> origin{0, 0, 0};
  r.get("origin", origin);
  const nlohmann::json* blocks = r.raw("blocks");
  r.finish();
  if (origin.size() != 3) throw ConfigError(json_path(path, "origin"), "expected 3 integers");
  std::vector<ShapeBlock> out;
  if (blocks) {
    if (!blocks->is_array()) throw ConfigError(json_path(path, "blocks"), "expected array, got " + json_type_name(*blocks));
    for (std::size_t i = 0; i < blocks->size(); ++i) {
      const std::string p = json_path(json_path(path, "blocks"), i);
      ConfigReader br((*blocks)[i], p);
      std::vector<int> off;
      std::string block;
      br.require("offset", off).require("block", block);
      br.finish();
      if (off.size() != 3) throw ConfigError(json_path(p, "offset"), "expected 3 integers");
      auto bt = geometry::parse_block(block);
      if (!bt) throw ConfigError(json_path(p, "block"), bt.error().message);
      out.push_back({{off[0], off[1], off[2]}, bt->name()});
    }
  }
  return Schematic(std::move(out), {origin[0], origin[1], origin[2]});
}

// --- named shapes

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> kNames = {"cube",   "cuboid", "sphere",   "hollow cube", "hollow sphere",
                                                  "square", "circle", "disk",     "triangle",    "wall",
                                                  "tower",  "pyramid", "arch",    "dome",        "ellipsoid"};
  return kNames;
}

Result<Schematic> make_shape(const std::string& name, const ShapeParams& p) {
  const std::string k = key_of(name);
  auto orient = parse_orientation(p.orientation);
  if (!orient) return orient.error();
  auto block = geometry::parse_block(p.block);
  if (!block) return fail(ErrorCode::kInvalidArgument, block.error().message);
  const std::string b = block->name();
  const int size = p.size.value_or(3);
  const int thick = p.thickness.value_or(1);
  const int radius = p.radius.value_or(std::max(1, size / 2));
  const Orientation o = *orient;
  try {
    std::vector<ShapeBlock> blocks;
    if (k == "cube" || k == "block") {
      blocks = cube(size, b);
    } else if (k == "cuboid" || k == "rectangle" || k == "rectanguloid" || k == "box") {
      blocks = cuboid(p.width.value_or(size), p.height.value_or(size), p.length.value_or(p.depth.value_or(size)), b);
    } else if (k == "sphere" || k == "ball") {
      blocks = sphere(radius, b);
    } else if (k == "hollowcube") {
      blocks = hollow_cube(size, thick, b);
    } else if (k == "hollowsphere") {
      blocks = hollow_sphere(radius, thick, b);
    } else if (k == "square") {
      blocks = square(size, o, b);
    } else if (k == "circle" || k == "ring") {
      blocks = circle(radius, thick, o, b);
    } else if (k == "disk" || k == "disc") {
      blocks = disk(radius, o, b);
    } else if (k == "triangle") {
      blocks = triangle(size, thick, o, b);
    } else if (k == "wall") {
      blocks = wall(p.height.value_or(size), p.length.value_or(p.width.value_or(size)),
                    p.thickness.value_or(p.depth.value_or(1)), o, b);
    } else if (k == "tower" || k == "column" || k == "pillar") {
      blocks = tower(p.height.value_or(std::max(size, 1) * 2), p.width.value_or(1), b);
    } else if (k == "pyramid") {
      blocks = pyramid(p.width.value_or(p.size.value_or(5)), b);
    } else if (k == "arch") {
      blocks = arch(size, p.distance.value_or(std::max(1, size - 1)), o, b);
    } else if (k == "dome") {
      blocks = dome(radius, thick, b);
    } else if (k == "ellipsoid") {
      blocks = ellipsoid(p.width.value_or(radius), p.height.value_or(radius), p.length.value_or(radius), b);
    } else {
      std::string known;
      for (const auto& n : shape_names()) known += (known.empty() ? "" : ", ") + n;
      return fail(ErrorCode::kNotFound, "unknown shape '" + name + "' (shapes: " + known + ")");
    }
    return Schematic(std::move(blocks));
  } catch (const Error& e) {
    return fail(ErrorCode::kInvalidArgument, e.what());
  }
}

// --- size words

namespace {
const SizeRange kTiers[] = {{1, 1}, {1, 2}, {2, 4}, {4, 6}, {6, 9}, {9, 13}, {13, 18}, {18, 24}};
constexpr int kMedium = 3;
constexpr int kTierCount = sizeof(kTiers) / sizeof(kTiers[0]);
}  // namespace

Result<SizeRange> size_range(const std::string& phrase) {
  std::istringstream in(phrase);
  std::string word;
  int modifiers = 0, tier = -1;
  while (in >> word) {
    word = key_of(word);
    if (tier >= 0) return fail(ErrorCode::kNotFound, "'" + phrase + "': nothing may follow the size word");
    if (word == "very" || word == "really" || word == "extremely" || word == "super" || word == "so") {
      ++modifiers;
    } else if (word == "tiny" || word == "little") {
      tier = 1;
    } else if (word == "small") {
      tier = 2;
    } else if (word == "medium" || word == "average" || word == "normal") {
      tier = kMedium;
    } else if (word == "large" || word == "big") {
      tier = 4;
    } else if (word == "huge" || word == "enormous") {
      tier = 5;
    } else if (word == "gigantic" || word == "giant") {
      tier = 6;
    } else {
      return fail(ErrorCode::kNotFound, "'" + word + "' is not a size word");
    }
  }
  if (tier < 0) return fail(ErrorCode::kNotFound, "'" + phrase + "' has no size word");
  if (tier < kMedium) tier = std::max(0, tier - modifiers);
  if (tier > kMedium) tier = std::min(kTierCount - 1, tier + modifiers);
  return kTiers[tier];
}

int pick_size(const SizeRange& range, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto span = static_cast<std::uint64_t>(std::max(0, range.max - range.min) + 1);
  return range.min + static_cast<int>(rng() % span);
}

Result<int> size_from_words(const std::string& phrase, std::uint64_t seed) {
  auto r = size_range(phrase);
  if (!r) return r.error();
  return pick_size(*r, seed);
}

}  // namespace droidlet::geometry
