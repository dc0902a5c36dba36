// SqliteMemory: the storage hooks over SQLite (schema, nodes, archives, triples, R*Tree) and the
// acceleration hooks its indexes make faster. The drivers they serve are in memory.cpp; the
// query engine is in sqlite_query.cpp.
#include "droidlet/memory/sqlite_memory.hpp"

#include <algorithm>
#include <cstring>
#include <variant>

#include "droidlet/core/registry.hpp"
#include "droidlet/core/types.hpp"
#include "memory/sqlite_impl.hpp"

namespace droidlet::memory {

using detail::Stmt;

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS nodes(
  id INTEGER PRIMARY KEY, kind INTEGER NOT NULL,
  create_time REAL NOT NULL, updated_time REAL NOT NULL, attended_time REAL NOT NULL,
  archive_of INTEGER NOT NULL DEFAULT 0, name TEXT NOT NULL DEFAULT '', eid INTEGER NOT NULL DEFAULT -1,
  ref_type TEXT NOT NULL DEFAULT '', has_pos INTEGER NOT NULL DEFAULT 0,
  x REAL, y REAL, z REAL, yaw REAL NOT NULL DEFAULT 0, pitch REAL NOT NULL DEFAULT 0,
  has_bounds INTEGER NOT NULL DEFAULT 0, minx REAL, miny REAL, minz REAL, maxx REAL, maxy REAL, maxz REAL,
  text TEXT, num REAL, data TEXT, vec BLOB);
CREATE INDEX IF NOT EXISTS nodes_player_name ON nodes(name) WHERE kind = 2;
CREATE INDEX IF NOT EXISTS nodes_player_eid ON nodes(eid) WHERE kind = 2;
CREATE INDEX IF NOT EXISTS nodes_attention_eid ON nodes(eid) WHERE kind = 5;
CREATE INDEX IF NOT EXISTS nodes_task_eid ON nodes(eid) WHERE kind = 35;
CREATE INDEX IF NOT EXISTS nodes_abstraction_name ON nodes(name) WHERE kind = 36;
CREATE INDEX IF NOT EXISTS nodes_self ON nodes(id) WHERE kind = 3;
CREATE INDEX IF NOT EXISTS nodes_archive ON nodes(archive_of) WHERE archive_of != 0;
CREATE INDEX IF NOT EXISTS nodes_chat_time ON nodes(num) WHERE kind = 32;
CREATE VIRTUAL TABLE IF NOT EXISTS positions USING rtree(id, minx, maxx, miny, maxy, minz, maxz);
CREATE TABLE IF NOT EXISTS triples(
  id INTEGER PRIMARY KEY, subj INTEGER NOT NULL DEFAULT 0, subj_text TEXT NOT NULL DEFAULT '',
  pred TEXT NOT NULL, obj INTEGER NOT NULL DEFAULT 0, obj_text TEXT NOT NULL DEFAULT '',
  skind INTEGER NOT NULL DEFAULT 0, confidence REAL NOT NULL DEFAULT 1,
  UNIQUE(subj, subj_text, pred, obj, obj_text));
CREATE INDEX IF NOT EXISTS triples_pred_obj ON triples(pred, obj_text, skind, subj);
CREATE INDEX IF NOT EXISTS triples_obj ON triples(obj, pred) WHERE obj != 0;
CREATE INDEX IF NOT EXISTS triples_subj_text ON triples(subj_text, pred) WHERE subj_text != '';
CREATE TABLE IF NOT EXISTS archive_tags(archive INTEGER NOT NULL, pred TEXT NOT NULL, obj_text TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS archive_tags_archive ON archive_tags(archive);
)sql";

constexpr const char* kNodeColumns =
    "id, kind, create_time, updated_time, attended_time, archive_of, name, eid, ref_type, has_pos, "
    "x, y, z, yaw, pitch, has_bounds, minx, miny, minz, maxx, maxy, maxz, text, num, data, vec";

bool is_chat(NodeKind k) { return k == NodeKind::kChat; }

std::string json_text(const nlohmann::json& j) { return j.dump(); }

// Binds the node columns 2.. (after id) of INSERT/UPDATE statements.
void bind_node(Stmt& s, const Node& n, double create, double updated, double attended) {
  s.bind(1, static_cast<int>(n.kind)).bind(2, create).bind(3, updated).bind(4, attended).bind(5, n.archive_of);
  s.bind(6, n.name).bind(7, n.eid).bind(8, n.ref_type).bind(9, n.position ? 1 : 0);
  if (n.position) s.bind(10, n.position->x()).bind(11, n.position->y()).bind(12, n.position->z());
  s.bind(13, n.yaw).bind(14, n.pitch).bind(15, n.bounds ? 1 : 0);
  if (n.bounds) {
    s.bind(16, n.bounds->min().x()).bind(17, n.bounds->min().y()).bind(18, n.bounds->min().z());
    s.bind(19, n.bounds->max().x()).bind(20, n.bounds->max().y()).bind(21, n.bounds->max().z());
  }
  if (is_chat(n.kind)) {
    s.bind(22, n.data.value("text", "")).bind(23, n.data.value("time", 0.0));
  } else if (!n.data.is_null() && !(n.data.is_object() && n.data.empty())) {
    s.bind(24, json_text(n.data));
  }
  if (n.vec.size() > 0) s.bind_blob(25, n.vec.data(), sizeof(float) * static_cast<std::size_t>(n.vec.size()));
}

Node read_node(const Stmt& s) {
  Node n;
  n.id = s.i64(0);
  n.kind = static_cast<NodeKind>(s.i64(1));
  n.create_time = s.f64(2);
  n.updated_time = s.f64(3);
  n.attended_time = s.f64(4);
  n.archive_of = s.i64(5);
  n.name = s.text(6);
  n.eid = s.i64(7);
  n.ref_type = s.text(8);
  if (s.i64(9)) n.position = Eigen::Vector3d(s.f64(10), s.f64(11), s.f64(12));
  n.yaw = s.f64(13);
  n.pitch = s.f64(14);
  if (s.i64(15))
    n.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(s.f64(16), s.f64(17), s.f64(18)),
                                   Eigen::Vector3d(s.f64(19), s.f64(20), s.f64(21)));
  if (is_chat(n.kind)) {
    n.data = {{"text", s.text(22)}, {"time", s.f64(23)}};
  } else if (!s.is_null(24)) {
    n.data = nlohmann::json::parse(s.text(24));
  }
  if (s.bytes(25) > 0) {
    auto count = static_cast<Eigen::Index>(s.bytes(25) / sizeof(float));
    n.vec.resize(count);
    std::memcpy(n.vec.data(), s.blob(25), sizeof(float) * static_cast<std::size_t>(count));
  }
  return n;
}

