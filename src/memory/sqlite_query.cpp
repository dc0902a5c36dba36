// SqliteMemory's FILTERS engine: the shared engine (query_engine.cpp) with its candidate
// primitives compiled to parameterised SQL over the triples index (the SQL text depends only on
// the query's shape; every value is bound), plus two fast paths: a single text triple answered
// by one SQL statement, and a nearest-to-location selector over text triples run as an
// expanding R*Tree search joined with the triples, so it does not grow with the number of
// matching nodes.
#include <algorithm>
#include <unordered_map>

#include "droidlet/core/types.hpp"
#include "memory/query_engine.hpp"
#include "memory/sqlite_impl.hpp"

namespace droidlet::memory {

using detail::KindRange;
using detail::Stmt;

namespace {

using detail::direction_of;
using detail::is_special_tag;
using detail::kind_range;
using detail::pred_matches_tags;

void sort_unique(std::vector<NodeId>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

class SqliteEngine : public detail::QueryEngine {
 public:
  SqliteEngine(const SqliteMemory& mem, SqliteMemory::Impl& impl, const QueryContext& ctx) : QueryEngine(mem, ctx), I_(impl) {}

 protected:
  std::vector<NodeId> subjects_with(const std::string& pred, const TripleTerm& object, bool tags_too, KindRange range) override {
    std::vector<NodeId> out;
    if (!object.is_node()) {
      // The subject's kind is stored with the triple: the kind range is part of the index scan.
      Stmt s(I_.db, tags_too ? "SELECT subj FROM triples WHERE pred IN (?1, 'has_tag') AND obj_text = ?2 AND skind BETWEEN ?3 AND ?4"
                             : "SELECT subj FROM triples WHERE pred = ?1 AND obj_text = ?2 AND skind BETWEEN ?3 AND ?4");
      s.bind(1, pred).bind(2, object.text).bind(3, range.first).bind(4, range.second);
      while (s.step()) out.push_back(s.i64(0));
    } else {
      Stmt s(I_.db, tags_too ? "SELECT subj FROM triples WHERE obj = ?1 AND pred IN (?2, 'has_tag')"
                             : "SELECT subj FROM triples WHERE obj = ?1 AND pred = ?2");
      s.bind(1, object.node).bind(2, pred);
      while (s.step())
        if (in_range(s.i64(0), range)) out.push_back(s.i64(0));
    }
    sort_unique(out);
    return out;
  }

  std::vector<NodeId> objects_of(const TripleTerm& subject, const std::string& pred, KindRange range) override {
    std::vector<NodeId> out;
    if (subject.is_node()) {
      Stmt s(I_.db, "SELECT obj FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj != 0");
      s.bind(1, subject.node).bind(2, pred);
      while (s.step())
        if (in_range(s.i64(0), range)) out.push_back(s.i64(0));
    } else {
      Stmt s(I_.db, "SELECT obj FROM triples WHERE subj_text = ?1 AND pred = ?2 AND subj = 0 AND obj != 0");
      s.bind(1, subject.text).bind(2, pred);
      while (s.step())
        if (in_range(s.i64(0), range)) out.push_back(s.i64(0));
    }
    sort_unique(out);
    return out;
  }

  std::vector<NodeId> all_in_range(KindRange range) override {
    std::vector<NodeId> ids;
    Stmt s(I_.db, "SELECT id FROM nodes WHERE archive_of = 0 AND kind BETWEEN ?1 AND ?2 ORDER BY id");
    s.bind(1, range.first).bind(2, range.second);
    while (s.step()) ids.push_back(s.i64(0));
    return ids;
  }

  std::string first_text(NodeId id, const std::string& pred) override {
    Stmt s(I_.db, "SELECT obj_text FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj = 0 ORDER BY id LIMIT 1");
    s.bind(1, id).bind(2, pred);
    return s.step() ? s.text(0) : std::string();
  }

  NodeId first_object(NodeId id, const std::string& pred) override {
    Stmt s(I_.db, "SELECT obj FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj != 0 ORDER BY id LIMIT 1");
    s.bind(1, id).bind(2, pred);
    return s.step() ? s.i64(0) : 0;
  }

  bool block_type_matches(const std::string& block, const std::string& want) override {
    Stmt s(I_.db,
           "SELECT 1 FROM nodes n JOIN triples t ON t.subj = n.id WHERE n.kind = 40 AND n.archive_of = 0 AND n.name = ?1 "
           "AND t.pred IN ('has_tag', 'has_colour', 'has_name', 'has_block_type') AND t.obj_text = ?2 LIMIT 1");
    s.bind(1, block).bind(2, want);
    return s.step();
  }

  std::optional<QueryResult> fast_path(const Query& q, const std::string& path) override {
    if (simple_path_applies(q)) return simple_text_query(q);
    if (spatial_path_applies(q)) {
      std::vector<NodeId> ids = nearest_spatial(q, path);
      return output(q, ids, path);
    }
    return std::nullopt;
  }

 private:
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

  bool in_meta_range(NodeId id, KindRange range) const {
    const NodeMeta* m = I_.find(id);
    return m && !m->archive() && static_cast<int>(m->kind) >= range.first && static_cast<int>(m->kind) <= range.second;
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
    NodeId self = mem_.self_id();
    bool drop_self = !wants_self(q);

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
            if ((id == self && drop_self) || !in_meta_range(id, range)) continue;
            double d = (pt - *p).norm();
            hits.emplace_back(d, id);
            if (d <= r) ++certain;
            continue;
          }
          auto v = verdict.find(id);
          if (v == verdict.end()) {
            bool ok = in_meta_range(id, range) && passes(q, id, path);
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
      if (drop_self && id == mem_.self_id()) continue;
      r.ids.push_back(id);
      r.kinds.push_back(kind);
    }
    r.count = r.ids.size();
    return r;
  }

  SqliteMemory::Impl& I_;
};

}  // namespace

QueryResult SqliteMemory::on_execute(const Query& query, const QueryContext& ctx) const {
  SqliteEngine engine(*this, *impl_, ctx);
  return engine.run(query, "filters");
}

}  // namespace droidlet::memory
