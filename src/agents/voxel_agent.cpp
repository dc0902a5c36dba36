// The voxel example agent: assembly, action handlers, and the scenario backend.
#include "droidlet/agents/voxel_agent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "agents/assembly.hpp"
#include "agents/voxel_writer.hpp"
#include "droidlet/agents/voxel_tasks.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/geometry/shapes.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/perception/voxel_perception.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "droidlet/geometry/block_types.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::agents {

using interpreter::HandlerResult;
using interpreter::InterpretContext;
using memory::NodeId;
using nlohmann::json;

namespace {
constexpr double kPi = 3.14159265358979323846;

using interpreter::leaf_text;
std::string leaf(const json& j) { return leaf_text(j); }
std::string lower(const std::string& s) { return interpreter::lower_case(s); }

Eigen::Vector3i to_cell(const Eigen::Vector3d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.z()))};
}

// The blocks as the body sees them (the body keeps the view alive).
const VoxelView& view_of(InterpretContext& ic) {
  auto* body = ic.agent().mover().voxel();
  auto v = body ? body->voxel_view() : nullptr;
  if (!v) throw LogicError("this body cannot see blocks");
  return *v;
}

// Text triples of a FILTERS dict: predicate → object text (last one wins).
std::multimap<std::string, std::string> triples_of(const json& filters) {
  std::multimap<std::string, std::string> out;
  if (!filters.is_object()) return out;
  for (const auto& t : filters.value("triples", json::array()))
    if (t.is_object() && t.contains("obj_text")) out.emplace(leaf(t.value("pred_text", json("has_tag"))), lower(leaf(t["obj_text"])));
  return out;
}

std::optional<std::string> first(const std::multimap<std::string, std::string>& m, const std::string& key) {
  auto it = m.find(key);
  if (it == m.end()) return std::nullopt;
  return it->second;
}

int count_of(const json& filters) {
  if (!filters.is_object() || !filters.contains("selector")) return 1;
  const json rq = filters["selector"].value("return_quantity", json());
  if (rq.is_object() && rq.contains("random")) {
    auto n = interpreter::parse_number(leaf(rq["random"]));
    if (n && *n >= 1) return static_cast<int>(std::min(*n, 50.0));
  }
  return 1;
}

std::string singular(const std::string& w) {
  if (w.size() > 3 && w.substr(w.size() - 3) == "ies") return w.substr(0, w.size() - 3) + "y";
  if (w.size() > 2 && w.back() == 's' && w[w.size() - 2] != 's') return w.substr(0, w.size() - 1);
  return w;
}

// Blocks of a voxel object relative to its lowest corner.
Result<geometry::Schematic> object_schematic(memory::Memory& m, NodeId id) {
  auto v = m.get<memory::VoxelObjectNode>(id);
  if (!v || v->blocks.empty()) return fail(ErrorCode::kNotFound, "I can only copy block objects");
  std::vector<std::pair<Eigen::Vector3i, std::string>> cells;
  for (const auto& [c, b] : v->blocks) cells.push_back({Eigen::Vector3i(c[0], c[1], c[2]), b});
  auto s = geometry::Schematic::from_cells(cells);
  return s.placed_at(Eigen::Vector3i::Zero());
}

// The whole numbers of a size phrase: "5 x 3", "1 by 1 by 1", "2 by 3", "4".
std::vector<int> dims_of(const std::string& text) {
  std::vector<int> dims;
  std::istringstream words(lower(text));
  std::string word;
  while (words >> word) {
    if (word == "by" || word == "x" || word == "*" || word == "times" || word == "a" || word == "an") continue;
    // "2x3" is two numbers; "six" is one word
    std::vector<std::string> parts;
    bool digits_x = word.find('x') != std::string::npos && std::isdigit(static_cast<unsigned char>(word.front()));
    if (digits_x) {
      std::string cur;
      for (char c : word) {
        if (c == 'x') parts.push_back(cur), cur.clear();
        else cur += c;
      }
      parts.push_back(cur);
    } else {
      parts.push_back(word);
    }
    for (const auto& part : parts)
      if (auto n = interpreter::parse_number(part)) dims.push_back(static_cast<int>(std::lround(*n)));
  }
  return dims;
}

// A size leaf ("3", "three", "big", "5 by 3") as a whole number of cells; kInvalidArgument for
// a size no world can hold, so "a cube of size 1000000000" is refused, not attempted.
constexpr int kMaxSize = 64;
Result<int> size_value(InterpretContext& ic, const std::string& text) {
  double v = 0;
  if (auto n = interpreter::parse_number(text)) {
    v = *n;
  } else {
    auto d = dims_of(text);
    if (d.size() == 1) {
      v = d[0];
    } else {
      auto w = geometry::size_from_words(text, ic.agent().step());
      if (!w) return fail(ErrorCode::kInvalidArgument, "how big is '" + text + "'?");
      v = *w;
    }
  }
  if (!(v >= 1)) return fail(ErrorCode::kInvalidArgument, "a size must be at least 1, not '" + text + "'");
  if (v > kMaxSize) return fail(ErrorCode::kInvalidArgument, fmt::format("'{}' is too big: I can make things at most {} blocks across", text, kMaxSize));
  return static_cast<int>(std::lround(v));
}

// Size words left inside a name ("cube 2 tall", "hole 3 deep", "square of height 1",
// "sphere with radius 4", "wall 5 by 2"): moved into size triples, the rest is the name.
std::string absorb_size_words(const std::string& name, std::multimap<std::string, std::string>& tr) {
  std::vector<std::string> w;
  {
    std::istringstream in(name);
    std::string t;
    while (in >> t) w.push_back(t);
  }
  auto is_num = [](const std::string& t) { return interpreter::parse_number(t).has_value() && t != "a" && t != "an"; };
  auto put = [&](const char* key, const std::string& v) {
    if (!tr.count(key)) tr.emplace(key, v);
  };
  static const std::map<std::string, const char*> kAdj = {{"tall", "has_height"}, {"high", "has_height"}, {"deep", "has_depth"},
                                                          {"wide", "has_width"}, {"long", "has_length"}, {"thick", "has_thickness"}};
  static const std::map<std::string, const char*> kNoun = {{"height", "has_height"}, {"size", "has_size"}, {"radius", "has_radius"},
                                                           {"width", "has_width"}, {"length", "has_length"}, {"depth", "has_depth"},
                                                           {"thickness", "has_thickness"}};
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < w.size(); ++i) {
    // N by M (by K)
    if (is_num(w[i]) && i + 2 < w.size() && (w[i + 1] == "by" || w[i + 1] == "x") && is_num(w[i + 2])) {
      std::string dims = w[i] + " by " + w[i + 2];
      i += 2;
      while (i + 2 < w.size() && (w[i + 1] == "by" || w[i + 1] == "x") && is_num(w[i + 2])) {
        dims += " by " + w[i + 2];
        i += 2;
      }
      put("has_size", dims);
      continue;
    }
    // N (blocks) tall
    if (is_num(w[i])) {
      std::size_t j = i + 1;
      if (j < w.size() && (w[j] == "blocks" || w[j] == "block")) ++j;
      if (j < w.size() && kAdj.count(w[j])) {
        put(kAdj.at(w[j]), w[i]);
        i = j;
        continue;
      }
    }
    // (of|with) height N
    std::size_t j = i;
    if ((w[j] == "of" || w[j] == "with") && j + 1 < w.size() && kNoun.count(w[j + 1])) ++j;
    if (kNoun.count(w[j]) && j + 1 < w.size() && is_num(w[j + 1])) {
      put(kNoun.at(w[j]), w[j + 1]);
      i = j + 1;
      continue;
    }
    rest.push_back(w[i]);
  }
  std::string out;
  for (const auto& t : rest) out += (out.empty() ? "" : " ") + t;
  return out.empty() ? name : out;
}