// WHERE clause for a TripleFilter, built only from fixed fragments; values are bound.
struct TripleWhere {
  std::string sql;
  std::vector<std::pair<bool, std::string>> texts;  // (is_text, value) in bind order
  std::vector<std::int64_t> ints;
};

std::string triple_where(const TripleFilter& f, std::vector<std::variant<std::int64_t, std::string>>& binds) {
  std::string w = " WHERE 1";
  auto term = [&](const TripleTerm& t, const char* node_col, const char* text_col) {
    if (t.is_node()) {
      binds.emplace_back(t.node);
      w += std::string(" AND ") + node_col + " = ?" + std::to_string(binds.size());
      w += std::string(" AND ") + text_col + " = ''";
    } else {
      w += std::string(" AND ") + node_col + " = 0";
      binds.emplace_back(t.text);
      w += std::string(" AND ") + text_col + " = ?" + std::to_string(binds.size());
    }
  };
  if (f.subject) term(*f.subject, "subj", "subj_text");
  if (f.predicate) {
    binds.emplace_back(*f.predicate);
    w += " AND pred = ?" + std::to_string(binds.size());
  }
  if (f.object) term(*f.object, "obj", "obj_text");
  return w;
}

void bind_all(Stmt& s, const std::vector<std::variant<std::int64_t, std::string>>& binds) {
  for (std::size_t i = 0; i < binds.size(); ++i) {
    if (std::holds_alternative<std::int64_t>(binds[i])) s.bind(static_cast<int>(i + 1), std::get<std::int64_t>(binds[i]));
    else s.bind(static_cast<int>(i + 1), std::get<std::string>(binds[i]));
  }
}

