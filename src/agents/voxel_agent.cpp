// The voxel example agent: assembly, action handlers, and the scenario backend.
#include "droidlet/agents/voxel_agent.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>
#include <cmath>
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

const VoxelView& view_of(InterpretContext& ic) {
  auto* v = ic.agent().service<VoxelView>();
  if (!v) throw LogicError("the voxel agent has no VoxelView service");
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

// A schematic from a `schematic` dict: a shape, a single block, or a named thing in memory.
Result<std::pair<geometry::Schematic, std::string>> interpret_schematic(InterpretContext& ic, const json& schematic) {
  auto tr = triples_of(schematic.value("filters", json::object()));
  std::string name = first(tr, "has_name").value_or("cube");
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
    if (auto n = interpreter::parse_number(*v)) return std::optional<int>(std::max(1, static_cast<int>(std::lround(*n))));
    auto w = geometry::size_from_words(*v, ic.agent().step());
    if (!w) return fail(ErrorCode::kInvalidArgument, "how big is '" + *v + "'?");
    return std::optional<int>(*w);
  };
  // droidlet writes "a 5 x 3 wall" as one has_size "5 x 3": the numbers are length, width, height
  if (auto sz = first(tr, "has_size")) {
    std::vector<int> dims;
    std::string word;
    std::istringstream words(*sz);
    while (words >> word)
      if (auto n = interpreter::parse_number(word)) dims.push_back(std::max(1, static_cast<int>(std::lround(*n))));
    if (dims.size() >= 2) {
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
  auto made = geometry::make_shape(shape, p);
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

// Where a build goes: the location (default where the speaker looks), on top of the ground,
// shifted so it does not swallow the agent or the speaker.
Result<Eigen::Vector3i> build_origin(InterpretContext& ic, const json& action, const geometry::Schematic& s) {
  auto p = ic.resolve_location(action.value("location", json::object()), "SPEAKER_LOOK");
  if (!p) return p.error();
  const VoxelView& v = view_of(ic);
  Eigen::Vector3i o = to_cell(*p);
  if (v.solid(o)) o.y() += 1;  // looking at a block: build on top of it
  Eigen::Vector3i dims = s.dims();
  Eigen::Vector3i agent = to_cell(ic.agent_position()), speaker = to_cell(ic.speaker_position());
  auto covers = [&](const Eigen::Vector3i& origin, const Eigen::Vector3i& c) {
    Eigen::Vector3i lo = origin, hi = origin + dims - Eigen::Vector3i::Ones();
    return (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
  };
  for (int i = 0; i < 20 && (covers(o, agent) || covers(o, speaker)); ++i) o.x() += 1;
  return o;
}

// Blocks of a voxel object, and its triples to restore on undo.
void object_edits(memory::Memory& m, NodeId id, BlockList& edits, std::vector<std::pair<std::string, std::string>>& triples) {
  auto v = m.get<memory::VoxelObjectNode>(id);
  if (!v) return;
  for (const auto& [c, b] : v->blocks) edits.push_back({Eigen::Vector3i(c[0], c[1], c[2]), "air"});
  for (const auto& t : m.get_triples({memory::TripleTerm::of(id), std::nullopt, std::nullopt}))
    if (!t.object.is_node()) triples.push_back({t.predicate, t.object.text});
}

std::shared_ptr<task::Task> command(std::string name, std::function<lowlevel::MoveHandle(lowlevel::VoxelActuator&)> fn) {
  return std::make_shared<VoxelCommandTask>(std::move(name), std::move(fn));
}
}  // namespace

void add_voxel_handlers(interpreter::ActionRegistry& reg) {
  interpreter::add_common_handlers(reg);
  auto& h = reg.hooks;
  h.default_steps = 5;
  h.metres_per_unit = 1;
  h.integer_cells = true;
  h.move_to = [](InterpretContext&, const Eigen::Vector3d& target, bool near) -> std::shared_ptr<task::Task> {
    return std::make_shared<VoxelMoveTask>(target, near ? 2.5 : 1.0);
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
          auto* v = ctx.service<VoxelView>();
          auto* b = ctx.mover().voxel();
          if (!v || !b) return false;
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

  reg.add("BUILD", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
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
    auto origin = build_origin(ic, a, s);
    if (!origin) return origin.error();
    for (int i = 0; i < count; ++i) {
      Eigen::Vector3i o = *origin + Eigen::Vector3i((s.dims().x() + 1) * i, 0, 0);
      BlockList edits = s.placed_at(o).world_blocks();
      auto t = std::make_shared<VoxelEditTask>("build", std::move(edits));
      t->set_result_tags(tags);
      r.tasks.push_back(t);
    }
    return r;
  });

  reg.add("DESTROY", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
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
  });

  reg.add("DIG", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    auto tr = triples_of(a.value("schematic", json::object()).value("filters", json::object()));
    auto dim = [&](const char* key, int def) -> Result<int> {
      auto v = first(tr, key);
      if (!v) return def;
      if (auto n = interpreter::parse_number(*v)) {
        if (!(*n <= 1e6)) return fail(ErrorCode::kInvalidArgument, "I can't dig a hole " + *v + " blocks across.");
        return std::max(1, static_cast<int>(std::lround(*n)));
      }
      auto w = geometry::size_from_words(*v, ic.agent().step());
      if (!w) return fail(ErrorCode::kInvalidArgument, "how big is '" + *v + "'?");
      return *w;
    };
    auto size = dim("has_size", 1);
    if (!size) return size.error();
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
    // Dig from the surface at that column downwards.
    while (c.y() > v.bounds_min().y() && !v.solid(c)) --c.y();
    while (c.y() < v.bounds_max().y() && v.solid(c + Eigen::Vector3i(0, 1, 0))) ++c.y();
    BlockList edits;
    int x0 = c.x() - (*width - 1) / 2, z0 = c.z() - (*length - 1) / 2;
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
  });

  reg.add("FILL", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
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
    if (objs) {
      auto p = ic.position_of(objs->front());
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
  });

  reg.add("FREEBUILD", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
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
  });

  reg.add("SPAWN", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    json filters = a.value("reference_object", json::object()).value("filters", json::object());
    auto tr = triples_of(filters);
    std::string type = singular(first(tr, "has_name").value_or(first(tr, "has_tag").value_or("")));
    auto* access = ic.agent().service<VoxelWorldAccess>();
    if (!access) return fail(ErrorCode::kUnsupported, "I can't spawn anything here");
    if (type == "sheep" || type == "sheeps") type = "sheep";
    if (std::find(access->mob_types.begin(), access->mob_types.end(), type) == access->mob_types.end())
      return fail(ErrorCode::kNotFound, "I don't know how to spawn a " + (type.empty() ? std::string("that") : type) + ".");
    auto p = ic.resolve_location(a.value("location", json::object()), "SPEAKER_LOOK");
    if (!p) return p.error();
    Eigen::Vector3i at = to_cell(*p);
    if (view_of(ic).solid(at)) at.y() += 1;
    HandlerResult r;
    r.tasks.push_back(std::make_shared<VoxelSpawnTask>(type, count_of(filters), at));
    return r;
  });
}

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