// A schematic from a `schematic` dict: a shape, a single block, or a named thing in memory.
Result<std::pair<geometry::Schematic, std::string>> interpret_schematic(InterpretContext& ic, const json& schematic) {
  auto tr = triples_of(schematic.value("filters", json::object()));
  std::string name = absorb_size_words(first(tr, "has_name").value_or("cube"), tr);
  std::string block;
  if (auto b = first(tr, "has_block_type")) block = *b;
  if (auto c = first(tr, "has_colour"); c && block.empty()) block = *c;
  if (!block.empty()) {
    if (geometry::is_colour(block)) block += " wool";
    auto pb = geometry::parse_block(block);
    if (!pb) return fail(ErrorCode::kNotFound, "I don't know the block '" + block + "'");
    block = pb->name();
  }
  geometry::ShapeParams p;
  p.block = block.empty() ? "stone" : block;
  auto num = [&](const char* key) -> Result<std::optional<int>> {
    auto v = first(tr, key);
    if (!v) return std::optional<int>();
    auto n = size_value(ic, *v);
    if (!n) return n.error();
    return std::optional<int>(*n);
  };
  // droidlet writes "a 5 x 3 wall" as one has_size "5 x 3": the numbers are length, width, height
  bool explicit_dims = false;
  if (auto sz = first(tr, "has_size")) {
    std::vector<int> dims = dims_of(*sz);
    if (dims.size() >= 2) {
      explicit_dims = true;
      tr.erase("has_size");
      tr.emplace("has_length", std::to_string(dims[0]));
      tr.emplace("has_width", std::to_string(dims[1]));
      if (dims.size() >= 3) tr.emplace("has_height", std::to_string(dims[2]));
    }
  }
  for (auto [key, field] : std::initializer_list<std::pair<const char*, std::optional<int>*>>{
           {"has_size", &p.size}, {"has_radius", &p.radius}, {"has_height", &p.height}, {"has_width", &p.width},
           {"has_length", &p.length}, {"has_depth", &p.depth}, {"has_thickness", &p.thickness}, {"has_distance", &p.distance}}) {
    auto r = num(key);
    if (!r) return r.error();
    *field = *r;
  }
  if (auto o = first(tr, "has_orientation")) p.orientation = *o;
  std::string shape = singular(name);
  static const std::map<std::string, std::string> kAlias = {
      {"box", "cuboid"}, {"rectanguloid", "cuboid"}, {"block", "cube"}, {"ball", "sphere"}, {"shell", "hollow sphere"},
      {"ring", "circle"}, {"column", "tower"}, {"pillar", "tower"}, {"platform", "square"}, {"floor", "square"}, {"slab", "square"}};
  if (auto it = kAlias.find(shape); it != kAlias.end()) shape = it->second;
  std::string made_as = shape;
  if (shape == "cube" && (p.width || p.height || p.length || p.depth)) {
    // "a 1 by 1 by 1 cube", "a cube 4 tall": the given extents; a lone extent is every side.
    const int side = p.size.value_or(p.height.value_or(p.width.value_or(p.length.value_or(p.depth.value_or(3)))));
    const int n_given = int(p.width.has_value()) + int(p.height.has_value()) + int(p.length.has_value()) + int(p.depth.has_value());
    if (!explicit_dims && !p.size && n_given == 1) {
      p.size = side;
    } else {
      made_as = "cuboid";
      p.width = p.width.value_or(side);
      p.height = p.height.value_or(side);
      p.length = p.length.value_or(p.depth.value_or(side));
    }
  }
  if ((shape == "square" || shape == "circle" || shape == "disk" || shape == "triangle") && p.height &&
      p.orientation.empty()) {
    // A flat shape "of height 1" lies on the ground; one "5 tall" stands up, that tall.
    if (*p.height <= 1) p.orientation = "xz";
    else if (!p.size && !p.radius) p.size = *p.height;
  }
  auto made = geometry::make_shape(made_as, p);
  if (made) return std::make_pair(*made, shape);
  if (made.error().code != ErrorCode::kNotFound) return made.error();
  // A block name: one block of it.
  if (auto pb = geometry::parse_block(name); pb && pb->name() != "air")
    return std::make_pair(geometry::Schematic({{Eigen::Vector3i::Zero(), pb->name()}}), name);
  // Something named in memory ("build another fluffy").
  memory::QueryResult r = ic.query({{"triples", {{{"pred_text", "has_name"}, {"obj_text", name}}}}}, {"VOXEL_OBJECT"});
  if (r.ids.empty()) r = ic.query({{"triples", {{{"pred_text", "has_tag"}, {"obj_text", name}}}}}, {"VOXEL_OBJECT"});
  for (NodeId id : r.ids) {
    auto s = object_schematic(ic.memory(), id);
    if (s) return std::make_pair(block.empty() ? *s : s->with_block(block), name);
  }
  return fail(ErrorCode::kNotFound, "I don't know how to build a " + name + ".");
}

// Where a build goes: the location (default where the speaker looks; on top of the block looked
// at), never swallowing the agent or the speaker, never onto blocks that are there or that an
// earlier action of the same command builds. When that spot is taken, a build without a location
// goes, as droidlet picks a nearby free location, to the nearest free spot around it, resting on
// what is below and a cell away from other objects (not squeezed against them). No spot within
// kBuildSearch cells is an answer saying so, never a build that places nothing.
constexpr int kBuildSearch = 12;