Triple read_triple(const Stmt& s) {
  Triple t;
  t.id = s.i64(0);
  t.subject.node = s.i64(1);
  if (!t.subject.node) t.subject.text = s.text(2);
  t.predicate = s.text(3);
  t.object.node = s.i64(4);
  if (!t.object.node) t.object.text = s.text(5);
  t.confidence = s.f64(6);
  return t;
}

}  // namespace

void SqliteMemory::Config::load(ConfigReader& r) {
  r.get("path", path).get("agent_name", agent_name).get("forget_after", forget_after).get("max_archives_per_node", max_archives_per_node);
}

void SqliteMemory::Impl::reload_meta() {
  meta.clear();
  live_count = 0;
  positioned = 0;
  world_lo = Eigen::Vector3d::Constant(1e300);
  world_hi = Eigen::Vector3d::Constant(-1e300);
  Stmt s(db, "SELECT id, kind, archive_of, has_pos, x, y, z FROM nodes");
  while (s.step()) {
    NodeMeta m{static_cast<NodeKind>(s.i64(1)), s.i64(2), s.i64(3) != 0};
    if (m.archive()) m.has_pos = false;  // archives are not in the R*Tree
    if (!m.archive()) ++live_count;
    if (m.has_pos) {
      ++positioned;
      grow_world({s.f64(4), s.f64(5), s.f64(6)});
    }
    meta.emplace(s.i64(0), m);
  }
}

SqliteMemory::SqliteMemory(Config config) : impl_(std::make_unique<Impl>(std::move(config))) {
  auto& I = *impl_;
  I.db.exec("PRAGMA foreign_keys = OFF");
  if (I.config.path != ":memory:" && !I.config.path.empty()) {
    I.db.exec("PRAGMA journal_mode = WAL");
    I.db.exec("PRAGMA synchronous = NORMAL");
  }
  I.db.exec("PRAGMA temp_store = MEMORY");
  I.db.exec(kSchema);
  I.reload_meta();
  ForgetPolicy policy;
  policy.forget_after = I.config.forget_after;
  policy.max_archives_per_node = I.config.max_archives_per_node;
  set_forget_policy(policy);
  open(I.config.agent_name);
  I.self = self_id();
}

SqliteMemory::SqliteMemory() : SqliteMemory(Config{}) {}

SqliteMemory::SqliteMemory(const ComponentArgs& args, Config config) : SqliteMemory(std::move(config)) {}

SqliteMemory::~SqliteMemory() = default;

const std::string& SqliteMemory::path() const noexcept { return impl_->config.path; }

// ---- transactions -------------------------------------------------------------------------

void SqliteMemory::on_begin() { impl_->db.exec("BEGIN"); }
void SqliteMemory::on_commit() { impl_->db.exec("COMMIT"); }
void SqliteMemory::on_rollback() {
  impl_->db.exec("ROLLBACK");
  impl_->reload_meta();
}

// ---- nodes --------------------------------------------------------------------------------

namespace {
void put_position(SqliteMemory::Impl& I, NodeId id, const Eigen::Vector3d& p) {
  Stmt r(I.db, "INSERT OR REPLACE INTO positions(id, minx, maxx, miny, maxy, minz, maxz) VALUES(?1,?2,?2,?3,?3,?4,?4)");
  r.bind(1, id).bind(2, p.x()).bind(3, p.y()).bind(4, p.z()).run();
  I.grow_world(p);
}
}  // namespace

