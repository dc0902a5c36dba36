// The FILTERS query engine of SqliteMemory: triple patterns compile to parameterised SQL over
// the triples index (the SQL text depends only on the query's shape; every value is bound),
// then a small in-process step applies author, comparators, selector and output. A nearest-to
// location selector over text triples runs as an expanding R*Tree search joined with the
// triples, so it does not grow with the number of matching nodes.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <set>
#include <unordered_set>

#include "droidlet/core/types.hpp"
#include "memory/sqlite_impl.hpp"

namespace droidlet::memory {

using detail::Stmt;

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& message) { throw ParseError(path + ": " + message); }

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::pair<int, int> kind_range(MemoryType t) {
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

// SQL for one text-object pattern; its shape depends only on whether tags also match.
const char* pattern_sql(const std::string& pred) {
  return pred_matches_tags(pred)
             ? "SELECT subj FROM triples WHERE pred IN (?1, 'has_tag') AND obj_text = ?2 AND skind BETWEEN ?3 AND ?4"
             : "SELECT subj FROM triples WHERE pred = ?1 AND obj_text = ?2 AND skind BETWEEN ?3 AND ?4";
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

void sort_unique(std::vector<NodeId>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

std::vector<NodeId> intersect(const std::vector<NodeId>& a, const std::vector<NodeId>& b) {
  std::vector<NodeId> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

bool is_special_tag(const TriplePattern& p) {
  if (p.pred_text != "has_tag" || !p.obj_text) return false;
  std::string u = upper(*p.obj_text);
  return u == "SELF" || u == "SPEAKER";
}

class Engine {
 public:
  Engine(const SqliteMemory& mem, SqliteMemory::Impl& impl, const QueryContext& ctx) : mem_(mem), I_(impl), ctx_(ctx) {}

  QueryResult run(const Query& q, const std::string& path) {
    validate(q, path);
    std::vector<NodeId> ids;
    if (simple_path_applies(q)) return simple_text_query(q);
    if (spatial_path_applies(q)) {
      ids = nearest_spatial(q, path);
    } else {
      ids = filtered_candidates(q, path);
      ids = select(q, std::move(ids), path);
    }
    return output(q, ids, path);
  }

 private:
  // ---- validation ----------------------------------------------------------------------
  void validate_attribute(const Attribute& a, const std::string& path) {
    if (a.kind == Attribute::Kind::kTaskInfo && !a.inner) bad(path + ".task_info", "needs an attribute of the reference object");
    if (a.kind == Attribute::Kind::kLinearExtent && a.relative_direction != "AWAY" && !direction_of(a.relative_direction, 0))
      bad(path + ".linear_extent.relative_direction", "unsupported direction '" + a.relative_direction + "' (LEFT, RIGHT, FRONT, BACK, UP, DOWN, AWAY)");
    if (a.source) validate_location(*a.source, path + ".linear_extent.source");
    if (a.inner) validate_attribute(*a.inner, path + ".task_info.reference_object");
  }
  void validate_location(const LocationRef& l, const std::string& path) {
    if (l.kind == LocationRef::Kind::kFilters && !l.filters) bad(path + ".reference_object.filters", "missing nested query");
    if (!std::isfinite(l.steps)) bad(path + ".steps", "not a finite number");
  }
  void validate_value(const ValueExpr& v, const std::string& path) {
    if (v.kind == ValueExpr::Kind::kQuery && !v.query) bad(path, "missing nested query");
    if (v.kind == ValueExpr::Kind::kAttribute) validate_attribute(v.attribute, path + ".attribute");
  }
  void validate(const Query& q, const std::string& path) {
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

  // ---- nodes ---------------------------------------------------------------------------
  const Node* node(NodeId id) {
    auto it = cache_.find(id);
    if (it != cache_.end()) return &it->second;
    auto n = mem_.get_node(id);
    if (!n) return nullptr;
    return &cache_.emplace(id, std::move(*n)).first->second;
  }

  NodeId speaker_id() {
    if (ctx_.speaker.empty()) return 0;
    return mem_.player_by_name(ctx_.speaker);
  }

  double frame_yaw(Frame f) {
    if (f == Frame::kAbsolute) return 0;
    NodeId who = f == Frame::kSpeaker ? speaker_id() : 0;
    if (!who) who = I_.self;
    const Node* n = node(who);
    return n ? n->yaw : 0;
  }

  std::optional<Eigen::Vector3d> position_of(NodeId id) {
    const Node* n = node(id);
    if (!n || !n->position) return std::nullopt;
    return *n->position;
  }

  // The reference point of a location, before any steps offset (BETWEEN: the midpoint).
  std::optional<Eigen::Vector3d> reference_point(const LocationRef& l, const std::string& path) {
    if (l.second) {
      LocationRef first = l;
      first.second.reset();
      auto a = reference_point(first, path + ".reference_object_1");
      auto b = reference_point(*l.second, path + ".reference_object_2");
      if (!a || !b) return std::nullopt;
      return Eigen::Vector3d(0.5 * (*a + *b));
    }
    switch (l.kind) {
      case LocationRef::Kind::kSpeaker: {
        NodeId s = speaker_id();
        return s ? position_of(s) : std::nullopt;
      }
      case LocationRef::Kind::kAgent: return position_of(I_.self);
      case LocationRef::Kind::kSpeakerLook: {
        NodeId s = speaker_id();
        NodeId a = s ? mem_.attention_of(s) : 0;
        return a ? position_of(a) : std::nullopt;
      }
      case LocationRef::Kind::kCoordinates: return l.coordinates;
      case LocationRef::Kind::kFilters: {
        Query sub = *l.filters;
        sub.output = Output{};
        QueryResult r = Engine(mem_, I_, ctx_).run(sub, path + ".reference_object.filters");
        for (NodeId id : r.ids)
          if (auto p = position_of(id)) return p;
        return std::nullopt;
      }
    }
    return std::nullopt;
  }

  std::optional<Eigen::Vector3d> location_point(const LocationRef& l, const std::string& path) {
    auto p = reference_point(l, path);
    if (!p) return p;
    if (l.steps != 0) {
      if (auto d = direction_of(l.relative_direction, frame_yaw(l.frame))) *p += l.steps * *d;
    }
    return p;
  }

  // ---- candidates ----------------------------------------------------------------------
  std::vector<NodeId> text_pattern(const TriplePattern& t, std::pair<int, int> range) {
    std::vector<NodeId> out;
    if (is_special_tag(t)) {
      NodeId id = upper(*t.obj_text) == "SELF" ? I_.self : speaker_id();
      const NodeMeta* m = I_.find(id);
      if (id && m && static_cast<int>(m->kind) >= range.first && static_cast<int>(m->kind) <= range.second) out.push_back(id);
      return out;
    }
    if (t.obj_text->empty()) return out;  // text objects are never empty; '' marks node objects
    Stmt s(I_.db, pattern_sql(t.pred_text));
    s.bind(1, t.pred_text).bind(2, *t.obj_text).bind(3, range.first).bind(4, range.second);
    while (s.step()) out.push_back(s.i64(0));
    sort_unique(out);
    return out;
  }

  bool in_range(NodeId id, std::pair<int, int> range) {
    const NodeMeta* m = I_.find(id);
    return m && !m->archive && static_cast<int>(m->kind) >= range.first && static_cast<int>(m->kind) <= range.second;
  }

  std::vector<NodeId> pattern(const TriplePattern& t, std::pair<int, int> range, const std::string& path) {
    std::vector<NodeId> out;
    bool tags_too = pred_matches_tags(t.pred_text);
    if (t.obj_text) return text_pattern(t, range);
    if (t.obj) {
      QueryResult sub = Engine(mem_, I_, ctx_).run(*t.obj, path + ".obj");
      Stmt s(I_.db, tags_too ? "SELECT subj FROM triples WHERE obj = ?1 AND pred IN (?2, 'has_tag')"
                             : "SELECT subj FROM triples WHERE obj = ?1 AND pred = ?2");
      for (NodeId o : sub.ids) {
        s.bind(1, o).bind(2, t.pred_text);
        while (s.step())
          if (in_range(s.i64(0), range)) out.push_back(s.i64(0));
        s.reset();
      }
    } else if (t.subj_text) {
      Stmt s(I_.db, "SELECT obj FROM triples WHERE subj_text = ?1 AND pred = ?2 AND subj = 0 AND obj != 0");
      s.bind(1, *t.subj_text).bind(2, t.pred_text);
      while (s.step())
        if (in_range(s.i64(0), range)) out.push_back(s.i64(0));
    } else if (t.subj) {
      QueryResult sub = Engine(mem_, I_, ctx_).run(*t.subj, path + ".subj");
      Stmt s(I_.db, "SELECT obj FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj != 0");
      for (NodeId o : sub.ids) {
        s.bind(1, o).bind(2, t.pred_text);
        while (s.step())
          if (in_range(s.i64(0), range)) out.push_back(s.i64(0));
        s.reset();
      }
    }
    sort_unique(out);
    return out;
  }

  std::vector<NodeId> triple_candidates(const Query& q, const std::string& path) {
    auto range = kind_range(q.memory_type);
    std::vector<NodeId> ids;
    if (q.triples.empty()) {
      Stmt s(I_.db, "SELECT id FROM nodes WHERE archive_of = 0 AND kind BETWEEN ?1 AND ?2 ORDER BY id");
      s.bind(1, range.first).bind(2, range.second);
      while (s.step()) ids.push_back(s.i64(0));
      return ids;
    }
    for (std::size_t i = 0; i < q.triples.size(); ++i) {
      auto part = pattern(q.triples[i], range, path + ".triples[" + std::to_string(i) + "]");
      ids = i == 0 ? std::move(part) : intersect(ids, part);
      if (ids.empty()) break;
    }
    return ids;
  }

  bool author_ok(const Query& q, NodeId id) {
    if (!q.author) return true;
    std::string who = *q.author;
    if (who == "SPEAKER") who = ctx_.speaker;
    std::vector<std::string> names = {who};
    if (who == "AGENT") {
      names = {kAgentSpeaker};
      if (const Node* self = node(I_.self)) names.push_back(self->name);
    }
    const NodeMeta* m = I_.find(id);
    if (m && m->kind == NodeKind::kChat) {
      const Node* n = node(id);
      return n && std::find(names.begin(), names.end(), n->name) != names.end();
    }
    for (const auto& n : names)
      if (!n.empty() && mem_.has_triple(id, "has_author", n)) return true;
    return false;
  }

  // SELF is excluded unless asked for (has_tag SELF, or include_self set by the caller).
  static bool wants_self(const Query& q) {
    if (q.include_self) return true;
    for (const auto& t : q.triples)
      if (t.pred_text == "has_tag" && t.obj_text && upper(*t.obj_text) == "SELF") return true;
    return false;
  }

  bool passes(const Query& q, NodeId id, const std::string& path) {
    if (id == I_.self && q.memory_type != MemoryType::kTasks && !wants_self(q)) return false;
    if (!author_ok(q, id)) return false;
    for (std::size_t i = 0; i < q.comparators.size(); ++i)
      if (!compare(q.comparators[i], id, path + ".comparator[" + std::to_string(i) + "]")) return false;
    return true;
  }

  std::vector<NodeId> filtered_candidates(const Query& q, const std::string& path) {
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

  // ---- attributes ----------------------------------------------------------------------
  std::string first_text(NodeId id, const char* pred) {
    Stmt s(I_.db, "SELECT obj_text FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj = 0 ORDER BY id LIMIT 1");
    s.bind(1, id).bind(2, pred);
    return s.step() ? s.text(0) : std::string();
  }

  bool block_matches(const std::string& block, const std::string& want) {
    if (block == want) return true;
    std::string padded = " " + block + " ";
    if (padded.find(" " + want + " ") != std::string::npos) return true;
    auto key = block + '\x1f' + want;
    auto it = block_cache_.find(key);
    if (it != block_cache_.end()) return it->second;
    Stmt s(I_.db,
           "SELECT 1 FROM nodes n JOIN triples t ON t.subj = n.id WHERE n.kind = 40 AND n.archive_of = 0 AND n.name = ?1 "
           "AND t.pred IN ('has_tag', 'has_colour', 'has_name', 'has_block_type') AND t.obj_text = ?2 LIMIT 1");
    s.bind(1, block).bind(2, want);
    bool ok = s.step();
    block_cache_.emplace(key, ok);
    return ok;
  }

  nlohmann::json attribute(const Attribute& a, NodeId id, const std::string& path) {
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
      case Attribute::Kind::kFinishedTime: return n->data.is_object() ? n->data.value("finished_time", nlohmann::json()) : nlohmann::json();
      case Attribute::Kind::kSpeaker: return n->kind == NodeKind::kChat ? nlohmann::json(n->name) : nlohmann::json();
      case Attribute::Kind::kChat: return n->kind == NodeKind::kChat ? n->data.value("text", nlohmann::json()) : nlohmann::json();
      case Attribute::Kind::kLogicalForm: return n->data.is_object() ? n->data.value("logical_form", nlohmann::json()) : nlohmann::json();
      case Attribute::Kind::kLocation:
        return n->position ? nlohmann::json::array({n->position->x(), n->position->y(), n->position->z()}) : nlohmann::json();
      case Attribute::Kind::kRunCount: return n->data.is_object() ? n->data.value("run_count", nlohmann::json()) : nlohmann::json();
      case Attribute::Kind::kCurrentTime: return ctx_.now;
      case Attribute::Kind::kLinearExtent: {
        if (!n->position) return nullptr;
        std::optional<Eigen::Vector3d> src = a.source ? location_point(*a.source, path + ".linear_extent.source") : position_of(I_.self);
        if (!src) return nullptr;
        Eigen::Vector3d d = *n->position - *src;
        if (a.relative_direction == "AWAY") return d.norm();
        auto dir = direction_of(a.relative_direction, frame_yaw(a.frame));
        return dir ? nlohmann::json(d.dot(*dir)) : nlohmann::json();
      }
      case Attribute::Kind::kNumBlocks: {
        if (!n->data.is_object() || !n->data.contains("blocks")) return nullptr;
        std::size_t count = 0;
        for (const auto& b : n->data["blocks"]) {
          std::string name = b[3].get<std::string>();
          bool all = true;
          for (const auto& want : a.block_names) all = all && block_matches(name, want);
          if (all) ++count;
        }
        return count;
      }
      case Attribute::Kind::kTaskInfo: {
        Stmt s(I_.db, "SELECT obj FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = 'task_reference_object' AND obj != 0 ORDER BY id LIMIT 1");
        s.bind(1, id);
        if (!s.step()) return nullptr;
        NodeId ref = s.i64(0);
        s.reset();
        return attribute(*a.inner, ref, path + ".task_info.reference_object");
      }
    }
    return nullptr;
  }

  // ---- comparators ---------------------------------------------------------------------
  nlohmann::json value(const ValueExpr& v, NodeId id, double scale, const std::string& path) {
    switch (v.kind) {
      case ValueExpr::Kind::kNumber: return v.number * scale;
      case ValueExpr::Kind::kText: return v.text;
      case ValueExpr::Kind::kAttribute: return attribute(v.attribute, id, path + ".attribute");
      case ValueExpr::Kind::kQuery: {
        QueryResult r = Engine(mem_, I_, ctx_).run(*v.query, path);
        if (v.query->output.kind == Output::Kind::kCount) return r.count;
        if (v.query->output.kind == Output::Kind::kAttribute) return r.values.empty() ? nlohmann::json() : r.values.front();
        return r.ids.empty() ? nlohmann::json() : nlohmann::json(r.ids.front());
      }
    }
    return nullptr;
  }

  static double unit_scale(const std::string& measure) {
    if (measure == "MINUTES" || measure == "MINUTE") return 60;
    if (measure == "HOURS" || measure == "HOUR") return 3600;
    return 1;
  }

  bool compare(const Comparator& c, NodeId id, const std::string& path) {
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

  bool compare_values(const Comparator& c, const nlohmann::json& l, const nlohmann::json& r) {
    if (l.is_null() || r.is_null()) return false;
    if (l.is_array() != r.is_array()) {
      // ANY (the default) over a list side: EQUAL is membership, NOT_EQUAL its absence, an
      // order comparison holds when it holds for some element.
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

  // ---- selector ------------------------------------------------------------------------
  // The box a location's reference occupies: the bounds of the node a nested query names, or
  // the unit cell around its point.
  std::optional<Eigen::AlignedBox3d> reference_box(const LocationRef& l, const std::string& path) {
    if (l.kind == LocationRef::Kind::kFilters && l.filters) {
      Query sub = *l.filters;
      sub.output = Output{};
      QueryResult r = Engine(mem_, I_, ctx_).run(sub, path + ".reference_object.filters");
      for (NodeId id : r.ids) {
        const Node* n = node(id);
        if (n && n->bounds) return *n->bounds;
        if (n && n->position) return Eigen::AlignedBox3d(*n->position - Eigen::Vector3d::Constant(0.5), *n->position + Eigen::Vector3d::Constant(0.5));
      }
      return std::nullopt;
    }
    auto p = reference_point(l, path);
    if (!p) return std::nullopt;
    return Eigen::AlignedBox3d(*p - Eigen::Vector3d::Constant(0.5), *p + Eigen::Vector3d::Constant(0.5));
  }

  // Whether a candidate lies where a selector's relative_direction says: a side of the
  // reference (FRONT ... DOWN, in the location's frame), NEAR / AROUND it (within
  // kNearDistance), INSIDE / OUTSIDE its box, or BETWEEN the two references.
  bool direction_ok(const LocationRef& l, const Eigen::Vector3d& ref, NodeId id, const std::string& path = "selector.location") {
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
    if (d == "BETWEEN" && l.second) {
      LocationRef first = l;
      first.second.reset();
      auto a = reference_point(first, path);
      auto b = reference_point(*l.second, path);
      if (!a || !b) return false;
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
  static constexpr double kNearDistance = 3.0;  ///< NEAR / AROUND: within this many units

  static bool restricting(const std::string& d) { return !d.empty() && d != "AWAY"; }

  std::vector<NodeId> select(const Query& q, std::vector<NodeId> ids, const std::string& path) {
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

  // The nearest-to-location selector over plain text triples: an R*Tree box around the point,
  // joined with the triples, doubled until the ordinal-th nearest match is certain.
  bool spatial_path_applies(const Query& q) {
    if (!q.selector || !q.selector->location) return false;
    const auto& s = *q.selector;
    if (s.quantity != Selector::Quantity::kArgval || s.polarity_max) return false;
    const auto& a = s.argval_quantity;
    if (a.kind != Attribute::Kind::kLinearExtent || a.relative_direction != "AWAY" || !a.source) return false;
    const auto& src = *a.source;
    const auto& loc = *s.location;
    if (src.kind != loc.kind || src.coordinates != loc.coordinates || src.filters != loc.filters ||
        src.relative_direction != loc.relative_direction || src.steps != loc.steps || src.frame != loc.frame)
      return false;
    if (q.memory_type != MemoryType::kReferenceObject) return false;
    if (restricting(loc.relative_direction) && !direction_of(loc.relative_direction, 0)) return false;  // NEAR, INSIDE, ...
    if (loc.second) return false;
    for (const auto& t : q.triples)
      if (!t.obj_text || is_special_tag(t)) return false;
    return true;
  }

  std::vector<NodeId> nearest_spatial(const Query& q, const std::string& path) {
    const Selector& s = *q.selector;
    std::string sp = path + ".selector.location";
    auto ref = reference_point(*s.location, sp);
    auto p = location_point(*s.location, sp);
    if (!ref || !p || I_.positioned == 0) return {};
    std::string sql =
        "SELECT r.id, r.minx, r.miny, r.minz FROM positions r WHERE r.minx >= ?1 AND r.maxx <= ?2 AND r.miny >= ?3 "
        "AND r.maxy <= ?4 AND r.minz >= ?5 AND r.maxz <= ?6";
    int param = 7;
    auto range = kind_range(q.memory_type);
    for (const auto& t : q.triples) {
      sql += " AND EXISTS(SELECT 1 FROM triples t WHERE t.subj = r.id AND t.subj_text = '' AND ";
      sql += pred_matches_tags(t.pred_text) ? "t.pred IN (?" + std::to_string(param) + ", 'has_tag')" : "t.pred = ?" + std::to_string(param);
      sql += " AND t.obj = 0 AND t.obj_text = ?" + std::to_string(param + 1) + ")";
      param += 2;
    }
    // The kind range is checked in process (one hash lookup beats a table row per candidate).
    bool check_more = q.author || !q.comparators.empty() || !s.location->relative_direction.empty();

    std::unordered_map<NodeId, bool> verdict;
    double r = 1.0;
    std::vector<std::pair<double, NodeId>> hits;
    while (true) {
      hits.clear();
      Eigen::Vector3d rv = Eigen::Vector3d::Constant(r);
      Eigen::Vector3d lo = *p - rv, hi = *p + rv;
      std::size_t rows = 0, certain = 0;
      {
        Stmt st(I_.db, sql);
        st.bind(1, lo.x()).bind(2, hi.x()).bind(3, lo.y()).bind(4, hi.y()).bind(5, lo.z()).bind(6, hi.z());
        int k = 7;
        for (const auto& t : q.triples) {
          st.bind(k, t.pred_text).bind(k + 1, *t.obj_text);
          k += 2;
        }
        while (st.step()) {
          ++rows;
          NodeId id = st.i64(0);
          Eigen::Vector3d pt(st.f64(1), st.f64(2), st.f64(3));
          if (!check_more) {
            if ((id == I_.self && !wants_self(q)) || !in_range(id, range)) continue;
            double d = (pt - *p).norm();
            hits.emplace_back(d, id);
            if (d <= r) ++certain;
            continue;
          }
          auto v = verdict.find(id);
          if (v == verdict.end()) {
            bool ok = in_range(id, range) && passes(q, id, path);
            if (ok && !s.location->relative_direction.empty()) {
              auto dir = direction_of(s.location->relative_direction, frame_yaw(s.location->frame));
              ok = !dir || (pt - *ref).dot(*dir) > 1e-9;
            }
            v = verdict.emplace(id, ok).first;
          }
          if (!v->second) continue;
          double d = (pt - *p).norm();
          hits.emplace_back(d, id);
          if (d <= r) ++certain;
        }
      }
      bool covers_all = rows >= I_.positioned ||
                        ((lo.array() <= I_.world_lo.array()).all() && (hi.array() >= I_.world_hi.array()).all());
      if (certain >= s.ordinal || covers_all) break;
      if (hits.size() >= s.ordinal) {
        // The k-th match found so far bounds the answer: one more box of that radius is exact.
        std::nth_element(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(s.ordinal - 1), hits.end());
        r = hits[s.ordinal - 1].first * (1 + 1e-9);
      } else {
        r *= 2;
      }
    }
    std::sort(hits.begin(), hits.end());
    if (s.ordinal > hits.size()) return {};
    return {hits[s.ordinal - 1].second};
  }

  // One text triple, nothing else: the SQL result is the answer (the common tag search).
  bool simple_path_applies(const Query& q) {
    return q.triples.size() == 1 && q.triples[0].obj_text && !is_special_tag(q.triples[0]) && q.comparators.empty() &&
           !q.author && !q.selector && q.output.kind != Output::Kind::kAttribute;
  }

  QueryResult simple_text_query(const Query& q) {
    const auto& t = q.triples[0];
    auto range = kind_range(q.memory_type);
    std::vector<std::pair<NodeId, NodeKind>> rows;
    if (!t.obj_text->empty()) {
      Stmt s(I_.db, pred_matches_tags(t.pred_text)
                        ? "SELECT subj, skind FROM triples WHERE pred IN (?1, 'has_tag') AND obj_text = ?2 AND skind BETWEEN ?3 AND ?4"
                        : "SELECT subj, skind FROM triples WHERE pred = ?1 AND obj_text = ?2 AND skind BETWEEN ?3 AND ?4");
      s.bind(1, t.pred_text).bind(2, *t.obj_text).bind(3, range.first).bind(4, range.second);
      while (s.step()) rows.emplace_back(s.i64(0), static_cast<NodeKind>(s.i64(1)));
    }
    auto by_id = [](const auto& a, const auto& b) { return a.first < b.first; };
    if (!std::is_sorted(rows.begin(), rows.end(), by_id)) std::sort(rows.begin(), rows.end(), by_id);
    // Only has_* predicates that also match tags can list one subject twice.
    if (pred_matches_tags(t.pred_text))
      rows.erase(std::unique(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), rows.end());
    QueryResult r;
    r.ids.reserve(rows.size());
    r.kinds.reserve(rows.size());
    bool drop_self = !q.include_self && q.memory_type != MemoryType::kTasks;
    for (const auto& [id, kind] : rows) {
      if (drop_self && id == I_.self) continue;
      r.ids.push_back(id);
      r.kinds.push_back(kind);
    }
    r.count = r.ids.size();
    return r;
  }

  // ---- output --------------------------------------------------------------------------
  QueryResult output(const Query& q, std::vector<NodeId>& ids, const std::string& path) {
    QueryResult r;
    r.ids = std::move(ids);
    r.count = r.ids.size();
    r.kinds.reserve(ids.size());
    for (NodeId id : r.ids) {
      const NodeMeta* m = I_.find(id);
      r.kinds.push_back(m ? m->kind : NodeKind::kReferenceObject);
    }
    if (q.output.kind == Output::Kind::kAttribute)
      for (NodeId id : r.ids) r.values.push_back(attribute(q.output.attribute, id, path + ".output.attribute"));
    return r;
  }

  const SqliteMemory& mem_;
  SqliteMemory::Impl& I_;
  const QueryContext& ctx_;
  std::unordered_map<NodeId, Node> cache_;
  std::unordered_map<std::string, bool> block_cache_;
};

}  // namespace

QueryResult SqliteMemory::execute(const Query& query, const QueryContext& ctx) const {
  return Engine(*this, *impl_, ctx).run(query, "filters");
}

}  // namespace droidlet::memory