Result<Eigen::Vector3i> build_origin(InterpretContext& ic, const json& action, const geometry::Schematic& s,
                                     const std::string& what) {
  const bool located = action.contains("location");
  auto p = ic.resolve_location(action.value("location", json::object()), "SPEAKER_LOOK");
  if (!p) return p.error();
  const VoxelView& v = view_of(ic);
  Eigen::Vector3i o = to_cell(*p);
  // looking at a block: build on top of it (of the whole column, not inside a tall thing)
  for (int i = 0; i < 64 && v.solid(o) && o.y() < v.bounds_max().y(); ++i) o.y() += 1;
  const Eigen::Vector3i dims = s.dims();
  const Eigen::Vector3i agent = to_cell(ic.agent_position()), speaker = to_cell(ic.speaker_position());
  std::vector<Eigen::Vector3i> cells;  // the schematic's blocks, relative to its origin
  for (const auto& [c, b] : s.placed_at(Eigen::Vector3i::Zero()).world_blocks())
    if (b != "air") cells.push_back(c);
  // Cells of the objects around (the ground is no object): a moved build keeps a gap from them.
  std::vector<Eigen::Vector3i> object_cells;
  if (!located)
    for (NodeId id : ic.memory().nodes_of_kind(memory::NodeKind::kVoxelObject))
      if (auto obj = ic.memory().get<memory::VoxelObjectNode>(id))
        for (const auto& [c, _] : obj->blocks) {
          Eigen::Vector3i cell(c[0], c[1], c[2]);
          if (((cell - o).cwiseAbs().array() <= (dims.array() + kBuildSearch + 2)).all()) object_cells.push_back(cell);
        }
  auto in_box = [](const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, const Eigen::Vector3i& c) {
    return (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
  };
  auto fits = [&](const Eigen::Vector3i& origin, bool apart) {
    const Eigen::Vector3i hi = origin + dims - Eigen::Vector3i::Ones();
    if (in_box(origin, hi, agent) || in_box(origin, hi, speaker)) return false;
    const int gap = apart ? 1 : 0;
    for (const auto& [clo, chi] : ic.claimed())
      if (((origin.array() - gap) <= chi.array()).all() && ((hi.array() + gap) >= clo.array()).all()) return false;
    for (const auto& c : cells) {
      const Eigen::Vector3i w = origin + c;
      if (!v.in_bounds(w) || v.solid(w)) return false;
    }
    if (!apart) return true;
    const Eigen::Vector3i glo = origin - Eigen::Vector3i::Ones(), ghi = hi + Eigen::Vector3i::Ones();
    for (const auto& c : object_cells)
      if (in_box(glo, ghi, c)) return false;
    return true;
  };
  // Candidates ring by ring around the point, nearest first; an unlocated build rests on
  // whatever is below its spot (the ground), a located one keeps the height it was given.
  std::vector<std::pair<int, Eigen::Vector3i>> ring;
  for (int r = 0; r <= kBuildSearch; ++r) {
    ring.clear();
    for (int dx = -r; dx <= r; ++dx)
      for (int dz = -r; dz <= r; ++dz)
        if (std::max(std::abs(dx), std::abs(dz)) == r) ring.push_back({dx * dx + dz * dz, Eigen::Vector3i(dx, 0, dz)});
    std::stable_sort(ring.begin(), ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [d2, off] : ring) {
      Eigen::Vector3i c = o + off;
      if (!located && r > 0) {
        for (int i = 0; i < 64 && v.in_bounds(c) && v.solid(c) && c.y() < v.bounds_max().y(); ++i) ++c.y();
        for (int i = 0; i < 64 && c.y() > v.bounds_min().y() && v.in_bounds(c) &&
                        !v.solid(c - Eigen::Vector3i(0, 1, 0));
             ++i)
          --c.y();
      }
      if (fits(c, !located && r > 0)) return c;
    }
  }
  return fail(ErrorCode::kNotFound, fmt::format("I can't find a free spot for the {} within {} blocks of ({}, {}, {}).",
                                                what, kBuildSearch, o.x(), o.y(), o.z()));
}

// Blocks of a voxel object, and its triples to restore on undo.
void object_edits(memory::Memory& m, NodeId id, BlockList& edits, std::vector<std::pair<std::string, std::string>>& triples) {
  auto v = m.get<memory::VoxelObjectNode>(id);
  if (!v) return;
  for (const auto& [c, b] : v->blocks) edits.push_back({Eigen::Vector3i(c[0], c[1], c[2]), "air"});
  for (const auto& t : m.get_triples({memory::TripleTerm::of(id), std::nullopt, std::nullopt}))
    if (!t.object.is_node()) triples.push_back({t.predicate, t.object.text});
}

// A block description of MODIFY (new_block / old_block): has_colour / has_block_type given
// directly, as triples, or as filters with triples. "" when it names none.
Result<std::string> modify_block(const json& b, const std::string& path) {
  if (!b.is_object()) return fail(ErrorCode::kInvalidArgument, path + ": expected a block description");
  std::multimap<std::string, std::string> tr;
  for (const char* k : {"has_colour", "has_block_type", "has_name"})
    if (b.contains(k)) tr.emplace(k, lower(leaf(b[k])));
  for (const auto& [k, v] : triples_of(b)) tr.emplace(k, v);
  if (b.contains("filters"))
    for (const auto& [k, v] : triples_of(b["filters"])) tr.emplace(k, v);
  std::string block = first(tr, "has_block_type").value_or(first(tr, "has_name").value_or(""));
  std::string colour = first(tr, "has_colour").value_or("");
  if (block.empty() && colour.empty()) return fail(ErrorCode::kInvalidArgument, path + ": names no colour or block type");
  std::string name = block.empty() ? colour + " wool" : (colour.empty() || block.find(colour) == 0 ? block : colour + " " + block);
  if (geometry::is_colour(name)) name += " wool";
  auto pb = geometry::parse_block(name);
  if (!pb) return fail(ErrorCode::kNotFound, path + ": I don't know the block '" + name + "'");
  return pb->name();
}

using CellMap = std::map<std::tuple<int, int, int>, std::string>;

// The new cells of an object under a MODIFY dict (droidlet's modify spec: REPLACE, FILL, HOLLOW,
// SCALE, RIGIDMOTION, THICKER, THINNER). Errors name the part of the dict by JSON path.
Result<CellMap> modified_cells(const CellMap& cur, const json& md) {
  const std::string path = "modify_dict";
  if (!md.is_object() || !md.contains("modify_type"))
    return fail(ErrorCode::kInvalidArgument, path + ".modify_type: required (REPLACE, FILL, HOLLOW, SCALE, RIGIDMOTION, THICKER, THINNER)");
  std::string type = leaf(md["modify_type"]);
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::toupper(c); });
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(1 << 20), hi = Eigen::Vector3i::Constant(-(1 << 20));
  std::map<std::string, int> counts;
  for (const auto& [c, b] : cur) {
    Eigen::Vector3i v(std::get<0>(c), std::get<1>(c), std::get<2>(c));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    ++counts[b];
  }
  const std::string main_block = std::max_element(counts.begin(), counts.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
  auto key = [](int x, int y, int z) { return std::make_tuple(x, y, z); };
  CellMap out;
  if (type == "REPLACE") {
    if (!md.contains("new_block")) return fail(ErrorCode::kInvalidArgument, path + ".new_block: REPLACE needs the new block");
    auto nb = modify_block(md["new_block"], path + ".new_block");
    if (!nb) return nb.error();
    std::string old;
    if (md.contains("old_block")) {
      auto ob = modify_block(md["old_block"], path + ".old_block");
      if (!ob) return ob.error();
      old = *ob;
    }
    // replace_geometry: only the TOP / BOTTOM / LEFT / RIGHT / FRONT / BACK half or quarter
    std::function<bool(int, int, int)> part = [](int, int, int) { return true; };
    if (md.contains("replace_geometry")) {
      const json& g = md["replace_geometry"];
      std::string dir = g.is_object() ? leaf(g.value("relative_direction", json())) : "";
      std::string amount = g.is_object() ? leaf(g.value("amount", json("HALF"))) : "HALF";
      double frac = amount == "QUARTER" ? 0.25 : 0.5;
      if (amount != "QUARTER" && amount != "HALF")
        return fail(ErrorCode::kUnsupported, path + ".replace_geometry.amount: '" + amount + "' (HALF or QUARTER)");
      auto span = [&](int a, int b) { return std::max(1, static_cast<int>(std::lround((b - a + 1) * frac))); };
      if (dir == "TOP") part = [=](int, int y, int) { return y > hi.y() - span(lo.y(), hi.y()); };
      else if (dir == "BOTTOM") part = [=](int, int y, int) { return y < lo.y() + span(lo.y(), hi.y()); };
      else if (dir == "LEFT") part = [=](int x, int, int) { return x > hi.x() - span(lo.x(), hi.x()); };  // +x is left facing +z
      else if (dir == "RIGHT") part = [=](int x, int, int) { return x < lo.x() + span(lo.x(), hi.x()); };
      else if (dir == "FRONT") part = [=](int, int, int z) { return z > hi.z() - span(lo.z(), hi.z()); };
      else if (dir == "BACK") part = [=](int, int, int z) { return z < lo.z() + span(lo.z(), hi.z()); };
      else return fail(ErrorCode::kUnsupported, path + ".replace_geometry.relative_direction: '" + dir + "' (TOP, BOTTOM, LEFT, RIGHT, FRONT, BACK)");
    }
    for (const auto& [c, b] : cur) {
      bool hit = (old.empty() || b == old) && part(std::get<0>(c), std::get<1>(c), std::get<2>(c));
      out[c] = hit ? *nb : b;
    }
    return out;
  }
  if (type == "FILL" || type == "HOLLOW") {
    std::string nb = main_block;
    if (md.contains("new_block")) {
      auto r = modify_block(md["new_block"], path + ".new_block");
      if (!r) return r.error();
      nb = *r;
    }
    out = cur;
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          bool inner = x > lo.x() && x < hi.x() && y > lo.y() && y < hi.y() && z > lo.z() && z < hi.z();
          if (!inner) continue;
          if (type == "FILL" && !cur.count(key(x, y, z))) out[key(x, y, z)] = nb;
          if (type == "HOLLOW") out.erase(key(x, y, z));
        }
    return out;
  }
  if (type == "SCALE") {
    double fx = 1, fy = 1, fz = 1;
    if (md.contains("categorical_scale_factor")) {
      std::string f = leaf(md["categorical_scale_factor"]);
      if (f == "BIGGER") fx = fy = fz = 2;
      else if (f == "SMALLER") fx = fy = fz = 0.5;
      else if (f == "TALLER") fy = 2;
      else if (f == "SHORTER") fy = 0.5;
      else if (f == "WIDER" || f == "FATTER") fx = fz = 2;
      else if (f == "NARROWER" || f == "SKINNIER") fx = fz = 0.5;
      else return fail(ErrorCode::kUnsupported, path + ".categorical_scale_factor: '" + f + "' (BIGGER, SMALLER, TALLER, SHORTER, WIDER, NARROWER, FATTER, SKINNIER)");
    } else {
      const char* k = md.contains("numerical_scale_factor") ? "numerical_scale_factor" : "text_scale_factor";
      if (!md.contains(k)) return fail(ErrorCode::kInvalidArgument, path + ".categorical_scale_factor: SCALE needs a factor");
      auto n = interpreter::parse_number(leaf(md[k]));
      if (!n || *n <= 0) return fail(ErrorCode::kInvalidArgument, path + "." + k + ": '" + leaf(md[k]) + "' is not a scale factor");
      fx = fy = fz = *n;
    }
    Eigen::Vector3i dims = hi - lo + Eigen::Vector3i::Ones();
    const Eigen::Vector3d want(dims.x() * fx, dims.y() * fy, dims.z() * fz);
    if (!(want.maxCoeff() <= kMaxSize))
      return fail(ErrorCode::kInvalidArgument, fmt::format("{}: that would be too big: I can make things at most {} blocks across", path, kMaxSize));
    Eigen::Vector3i nd(std::max(1, static_cast<int>(std::lround(want.x()))), std::max(1, static_cast<int>(std::lround(want.y()))),
                       std::max(1, static_cast<int>(std::lround(want.z()))));
    // Nearest-neighbour resampling; the base stays on the ground, centred where it was.
    Eigen::Vector3i o(lo.x() + (dims.x() - nd.x()) / 2, lo.y(), lo.z() + (dims.z() - nd.z()) / 2);
    for (int x = 0; x < nd.x(); ++x)
      for (int y = 0; y < nd.y(); ++y)
        for (int z = 0; z < nd.z(); ++z) {
          int sx = lo.x() + std::min(dims.x() - 1, x * dims.x() / nd.x());
          int sy = lo.y() + std::min(dims.y() - 1, y * dims.y() / nd.y());
          int sz = lo.z() + std::min(dims.z() - 1, z * dims.z() / nd.z());
          auto it = cur.find(key(sx, sy, sz));
          if (it != cur.end()) out[key(o.x() + x, o.y() + y, o.z() + z)] = it->second;
        }
    return out;
  }
  if (type == "RIGIDMOTION") {
    std::string angle = md.contains("categorical_angle") ? leaf(md["categorical_angle"]) : "";
    bool mirror = md.contains("mirror") && leaf(md["mirror"]) != "" && leaf(md["mirror"]) != "false" && leaf(md["mirror"]) != "False";
    if (angle.empty() && !mirror) return fail(ErrorCode::kInvalidArgument, path + ".categorical_angle: RIGIDMOTION needs an angle (LEFT, RIGHT, AROUND) or mirror");
    int quarter = angle == "LEFT" ? 1 : angle == "RIGHT" ? 3 : angle == "AROUND" ? 2 : 0;
    if (!angle.empty() && quarter == 0) return fail(ErrorCode::kUnsupported, path + ".categorical_angle: '" + angle + "' (LEFT, RIGHT, AROUND)");
    // Turn about the vertical axis through the footprint's centre (counter-clockwise seen from
    // above is LEFT), then put the footprint's low corner back where it was.
    std::vector<std::pair<Eigen::Vector3i, std::string>> moved;
    Eigen::Vector3i mlo = Eigen::Vector3i::Constant(1 << 20);
    for (const auto& [c, b] : cur) {
      int x = std::get<0>(c) - lo.x(), y = std::get<1>(c), z = std::get<2>(c) - lo.z();
      if (mirror) x = (hi.x() - lo.x()) - x;
      for (int q = 0; q < quarter; ++q) {  // left turn: (x, z) -> (z, -x)
        int nx = z, nz = -x;
        x = nx;
        z = nz;
      }
      moved.push_back({Eigen::Vector3i(x, y, z), b});
      mlo = mlo.cwiseMin(Eigen::Vector3i(x, y, z));
    }
    for (const auto& [c, b] : moved) out[key(c.x() - mlo.x() + lo.x(), c.y(), c.z() - mlo.z() + lo.z())] = b;
    return out;
  }
  if (type == "THICKER" || type == "THINNER") {
    int n = 1;
    if (md.contains("num_blocks")) {
      auto v = interpreter::parse_number(leaf(md["num_blocks"]));
      if (!v || *v < 1 || *v > 8) return fail(ErrorCode::kInvalidArgument, path + ".num_blocks: '" + leaf(md["num_blocks"]) + "' (1 to 8)");
      n = static_cast<int>(*v);
    }
    out = cur;
    for (int i = 0; i < n; ++i) {
      CellMap next = out;
      for (const auto& [c, b] : out) {
        auto [x, y, z] = c;
        for (auto [dx, dz] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          auto nb = key(x + dx, y, z + dz);
          if (type == "THICKER" && !out.count(nb)) next[nb] = b;
          if (type == "THINNER" && !out.count(nb)) next.erase(c);
        }
      }
      if (next.empty()) return fail(ErrorCode::kInvalidArgument, path + ": it is too thin to make thinner");
      out.swap(next);
    }
    return out;
  }
  return fail(ErrorCode::kUnsupported, path + ".modify_type: '" + type + "' is not supported (REPLACE, FILL, HOLLOW, SCALE, RIGIDMOTION, THICKER, THINNER)");
}