NodeId SqliteMemory::on_insert(const Node& node) {
  auto& I = *impl_;
  NodeId id;
  if (is_chat(node.kind) && node.archive_of == 0 && !node.position && !node.bounds && node.vec.size() == 0 &&
      node.eid == -1 && node.ref_type.empty() && node.yaw == 0 && node.pitch == 0 && node.data.is_object()) {
    // Chats are the most frequent insert: their own short statement.
    Stmt s(I.db,
           "INSERT INTO nodes(kind, create_time, updated_time, attended_time, name, text, num) VALUES(32, ?1, ?2, ?3, ?4, ?5, ?6)");
    const auto text = node.data.find("text");
    const auto time = node.data.find("time");
    s.bind(1, node.create_time).bind(2, node.updated_time).bind(3, node.attended_time).bind(4, node.name);
    s.bind(5, text != node.data.end() && text->is_string() ? text->get_ref<const std::string&>() : std::string());
    s.bind(6, time != node.data.end() && time->is_number() ? time->get<double>() : 0.0);
    s.run();
    id = I.db.last_id();
    I.meta.emplace(id, NodeMeta{NodeKind::kChat, 0, false});
    ++I.live_count;
    return id;
  }
  {
    Stmt s(I.db,
           "INSERT INTO nodes(kind, create_time, updated_time, attended_time, archive_of, name, eid, ref_type, has_pos, "
           "x, y, z, yaw, pitch, has_bounds, minx, miny, minz, maxx, maxy, maxz, text, num, data, vec) "
           "VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17,?18,?19,?20,?21,?22,?23,?24,?25)");
    bind_node(s, node, node.create_time, node.updated_time, node.attended_time);
    s.run();
    id = I.db.last_id();
  }
  bool live = node.archive_of == 0;
  NodeMeta m{node.kind, node.archive_of, live && node.position.has_value()};
  if (m.has_pos) {
    put_position(I, id, *node.position);
    ++I.positioned;
  }
  if (I.meta.size() + 1 > I.meta.bucket_count()) I.meta.reserve(2 * I.meta.size() + 64);
  I.meta.emplace(id, m);
  if (live) ++I.live_count;
  return id;
}

void SqliteMemory::on_replace(const Node& node) {
  auto& I = *impl_;
  auto it = I.meta.find(node.id);
  if (it == I.meta.end()) throw NotFoundError("memory: no node " + std::to_string(node.id) + " to update");
  {
    Stmt u(I.db,
           "UPDATE nodes SET kind=?1, create_time=?2, updated_time=?3, attended_time=?4, archive_of=?5, name=?6, eid=?7, "
           "ref_type=?8, has_pos=?9, x=?10, y=?11, z=?12, yaw=?13, pitch=?14, has_bounds=?15, minx=?16, miny=?17, "
           "minz=?18, maxx=?19, maxy=?20, maxz=?21, text=?22, num=?23, data=?24, vec=?25 WHERE id=?26");
    bind_node(u, node, node.create_time, node.updated_time, node.attended_time);
    u.bind(26, node.id).run();
  }
  if (it->second.archive()) return;
  if (node.position) {
    put_position(I, node.id, *node.position);
    if (!it->second.has_pos) ++I.positioned;
  } else if (it->second.has_pos) {
    Stmt r(I.db, "DELETE FROM positions WHERE id = ?1");
    r.bind(1, node.id).run();
    --I.positioned;
  }
  it->second.has_pos = node.position.has_value();
}

