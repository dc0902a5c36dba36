// SqliteMemory storage: schema, nodes, archives, triples, chats, tasks, players, spatial index,
// events and forgetting. The query engine is in sqlite_query.cpp.
#include "droidlet/memory/sqlite_memory.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <random>

#include "droidlet/core/agent_context.hpp"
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

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool is_chat(NodeKind k) { return k == NodeKind::kChat; }

// Tags and triples a kind implies when a node is written.
void implied_triples(const Node& n, std::vector<std::pair<std::string, std::string>>& out) {
  auto add = [&](const char* pred, const std::string& obj) {
    if (!obj.empty()) out.emplace_back(pred, obj);
  };
  switch (n.kind) {
    case NodeKind::kPlayer:
      add("has_name", n.name);
      add("has_tag", "_player");
      add("has_tag", "_animate");
      add("has_tag", "_physical_object");
      add("has_tag", "_not_location");
      if (n.ref_type == "human") add("has_tag", "_human");
      break;
    case NodeKind::kSelf:
      add("has_name", n.name);
      add("has_tag", "SELF");
      add("has_tag", "AGENT");
      add("has_tag", "_animate");
      add("has_tag", "_physical_object");
      break;
    case NodeKind::kDetectedObject: {
      add("has_name", n.name);
      add("has_tag", n.name);
      std::string colour = n.data.value("colour", "");
      add("has_colour", colour);
      add("has_tag", colour);
      for (const auto& p : n.data.value("properties", std::vector<std::string>{})) {
        add("has_properties", p);
        add("has_tag", p);
      }
      add("has_tag", "_physical_object");
      add("has_tag", "_not_location");
      break;
    }
    case NodeKind::kHumanPose: add("has_tag", "_human_pose"); break;
    case NodeKind::kVoxelObject:
      add("has_name", n.name);
      add("has_tag", "_voxel_object");
      add("has_tag", "VOXEL_OBJECT");
      add("has_tag", "_physical_object");
      add("has_tag", "_destructible");
      add("has_tag", "_not_location");
      if (n.data.value("agent_placed", false)) add("has_author", kAgentSpeaker);
      break;
    case NodeKind::kInstSeg:
      add("has_tag", "_inst_seg");
      add("has_tag", "VOXEL_OBJECT");
      add("has_tag", "_not_location");
      for (const auto& l : n.data.value("labels", std::vector<std::string>{})) add("has_tag", l);
      break;
    case NodeKind::kMob:
      add("has_name", n.name);
      add("has_tag", n.name);
      add("has_tag", "mob");
      add("has_tag", "_animate");
      add("has_tag", "_physical_object");
      add("has_tag", "_not_location");
      break;
    case NodeKind::kItemStack:
      add("has_name", n.name);
      add("has_tag", n.name);
      add("has_tag", "_item_stack");
      add("has_tag", "_on_ground");
      add("has_tag", "_physical_object");
      add("has_tag", "_not_location");
      break;
    case NodeKind::kReferenceObject:
    case NodeKind::kSchematic:
    case NodeKind::kBlockType:
    case NodeKind::kMobType:
    case NodeKind::kDance:
    case NodeKind::kSet:
      add("has_name", n.name);
      break;
    case NodeKind::kReward: add("has_tag", n.data.value("value", "") == "NEGATIVE" ? "neg_reward" : "pos_reward"); break;
    default: break;
  }
}

std::string json_text(const nlohmann::json& j) { return j.dump(); }

}  // namespace

void SqliteMemory::Config::load(ConfigReader& r) {
  r.get("path", path).get("agent_name", agent_name).get("forget_after", forget_after).get("max_archives_per_node", max_archives_per_node);
}

const char* to_string(MemoryEventKind kind) noexcept {
  switch (kind) {
    case MemoryEventKind::kInsert: return "insert";
    case MemoryEventKind::kUpdate: return "update";
    case MemoryEventKind::kDelete: return "delete";
    case MemoryEventKind::kTag: return "tag";
    case MemoryEventKind::kUntag: return "untag";
    case MemoryEventKind::kArchive: return "archive";
  }
  return "unknown";
}

