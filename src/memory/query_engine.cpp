// The shared FILTERS engine: triple patterns give candidate sets (intersected), then author,
// comparators, selector and output are applied in process. Memory::on_execute's default.
#include "memory/query_engine.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>

#include "droidlet/core/error.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet::memory {

namespace detail {

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& message) { throw ParseError(path + ": " + message); }

void sort_unique(std::vector<NodeId>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

std::vector<NodeId> intersect(const std::vector<NodeId>& a, const std::vector<NodeId>& b) {
  std::vector<NodeId> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

double unit_scale(const std::string& measure) {
  if (measure == "MINUTES" || measure == "MINUTE") return 60;
  if (measure == "HOURS" || measure == "HOUR") return 3600;
  return 1;
}

}  // namespace

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

KindRange kind_range(MemoryType t) {
  switch (t) {
    case MemoryType::kReferenceObject: return {1, 31};
    case MemoryType::kTasks: return {35, 35};
    case MemoryType::kChat: return {32, 32};
    case MemoryType::kProgram: return {33, 33};
    case MemoryType::kAll: return {1, 1 << 20};
  }
  return {1, 31};
}

bool pred_matches_tags(const std::string& pred) { return pred.rfind("has_", 0) == 0 && pred != "has_tag"; }

bool is_special_tag(const TriplePattern& p) {
  if (p.pred_text != "has_tag" || !p.obj_text) return false;
  std::string u = upper(*p.obj_text);
  return u == "SELF" || u == "SPEAKER";
}

std::optional<Eigen::Vector3d> direction_of(const std::string& dir, double yaw) {
  if (dir == "FRONT") return forward_of(yaw);
  if (dir == "BACK") return Eigen::Vector3d(-forward_of(yaw));
  if (dir == "LEFT") return left_of(yaw);
  if (dir == "RIGHT") return Eigen::Vector3d(-left_of(yaw));
  if (dir == "UP") return Eigen::Vector3d(0, 1, 0);
  if (dir == "DOWN") return Eigen::Vector3d(0, -1, 0);
  return std::nullopt;
}

QueryResult QueryEngine::run(const Query& q, const std::string& path) {
  validate(q, path);
  if (auto r = fast_path(q, path)) return std::move(*r);
  std::vector<NodeId> ids = filtered_candidates(q, path);
  ids = select(q, std::move(ids), path);
  return output(q, ids, path);
}

// ---- validation ---------------------------------------------------------------------------

void QueryEngine::validate_attribute(const Attribute& a, const std::string& path) {
  if (a.kind == Attribute::Kind::kTaskInfo && !a.inner) bad(path + ".task_info", "needs an attribute of the reference object");
  if (a.kind == Attribute::Kind::kLinearExtent && a.relative_direction != "AWAY" && !direction_of(a.relative_direction, 0))
    bad(path + ".linear_extent.relative_direction",
        "unsupported direction '" + a.relative_direction + "' (LEFT, RIGHT, FRONT, BACK, UP, DOWN, AWAY)");
  if (a.source) validate_location(*a.source, path + ".linear_extent.source");
  if (a.inner) validate_attribute(*a.inner, path + ".task_info.reference_object");
}

void QueryEngine::validate_location(const LocationRef& l, const std::string& path) {
  if (l.kind == LocationRef::Kind::kFilters && !l.filters) bad(path + ".reference_object.filters", "missing nested query");
  if (!std::isfinite(l.steps)) bad(path + ".steps", "not a finite number");
}

void QueryEngine::validate_value(const ValueExpr& v, const std::string& path) {
  if (v.kind == ValueExpr::Kind::kQuery && !v.query) bad(path, "missing nested query");
  if (v.kind == ValueExpr::Kind::kAttribute) validate_attribute(v.attribute, path + ".attribute");
}

void QueryEngine::validate(const Query& q, const std::string& path) {
  for (std::size_t i = 0; i < q.triples.size(); ++i) {
    const auto& t = q.triples[i];
    std::string tp = path + ".triples[" + std::to_string(i) + "]";
    bool has_obj = t.obj_text || t.obj, has_subj = t.subj_text || t.subj;
    if (t.pred_text.empty()) bad(tp + ".pred_text", "empty predicate");
    if (!has_obj && !has_subj) bad(tp, "a triple needs an object or a subject");
    if (has_obj && has_subj) bad(tp, "a triple may give an object or a subject, not both");
  }
  for (std::size_t i = 0; i < q.comparators.size(); ++i) {
    std::string cp = path + ".comparator[" + std::to_string(i) + "]";
    validate_value(q.comparators[i].left, cp + ".input_left");
    validate_value(q.comparators[i].right, cp + ".input_right");
    if (q.comparators[i].modulus && *q.comparators[i].modulus == 0) bad(cp + ".comparison_type.modulus", "modulus must not be 0");
    if (q.comparators[i].close_tolerance && *q.comparators[i].close_tolerance < 0)
      bad(cp + ".comparison_type.close_tolerance", "tolerance must not be negative");
  }
  if (q.selector) {
    const auto& s = *q.selector;
    std::string sp = path + ".selector";
    if (s.quantity == Selector::Quantity::kRandom && s.random_n == 0) bad(sp + ".return_quantity.random", "must be at least 1");
    if (s.quantity == Selector::Quantity::kArgval) {
      if (s.ordinal == 0) bad(sp + ".return_quantity.argval.ordinal", "must be at least 1 (FIRST)");
      validate_attribute(s.argval_quantity, sp + ".return_quantity.argval.quantity");
    }
    if (s.location) validate_location(*s.location, sp + ".location");
  }
  if (q.output.kind == Output::Kind::kAttribute) validate_attribute(q.output.attribute, path + ".output.attribute");
}

// ---- primitives (generic) -----------------------------------------------------------------

std::vector<NodeId> QueryEngine::subjects_with(const std::string& pred, const TripleTerm& object, bool tags_too,
                                               KindRange range) {
  std::vector<NodeId> out;
  auto collect = [&](const std::string& p) {
    for (const auto& t : mem_.get_triples({std::nullopt, p, object}))
      if (t.subject.is_node() && in_range(t.subject.node, range)) out.push_back(t.subject.node);
  };
  collect(pred);
  if (tags_too) collect("has_tag");
  sort_unique(out);
  return out;
}

std::vector<NodeId> QueryEngine::objects_of(const TripleTerm& subject, const std::string& pred, KindRange range) {
  std::vector<NodeId> out;
  for (const auto& t : mem_.get_triples({subject, pred, std::nullopt}))
    if (t.object.is_node() && in_range(t.object.node, range)) out.push_back(t.object.node);
  sort_unique(out);
  return out;
}

std::vector<NodeId> QueryEngine::all_in_range(KindRange range) {
  std::vector<NodeId> ids;
  for (NodeKind k : all_node_kinds()) {
    int v = static_cast<int>(k);
    if (v < range.first || v > range.second) continue;
    auto part = mem_.nodes_of_kind(k);
    ids.insert(ids.end(), part.begin(), part.end());
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::string QueryEngine::first_text(NodeId id, const std::string& pred) {
  for (const auto& t : mem_.get_triples({TripleTerm::of(id), pred, std::nullopt}))
    if (!t.object.is_node()) return t.object.text;
  return {};
}

NodeId QueryEngine::first_object(NodeId id, const std::string& pred) {
  for (const auto& t : mem_.get_triples({TripleTerm::of(id), pred, std::nullopt}))
    if (t.object.is_node()) return t.object.node;
  return 0;
}

bool QueryEngine::block_type_matches(const std::string& block, const std::string& want) {
  NodeFilter f;
  f.kind = NodeKind::kBlockType;
  f.name = block;
  for (NodeId id : mem_.find_nodes(f))
    for (const char* pred : {"has_tag", "has_colour", "has_name", "has_block_type"})
      if (mem_.has_triple(id, pred, want)) return true;
  return false;
}

// ---- nodes and places ---------------------------------------------------------------------

const Node* QueryEngine::node(NodeId id) {
  auto it = cache_.find(id);
  if (it != cache_.end()) return &it->second;
  auto n = mem_.get_node(id);
  if (!n) return nullptr;
  return &cache_.emplace(id, std::move(*n)).first->second;
}

NodeId QueryEngine::speaker_id() {
  if (ctx_.speaker.empty()) return 0;
  return mem_.player_by_name(ctx_.speaker);
}

double QueryEngine::frame_yaw(Frame f) {
  if (f == Frame::kAbsolute) return 0;
  NodeId who = f == Frame::kSpeaker ? speaker_id() : 0;
  if (!who) who = mem_.self_id();
  const Node* n = node(who);
  return n ? n->yaw : 0;
}

std::optional<Eigen::Vector3d> QueryEngine::position_of(NodeId id) {
  const Node* n = node(id);
  if (!n || !n->position) return std::nullopt;
  return *n->position;
}

std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> QueryEngine::between_ends(const LocationRef& l,
                                                                                     const std::string& path) {
  if (l.second) {
    LocationRef first = l;
    first.second.reset();
    first.relative_direction.clear();
    auto a = reference_point(first, path + ".reference_object_1");
    auto b = reference_point(*l.second, path + ".reference_object_2");
    if (!a || !b) return std::nullopt;
    return std::make_pair(*a, *b);
  }
  // droidlet's "between the two towers": one reference whose query names both ends; the
  // first two matches with a position are the ends.
  if (l.kind != LocationRef::Kind::kFilters || !l.filters) return std::nullopt;
  Query sub = *l.filters;
  sub.output = Output{};
  QueryResult r = run(sub, path + ".reference_object.filters");
  std::vector<Eigen::Vector3d> ends;
  for (NodeId id : r.ids)
    if (auto p = position_of(id)) {
      ends.push_back(*p);
      if (ends.size() == 2) return std::make_pair(ends[0], ends[1]);
    }
  return std::nullopt;
}

std::optional<Eigen::Vector3d> QueryEngine::reference_point(const LocationRef& l, const std::string& path) {
  if (l.second || l.relative_direction == "BETWEEN") {
    // BETWEEN two references: the midpoint.
    auto ends = between_ends(l, path);
    if (!ends) return std::nullopt;
    return Eigen::Vector3d(0.5 * (ends->first + ends->second));
  }
  switch (l.kind) {
    case LocationRef::Kind::kSpeaker: {
      NodeId s = speaker_id();
      return s ? position_of(s) : std::nullopt;
    }
    case LocationRef::Kind::kAgent: return position_of(mem_.self_id());
    case LocationRef::Kind::kSpeakerLook: {
      NodeId s = speaker_id();
      NodeId a = s ? mem_.attention_of(s) : 0;
      return a ? position_of(a) : std::nullopt;
    }
    case LocationRef::Kind::kCoordinates: return l.coordinates;
    case LocationRef::Kind::kFilters: {
      Query sub = *l.filters;
      sub.output = Output{};
      QueryResult r = run(sub, path + ".reference_object.filters");
      for (NodeId id : r.ids)
        if (auto p = position_of(id)) return p;
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::optional<Eigen::Vector3d> QueryEngine::location_point(const LocationRef& l, const std::string& path) {
  auto p = reference_point(l, path);
  if (!p) return p;
  if (l.steps != 0) {
    if (auto d = direction_of(l.relative_direction, frame_yaw(l.frame))) *p += l.steps * *d;
  }
  return p;
}

// ---- candidates ---------------------------------------------------------------------------

bool QueryEngine::in_range(NodeId id, KindRange range) {
  auto m = mem_.info(id);
  return m && !m->is_archive() && static_cast<int>(m->kind) >= range.first && static_cast<int>(m->kind) <= range.second;
}

std::vector<NodeId> QueryEngine::pattern(const TriplePattern& t, KindRange range, const std::string& path) {
  bool tags_too = pred_matches_tags(t.pred_text);
  if (t.obj_text) {
    if (is_special_tag(t)) {
      NodeId id = upper(*t.obj_text) == "SELF" ? mem_.self_id() : speaker_id();
      if (id && in_range(id, range)) return {id};
      return {};
    }
    if (t.obj_text->empty()) return {};  // text objects are never empty
    return subjects_with(t.pred_text, TripleTerm::of(*t.obj_text), tags_too, range);
  }
  std::vector<NodeId> out;
  if (t.obj) {
    QueryResult sub = run(*t.obj, path + ".obj");
    for (NodeId o : sub.ids) {
      auto part = subjects_with(t.pred_text, TripleTerm::of(o), tags_too, range);
      out.insert(out.end(), part.begin(), part.end());
    }
  } else if (t.subj_text) {
    if (!t.subj_text->empty()) out = objects_of(TripleTerm::of(*t.subj_text), t.pred_text, range);
  } else if (t.subj) {
    QueryResult sub = run(*t.subj, path + ".subj");
    for (NodeId s : sub.ids) {
      auto part = objects_of(TripleTerm::of(s), t.pred_text, range);
      out.insert(out.end(), part.begin(), part.end());
    }
  }
  sort_unique(out);
  return out;
}

std::vector<NodeId> QueryEngine::triple_candidates(const Query& q, const std::string& path) {
  auto range = kind_range(q.memory_type);
  if (q.triples.empty()) return all_in_range(range);
  std::vector<NodeId> ids;
  for (std::size_t i = 0; i < q.triples.size(); ++i) {
    auto part = pattern(q.triples[i], range, path + ".triples[" + std::to_string(i) + "]");
    ids = i == 0 ? std::move(part) : intersect(ids, part);
    if (ids.empty()) break;
  }
  return ids;
}

bool QueryEngine::author_ok(const Query& q, NodeId id) {
  if (!q.author) return true;
  std::string who = *q.author;
  if (who == "SPEAKER") who = ctx_.speaker;
  std::vector<std::string> names = {who};
  if (who == "AGENT") {
    names = {kAgentSpeaker};
    if (const Node* self = node(mem_.self_id())) names.push_back(self->name);
  }
  auto m = mem_.info(id);
  if (m && m->kind == NodeKind::kChat) {
    const Node* n = node(id);
    return n && std::find(names.begin(), names.end(), n->name) != names.end();
  }
  for (const auto& n : names)
    if (!n.empty() && mem_.has_triple(id, "has_author", n)) return true;
  return false;
}

bool QueryEngine::wants_self(const Query& q) {
  if (q.include_self) return true;
  for (const auto& t : q.triples)
    if (t.pred_text == "has_tag" && t.obj_text && upper(*t.obj_text) == "SELF") return true;
  return false;
}

bool QueryEngine::passes(const Query& q, NodeId id, const std::string& path) {
  if (id == mem_.self_id() && q.memory_type != MemoryType::kTasks && !wants_self(q)) return false;
  if (!author_ok(q, id)) return false;
  for (std::size_t i = 0; i < q.comparators.size(); ++i)
    if (!compare(q.comparators[i], id, path + ".comparator[" + std::to_string(i) + "]")) return false;
  return true;
}

std::vector<NodeId> QueryEngine::filtered_candidates(const Query& q, const std::string& path) {
  std::vector<NodeId> ids = triple_candidates(q, path);
  if (q.include_self == false || q.author || !q.comparators.empty()) {
    std::vector<NodeId> kept;
    kept.reserve(ids.size());
    for (NodeId id : ids)
      if (passes(q, id, path)) kept.push_back(id);
    ids.swap(kept);
  }
  return ids;
}

// ---- attributes ---------------------------------------------------------------------------

bool QueryEngine::block_matches(const std::string& block, const std::string& want) {
  if (block == want) return true;
  std::string padded = " " + block + " ";
  if (padded.find(" " + want + " ") != std::string::npos) return true;
  auto key = block + '\x1f' + want;
  auto it = block_cache_.find(key);
  if (it != block_cache_.end()) return it->second;
  bool ok = block_type_matches(block, want);
  block_cache_.emplace(key, ok);
  return ok;
}

nlohmann::json QueryEngine::attribute(const Attribute& a, NodeId id, const std::string& path) {
  const Node* n = node(id);
  if (!n) return nullptr;
  auto pos = [&](int axis) -> nlohmann::json { return n->position ? nlohmann::json((*n->position)[axis]) : nlohmann::json(); };
  auto extent = [&](int axis) -> double { return n->bounds ? n->bounds->max()[axis] - n->bounds->min()[axis] : 0.0; };
  switch (a.kind) {
    case Attribute::Kind::kX: return pos(0);
    case Attribute::Kind::kY: return pos(1);
    case Attribute::Kind::kZ: return pos(2);
    case Attribute::Kind::kHeight: return extent(1);
    case Attribute::Kind::kWidth: return std::max(extent(0), extent(2));
    case Attribute::Kind::kSize: return std::max({extent(0), extent(1), extent(2)});
    case Attribute::Kind::kColour: {
      std::string c = first_text(id, "has_colour");
      return c.empty() ? nlohmann::json() : nlohmann::json(c);
    }
    case Attribute::Kind::kName: {
      if (!n->name.empty() && n->kind != NodeKind::kChat) return n->name;
      std::string c = first_text(id, "has_name");
      return c.empty() ? nlohmann::json() : nlohmann::json(c);
    }
    case Attribute::Kind::kTag: return mem_.tags_of(id);
    case Attribute::Kind::kRefType: return n->ref_type;
    case Attribute::Kind::kHeadPitch: return n->pitch;
    case Attribute::Kind::kHeadYaw: return n->yaw;
    case Attribute::Kind::kBornTime: return n->create_time;
    case Attribute::Kind::kModifyTime: return n->updated_time;
    case Attribute::Kind::kVisitTime: return n->attended_time;
    case Attribute::Kind::kFinishedTime:
      return n->data.is_object() ? n->data.value("finished_time", nlohmann::json()) : nlohmann::json();
    case Attribute::Kind::kSpeaker: return n->kind == NodeKind::kChat ? nlohmann::json(n->name) : nlohmann::json();
    case Attribute::Kind::kChat:
      return n->kind == NodeKind::kChat && n->data.is_object() ? n->data.value("text", nlohmann::json()) : nlohmann::json();
    case Attribute::Kind::kLogicalForm:
      return n->data.is_object() ? n->data.value("logical_form", nlohmann::json()) : nlohmann::json();
    case Attribute::Kind::kLocation:
      return n->position ? nlohmann::json::array({n->position->x(), n->position->y(), n->position->z()}) : nlohmann::json();
    case Attribute::Kind::kRunCount: return n->data.is_object() ? n->data.value("run_count", nlohmann::json()) : nlohmann::json();
    case Attribute::Kind::kCurrentTime: return ctx_.now;
    case Attribute::Kind::kLinearExtent: {
      if (!n->position) return nullptr;
      Eigen::Vector3d here = *n->position;
      std::optional<Eigen::Vector3d> src =
          a.source ? location_point(*a.source, path + ".linear_extent.source") : position_of(mem_.self_id());
      if (!src) return nullptr;
      Eigen::Vector3d d = here - *src;
      if (a.relative_direction == "AWAY") return d.norm();
      auto dir = direction_of(a.relative_direction, frame_yaw(a.frame));
      return dir ? nlohmann::json(d.dot(*dir)) : nlohmann::json();
    }
    case Attribute::Kind::kNumBlocks: {
      if (!n->data.is_object() || !n->data.contains("blocks")) return nullptr;
      const nlohmann::json& blocks = n->data.at("blocks");
      std::size_t count = 0;
      for (const auto& b : blocks) {
        std::string name = b[3].get<std::string>();
        bool all = true;
        for (const auto& want : a.block_names) all = all && block_matches(name, want);
        if (all) ++count;
      }
      return count;
    }
    case Attribute::Kind::kTaskInfo: {
      NodeId ref = first_object(id, "task_reference_object");
      if (!ref) return nullptr;
      return attribute(*a.inner, ref, path + ".task_info.reference_object");
    }
  }
  return nullptr;
}

// ---- comparators --------------------------------------------------------------------------

nlohmann::json QueryEngine::value(const ValueExpr& v, NodeId id, double scale, const std::string& path) {
  switch (v.kind) {
    case ValueExpr::Kind::kNumber: return v.number * scale;
    case ValueExpr::Kind::kText: return v.text;
    case ValueExpr::Kind::kAttribute: return attribute(v.attribute, id, path + ".attribute");
    case ValueExpr::Kind::kQuery: {
      QueryResult r = run(*v.query, path);
      if (v.query->output.kind == Output::Kind::kCount) return r.count;
      if (v.query->output.kind == Output::Kind::kAttribute) return r.values.empty() ? nlohmann::json() : r.values.front();
      return r.ids.empty() ? nlohmann::json() : nlohmann::json(r.ids.front());
    }
  }
  return nullptr;
}

bool QueryEngine::compare(const Comparator& c, NodeId id, const std::string& path) {
  double scale = unit_scale(c.measure);
  nlohmann::json l = value(c.left, id, scale, path + ".input_left");
  nlohmann::json r = value(c.right, id, scale, path + ".input_right");
  if (l.is_null() || r.is_null()) return false;
  if (c.set_all && (l.is_array() || r.is_array())) {
    // ALL: every element of the list side compares true against the other side.
    Comparator each = c;
    each.set_all = false;
    const nlohmann::json& list = l.is_array() ? l : r;
    if (list.empty()) return false;
    for (const auto& e : list)
      if (!compare_values(each, l.is_array() ? e : l, l.is_array() ? r : e)) return false;
    return true;
  }
  return compare_values(c, l, r);
}

bool QueryEngine::compare_values(const Comparator& c, const nlohmann::json& l, const nlohmann::json& r) {
  if (l.is_null() || r.is_null()) return false;
  if (l.is_array() != r.is_array()) {
    // ANY (the default) over a list side: EQUAL is membership, NOT_EQUAL its absence, an order
    // comparison holds when it holds for some element.
    const nlohmann::json& list = l.is_array() ? l : r;
    const nlohmann::json& one = l.is_array() ? r : l;
    bool contains = std::find(list.begin(), list.end(), one) != list.end();
    if (c.op == CompareOp::kEqual && !c.close_tolerance && !c.modulus) return contains;
    if (c.op == CompareOp::kNotEqual && !c.close_tolerance && !c.modulus) return !contains;
    for (const auto& e : list)
      if (compare_values(c, l.is_array() ? e : l, l.is_array() ? r : e)) return true;
    return false;
  }
  if (l.is_number() && r.is_number()) {
    double a = l.get<double>(), b = r.get<double>();
    if (c.modulus) {
      a = std::fmod(a, *c.modulus);
      if (a < 0) a += std::abs(*c.modulus);
    }
    double tol = c.close_tolerance.value_or(0);
    switch (c.op) {
      case CompareOp::kEqual: return std::abs(a - b) <= tol;
      case CompareOp::kNotEqual: return std::abs(a - b) > tol;
      case CompareOp::kGreater: return a > b;
      case CompareOp::kLess: return a < b;
      case CompareOp::kGreaterEqual: return a >= b - tol;
      case CompareOp::kLessEqual: return a <= b + tol;
    }
  }
  if (l.is_string() && r.is_string()) {
    const auto& a = l.get_ref<const std::string&>();
    const auto& b = r.get_ref<const std::string&>();
    switch (c.op) {
      case CompareOp::kEqual: return a == b;
      case CompareOp::kNotEqual: return a != b;
      case CompareOp::kGreater: return a > b;
      case CompareOp::kLess: return a < b;
      case CompareOp::kGreaterEqual: return a >= b;
      case CompareOp::kLessEqual: return a <= b;
    }
  }
  if (c.op == CompareOp::kEqual) return l == r;
  if (c.op == CompareOp::kNotEqual) return l != r;
  return false;
}

// ---- selector -----------------------------------------------------------------------------

std::optional<Eigen::AlignedBox3d> QueryEngine::reference_box(const LocationRef& l, const std::string& path) {
  if (l.kind == LocationRef::Kind::kFilters && l.filters) {
    Query sub = *l.filters;
    sub.output = Output{};
    QueryResult r = run(sub, path + ".reference_object.filters");
    for (NodeId id : r.ids) {
      const Node* n = node(id);
      if (n && n->bounds) return *n->bounds;
      if (n && n->position)
        return Eigen::AlignedBox3d(*n->position - Eigen::Vector3d::Constant(0.5), *n->position + Eigen::Vector3d::Constant(0.5));
    }
    return std::nullopt;
  }
  auto p = reference_point(l, path);
  if (!p) return std::nullopt;
  return Eigen::AlignedBox3d(*p - Eigen::Vector3d::Constant(0.5), *p + Eigen::Vector3d::Constant(0.5));
}

bool QueryEngine::direction_ok(const LocationRef& l, const Eigen::Vector3d& ref, NodeId id, const std::string& path) {
  auto p = position_of(id);
  const std::string& d = l.relative_direction;
  if (d.empty() || d == "AWAY") return true;
  if (!p) return false;
  if (auto dir = direction_of(d, frame_yaw(l.frame))) return (*p - ref).dot(*dir) > 1e-9;
  if (d == "NEAR" || d == "AROUND") {
    // the gap between the two boxes (a big object is near what touches its side)
    auto box = reference_box(l, path);
    const Node* n = node(id);
    if (!box || !n) return (*p - ref).norm() <= kNearDistance;
    Eigen::AlignedBox3d mine = n->bounds ? *n->bounds : Eigen::AlignedBox3d(*p, *p);
    Eigen::Vector3d gap = (box->min() - mine.max()).cwiseMax(mine.min() - box->max()).cwiseMax(0.0);
    return gap.norm() <= kNearDistance;
  }
  if (d == "INSIDE" || d == "OUTSIDE") {
    auto box = reference_box(l, path);
    if (!box) return false;
    Eigen::AlignedBox3d grown(box->min() - Eigen::Vector3d::Constant(0.5), box->max() + Eigen::Vector3d::Constant(0.5));
    return grown.contains(*p) == (d == "INSIDE");
  }
  if (d == "BETWEEN") {
    auto ends = between_ends(l, path);
    if (!ends) return false;
    const Eigen::Vector3d* a = &ends->first;
    const Eigen::Vector3d* b = &ends->second;
    Eigen::Vector3d ab = *b - *a;
    double len2 = ab.squaredNorm();
    if (len2 < 1e-12) return false;
    double t = (*p - *a).dot(ab) / len2;
    if (t <= 0 || t >= 1) return false;
    double off = (*p - (*a + t * ab)).norm();
    return off <= 0.5 * std::sqrt(len2) + 1.0;
  }
  return true;
}

std::vector<NodeId> QueryEngine::select(const Query& q, std::vector<NodeId> ids, const std::string& path) {
  if (!q.selector) return ids;
  const Selector& s = *q.selector;
  std::string sp = path + ".selector";
  if (s.location) {
    auto ref = reference_point(*s.location, sp + ".location");
    if (!ref) return {};
    std::vector<NodeId> kept;
    for (NodeId id : ids)
      if (position_of(id) && direction_ok(*s.location, *ref, id, sp + ".location")) kept.push_back(id);
    ids.swap(kept);
    if (s.quantity == Selector::Quantity::kAll) {
      auto p = location_point(*s.location, sp + ".location");
      std::vector<std::pair<double, NodeId>> d;
      for (NodeId id : ids) d.emplace_back((*position_of(id) - *p).norm(), id);
      std::sort(d.begin(), d.end());
      ids.clear();
      for (auto& e : d) ids.push_back(e.second);
    }
  }
  switch (s.quantity) {
    case Selector::Quantity::kAll: return ids;
    case Selector::Quantity::kRandom: {
      if (ids.empty()) return ids;
      std::mt19937_64 rng(ctx_.seed);
      std::vector<NodeId> out;
      if (s.same == Selector::Same::kDisallowed) {
        std::shuffle(ids.begin(), ids.end(), rng);
        ids.resize(std::min(ids.size(), s.random_n));
        return ids;
      }
      std::uniform_int_distribution<std::size_t> pick(0, ids.size() - 1);
      if (s.same == Selector::Same::kRequired) return std::vector<NodeId>(s.random_n, ids[pick(rng)]);
      for (std::size_t i = 0; i < s.random_n; ++i) out.push_back(ids[pick(rng)]);
      return out;
    }
    case Selector::Quantity::kArgval: {
      std::vector<std::pair<double, NodeId>> scored;
      for (NodeId id : ids) {
        nlohmann::json v = attribute(s.argval_quantity, id, sp + ".return_quantity.argval.quantity");
        if (v.is_number()) scored.emplace_back(v.get<double>(), id);
      }
      std::sort(scored.begin(), scored.end(), [&](const auto& a, const auto& b) {
        if (a.first != b.first) return s.polarity_max ? a.first > b.first : a.first < b.first;
        return a.second < b.second;
      });
      if (s.ordinal > scored.size()) return {};
      return {scored[s.ordinal - 1].second};
    }
  }
  return ids;
}

// ---- output -------------------------------------------------------------------------------

QueryResult QueryEngine::output(const Query& q, std::vector<NodeId>& ids, const std::string& path) {
  QueryResult r;
  r.ids = std::move(ids);
  r.count = r.ids.size();
  r.kinds.reserve(r.ids.size());
  for (NodeId id : r.ids) {
    auto m = mem_.info(id);
    r.kinds.push_back(m ? m->kind : NodeKind::kReferenceObject);
  }
  if (q.output.kind == Output::Kind::kAttribute)
    for (NodeId id : r.ids) r.values.push_back(attribute(q.output.attribute, id, path + ".output.attribute"));
  return r;
}

}  // namespace detail

QueryResult Memory::execute(const Query& query, const QueryContext& ctx) const { return on_execute(query, ctx); }

QueryResult Memory::on_execute(const Query& query, const QueryContext& ctx) const {
  detail::QueryEngine engine(*this, ctx);
  return engine.run(query, "filters");
}

}  // namespace droidlet::memory