std::optional<Node> SqliteMemory::on_get(NodeId id) const {
  auto& I = *impl_;
  if (!I.find(id)) return std::nullopt;
  Stmt s(I.db, std::string("SELECT ") + kNodeColumns + " FROM nodes WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_node(s);
}

std::optional<NodeInfo> SqliteMemory::on_info(NodeId id) const {
  const auto* m = impl_->find(id);
  if (!m) return std::nullopt;
  return NodeInfo{m->kind, m->archive_of};
}

void SqliteMemory::on_erase(NodeId id) {
  auto& I = *impl_;
  auto it = I.meta.find(id);
  if (it == I.meta.end()) return;
  NodeMeta m = it->second;
  if (m.has_pos) {
    Stmt r(I.db, "DELETE FROM positions WHERE id = ?1");
    r.bind(1, id).run();
  }
  Stmt at(I.db, "DELETE FROM archive_tags WHERE archive = ?1");
  at.bind(1, id).run();
  Stmt n(I.db, "DELETE FROM nodes WHERE id = ?1");
  n.bind(1, id).run();
  I.meta.erase(it);
  if (!m.archive()) --I.live_count;
  if (m.has_pos) --I.positioned;
}

std::vector<NodeId> SqliteMemory::on_find(const NodeFilter& f) const {
  auto& I = *impl_;
  std::vector<NodeId> out;
  bool live = f.scope == NodeFilter::Scope::kLive;
  if (live && f.kind && !f.name && !f.eid) {
    // nodes_of_kind: the in-process index answers without SQL.
    for (const auto& [id, m] : I.meta)
      if (m.kind == *f.kind && !m.archive()) out.push_back(id);
    std::sort(out.begin(), out.end());
    return out;
  }
  // Fixed fragments only; values are bound. The kind is an enum value spelled as a literal so
  // SQLite can use the per-kind partial indexes (players by name, tasks by eid, ...).
  std::vector<std::variant<std::int64_t, std::string>> binds;
  std::string sql = "SELECT id FROM nodes WHERE ";
  if (live) {
    sql += "archive_of = 0";
  } else if (f.archive_of) {
    binds.emplace_back(f.archive_of);
    sql += "archive_of = ?1 AND archive_of != 0";
  } else {
    sql += "archive_of != 0";
  }
  if (f.kind) sql += " AND kind = " + std::to_string(static_cast<int>(*f.kind));
  if (f.name) {
    binds.emplace_back(*f.name);
    sql += " AND name = ?" + std::to_string(binds.size());
  }
  if (f.eid) {
    binds.emplace_back(*f.eid);
    sql += " AND eid = ?" + std::to_string(binds.size());
  }
  sql += " ORDER BY id";
  Stmt s(I.db, sql);
  bind_all(s, binds);
  while (s.step()) out.push_back(s.i64(0));
  return out;
}

std::size_t SqliteMemory::on_count() const { return impl_->live_count; }

void SqliteMemory::on_move(NodeId id, const Eigen::Vector3d& p) {
  auto& I = *impl_;
  auto it = I.meta.find(id);
  if (it == I.meta.end()) throw NotFoundError("memory: no live node " + std::to_string(id) + " to move");
  Stmt s(I.db, "UPDATE nodes SET has_pos=1, x=?1, y=?2, z=?3, updated_time=?4 WHERE id=?5");
  s.bind(1, p.x()).bind(2, p.y()).bind(3, p.z()).bind(4, time()).bind(5, id).run();
  put_position(I, id, p);
  if (!it->second.has_pos) {
    it->second.has_pos = true;
    ++I.positioned;
  }
}

void SqliteMemory::on_attend(NodeId id) {
  Stmt s(impl_->db, "UPDATE nodes SET attended_time = ?1 WHERE id = ?2");
  s.bind(1, time()).bind(2, id).run();
}

// ---- archives -----------------------------------------------------------------------------

void SqliteMemory::on_store_archived_tags(NodeId archive, const std::vector<std::string>& tags) {
  Stmt t(impl_->db, "INSERT INTO archive_tags(archive, pred, obj_text) VALUES(?1, 'has_tag', ?2)");
  for (const auto& tag : tags) t.bind(1, archive).bind(2, tag).run();
}

std::vector<std::string> SqliteMemory::on_archived_tags(NodeId archive) const {
  std::vector<std::string> out;
  Stmt s(impl_->db, "SELECT obj_text FROM archive_tags WHERE archive = ?1 AND pred = 'has_tag' ORDER BY obj_text");
  s.bind(1, archive);
  while (s.step()) out.push_back(s.text(0));
  return out;
}

// ---- triples ------------------------------------------------------------------------------

std::int64_t SqliteMemory::on_add_triple(const Triple& t) {
  auto& I = *impl_;
  int skind = 0;
  if (t.subject.is_node())
    if (const auto* m = I.find(t.subject.node)) skind = static_cast<int>(m->kind);
  static const std::string kEmpty;
  const std::string& subj_text = t.subject.is_node() ? kEmpty : t.subject.text;
  const std::string& obj_text = t.object.is_node() ? kEmpty : t.object.text;
  std::int64_t before = I.db.last_id();
  {
    Stmt s(I.db,
           "INSERT INTO triples(subj, subj_text, pred, obj, obj_text, skind, confidence) VALUES(?1,?2,?3,?4,?5,?6,?7) "
           "ON CONFLICT(subj, subj_text, pred, obj, obj_text) DO UPDATE SET confidence = excluded.confidence");
    s.bind(1, t.subject.node).bind(2, subj_text).bind(3, t.predicate);
    s.bind(4, t.object.node).bind(5, obj_text).bind(6, skind).bind(7, t.confidence);
    s.run();
  }
  std::int64_t id = I.db.last_id();
  if (id == before) {  // an existing triple was updated: find its id
    Stmt f(I.db, "SELECT id FROM triples WHERE subj = ?1 AND subj_text = ?2 AND pred = ?3 AND obj = ?4 AND obj_text = ?5");
    f.bind(1, t.subject.node).bind(2, subj_text).bind(3, t.predicate).bind(4, t.object.node).bind(5, obj_text);
    id = f.step() ? f.i64(0) : 0;
  }
  return id;
}

std::vector<Triple> SqliteMemory::on_triples(const TripleFilter& f) const {
  std::vector<Triple> out;
  if (f.subject && f.subject->is_node() && f.predicate && f.object && !f.object->is_node()) {
    // Hot path (has_tag, has_name): one exact triple, by the unique index.
    Stmt s(impl_->db,
           "SELECT id, subj, subj_text, pred, obj, obj_text, confidence FROM triples "
           "WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj = 0 AND obj_text = ?3");
    s.bind(1, f.subject->node).bind(2, *f.predicate).bind(3, f.object->text);
    while (s.step()) out.push_back(read_triple(s));
    return out;
  }
  if (f.subject && f.subject->is_node() && !f.predicate && !f.object) {
    // Hot path (perception, dialogue): everything known about one node.
    Stmt s(impl_->db, "SELECT id, subj, subj_text, pred, obj, obj_text, confidence FROM triples WHERE subj = ?1 AND subj_text = ''");
    s.bind(1, f.subject->node);
    while (s.step()) out.push_back(read_triple(s));
    std::sort(out.begin(), out.end(), [](const Triple& a, const Triple& b) { return a.id < b.id; });
    return out;
  }
  std::vector<std::variant<std::int64_t, std::string>> binds;
  std::string sql = "SELECT id, subj, subj_text, pred, obj, obj_text, confidence FROM triples" + triple_where(f, binds) + " ORDER BY id";
  Stmt s(impl_->db, sql);
  bind_all(s, binds);
  while (s.step()) out.push_back(read_triple(s));
  return out;
}

std::size_t SqliteMemory::on_remove_triples(const TripleFilter& f) {
  auto& I = *impl_;
  if (f.subject && f.subject->is_node() && f.predicate && f.object && !f.object->is_node()) {
    // Hot path (untag): one exact triple, by the unique index.
    Stmt s(I.db, "DELETE FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj = 0 AND obj_text = ?3");
    s.bind(1, f.subject->node).bind(2, *f.predicate).bind(3, f.object->text);
    s.run();
    return static_cast<std::size_t>(I.db.changes());
  }
  std::vector<std::variant<std::int64_t, std::string>> binds;
  std::string where = triple_where(f, binds);
  Stmt s(I.db, "DELETE FROM triples" + where);
  bind_all(s, binds);
  s.run();
  return static_cast<std::size_t>(I.db.changes());
}

// ---- chats --------------------------------------------------------------------------------

std::vector<Node> SqliteMemory::on_recent_chats(std::size_t n, double after, const std::string& skip_speaker) const {
  // Only the chat columns, by the chat-time index.
  std::vector<Node> out;
  auto limit = n == 0 ? std::int64_t{-1} : static_cast<std::int64_t>(n);
  auto read = [&](Stmt& s) {
    while (s.step()) {
      Node c;
      c.id = s.i64(0);
      c.kind = NodeKind::kChat;
      c.create_time = s.f64(1);
      c.updated_time = s.f64(2);
      c.attended_time = s.f64(3);
      c.name = s.text(4);
      c.data = nlohmann::json::object({{"text", s.text(5)}, {"time", s.f64(6)}});
      out.push_back(std::move(c));
    }
  };
  if (skip_speaker.empty()) {
    Stmt s(impl_->db,
           "SELECT id, create_time, updated_time, attended_time, name, text, num FROM nodes INDEXED BY nodes_chat_time "
           "WHERE kind = 32 AND archive_of = 0 AND num >= ?1 ORDER BY num DESC, id DESC LIMIT ?2");
    s.bind(1, after).bind(2, limit);
    read(s);
  } else {
    Stmt s(impl_->db,
           "SELECT id, create_time, updated_time, attended_time, name, text, num FROM nodes INDEXED BY nodes_chat_time "
           "WHERE kind = 32 AND archive_of = 0 AND num >= ?1 AND name != ?2 ORDER BY num DESC, id DESC LIMIT ?3");
    s.bind(1, after).bind(2, skip_speaker).bind(3, limit);
    read(s);
  }
  return out;
}

// ---- spatial ------------------------------------------------------------------------------

std::vector<std::pair<NodeId, Eigen::Vector3d>> SqliteMemory::on_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  std::vector<std::pair<NodeId, Eigen::Vector3d>> out;
  Stmt s(impl_->db,
         "SELECT id, minx, miny, minz FROM positions WHERE minx >= ?1 AND maxx <= ?2 AND miny >= ?3 AND maxy <= ?4 AND minz >= ?5 AND maxz <= ?6");
  s.bind(1, lo.x()).bind(2, hi.x()).bind(3, lo.y()).bind(4, hi.y()).bind(5, lo.z()).bind(6, hi.z());
  while (s.step()) out.emplace_back(s.i64(0), Eigen::Vector3d(s.f64(1), s.f64(2), s.f64(3)));
  return out;
}