std::shared_ptr<task::Task> command(std::string name, std::function<lowlevel::MoveHandle(lowlevel::VoxelActuator&)> fn) {
  return std::make_shared<VoxelCommandTask>(std::move(name), std::move(fn));
}

// Hooks the common handlers call: how this body moves, turns, looks, points, dances, and the
// voxel-only stop condition ADJACENT_TO_BLOCK_TYPE.
void add_voxel_hooks(interpreter::ActionRegistry& reg) {
  auto& h = reg.hooks;
  h.default_steps = 5;
  h.metres_per_unit = 1;
  h.integer_cells = true;
  h.move_to = [](InterpretContext& ic, const Eigen::Vector3d& target, bool near) -> std::shared_ptr<task::Task> {
    Eigen::Vector3d goal = target;
    if (!near) {
      // The agent walks: a point in the air ("between the two cubes", whose centres float) is
      // reached on the ground below it; a point inside blocks, on top of them.
      const VoxelView& v = view_of(ic);
      Eigen::Vector3i c = to_cell(target);
      if (v.in_bounds(c)) {
        for (int i = 0; i < 64 && v.solid(c) && c.y() < v.bounds_max().y(); ++i) ++c.y();
        for (int i = 0; i < 64 && c.y() > v.bounds_min().y() && !v.solid(c - Eigen::Vector3i(0, 1, 0)); ++i) --c.y();
        goal = c.cast<double>();
      }
    }
    return std::make_shared<VoxelMoveTask>(goal, near ? 2.5 : 1.0);
  };
  h.turn = [](InterpretContext& ic, double dyaw) {
    double yaw = ic.agent().mover().voxel()->yaw() + dyaw;
    double pitch = ic.agent().mover().voxel()->pitch();
    return command("turn", [yaw, pitch](lowlevel::VoxelActuator& b) { return b.set_look(yaw, pitch); });
  };
  h.look_turn = [](InterpretContext& ic, double dyaw, double dpitch) {
    double yaw = ic.agent().mover().voxel()->yaw() + dyaw;
    double pitch = ic.agent().mover().voxel()->pitch() + dpitch;
    return command("look", [yaw, pitch](lowlevel::VoxelActuator& b) { return b.set_look(yaw, pitch); });
  };
  h.look_at = [](InterpretContext&, const Eigen::Vector3d& p) {
    return command("look", [p](lowlevel::VoxelActuator& b) { return b.look_at(p); });
  };
  h.point_at = [](InterpretContext&, const Eigen::Vector3d& p) {
    Eigen::Vector3i c = to_cell(p);
    return command("point", [c](lowlevel::VoxelActuator& b) { return b.point_at(c, c); });
  };
  h.dance = [](InterpretContext& ic, const std::string& name) -> std::shared_ptr<task::Task> {
    // Named dances are turn patterns of the body and head.
    std::vector<std::pair<double, double>> moves;
    if (name == "dance" || name == "spin" || name == "twirl")
      moves = {{kPi / 2, 0}, {kPi / 2, 0}, {kPi / 2, 0}, {kPi / 2, 0}};
    else if (name == "wave" || name == "wiggle" || name == "shake")
      moves = {{0.5, 0}, {-1.0, 0}, {1.0, 0}, {-0.5, 0}};
    else if (name == "nod" || name == "jump" || name == "bounce")
      moves = {{0, 0.5}, {0, -0.5}, {0, 0.5}, {0, -0.5}};
    else
      return nullptr;
    auto* body = ic.agent().mover().voxel();
    double yaw = body->yaw(), pitch = body->pitch();
    std::vector<std::shared_ptr<task::Task>> parts;
    for (auto [dy, dp] : moves) {
      yaw += dy;
      pitch += dp;
      parts.push_back(command("dance", [yaw, pitch](lowlevel::VoxelActuator& b) { return b.set_look(yaw, pitch); }));
    }
    return std::make_shared<task::Sequence>(parts, "dance");
  };
  h.conditions["ADJACENT_TO_BLOCK_TYPE"] = [](InterpretContext& ic, const json& c, const std::string& path) {
    std::string block = lower(leaf(c.value("block_type", json())));
    if (block.empty()) throw ParseError(json_path(path, "block_type") + ": a block type is needed");
    if (geometry::is_colour(block)) block += " wool";
    return task::make_condition(
        [block](AgentContext& ctx) {
          auto* b = ctx.has_mover() ? ctx.mover().voxel() : nullptr;
          auto v = b ? b->voxel_view() : nullptr;
          if (!v) return false;
          Eigen::Vector3i at = b->cell();
          for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dz = -1; dz <= 1; ++dz) {
                if (!dx && !dy && !dz) continue;
                std::string here = v->block_at(at + Eigen::Vector3i(dx, dy, dz));
                if (here == block || geometry::normalise_block_name(here).find(block) != std::string::npos) return true;
              }
          return false;
        },
        "adjacent to " + block);
  };
}

// BUILD: a schematic (a shape, a block, something named) or a copy of a reference object.
Result<HandlerResult> handle_build(InterpretContext& ic, const json& a) {
  HandlerResult r;
  geometry::Schematic s;
  std::string name;
  std::vector<std::pair<std::string, std::string>> tags;
  int count = 1;
  if (a.contains("reference_object")) {  // copy
    auto objs = ic.resolve_reference_objects(a["reference_object"], {{"VOXEL_OBJECT"}});
    if (!objs) return objs.error();
    auto os = object_schematic(ic.memory(), objs->front());
    if (!os) return os.error();
    s = *os;
    name = "copy";
    for (const auto& t : ic.memory().get_triples({memory::TripleTerm::of(objs->front()), std::nullopt, std::nullopt}))
      if (!t.object.is_node() && !t.object.text.empty() && t.object.text[0] != '_' && t.object.text != "VOXEL_OBJECT")
        tags.push_back({t.predicate, t.object.text});
  } else {
    json sch = a.value("schematic", json::object());
    auto made = interpret_schematic(ic, sch);
    if (!made) return made.error();
    s = made->first;
    name = made->second;
    tags.push_back({"has_name", name});
    for (const auto& [pred, obj] : triples_of(sch.value("filters", json::object())))
      if (pred == "has_colour" || pred == "has_tag") tags.push_back({pred, obj});
    count = count_of(sch.value("filters", json::object()));
  }
  auto origin = build_origin(ic, a, s, name);
  if (!origin) return origin.error();
  if (a.contains("reference_object")) {
    auto objs = ic.resolve_reference_objects(a["reference_object"], {{"VOXEL_OBJECT"}});
    if (objs) r.target = objs->front();
  } else {
    memory::SchematicNode plan;  // what is being built, for "what are you building"
    plan.name = name;
    r.target = ic.memory().add(plan);
  }
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3i o = *origin + Eigen::Vector3i((s.dims().x() + 1) * i, 0, 0);
    ic.claimed().push_back({o, o + s.dims() - Eigen::Vector3i::Ones()});
    BlockList edits = s.placed_at(o).world_blocks();
    auto t = std::make_shared<VoxelEditTask>("build", std::move(edits));
    t->set_result_tags(tags);
    t->set_new_object(true);
    r.tasks.push_back(t);
  }
  return r;
}