VoxelAgent::VoxelAgent(std::shared_ptr<sim::VoxelWorld> world, VoxelAgentConfig config) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.world = std::move(world);
  std::tie(I.agent, I.memory) = make_agent_core(config);
  I.agent->set_mover(sim::make_voxel_sim_mover(I.world, true));
  I.agent->provide<VoxelView>(std::static_pointer_cast<VoxelView>(I.world));
  auto access = std::make_shared<VoxelWorldAccess>();
  std::weak_ptr<sim::VoxelWorld> weak = I.world;
  access->spawn_mob = [weak](const std::string& type, const Eigen::Vector3i& at) {
    auto w = weak.lock();
    if (!w || !w->in_bounds(at)) return false;
    w->spawn_mob(type, at);
    return true;
  };
  access->mob_types = {"cow", "sheep", "pig", "chicken", "horse", "rabbit", "wolf", "cat", "llama", "zombie", "skeleton", "spider", "creeper", "villager"};
  I.agent->provide(access);
  I.agent->add_perception(std::make_shared<perception::VoxelHeuristicPerception>(
      ComponentArgs{"voxel/heuristic_perception", "perception", Logger("perception"), config.seed, "", ""},
      perception::VoxelHeuristicPerception::Config{}));
  I.writer = std::make_shared<VoxelMemoryWriter>(I.world->ground_top());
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
      if (!obj.colour.empty())
        I.memory->add_triple({0, memory::TripleTerm::of(id), "has_colour", memory::TripleTerm::of(obj.colour), 1.0});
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
  for (auto kind : {memory::NodeKind::kVoxelObject, memory::NodeKind::kMob}) {
    for (NodeId id : m.nodes_of_kind(kind)) {
      auto n = m.get_node(id);
      if (!n) continue;
      Eigen::Vector3d at = n->position.value_or(Eigen::Vector3d::Zero());
      if (kind == memory::NodeKind::kVoxelObject) at = memory::VoxelObjectNode::from_node(*n).position();
      json tags = json::array();
      for (const auto& t : m.tags_of(id))
        if (!t.empty() && t[0] != '_' && t != "VOXEL_OBJECT") tags.push_back(t);
      std::string name = n->name;
      ros.push_back({{"memid", std::to_string(id)},
                     {"node_type", kind == memory::NodeKind::kVoxelObject ? "BlockObject" : "Mob"},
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
  void step_world() override {}  // the body steps the world in each observe()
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