std::vector<NodeId> SqliteMemory::on_nearest(const Eigen::Vector3d& p, std::size_t k, const std::vector<NodeKind>& kinds) const {
  auto& I = *impl_;
  std::vector<NodeId> out;
  if (k == 0 || I.positioned == 0) return out;
  auto kind_ok = [&](const NodeMeta& m) {
    return kinds.empty() || std::find(kinds.begin(), kinds.end(), m.kind) != kinds.end();
  };
  double r = 1.0;
  std::vector<std::pair<double, NodeId>> hits;
  while (true) {
    hits.clear();
    Eigen::Vector3d rv = Eigen::Vector3d::Constant(r);
    auto pts = on_in_box(p - rv, p + rv);
    bool covers_all = pts.size() >= I.positioned ||
                      (((p - rv).array() <= I.world_lo.array()).all() && ((p + rv).array() >= I.world_hi.array()).all());
    std::size_t certain = 0;
    for (const auto& [id, q] : pts) {
      const auto* m = I.find(id);
      if (!m || !kind_ok(*m)) continue;
      double d = (q - p).norm();
      hits.emplace_back(d, id);
      if (d <= r) ++certain;
    }
    if (certain >= k || covers_all) break;
    if (hits.size() >= k) {
      // The k-th point found so far bounds the answer: one more box of that radius is exact.
      std::nth_element(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(k - 1), hits.end());
      r = hits[k - 1].first * (1 + 1e-9);
    } else {
      r *= 2;
    }
  }
  std::sort(hits.begin(), hits.end());
  for (std::size_t i = 0; i < hits.size() && i < k; ++i) out.push_back(hits[i].second);
  return out;
}

// ---- forgetting ---------------------------------------------------------------------------

std::vector<NodeId> SqliteMemory::on_stale(double cutoff) const {
  std::vector<NodeId> out;
  Stmt s(impl_->db,
         "SELECT id FROM nodes WHERE archive_of = 0 AND kind < 32 AND kind NOT IN (2, 3) "
         "AND updated_time < ?1 AND attended_time < ?1 ORDER BY id");
  s.bind(1, cutoff);
  while (s.step()) out.push_back(s.i64(0));
  return out;
}

}  // namespace droidlet::memory