// DESTROY: every block of the referenced objects to air, undoable with their triples.
Result<HandlerResult> handle_destroy(InterpretContext& ic, const json& a) {
  json ref = a.value("reference_object", json::object());
  auto objs = ic.resolve_reference_objects(ref, {{"_destructible"}});
  if (!objs) {
    // droidlet refuses living things with a reason rather than "not found".
    auto any = ic.resolve_reference_objects(ref);
    if (any && !any->empty()) {
      auto k = ic.memory().kind_of(any->front());
      if (k == memory::NodeKind::kMob) return fail(ErrorCode::kUnsupported, "I don't kill animals, sorry!");
      if (k == memory::NodeKind::kPlayer) return fail(ErrorCode::kUnsupported, "I don't kill players, sorry!");
    }
    return objs.error();
  }
  HandlerResult r;
  r.target = objs->front();
  for (NodeId id : *objs) {
    BlockList edits;
    std::vector<std::pair<std::string, std::string>> triples;
    object_edits(ic.memory(), id, edits, triples);
    if (edits.empty()) continue;
    auto t = std::make_shared<VoxelEditTask>("destroy", std::move(edits));
    t->set_restore(triples);
    r.tasks.push_back(t);
  }
  if (r.tasks.empty()) return fail(ErrorCode::kNotFound, "I don't know what you're referring to");
  return r;
}

// DIG: a hole of the given length, width and depth, from the surface where the speaker looks.
Result<HandlerResult> handle_dig(InterpretContext& ic, const json& a) {
  auto tr = triples_of(a.value("schematic", json::object()).value("filters", json::object()));
  if (auto n = first(tr, "has_name")) absorb_size_words(*n, tr);  // "hole 3 deep"
  // "a 2 by 3 by 4 hole": length, width, depth (as droidlet reads a hole's numbers)
  if (auto sz = first(tr, "has_size")) {
    std::vector<int> dims = dims_of(*sz);
    if (dims.size() >= 2) {
      tr.erase("has_size");
      tr.emplace("has_length", std::to_string(dims[0]));
      tr.emplace("has_width", std::to_string(dims[1]));
      tr.emplace("has_depth", std::to_string(dims.size() >= 3 ? dims[2] : 1));
    }
  }
  auto dim = [&](const char* key, int def) -> Result<int> {
    auto v = first(tr, key);
    if (!v) return def;
    return size_value(ic, *v);
  };
  auto size = dim("has_size", 1);
  if (!size) return size.error();
  if (!first(tr, "has_depth"))
    if (auto h = first(tr, "has_height")) tr.emplace("has_depth", *h);  // "a hole 3 high" means its depth
  auto length = dim("has_length", *size), width = dim("has_width", *size), depth = dim("has_depth", first(tr, "has_size") ? *size : 1);
  if (!length) return length.error();
  if (!width) return width.error();
  if (!depth) return depth.error();
  // A hole is dug block by block; one of a billion cells would never end (and its edit list
  // would not fit in memory), so the request is refused before any cell is visited.
  constexpr std::int64_t kMaxDigCells = std::int64_t{1} << 16;
  const std::int64_t cells = std::int64_t{*length} * *width * *depth;
  if (cells > kMaxDigCells)
    return fail(ErrorCode::kInvalidArgument, "That hole is too big for me: " + std::to_string(cells) +
                                                 " blocks; I dig at most " + std::to_string(kMaxDigCells) + " at a time.");
  auto p = ic.resolve_location(a.value("location", json::object()), "SPEAKER_LOOK");
  if (!p) return p.error();
  const VoxelView& v = view_of(ic);
  Eigen::Vector3i c = to_cell(*p);
  int x0 = c.x() - (*width - 1) / 2, z0 = c.z() - (*length - 1) / 2;
  const json loc = a.value("location", json::object());
  if (loc.is_object() && (loc.contains("reference_object") || loc.contains("reference_object_1"))) {
    // "dig a hole next to the tower": a hole goes into the ground beside what stands there,
    // never through it; the footprint moves to the nearest one with nothing built on it.
    auto built_on = [&](int bx, int bz) {
      for (int dx = 0; dx < *width; ++dx)
        for (int dz = 0; dz < *length; ++dz)
          for (int y = v.ground_top() + 1; y <= std::min(v.ground_top() + 64, v.bounds_max().y()); ++y)
            if (v.solid({bx + dx, y, bz + dz})) return true;
      return false;
    };
    if (built_on(x0, z0)) {
      std::optional<std::pair<int, int>> best;
      int best_d = 0;
      for (int r = 1; r <= 12 && !best; ++r)
        for (int ox = -r; ox <= r; ++ox)
          for (int oz = -r; oz <= r; ++oz) {
            if (std::max(std::abs(ox), std::abs(oz)) != r || built_on(x0 + ox, z0 + oz)) continue;
            int d = ox * ox + oz * oz;
            if (!best || d < best_d) best = std::make_pair(ox, oz), best_d = d;
          }
      if (!best) return fail(ErrorCode::kNotFound, "I can't find free ground there to dig a hole.");
      x0 += best->first;
      z0 += best->second;
      c.x() += best->first;
      c.z() += best->second;
    }
    c.y() = std::min(c.y(), v.ground_top() + 1);
  }
  // Dig from the surface at that column downwards.
  while (c.y() > v.bounds_min().y() && !v.solid(c)) --c.y();
  while (c.y() < v.bounds_max().y() && v.solid(c + Eigen::Vector3i(0, 1, 0))) ++c.y();
  BlockList edits;
  for (int dy = 0; dy < *depth; ++dy)
    for (int dx = 0; dx < *width; ++dx)
      for (int dz = 0; dz < *length; ++dz) {
        Eigen::Vector3i cell(x0 + dx, c.y() - dy, z0 + dz);
        if (v.in_bounds(cell) && v.solid(cell)) edits.push_back({cell, "air"});
      }
  if (edits.empty()) return fail(ErrorCode::kNotFound, "there is nothing to dig there");
  HandlerResult r;
  r.tasks.push_back(std::make_shared<VoxelEditTask>("dig", std::move(edits)));
  return r;
}

// FILL: the hole nearest the referenced object (or where the speaker looks) with one block.
Result<HandlerResult> handle_fill(InterpretContext& ic, const json& a) {
  std::string block = "dirt";
  auto tr = triples_of(a.value("schematic", json::object()).value("filters", json::object()));
  if (auto b = first(tr, "has_block_type")) block = *b;
  else if (auto c = first(tr, "has_colour")) block = *c;
  if (geometry::is_colour(block)) block += " wool";
  auto pb = geometry::parse_block(block);
  if (!pb) return fail(ErrorCode::kNotFound, "I don't know the block '" + block + "'");
  Eigen::Vector3d near;
  // Holes are found in the world, not in memory: a reference that memory cannot resolve
  // ("that hole", "the hole") means the one where the speaker looks.
  Result<std::vector<NodeId>> objs = fail(ErrorCode::kNotFound, "");
  if (a.contains("reference_object")) objs = ic.resolve_reference_objects(a["reference_object"]);
  const json sel_loc = a.value("reference_object", json::object()).value("filters", json::object())
                           .value("selector", json::object()).value("location", json());
  if (objs) {
    auto p = ic.position_of(objs->front());
    if (!p) return p.error();
    near = *p;
  } else if (sel_loc.is_object()) {
    // "the hole next to the tower": memory has no hole, but the place it is said to be is known.
    auto p = ic.resolve_location(sel_loc, "SPEAKER_LOOK");
    if (!p) return p.error();
    near = *p;
  } else {
    auto look = ic.speaker_look();
    if (!look) return look.error();
    near = *look;
  }
  auto holes = perception::find_holes(view_of(ic), to_cell(near), 3);
  if (holes.empty()) return fail(ErrorCode::kNotFound, "I don't see a hole there.");
  BlockList edits;
  for (const auto& c : holes.front().cells) edits.push_back({c, pb->name()});
  HandlerResult r;
  r.tasks.push_back(std::make_shared<VoxelEditTask>("fill", std::move(edits)));
  r.reply = "ok, I'll fill that hole up.";
  return r;
}

// FREEBUILD: finish an object the speaker points at (or names).
Result<HandlerResult> handle_freebuild(InterpretContext& ic, const json& a) {
  // "finish that": close the gaps of an object — every empty cell inside its bounding box
  // with at least three of its six neighbours in the object gets the object's main block.
  static const json kLooked = json::parse(
      R"({"filters": {"selector": {"location": {"reference_object": {"special_reference": "SPEAKER_LOOK"}}}}})");
  json ref = a.contains("reference_object") ? a["reference_object"] : kLooked;
  auto objs = ic.resolve_reference_objects(ref, {{"VOXEL_OBJECT"}});
  if (!objs) return objs.error();
  auto v = ic.memory().get<memory::VoxelObjectNode>(objs->front());
  if (!v || v->blocks.empty()) return fail(ErrorCode::kNotFound, "I can only finish block objects");
  std::map<std::string, int> counts;
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(1 << 20), hi = Eigen::Vector3i::Constant(-(1 << 20));
  for (const auto& [c, b] : v->blocks) {
    ++counts[b];
    Eigen::Vector3i cell(c[0], c[1], c[2]);
    lo = lo.cwiseMin(cell);
    hi = hi.cwiseMax(cell);
  }
  std::string block = std::max_element(counts.begin(), counts.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
  const VoxelView& view = view_of(ic);
  BlockList edits;
  for (int x = lo.x(); x <= hi.x(); ++x)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int z = lo.z(); z <= hi.z(); ++z) {
        Eigen::Vector3i c(x, y, z);
        if (view.solid(c)) continue;
        int n = 0;
        for (const Eigen::Vector3i& d : {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(0, 1, 0),
                                         Eigen::Vector3i(0, -1, 0), Eigen::Vector3i(0, 0, 1), Eigen::Vector3i(0, 0, -1)})
          n += v->blocks.count({c.x() + d.x(), c.y() + d.y(), c.z() + d.z()}) ? 1 : 0;
        if (n >= 3) edits.push_back({c, block});
      }
  if (edits.empty()) return fail(ErrorCode::kNotFound, "that looks finished to me.");
  HandlerResult r;
  r.tasks.push_back(std::make_shared<VoxelEditTask>("freebuild", std::move(edits)));
  return r;
}