void SqliteMemory::Impl::reload_meta() {
  meta.clear();
  live_count = 0;
  positioned = 0;
  world_lo = Eigen::Vector3d::Constant(1e300);
  world_hi = Eigen::Vector3d::Constant(-1e300);
  Stmt s(db, "SELECT id, kind, archive_of, has_pos, x, y, z FROM nodes");
  while (s.step()) {
    NodeMeta m{static_cast<NodeKind>(s.i64(1)), s.i64(2) != 0, s.i64(3) != 0};
    if (!m.archive) ++live_count;
    if (m.has_pos && !m.archive) {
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
  {
    Stmt s(I.db, "SELECT id FROM nodes WHERE kind = 3 AND archive_of = 0 ORDER BY id LIMIT 1");
    if (s.step()) I.self = s.i64(0);
  }
  if (!I.self) {
    SelfNode self;
    self.name = I.config.agent_name;
    I.self = add(self);
  }
  I.policy.forget_after = I.config.forget_after;
  I.policy.max_archives_per_node = I.config.max_archives_per_node;
}

SqliteMemory::SqliteMemory() : SqliteMemory(Config{}) {}

SqliteMemory::SqliteMemory(const ComponentArgs& args, Config config) : SqliteMemory(std::move(config)) {}

SqliteMemory::~SqliteMemory() = default;

const std::string& SqliteMemory::path() const noexcept { return impl_->config.path; }

void SqliteMemory::set_time(double now) { impl_->now = now; }
double SqliteMemory::time() const { return impl_->now; }

NodeId SqliteMemory::self_id() const { return impl_->self; }

void SqliteMemory::transaction(const std::function<void()>& fn) {
  TxGuard tx(*impl_);
  fn();
  tx.commit();
}

namespace {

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

}  // namespace

NodeId SqliteMemory::add_node(const Node& node) {
  auto& I = *impl_;
  TxGuard tx(I);
  NodeId id;
  {
    Stmt s(I.db,
           "INSERT INTO nodes(kind, create_time, updated_time, attended_time, archive_of, name, eid, ref_type, has_pos, "
           "x, y, z, yaw, pitch, has_bounds, minx, miny, minz, maxx, maxy, maxz, text, num, data, vec) "
           "VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17,?18,?19,?20,?21,?22,?23,?24,?25)");
    bind_node(s, node, I.now, I.now, I.now);
    s.bind(5, 0);  // a new node is never an archive
    s.run();
    id = I.db.last_id();
  }
  NodeMeta m{node.kind, false, node.position.has_value()};
  if (node.position) {
    const auto& p = *node.position;
    Stmt r(I.db, "INSERT INTO positions(id, minx, maxx, miny, maxy, minz, maxz) VALUES(?1,?2,?2,?3,?3,?4,?4)");
    r.bind(1, id).bind(2, p.x()).bind(3, p.y()).bind(4, p.z()).run();
    ++I.positioned;
    I.grow_world(p);
  }
  if (I.meta.size() + 1 > I.meta.bucket_count()) I.meta.reserve(2 * I.meta.size() + 64);
  I.meta.emplace(id, m);
  ++I.live_count;
  std::vector<std::pair<std::string, std::string>> implied;
  implied_triples(node, implied);
  if (!implied.empty()) {
    Stmt t(I.db,
           "INSERT INTO triples(subj, pred, obj_text, skind, confidence) VALUES(?1,?2,?3,?4,1) "
           "ON CONFLICT(subj, subj_text, pred, obj, obj_text) DO NOTHING");
    for (const auto& [pred, obj] : implied) {
      t.bind(1, id).bind(2, pred).bind(3, obj).bind(4, static_cast<int>(node.kind)).run();
    }
  }
  tx.commit();
  if (I.has_subscribers()) {
    I.notify({MemoryEventKind::kInsert, id, node.kind, I.now, std::nullopt, 0});
  }
  return id;
}

void SqliteMemory::update_node(const Node& node) {
  auto& I = *impl_;
  auto it = I.meta.find(node.id);
  if (it == I.meta.end()) throw NotFoundError("memory: no node " + std::to_string(node.id) + " to update");
  if (it->second.kind != node.kind)
    throw LogicError(std::string("memory: node ") + std::to_string(node.id) + " is a " + to_string(it->second.kind) +
                     ", not a " + to_string(node.kind));
  TxGuard tx(I);
  std::string old_name;
  {
    Stmt s(I.db, "SELECT name, create_time, attended_time, archive_of FROM nodes WHERE id = ?1");
    s.bind(1, node.id);
    s.step();
    old_name = s.text(0);
    Node n = node;
    n.archive_of = s.i64(3);
    double create = s.f64(1), attended = s.f64(2);
    s.reset();
    Stmt u(I.db,
           "UPDATE nodes SET kind=?1, create_time=?2, updated_time=?3, attended_time=?4, archive_of=?5, name=?6, eid=?7, "
           "ref_type=?8, has_pos=?9, x=?10, y=?11, z=?12, yaw=?13, pitch=?14, has_bounds=?15, minx=?16, miny=?17, "
           "minz=?18, maxx=?19, maxy=?20, maxz=?21, text=?22, num=?23, data=?24, vec=?25 WHERE id=?26");
    bind_node(u, n, create, I.now, attended);
    u.bind(26, node.id).run();
  }
  bool live = !it->second.archive;
  if (live) {
    if (node.position) {
      const auto& p = *node.position;
      Stmt r(I.db, "INSERT OR REPLACE INTO positions(id, minx, maxx, miny, maxy, minz, maxz) VALUES(?1,?2,?2,?3,?3,?4,?4)");
      r.bind(1, node.id).bind(2, p.x()).bind(3, p.y()).bind(4, p.z()).run();
      if (!it->second.has_pos) ++I.positioned;
      I.grow_world(p);
    } else if (it->second.has_pos) {
      Stmt r(I.db, "DELETE FROM positions WHERE id = ?1");
      r.bind(1, node.id).run();
      --I.positioned;
    }
    it->second.has_pos = node.position.has_value();
    if (old_name != node.name && !old_name.empty()) {
      Stmt d(I.db, "DELETE FROM triples WHERE subj=?1 AND subj_text='' AND pred='has_name' AND obj=0 AND obj_text=?2");
      d.bind(1, node.id).bind(2, old_name).run();
    }
    std::vector<std::pair<std::string, std::string>> implied;
    implied_triples(node, implied);
    Stmt t(I.db,
           "INSERT INTO triples(subj, pred, obj_text, skind, confidence) VALUES(?1,?2,?3,?4,1) "
           "ON CONFLICT(subj, subj_text, pred, obj, obj_text) DO NOTHING");
    for (const auto& [pred, obj] : implied) t.bind(1, node.id).bind(2, pred).bind(3, obj).bind(4, static_cast<int>(node.kind)).run();
  }
  tx.commit();
  I.notify({MemoryEventKind::kUpdate, node.id, node.kind, I.now, std::nullopt, 0});
}

std::optional<Node> SqliteMemory::get_node(NodeId id) const {
  auto& I = *impl_;
  if (!I.find(id)) return std::nullopt;
  Stmt s(I.db, std::string("SELECT ") + kNodeColumns + " FROM nodes WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_node(s);
}

std::optional<NodeKind> SqliteMemory::kind_of(NodeId id) const {
  const auto* m = impl_->find(id);
  if (!m) return std::nullopt;
  return m->kind;
}

bool SqliteMemory::remove_node(NodeId id) {
  auto& I = *impl_;
  auto it = I.meta.find(id);
  if (it == I.meta.end()) return false;
  if (id == I.self) throw LogicError("memory: the self node cannot be removed");
  NodeMeta m = it->second;
  std::vector<NodeId> archives = archives_of(id);
  TxGuard tx(I);
  {
    Stmt d(I.db, "DELETE FROM triples WHERE subj = ?1");
    d.bind(1, id).run();
    Stmt o(I.db, "DELETE FROM triples WHERE obj = ?1 AND obj != 0");
    o.bind(1, id).run();
    Stmt r(I.db, "DELETE FROM positions WHERE id = ?1");
    r.bind(1, id).run();
    Stmt a(I.db, "DELETE FROM archive_tags WHERE archive IN (SELECT id FROM nodes WHERE archive_of = ?1)");
    a.bind(1, id).run();
    Stmt da(I.db, "DELETE FROM nodes WHERE archive_of = ?1 AND archive_of != 0");
    da.bind(1, id).run();
    Stmt at(I.db, "DELETE FROM archive_tags WHERE archive = ?1");
    at.bind(1, id).run();
    Stmt n(I.db, "DELETE FROM nodes WHERE id = ?1");
    n.bind(1, id).run();
  }
  tx.commit();
  for (NodeId a : archives) I.meta.erase(a);
  I.meta.erase(id);
  if (!m.archive) {
    --I.live_count;
    if (m.has_pos) --I.positioned;
  }
  I.notify({MemoryEventKind::kDelete, id, m.kind, I.now, std::nullopt, 0});
  return true;
}

void SqliteMemory::set_position(NodeId id, const Eigen::Vector3d& p) {
  auto& I = *impl_;
  auto it = I.meta.find(id);
  if (it == I.meta.end() || it->second.archive) throw NotFoundError("memory: no live node " + std::to_string(id) + " to move");
  {
    Stmt s(I.db, "UPDATE nodes SET has_pos=1, x=?1, y=?2, z=?3, updated_time=?4 WHERE id=?5");
    s.bind(1, p.x()).bind(2, p.y()).bind(3, p.z()).bind(4, I.now).bind(5, id).run();
    Stmt r(I.db, "INSERT OR REPLACE INTO positions(id, minx, maxx, miny, maxy, minz, maxz) VALUES(?1,?2,?2,?3,?3,?4,?4)");
    r.bind(1, id).bind(2, p.x()).bind(3, p.y()).bind(4, p.z()).run();
  }
  if (!it->second.has_pos) {
    it->second.has_pos = true;
    ++I.positioned;
  }
  I.grow_world(p);
  I.notify({MemoryEventKind::kUpdate, id, it->second.kind, I.now, std::nullopt, 0});
}

void SqliteMemory::set_positions(const std::vector<std::pair<NodeId, Eigen::Vector3d>>& moves) {
  transaction([&] {
    for (const auto& [id, p] : moves) set_position(id, p);
  });
}

void SqliteMemory::attend(NodeId id) {
  auto& I = *impl_;
  const auto* m = I.find(id);
  if (!m) throw NotFoundError("memory: no node " + std::to_string(id) + " to attend");
  Stmt s(I.db, "UPDATE nodes SET attended_time = ?1 WHERE id = ?2");
  s.bind(1, I.now).bind(2, id).run();
  I.notify({MemoryEventKind::kUpdate, id, m->kind, I.now, std::nullopt, 0});
}

std::vector<NodeId> SqliteMemory::nodes_of_kind(NodeKind kind) const {
  std::vector<NodeId> out;
  for (const auto& [id, m] : impl_->meta)
    if (m.kind == kind && !m.archive) out.push_back(id);
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t SqliteMemory::node_count() const { return impl_->live_count; }

// ---- archives -----------------------------------------------------------------------------

NodeId SqliteMemory::archive(NodeId id) {
  auto& I = *impl_;
  const auto* m = I.find(id);
  if (!m || m->archive) throw NotFoundError("memory: no live node " + std::to_string(id) + " to archive");
  NodeKind kind = m->kind;
  TxGuard tx(I);
  NodeId aid;
  {
    Stmt s(I.db,
           "INSERT INTO nodes(kind, create_time, updated_time, attended_time, archive_of, name, eid, ref_type, has_pos, "
           "x, y, z, yaw, pitch, has_bounds, minx, miny, minz, maxx, maxy, maxz, text, num, data, vec) "
           "SELECT kind, create_time, ?2, attended_time, id, name, eid, ref_type, has_pos, x, y, z, yaw, pitch, "
           "has_bounds, minx, miny, minz, maxx, maxy, maxz, text, num, data, vec FROM nodes WHERE id = ?1");
    s.bind(1, id).bind(2, I.now).run();
    aid = I.db.last_id();
    Stmt t(I.db, "INSERT INTO archive_tags(archive, pred, obj_text) SELECT ?1, pred, obj_text FROM triples WHERE subj = ?2 AND obj = 0");
    t.bind(1, aid).bind(2, id).run();
  }
  I.meta.emplace(aid, NodeMeta{kind, true, false});
  if (I.policy.max_archives_per_node > 0) {
    std::vector<NodeId> all = archives_of(id);
    std::size_t limit = static_cast<std::size_t>(I.policy.max_archives_per_node);
    for (std::size_t i = 0; i + limit < all.size(); ++i) {
      Stmt at(I.db, "DELETE FROM archive_tags WHERE archive = ?1");
      at.bind(1, all[i]).run();
      Stmt d(I.db, "DELETE FROM nodes WHERE id = ?1");
      d.bind(1, all[i]).run();
      I.meta.erase(all[i]);
    }
  }
  tx.commit();
  I.notify({MemoryEventKind::kArchive, id, kind, I.now, std::nullopt, aid});
  return aid;
}

std::vector<NodeId> SqliteMemory::archives_of(NodeId id) const {
  std::vector<NodeId> out;
  if (id == 0) return out;
  Stmt s(impl_->db, "SELECT id FROM nodes WHERE archive_of = ?1 AND archive_of != 0 ORDER BY id");
  s.bind(1, id);
  while (s.step()) out.push_back(s.i64(0));
  return out;
}

std::vector<std::string> SqliteMemory::archived_tags(NodeId archive) const {
  std::vector<std::string> out;
  Stmt s(impl_->db, "SELECT obj_text FROM archive_tags WHERE archive = ?1 AND pred = 'has_tag' ORDER BY obj_text");
  s.bind(1, archive);
  while (s.step()) out.push_back(s.text(0));
  return out;
}

// ---- triples ------------------------------------------------------------------------------

std::int64_t SqliteMemory::add_triple(const Triple& t) {
  auto& I = *impl_;
  if (t.predicate.empty()) throw LogicError("memory: a triple needs a predicate");
  int skind = 0;
  if (t.subject.is_node()) {
    const auto* m = I.find(t.subject.node);
    if (!m) throw NotFoundError("memory: triple subject " + std::to_string(t.subject.node) + " does not exist");
    if (m->archive) throw LogicError("memory: archives are read-only; cannot add a triple to " + std::to_string(t.subject.node));
    skind = static_cast<int>(m->kind);
  } else if (t.subject.text.empty()) {
    throw LogicError("memory: a triple needs a subject node or text");
  }
  if (t.object.is_node() && !I.find(t.object.node))
    throw NotFoundError("memory: triple object " + std::to_string(t.object.node) + " does not exist");
  if (!t.object.is_node() && t.object.text.empty()) throw LogicError("memory: a triple needs an object node or text");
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
  if (I.has_subscribers()) {
    Triple stored = t;
    stored.id = id;
    I.notify({MemoryEventKind::kTag, t.subject.node, static_cast<NodeKind>(skind), I.now, stored, 0});
  }
  return id;
}

namespace {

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

std::vector<Triple> SqliteMemory::get_triples(const TripleFilter& f) const {
  if (f.subject && f.subject->is_node() && !f.predicate && !f.object) {
    // Hot path (perception, dialogue): everything known about one node.
    Stmt s(impl_->db, "SELECT id, subj, subj_text, pred, obj, obj_text, confidence FROM triples WHERE subj = ?1 AND subj_text = ''");
    s.bind(1, f.subject->node);
    std::vector<Triple> out;
    while (s.step()) out.push_back(read_triple(s));
    std::sort(out.begin(), out.end(), [](const Triple& a, const Triple& b) { return a.id < b.id; });
    return out;
  }
  std::vector<std::variant<std::int64_t, std::string>> binds;
  std::string sql = "SELECT id, subj, subj_text, pred, obj, obj_text, confidence FROM triples" + triple_where(f, binds) + " ORDER BY id";
  Stmt s(impl_->db, sql);
  bind_all(s, binds);
  std::vector<Triple> out;
  while (s.step()) out.push_back(read_triple(s));
  return out;
}

std::size_t SqliteMemory::remove_triples(const TripleFilter& f) {
  auto& I = *impl_;
  if (f.subject && f.subject->is_node() && f.predicate && f.object && !f.object->is_node() && !I.has_subscribers()) {
    // Hot path (untag): one exact triple, by the unique index.
    Stmt s(I.db, "DELETE FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj = 0 AND obj_text = ?3");
    s.bind(1, f.subject->node).bind(2, *f.predicate).bind(3, f.object->text);
    s.run();
    return static_cast<std::size_t>(I.db.changes());
  }
  std::vector<std::variant<std::int64_t, std::string>> binds;
  std::string where = triple_where(f, binds);
  std::vector<Triple> removed;
  if (I.has_subscribers()) removed = get_triples(f);
  Stmt s(I.db, "DELETE FROM triples" + where);
  bind_all(s, binds);
  s.run();
  auto n = static_cast<std::size_t>(I.db.changes());
  for (const auto& t : removed) {
    const auto* m = I.find(t.subject.node);
    I.notify({MemoryEventKind::kUntag, t.subject.node, m ? m->kind : NodeKind::kReferenceObject, I.now, t, 0});
  }
  return n;
}

void SqliteMemory::tag(NodeId node, const std::string& tag) {
  auto& I = *impl_;
  if (I.has_subscribers()) return Memory::tag(node, tag);
  const NodeMeta* m = I.find(node);
  if (!m) throw NotFoundError("memory: triple subject " + std::to_string(node) + " does not exist");
  if (m->archive) throw LogicError("memory: archives are read-only; cannot tag " + std::to_string(node));
  if (tag.empty()) throw LogicError("memory: a triple needs an object node or text");
  Stmt s(I.db,
         "INSERT INTO triples(subj, pred, obj_text, skind, confidence) VALUES(?1, 'has_tag', ?2, ?3, 1) "
         "ON CONFLICT(subj, subj_text, pred, obj, obj_text) DO NOTHING");
  s.bind(1, node).bind(2, tag).bind(3, static_cast<int>(m->kind)).run();
}

bool SqliteMemory::untag(NodeId node, const std::string& tag) {
  auto& I = *impl_;
  if (I.has_subscribers()) return Memory::untag(node, tag);
  Stmt s(I.db, "DELETE FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = 'has_tag' AND obj = 0 AND obj_text = ?2");
  s.bind(1, node).bind(2, tag).run();
  return I.db.changes() > 0;
}

bool SqliteMemory::has_triple(NodeId node, const std::string& predicate, const std::string& text) const {
  Stmt s(impl_->db, "SELECT 1 FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = ?2 AND obj = 0 AND obj_text = ?3");
  s.bind(1, node).bind(2, predicate).bind(3, text);
  return s.step();
}

std::vector<std::string> SqliteMemory::tags_of(NodeId node) const {
  std::vector<std::string> out;
  Stmt s(impl_->db, "SELECT obj_text FROM triples WHERE subj = ?1 AND subj_text = '' AND pred = 'has_tag' AND obj = 0 ORDER BY obj_text");
  s.bind(1, node);
  while (s.step()) out.push_back(s.text(0));
  return out;
}

std::vector<NodeId> SqliteMemory::nodes_with_tag(const std::string& tag) const {
  std::vector<NodeId> out;
  if (tag.empty()) return out;
  Stmt s(impl_->db, "SELECT subj FROM triples WHERE pred = 'has_tag' AND obj_text = ?1 AND skind > 0");
  s.bind(1, tag);
  while (s.step()) out.push_back(s.i64(0));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

NodeId SqliteMemory::named_abstraction(const std::string& name) {
  {
    Stmt s(impl_->db, "SELECT id FROM nodes WHERE kind = 36 AND name = ?1 AND archive_of = 0 LIMIT 1");
    s.bind(1, name);
    if (s.step()) return s.i64(0);
  }
  NamedAbstractionNode n;
  n.name = name;
  return add(n);
}

// ---- chats --------------------------------------------------------------------------------

NodeId SqliteMemory::add_chat(const std::string& speaker, const std::string& text, double time) {
  auto& I = *impl_;
  Stmt s(I.db,
         "INSERT INTO nodes(kind, create_time, updated_time, attended_time, name, text, num) VALUES(32, ?1, ?1, ?1, ?2, ?3, ?4)");
  s.bind(1, I.now).bind(2, speaker).bind(3, text).bind(4, time).run();
  NodeId id = I.db.last_id();
  I.meta.emplace(id, NodeMeta{NodeKind::kChat, false, false});
  ++I.live_count;
  if (I.has_subscribers()) I.notify({MemoryEventKind::kInsert, id, NodeKind::kChat, I.now, std::nullopt, 0});
  return id;
}

namespace {
ChatNode read_chat(const Stmt& s) {
  ChatNode c;
  c.id = s.i64(0);
  c.create_time = s.f64(1);
  c.updated_time = s.f64(2);
  c.attended_time = s.f64(3);
  c.speaker = s.text(4);
  c.text = s.text(5);
  c.time = s.f64(6);
  return c;
}
}  // namespace

std::vector<ChatNode> SqliteMemory::recent_chats(std::size_t n) const {
  std::vector<ChatNode> out;
  Stmt s(impl_->db,
         "SELECT id, create_time, updated_time, attended_time, name, text, num FROM nodes "
         "INDEXED BY nodes_chat_time WHERE kind = 32 AND archive_of = 0 ORDER BY num DESC, id DESC LIMIT ?1");
  s.bind(1, static_cast<std::int64_t>(n));
  while (s.step()) out.push_back(read_chat(s));
  std::reverse(out.begin(), out.end());
  return out;
}

std::optional<ChatNode> SqliteMemory::most_recent_incoming_chat(double after) const {
  Stmt s(impl_->db,
         "SELECT id, create_time, updated_time, attended_time, name, text, num FROM nodes "
         "INDEXED BY nodes_chat_time WHERE kind = 32 AND archive_of = 0 AND num >= ?1 AND name != ?2 ORDER BY num DESC, id DESC LIMIT 1");
  s.bind(1, after).bind(2, kAgentSpeaker);
  if (!s.step()) return std::nullopt;
  return read_chat(s);
}

// ---- tasks --------------------------------------------------------------------------------

NodeId SqliteMemory::task_node(std::int64_t task_id) const {
  Stmt s(impl_->db, "SELECT id FROM nodes WHERE kind = 35 AND archive_of = 0 AND eid = ?1 LIMIT 1");
  s.bind(1, task_id);
  return s.step() ? s.i64(0) : 0;
}

NodeId SqliteMemory::upsert_task(const TaskNode& task) {
  auto& I = *impl_;
  TxGuard tx(I);
  NodeId id = task_node(task.task_id);
  Node n = task.to_node();
  bool finished = task.status == "finished" || task.status == "stopped" || task.status == "failed";
  if (id) {
    n.id = id;
    auto old = get_node(id);
    if (old && old->data.contains("finished_time")) n.data["finished_time"] = old->data["finished_time"];
    if (finished && !n.data.contains("finished_time")) n.data["finished_time"] = I.now;
    update_node(n);
  } else {
    if (finished) n.data["finished_time"] = I.now;
    id = add_node(n);
  }
  for (const char* t : {"CURRENTLY_RUNNING", "PAUSED", "FINISHED", "WAITING"}) {
    if (has_tag(id, t)) untag(id, t);
  }
  if (task.status == "running") tag(id, "CURRENTLY_RUNNING");
  else if (task.status == "paused") tag(id, "PAUSED");
  else if (finished) tag(id, "FINISHED");
  else tag(id, "WAITING");
  if (!task.name.empty()) {
    add_triple({0, TripleTerm::of(id), "has_name", TripleTerm::of(task.name), 1.0});
    std::string up = upper(task.name);
    if (up != task.name) add_triple({0, TripleTerm::of(id), "has_name", TripleTerm::of(up), 1.0});
  }
  if (task.parent && I.find(task.parent)) {
    add_triple({0, TripleTerm::of(id), "_has_parent_task", TripleTerm::of(task.parent), 1.0});
    add_triple({0, TripleTerm::of(task.parent), "_has_child_task", TripleTerm::of(id), 1.0});
  }
  tx.commit();
  return id;
}

// ---- players and attention ----------------------------------------------------------------

NodeId SqliteMemory::player_by_name(const std::string& name) const {
  Stmt s(impl_->db, "SELECT id FROM nodes WHERE kind = 2 AND name = ?1 AND archive_of = 0 ORDER BY id LIMIT 1");
  s.bind(1, name);
  return s.step() ? s.i64(0) : 0;
}

NodeId SqliteMemory::player_by_eid(std::int64_t eid) const {
  Stmt s(impl_->db, "SELECT id FROM nodes WHERE kind = 2 AND archive_of = 0 AND eid = ?1 ORDER BY id LIMIT 1");
  s.bind(1, eid);
  return s.step() ? s.i64(0) : 0;
}

NodeId SqliteMemory::attention_of(NodeId attender) const {
  Stmt s(impl_->db, "SELECT id FROM nodes WHERE kind = 5 AND archive_of = 0 AND eid = ?1 ORDER BY id LIMIT 1");
  s.bind(1, attender);
  return s.step() ? s.i64(0) : 0;
}

NodeId SqliteMemory::set_attention(NodeId attender, const Eigen::Vector3d& target, const std::string& how) {
  if (!impl_->find(attender)) throw NotFoundError("memory: no attender node " + std::to_string(attender));
  AttentionNode a;
  a.attender = attender;
  a.target = target;
  a.how = how;
  Node n = a.to_node();
  n.eid = attender;  // indexed lookup key
  NodeId id = attention_of(attender);
  if (id) {
    n.id = id;
    update_node(n);
    return id;
  }
  return add_node(n);
}

// ---- spatial ------------------------------------------------------------------------------

namespace {
bool kind_ok(const NodeMeta& m, const std::vector<NodeKind>& kinds) {
  return kinds.empty() || std::find(kinds.begin(), kinds.end(), m.kind) != kinds.end();
}
}  // namespace

std::vector<NodeId> SqliteMemory::within_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                             const std::vector<NodeKind>& kinds) const {
  auto& I = *impl_;
  std::vector<NodeId> out;
  Stmt s(I.db, "SELECT id FROM positions WHERE minx >= ?1 AND maxx <= ?2 AND miny >= ?3 AND maxy <= ?4 AND minz >= ?5 AND maxz <= ?6");
  s.bind(1, lo.x()).bind(2, hi.x()).bind(3, lo.y()).bind(4, hi.y()).bind(5, lo.z()).bind(6, hi.z());
  while (s.step()) {
    NodeId id = s.i64(0);
    const auto* m = I.find(id);
    if (m && kind_ok(*m, kinds)) out.push_back(id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {
// Points in a box with their coordinates (R*Tree stores each point as a degenerate box).
void box_points(detail::Db& db, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                std::vector<std::pair<NodeId, Eigen::Vector3d>>& out) {
  Stmt s(db, "SELECT id, minx, miny, minz FROM positions WHERE minx >= ?1 AND maxx <= ?2 AND miny >= ?3 AND maxy <= ?4 AND minz >= ?5 AND maxz <= ?6");
  s.bind(1, lo.x()).bind(2, hi.x()).bind(3, lo.y()).bind(4, hi.y()).bind(5, lo.z()).bind(6, hi.z());
  while (s.step()) out.emplace_back(s.i64(0), Eigen::Vector3d(s.f64(1), s.f64(2), s.f64(3)));
}
}  // namespace

std::vector<NodeId> SqliteMemory::within_radius(const Eigen::Vector3d& p, double radius,
                                                const std::vector<NodeKind>& kinds) const {
  auto& I = *impl_;
  std::vector<std::pair<NodeId, Eigen::Vector3d>> pts;
  Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
  box_points(I.db, p - r, p + r, pts);
  std::vector<std::pair<double, NodeId>> hits;
  for (const auto& [id, q] : pts) {
    const auto* m = I.find(id);
    double d = (q - p).norm();
    if (m && kind_ok(*m, kinds) && d <= radius) hits.emplace_back(d, id);
  }
  std::sort(hits.begin(), hits.end());
  std::vector<NodeId> out;
  for (const auto& h : hits) out.push_back(h.second);
  return out;
}

std::vector<NodeId> SqliteMemory::nearest(const Eigen::Vector3d& p, std::size_t k, const std::vector<NodeKind>& kinds) const {
  auto& I = *impl_;
  std::vector<NodeId> out;
  if (k == 0 || I.positioned == 0) return out;
  double r = 1.0;
  std::vector<std::pair<NodeId, Eigen::Vector3d>> pts;
  std::vector<std::pair<double, NodeId>> hits;
  while (true) {
    pts.clear();
    hits.clear();
    Eigen::Vector3d rv = Eigen::Vector3d::Constant(r);
    box_points(I.db, p - rv, p + rv, pts);
    bool covers_all = pts.size() >= I.positioned ||
                      (((p - rv).array() <= I.world_lo.array()).all() && ((p + rv).array() >= I.world_hi.array()).all());
    std::size_t certain = 0;
    for (const auto& [id, q] : pts) {
      const auto* m = I.find(id);
      if (!m || !kind_ok(*m, kinds)) continue;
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

// ---- events, forgetting, housekeeping -----------------------------------------------------

int SqliteMemory::subscribe(MemorySubscriber subscriber) {
  int h = impl_->next_handle++;
  impl_->subscribers.emplace(h, std::move(subscriber));
  return h;
}

bool SqliteMemory::unsubscribe(int handle) { return impl_->subscribers.erase(handle) > 0; }

void SqliteMemory::set_forget_policy(const ForgetPolicy& policy) { impl_->policy = policy; }

std::size_t SqliteMemory::apply_forget_policy() {
  auto& I = *impl_;
  std::size_t dropped = 0;
  I.last_forget = I.now;
  if (I.policy.forget_after > 0) {
    std::vector<NodeId> victims;
    double cutoff = I.now - I.policy.forget_after;
    Stmt s(I.db,
           "SELECT id, kind FROM nodes WHERE archive_of = 0 AND kind < 32 AND kind NOT IN (2, 3) "
           "AND updated_time < ?1 AND attended_time < ?1");
    s.bind(1, cutoff);
    while (s.step()) {
      auto kind = static_cast<NodeKind>(s.i64(1));
      if (!I.policy.kinds.empty() && std::find(I.policy.kinds.begin(), I.policy.kinds.end(), kind) == I.policy.kinds.end()) continue;
      victims.push_back(s.i64(0));
    }
    s.reset();
    transaction([&] {
      for (NodeId id : victims) {
        if (has_tag(id, "_keep")) continue;
        dropped += 1 + archives_of(id).size();
        remove_node(id);
      }
    });
  }
  if (I.policy.max_archives_per_node > 0) {
    std::vector<std::pair<NodeId, std::int64_t>> over;
    Stmt s(I.db, "SELECT archive_of, count(*) FROM nodes WHERE archive_of != 0 GROUP BY archive_of HAVING count(*) > ?1");
    s.bind(1, static_cast<std::int64_t>(I.policy.max_archives_per_node));
    while (s.step()) over.emplace_back(s.i64(0), s.i64(1));
    s.reset();
    transaction([&] {
      for (const auto& [live, count] : over) {
        std::vector<NodeId> all = archives_of(live);
        std::size_t limit = static_cast<std::size_t>(I.policy.max_archives_per_node);
        for (std::size_t i = 0; i + limit < all.size(); ++i) {
          Stmt at(I.db, "DELETE FROM archive_tags WHERE archive = ?1");
          at.bind(1, all[i]).run();
          Stmt d(I.db, "DELETE FROM nodes WHERE id = ?1");
          d.bind(1, all[i]).run();
          I.meta.erase(all[i]);
          ++dropped;
        }
      }
    });
  }
  return dropped;
}

void SqliteMemory::on_housekeeping(AgentContext& ctx) {
  auto& I = *impl_;
  I.now = ctx.now();
  // The time rule is checked a few times per forget period, not every step: the idle step
  // must stay O(1) whatever the memory holds.
  if (I.policy.forget_after > 0 && I.now - I.last_forget >= I.policy.forget_after / 4) apply_forget_policy();
}

void register_components(ComponentRegistry& registry) {
  registry.of<Memory>("memory").add<SqliteMemory>(
      "memory/sqlite", "agent memory over SQLite: nodes, triples, archives, FILTERS queries, R*Tree spatial index",
      {"memory"});
}

}  // namespace droidlet::memory