// MODIFY: change an object in place by its modify_dict.
Result<HandlerResult> handle_modify(InterpretContext& ic, const json& a) {
  // Change an object in place; the edit is one undoable task.
  static const json kLooked = json::parse(
      R"({"filters": {"selector": {"location": {"reference_object": {"special_reference": "SPEAKER_LOOK"}}}}})");
  json ref = a.contains("reference_object") ? a["reference_object"] : kLooked;
  auto objs = ic.resolve_reference_objects(ref, {{"VOXEL_OBJECT"}});
  if (!objs) {
    auto any = ic.resolve_reference_objects(ref);
    if (any && !any->empty()) {
      auto k = ic.memory().kind_of(any->front());
      if (k == memory::NodeKind::kPlayer) return fail(ErrorCode::kUnsupported, "I can't change a player.");
      if (k == memory::NodeKind::kMob) return fail(ErrorCode::kUnsupported, "I can't change animals.");
      if (k == memory::NodeKind::kSelf) return fail(ErrorCode::kUnsupported, "I can't change myself.");
    }
    return objs.error();
  }
  NodeId id = objs->front();
  auto kind = ic.memory().kind_of(id);
  if (kind == memory::NodeKind::kPlayer) return fail(ErrorCode::kUnsupported, "I can't change a player.");
  if (kind == memory::NodeKind::kSelf) return fail(ErrorCode::kUnsupported, "I can't change myself.");
  if (kind == memory::NodeKind::kMob) return fail(ErrorCode::kUnsupported, "I can't change animals.");
  auto v = ic.memory().get<memory::VoxelObjectNode>(id);
  if (!v || v->blocks.empty()) return fail(ErrorCode::kNotFound, "I can only change things made of blocks.");
  CellMap cur;
  for (const auto& [c, b] : v->blocks) cur[std::make_tuple(c[0], c[1], c[2])] = b;
  auto next = modified_cells(cur, a.value("modify_dict", json::object()));
  if (!next) return next.error();
  const VoxelView& view = view_of(ic);
  BlockList edits;
  for (const auto& [c, b] : cur)
    if (!next->count(c)) edits.push_back({Eigen::Vector3i(std::get<0>(c), std::get<1>(c), std::get<2>(c)), "air"});
  for (const auto& [c, b] : *next) {
    Eigen::Vector3i cell(std::get<0>(c), std::get<1>(c), std::get<2>(c));
    if (!view.in_bounds(cell)) return fail(ErrorCode::kOutOfReach, "that would reach outside the world.");
    auto it = cur.find(c);
    if (it == cur.end() || it->second != b) edits.push_back({cell, b});
  }
  if (edits.empty()) return fail(ErrorCode::kNotFound, "it is like that already.");
  std::vector<std::pair<std::string, std::string>> keep;
  for (const auto& t : ic.memory().get_triples({memory::TripleTerm::of(id), std::nullopt, std::nullopt}))
    if (!t.object.is_node() && !t.object.text.empty() && t.object.text[0] != '_' && t.object.text != "VOXEL_OBJECT")
      keep.push_back({t.predicate, t.object.text});
  if (!v->name.empty()) keep.push_back({"has_name", v->name});
  const auto restore = keep;  // undo gives the old colour back
  const json& md = a.value("modify_dict", json::object());
  if (leaf(md.value("modify_type", json())) == "REPLACE" && !md.contains("old_block") && !md.contains("replace_geometry")) {
    // the whole object changed colour: it no longer has the old one
    auto nb = modify_block(md["new_block"], "modify_dict.new_block");
    std::string colour = nb ? nb->substr(0, nb->find(' ')) : "";
    if (nb && nb->rfind("light ", 0) == 0) colour = nb->substr(0, nb->find(' ', 6));
    keep.erase(std::remove_if(keep.begin(), keep.end(), [](const auto& p) { return p.first == "has_colour"; }), keep.end());
    if (geometry::is_colour(colour)) keep.push_back({"has_colour", colour});
    ic.memory().remove_triples({memory::TripleTerm::of(id), std::string("has_colour"), std::nullopt});
  }
  auto t = std::make_shared<VoxelEditTask>("modify", std::move(edits));
  t->set_result_tags(keep);
  t->set_restore(restore);
  HandlerResult r;
  r.tasks.push_back(t);
  ic.remember_referent(id);
  return r;
}

// GET / DROP: item stacks through the body's inventory (VoxelActuator::pick_up, drop_item);
// a body without an inventory answers that it cannot.
// GET walks to an item stack and picks it up, and hands it to a receiver when one is named.
Result<HandlerResult> handle_get(InterpretContext& ic, const json& a) {
  auto objs = ic.resolve_reference_objects(a.value("reference_object", json::object()));
  if (!objs) return objs.error();
  NodeId id = objs->front();
  auto kind = ic.memory().kind_of(id);
  if (kind == memory::NodeKind::kPlayer) return fail(ErrorCode::kUnsupported, "I can't pick up a person.");
  if (kind == memory::NodeKind::kMob) return fail(ErrorCode::kUnsupported, "I can't pick up animals.");
  if (kind != memory::NodeKind::kItemStack)
    return fail(ErrorCode::kUnsupported, "I can only pick up items lying on the ground, not blocks or buildings.");
  auto item = ic.memory().get<memory::ItemStackNode>(id);
  if (!item) return fail(ErrorCode::kNotFound, "that is gone");
  Eigen::Vector3i cell = to_cell(item->position);
  HandlerResult r;
  r.target = id;
  std::vector<std::shared_ptr<task::Task>> parts;
  parts.push_back(std::make_shared<VoxelMoveTask>(item->position, 1.0));
  parts.push_back(command("get", [cell](lowlevel::VoxelActuator& b) { return b.pick_up(cell); }));
  if (a.contains("receiver")) {
    const json& rc = a["receiver"];
    Result<Eigen::Vector3d> to = fail(ErrorCode::kInvalidArgument, "receiver: needs a reference_object or a location");
    if (rc.contains("reference_object")) {
      auto who = ic.resolve_reference_objects(rc["reference_object"]);
      if (!who) return who.error();
      to = ic.position_of(who->front());
    } else if (rc.contains("location")) {
      to = ic.resolve_location(rc["location"], "SPEAKER");
    }
    if (!to) return to.error();
    std::string type = item->type_name;
    int count = item->count;
    Eigen::Vector3i at = to_cell(*to);
    parts.push_back(std::make_shared<VoxelMoveTask>(*to, 2.5));
    parts.push_back(command("drop", [type, count, at](lowlevel::VoxelActuator& b) { return b.drop_item(type, count, at); }));
  }
  r.tasks.push_back(std::make_shared<task::Sequence>(parts, "get"));
  return r;
}

// DROP: put down what the body carries (the named item, or the first one).
Result<HandlerResult> handle_drop(InterpretContext& ic, const json& a) {
  auto* body = ic.agent().mover().voxel();
  if (!body) return fail(ErrorCode::kUnsupported, "I have no hands here.");
  auto inv = body->inventory();
  if (inv.empty()) return fail(ErrorCode::kNotFound, "I'm not carrying anything.");
  std::string type = inv.begin()->first;
  if (a.contains("reference_object")) {  // "drop the wool": the named item
    auto tr = triples_of(a["reference_object"].value("filters", json::object()));
    std::string want = first(tr, "has_name").value_or(first(tr, "has_tag").value_or(""));
    if (!want.empty()) {
      auto it = std::find_if(inv.begin(), inv.end(), [&](const auto& e) { return e.first.find(singular(want)) != std::string::npos; });
      if (it == inv.end()) return fail(ErrorCode::kNotFound, "I'm not carrying any " + want + ".");
      type = it->first;
    }
  }
  int count = inv[type];
  std::vector<std::shared_ptr<task::Task>> parts;
  Eigen::Vector3i at = body->cell();
  if (a.contains("location")) {
    auto p = ic.resolve_location(a["location"], "SPEAKER");
    if (!p) return p.error();
    parts.push_back(std::make_shared<VoxelMoveTask>(*p, 1.0));
    at = to_cell(*p);
  }
  parts.push_back(command("drop", [type, count, at](lowlevel::VoxelActuator& b) { return b.drop_item(type, count, at); }));
  HandlerResult r;
  r.tasks.push_back(parts.size() == 1 ? parts.front() : std::make_shared<task::Sequence>(parts, "drop"));
  return r;
}

// SCOUT: walk a square around the agent, looking for the reference object.
Result<HandlerResult> handle_scout(InterpretContext& ic, const json& a) {
  // Walk a square around where the agent stands (8 blocks out), looking as it goes; with a
  // target, until memory knows it, then say where it is.
  Eigen::Vector3d at = ic.agent_position();
  std::vector<std::shared_ptr<task::Task>> legs;
  for (auto [dx, dz] : {std::pair{8, 0}, {8, 8}, {-8, 8}, {-8, -8}, {8, -8}, {0, 0}})
    legs.push_back(std::make_shared<VoxelMoveTask>(at + Eigen::Vector3d(dx, 0, dz), 2.5));
  auto explore = std::make_shared<task::Sequence>(legs, "scout");
  auto t = interpreter::scout_for(ic, a.value("reference_object", json()), explore);
  if (!t) return t.error();
  HandlerResult r;
  r.tasks.push_back(*t);
  return r;
}

// SPAWN: a mob of a type the body knows, where the speaker looks.
Result<HandlerResult> handle_spawn(InterpretContext& ic, const json& a) {
  json filters = a.value("reference_object", json::object()).value("filters", json::object());
  auto tr = triples_of(filters);
  std::string type = singular(first(tr, "has_name").value_or(first(tr, "has_tag").value_or("")));
  auto* body = ic.agent().mover().voxel();
  const std::vector<std::string> known = body ? body->mob_types() : std::vector<std::string>{};
  if (known.empty()) return fail(ErrorCode::kUnsupported, "I can't spawn anything here");
  if (type == "sheep" || type == "sheeps") type = "sheep";
  if (std::find(known.begin(), known.end(), type) == known.end())
    return fail(ErrorCode::kNotFound, "I don't know how to spawn a " + (type.empty() ? std::string("that") : type) + ".");
  auto p = ic.resolve_location(a.value("location", json::object()), "SPEAKER_LOOK");
  if (!p) return p.error();
  Eigen::Vector3i at = to_cell(*p);
  if (view_of(ic).solid(at)) at.y() += 1;
  HandlerResult r;
  r.tasks.push_back(std::make_shared<VoxelSpawnTask>(type, count_of(filters), at));
  return r;
}

}  // namespace

void add_voxel_handlers(interpreter::ActionRegistry& reg) {
  interpreter::add_common_handlers(reg);
  add_voxel_hooks(reg);
  // A MOVE with a stop condition ("follow me") is one VoxelFollowTask that walks itself: the
  // common handler's repeat adds a move task per step, which grows memory and floods the tasks
  // pane while the agent stands by a still player. Plain moves stay the common handler's.
  if (const interpreter::ActionHandler* common = reg.find("MOVE")) {
    reg.add("MOVE", [move = *common](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
      if (!a.contains("stop_condition")) return move(ic, a);
      auto stop = ic.resolve_condition(a["stop_condition"], "stop_condition");
      const interpreter::ActionRegistry* actions = &ic.registry();
      json location = a.value("location", json::object());
      auto follow = std::make_shared<VoxelFollowTask>(
          [actions, speaker = ic.speaker(), location](AgentContext& ctx) -> std::optional<Eigen::Vector3d> {
            InterpretContext inner(ctx, *actions, speaker, "");
            auto p = inner.resolve_location(location);
            if (!p) return std::nullopt;
            return *p;
          });
      follow->set_stop_condition(std::move(stop));
      HandlerResult r;
      r.tasks.push_back(std::move(follow));
      return r;
    });
  }
  reg.add("BUILD", handle_build);
  reg.add("DESTROY", handle_destroy);
  reg.add("DIG", handle_dig);
  reg.add("FILL", handle_fill);
  reg.add("FREEBUILD", handle_freebuild);
  reg.add("MODIFY", handle_modify);
  reg.add("GET", handle_get);
  reg.add("DROP", handle_drop);
  reg.add("SCOUT", handle_scout);
  reg.add("SPAWN", handle_spawn);
}

// ---------------------------------------------------------------------------------------------
// Idle behaviours

void IdleBehaviourConfig::load(ConfigReader& r) {
  r.get("enabled", enabled).get("after_seconds", after_seconds).get("behaviours", behaviours);
  if (!(after_seconds >= 0)) throw ConfigError(json_path(r.path(), "after_seconds"), "must be >= 0");
  for (std::size_t i = 0; i < behaviours.size(); ++i)
    if (behaviours[i] != "come_to_player" && behaviours[i] != "build_random_shape")
      throw ConfigError(json_path(json_path(r.path(), "behaviours"), i),
                        "unknown idle behaviour '" + behaviours[i] + "' (come_to_player, build_random_shape)");
}

void VoxelAgentConfig::load(ConfigReader& r) {
  SimAgentConfig::load(r);
  if (const auto* d = r.raw("idle")) idle = load_config<IdleBehaviourConfig>(*d, json_path(r.path(), "idle"));
}

namespace {
// The action an idle behaviour runs, as a logical form's action dict, so it goes through the
// same handlers (reach, build ledger, undo) as a spoken command; "" speaker when none is known.
std::pair<json, std::string> idle_action(const std::string& behaviour, AgentContext& ctx, const sim::VoxelWorld& world,
                                         const Eigen::Vector3d& agent_at, double agent_yaw) {
  if (behaviour == "come_to_player") {
    const sim::Player* best = nullptr;
    double best_d = 0;
    for (const auto& p : world.players()) {
      double d = (p.at.cast<double>() - agent_at).norm();
      if (!best || d < best_d) best = &p, best_d = d;
    }
    if (!best) return {json(), ""};
    return {{{"action_type", "MOVE"}, {"location", {{"reference_object", {{"special_reference", "SPEAKER"}}}}}}, best->name};
  }
  static const char* kShapes[] = {"cube", "tower", "sphere", "square"};
  static const char* kColours[] = {"red", "blue", "yellow", "green", "white", "orange"};
  std::uniform_int_distribution<int> shape(0, 3), colour(0, 5), size(2, 3);
  std::string name = kShapes[shape(ctx.rng())];
  json triples = json::array({{{"pred_text", "has_name"}, {"obj_text", name}},
                              {{"pred_text", "has_colour"}, {"obj_text", kColours[colour(ctx.rng())]}}});
  if (name != "tower") triples.push_back({{"pred_text", "has_size"}, {"obj_text", std::to_string(size(ctx.rng()))}});
  Eigen::Vector3d at = agent_at + 4.0 * Eigen::Vector3d(std::sin(agent_yaw), 0, std::cos(agent_yaw));
  std::string coords = fmt::format("{} {} {}", std::lround(at.x()), std::lround(at.y()), std::lround(at.z()));
  return {{{"action_type", "BUILD"},
           {"schematic", {{"filters", {{"triples", triples}}}}},
           {"location", {{"reference_object", {{"special_reference", {{"coordinates_span", coords}}}}}}}},
          ""};
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Assembly

struct VoxelAgent::Impl {
  std::shared_ptr<sim::VoxelWorld> world;
  std::unique_ptr<Agent> agent;
  std::shared_ptr<memory::SqliteMemory> memory;
  std::shared_ptr<dialogue::DialogueManager> dialogue;
  std::shared_ptr<interpreter::ActionRegistry> actions;
  std::shared_ptr<VoxelMemoryWriter> writer;
};

VoxelAgent::VoxelAgent(std::shared_ptr<sim::VoxelWorld> world, VoxelAgentConfig config)
    : VoxelAgent(std::move(world), std::move(config), nullptr) {}

VoxelAgent::VoxelAgent(std::shared_ptr<sim::VoxelWorld> world, VoxelAgentConfig config,
                       std::unique_ptr<lowlevel::LowLevelMover> body)
    : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.world = std::move(world);
  std::tie(I.agent, I.memory) = make_agent_core(config);
  if (body) {
    // Another body (a game server): the agent reads blocks and spawns only through its facet.
    lowlevel::VoxelActuator* facet = body->voxel();
    if (!facet || !facet->voxel_view()) throw LogicError("VoxelAgent: the body has no voxel facet with a voxel_view()");
    I.agent->set_mover(std::move(body));
  } else {
    // The simulated world steps itself at the start of every agent step; the body only commands.
    auto simulation = std::make_shared<sim::VoxelSimulation>(I.world);
    I.agent->set_mover(std::make_shared<sim::VoxelSimMover>(simulation));
    I.agent->add_world_step("world", [simulation] { simulation->step(); });
    // Item stacks on the ground are seen as they are (the simulator's ground truth, as droidlet's
    // low-level perception reads item stacks within 64 cells): one ItemStack node per stack,
    // updated when it grows and removed when it is picked up.
    auto item_nodes = std::make_shared<std::map<std::int64_t, NodeId>>();
    std::weak_ptr<sim::VoxelWorld> weak_world = I.world;
    std::weak_ptr<memory::SqliteMemory> weak_memory = I.memory;
    Agent* agent = I.agent.get();
    I.agent->add_world_step("items", [weak_world, weak_memory, item_nodes, agent] {
      auto world = weak_world.lock();
      auto memory = weak_memory.lock();
      if (!world || !memory) return;
      std::set<std::int64_t> seen;
      for (const auto& st : world->items()) {
        seen.insert(st.eid);
        const Eigen::Vector3d at = st.at.cast<double>();
        auto it = item_nodes->find(st.eid);
        if (it == item_nodes->end()) {
          memory::ItemStackNode n;
          n.eid = st.eid;
          n.type_name = st.item;
          n.count = st.count;
          n.position = at;
          n.create_time = n.updated_time = agent->now();
          (*item_nodes)[st.eid] = memory->add(n);
        } else if (auto cur = memory->get<memory::ItemStackNode>(it->second);
                   cur && (cur->count != st.count || (cur->position - at).norm() > 1e-9)) {
          cur->count = st.count;
          cur->position = at;
          cur->updated_time = agent->now();
          memory->update(*cur);
        }
      }
      for (auto it = item_nodes->begin(); it != item_nodes->end();) {
        if (seen.count(it->first)) {
          ++it;
        } else {
          memory->remove_node(it->second);
          it = item_nodes->erase(it);
        }
      }
    });
  }
  ComponentArgs perception_args;
  perception_args.type = "voxel/heuristic_perception";
  perception_args.name = "perception";
  perception_args.logger = Logger("perception");
  perception_args.seed = config.seed;
  I.agent->add_perception(std::make_shared<perception::VoxelHeuristicPerception>(
      perception_args, perception::VoxelHeuristicPerception::Config{}));
  auto ledger = std::make_shared<VoxelBuildLedger>();  // builds claim cells, the writer reads them
  I.agent->provide<VoxelBuildLedger>(ledger);
  I.writer = std::make_shared<VoxelMemoryWriter>(I.world->ground_top(), ledger);
  I.agent->set_perception_writer(I.writer);

  // Known objects and plain blocks go into memory before the first step.
  I.memory->transaction([&] {
    for (const auto& obj : I.world->objects()) {
      memory::VoxelObjectNode v;
      for (const auto& b : obj.blocks) v.blocks[{b.at.x(), b.at.y(), b.at.z()}] = b.block;
      v.name = obj.name;
      NodeId id = I.memory->add(v);
      for (const char* t : {"_block_object", "VOXEL_OBJECT", "_physical_object", "_destructible", "_not_location"}) I.memory->tag(id, t);
      for (const auto& t : obj.tags) I.memory->tag(id, t);
      if (!obj.colour.empty()) {
        I.memory->add_triple({0, memory::TripleTerm::of(id), "has_colour", memory::TripleTerm::of(obj.colour), 1.0});
      } else {
        // No colour given: the blocks' colours, as droidlet's perception reads them from its
        // colour tables (red wool → red, gold → yellow), so "the red tower" finds it.
        std::set<std::string> colours;
        for (const auto& b : obj.blocks)
          if (std::string c = geometry::colour_of(b.block); !c.empty()) colours.insert(c);
        for (const auto& c : colours)
          I.memory->add_triple({0, memory::TripleTerm::of(id), "has_colour", memory::TripleTerm::of(c), 1.0});
      }
      I.writer->adopt(*I.memory, id);
    }
    for (const auto& b : I.world->blocks_above_ground())
      if (!I.writer->owner(b.at)) I.writer->change(*I.memory, b.at, "air", b.block, false);
    I.writer->flush(*I.memory);  // each object written once, however many blocks it has
  });

  I.actions = std::make_shared<interpreter::ActionRegistry>();
  add_voxel_handlers(*I.actions);
  I.dialogue = std::make_shared<dialogue::DialogueManager>(config.dialogue);
  wire_controller(*I.agent, I.dialogue, I.actions, I.memory);
  if (config.idle.enabled && !config.idle.behaviours.empty()) {
    // Checked at the start of each step: after `after_seconds` of idling, one behaviour runs
    // through its action handler and its tasks are scheduled like a command's.
    auto idle_since = std::make_shared<double>(-1);
    Agent* agent = I.agent.get();
    auto actions = I.actions;
    auto world = I.world;
    auto memory = I.memory;
    IdleBehaviourConfig cfg = config.idle;
    I.agent->add_world_step("idle", [agent, actions, world, memory, cfg, idle_since] {
      const double now = agent->now();
      if (!agent->idle()) {
        *idle_since = now;
        return;
      }
      if (*idle_since < 0) *idle_since = now;
      if (now - *idle_since < cfg.after_seconds) return;
      *idle_since = now;
      AgentContext& ctx = agent->context();
      auto self = memory->get_node(memory->self_id());
      if (!self || !self->position) return;
      std::uniform_int_distribution<std::size_t> pick(0, cfg.behaviours.size() - 1);
      auto [action, speaker] = idle_action(cfg.behaviours[pick(ctx.rng())], ctx, *world, *self->position, self->yaw);
      if (action.is_null()) return;
      const interpreter::ActionHandler* handler = actions->find(action["action_type"].get<std::string>());
      if (!handler) return;
      InterpretContext ic(ctx, *actions, speaker, "");
      auto r = (*handler)(ic, action);
      if (!r) return;  // nowhere to build, nobody to visit: try again after the next idle spell
      if (r->tasks.empty()) return;
      ctx.tasks().add(ctx, r->tasks.size() == 1 ? r->tasks.front() : std::make_shared<task::Sequence>(r->tasks));
    });
  }
}

VoxelAgent::~VoxelAgent() = default;
Agent& VoxelAgent::agent() { return *impl_->agent; }
sim::VoxelWorld& VoxelAgent::world() { return *impl_->world; }
memory::Memory& VoxelAgent::memory() { return *impl_->memory; }
dialogue::DialogueManager& VoxelAgent::dialogue() { return *impl_->dialogue; }
interpreter::ActionRegistry& VoxelAgent::actions() { return *impl_->actions; }
void VoxelAgent::set_parser(dialogue::ParseFn parser) { impl_->dialogue->set_parser(std::move(parser)); }

json VoxelAgent::memory_report() const {
  json ros = json::array();
  auto& m = *impl_->memory;
  for (auto kind : {memory::NodeKind::kVoxelObject, memory::NodeKind::kMob, memory::NodeKind::kItemStack}) {
    for (NodeId id : m.nodes_of_kind(kind)) {
      auto n = m.get_node(id);
      if (!n) continue;
      Eigen::Vector3d at = n->position.value_or(Eigen::Vector3d::Zero());
      if (kind == memory::NodeKind::kVoxelObject) at = memory::VoxelObjectNode::from_node(*n).position();
      json tags = json::array();
      for (const auto& t : m.tags_of(id))
        if (!t.empty() && t[0] != '_' && t != "VOXEL_OBJECT") tags.push_back(t);
      std::string name = n->name;
      if (name.empty())  // a build's name is its has_name triple ("cube", "tower")
        for (const auto& t : m.get_triples({memory::TripleTerm::of(id), std::string("has_name"), std::nullopt}))
          if (!t.object.is_node()) {
            name = t.object.text;
            break;
          }
      ros.push_back({{"memid", std::to_string(id)},
                     {"node_type", kind == memory::NodeKind::kVoxelObject ? "BlockObject"
                                    : kind == memory::NodeKind::kMob   ? "Mob"
                                                                        : "ItemStack"},
                     {"at", {at.x(), at.y(), at.z()}},
                     {"name", name},
                     {"tags", tags}});
    }
  }
  return {{"reference_objects", ros}};
}

// ---------------------------------------------------------------------------------------------
// Scenario backend

namespace {
class VoxelBackend : public scenario::Backend {
 public:
  explicit VoxelBackend(const scenario::Scenario& s) {
    world_ = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(s.world, "world"));
    VoxelAgentConfig c;
    c.seed = s.seed;
    c.dt = s.dt;
    agent_ = std::make_unique<VoxelAgent>(world_, c);
  }
  Agent& agent() override { return agent_->agent(); }
  std::vector<std::string> speakers() const override {
    std::vector<std::string> out;
    for (const auto& p : world_->players()) out.push_back(p.name);
    return out;
  }
  void apply(const scenario::Event& e, const std::string& speaker) override {
    if (e.move_to) world_->move_player(speaker, to_cell(*e.move_to));
    if (e.look_at) world_->set_player_look(speaker, to_cell(*e.look_at));
  }
  void step_world() override {}  // the agent steps the simulation (Agent::add_world_step)
  json world_report() const override { return world_->report_json(); }
  json memory_report() const override { return agent_->memory_report(); }
  json report_logical_form(const json& lf, const Chat& chat) const override {
    return interpreter::text_leaves(lf, chat, false);
  }
  void validate_logical_form(const json& lf, const std::string& path) const override {
    check_scenario_logical_form(lf, path);
  }

 private:
  std::shared_ptr<sim::VoxelWorld> world_;
  std::unique_ptr<VoxelAgent> agent_;
};
}  // namespace

void register_voxel_backend(scenario::BackendRegistry& registry) {
  registry.add("voxel", [](const scenario::Scenario& s) { return std::make_unique<VoxelBackend>(s); });
}

}  // namespace droidlet::agents
