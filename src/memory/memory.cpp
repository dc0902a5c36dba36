// Memory's drivers: everything a backend would otherwise write again (time stamps, implied
// triples, one node per task / attender / abstraction, cascading deletes, archives, events,
// forgetting), over the storage hooks. The generic FILTERS engine is in query_engine.cpp.
#include "droidlet/memory/memory.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/memory/in_memory_memory.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

namespace droidlet::memory {

namespace {

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool kind_ok(NodeKind k, const std::vector<NodeKind>& kinds) {
  return kinds.empty() || std::find(kinds.begin(), kinds.end(), k) != kinds.end();
}

NodeId first_or_zero(const std::vector<NodeId>& ids) { return ids.empty() ? 0 : ids.front(); }

}  // namespace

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

std::vector<std::pair<std::string, std::string>> implied_triples(const Node& n) {
  std::vector<std::pair<std::string, std::string>> out;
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
      std::string colour = n.data.is_object() ? n.data.value("colour", "") : "";
      add("has_colour", colour);
      add("has_tag", colour);
      if (n.data.is_object())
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
      if (n.data.is_object() && n.data.value("agent_placed", false)) add("has_author", kAgentSpeaker);
      break;
    case NodeKind::kInstSeg:
      add("has_tag", "_inst_seg");
      add("has_tag", "VOXEL_OBJECT");
      add("has_tag", "_not_location");
      if (n.data.is_object())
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
    case NodeKind::kReward:
      add("has_tag", n.data.is_object() && n.data.value("value", "") == "NEGATIVE" ? "neg_reward" : "pos_reward");
      break;
    default: break;
  }
  return out;
}

// ---- transactions -------------------------------------------------------------------------

Memory::Batch::Batch(Memory& memory) : m_(memory), own_(memory.tx_depth_ == 0) {
  if (own_) m_.on_begin();
  ++m_.tx_depth_;
}

Memory::Batch::~Batch() {
  --m_.tx_depth_;
  if (own_ && !done_) {
    try {
      m_.on_rollback();
    } catch (...) {
    }
  }
}

void Memory::Batch::commit() {
  if (own_) m_.on_commit();
  done_ = true;
}

void Memory::transaction(const std::function<void()>& fn) {
  Batch b(*this);
  fn();
  b.commit();
}

// ---- lifecycle and events ----------------------------------------------------------------

void Memory::open(const std::string& agent_name) {
  NodeFilter f;
  f.kind = NodeKind::kSelf;
  self_ = first_or_zero(on_find(f));
  if (!self_) {
    SelfNode self;
    self.name = agent_name;
    self_ = add(self);
  }
}

void Memory::notify(const MemoryEvent& e) const {
  if (subscribers_.empty()) return;
  auto subs = subscribers_;  // a subscriber may unsubscribe while being called
  for (auto& [_, fn] : subs) fn(e);
}

int Memory::subscribe(MemorySubscriber subscriber) {
  int h = next_handle_++;
  subscribers_.emplace(h, std::move(subscriber));
  return h;
}

bool Memory::unsubscribe(int handle) { return subscribers_.erase(handle) > 0; }

void Memory::housekeeping(AgentContext& ctx) {
  now_ = ctx.now();
  on_housekeeping(ctx);
  if (policy_.forget_after > 0 && now_ - last_forget_ >= policy_.forget_after / 4) apply_forget_policy();
}

// ---- nodes --------------------------------------------------------------------------------

NodeId Memory::add_node(const Node& node) {
  Node n = node;
  n.id = 0;
  n.archive_of = 0;  // a new node is never an archive
  n.create_time = n.updated_time = n.attended_time = now_;
  auto implied = implied_triples(n);
  // A node with nothing implied is one write (chats, unnamed objects): no transaction needed.
  std::optional<Batch> b;
  if (!implied.empty() || n.position) b.emplace(*this);
  NodeId id = on_insert(n);
  for (const auto& [pred, obj] : implied) on_add_triple({0, TripleTerm::of(id), pred, TripleTerm::of(obj), 1.0});
  if (b) b->commit();
  if (has_subscribers()) notify({MemoryEventKind::kInsert, id, n.kind, now_, std::nullopt, 0});
  return id;
}

void Memory::update_node(const Node& node) {
  auto info = on_info(node.id);
  if (!info) throw NotFoundError("memory: no node " + std::to_string(node.id) + " to update");
  if (info->kind != node.kind)
    throw LogicError(std::string("memory: node ") + std::to_string(node.id) + " is a " + to_string(info->kind) +
                     ", not a " + to_string(node.kind));
  auto old = on_get(node.id);
  if (!old) throw NotFoundError("memory: no node " + std::to_string(node.id) + " to update");
  Node n = node;
  n.create_time = old->create_time;
  n.attended_time = old->attended_time;
  n.updated_time = now_;
  n.archive_of = old->archive_of;
  Batch b(*this);
  on_replace(n);
  if (!info->is_archive()) {
    if (old->name != n.name && !old->name.empty())
      on_remove_triples({TripleTerm::of(n.id), std::string("has_name"), TripleTerm::of(old->name)});
    for (const auto& [pred, obj] : implied_triples(n)) {
      TripleFilter exact{TripleTerm::of(n.id), pred, TripleTerm::of(obj)};
      if (on_triples(exact).empty()) on_add_triple({0, TripleTerm::of(n.id), pred, TripleTerm::of(obj), 1.0});
    }
  }
  b.commit();
  notify({MemoryEventKind::kUpdate, n.id, n.kind, now_, std::nullopt, 0});
}

std::optional<NodeKind> Memory::kind_of(NodeId id) const {
  auto i = on_info(id);
  if (!i) return std::nullopt;
  return i->kind;
}

bool Memory::remove_node(NodeId id) {
  auto info = on_info(id);
  if (!info) return false;
  if (id == self_) throw LogicError("memory: the self node cannot be removed");
  std::vector<NodeId> archives = info->is_archive() ? std::vector<NodeId>{} : archives_of(id);
  Batch b(*this);
  on_remove_triples({TripleTerm::of(id), std::nullopt, std::nullopt});
  on_remove_triples({std::nullopt, std::nullopt, TripleTerm::of(id)});
  for (NodeId a : archives) on_erase(a);
  on_erase(id);
  b.commit();
  notify({MemoryEventKind::kDelete, id, info->kind, now_, std::nullopt, 0});
  return true;
}

void Memory::set_position(NodeId id, const Eigen::Vector3d& p) {
  auto info = on_info(id);
  if (!info || info->is_archive()) throw NotFoundError("memory: no live node " + std::to_string(id) + " to move");
  on_move(id, p);
  if (has_subscribers()) notify({MemoryEventKind::kUpdate, id, info->kind, now_, std::nullopt, 0});
}

void Memory::set_positions(const std::vector<std::pair<NodeId, Eigen::Vector3d>>& moves) {
  Batch b(*this);
  for (const auto& [id, p] : moves) set_position(id, p);
  b.commit();
}

void Memory::attend(NodeId id) {
  auto info = on_info(id);
  if (!info) throw NotFoundError("memory: no node " + std::to_string(id) + " to attend");
  on_attend(id);
  if (has_subscribers()) notify({MemoryEventKind::kUpdate, id, info->kind, now_, std::nullopt, 0});
}

std::vector<NodeId> Memory::nodes_of_kind(NodeKind kind) const {
  NodeFilter f;
  f.kind = kind;
  return on_find(f);
}

// ---- archives -----------------------------------------------------------------------------

NodeId Memory::archive(NodeId id) {
  auto info = on_info(id);
  if (!info || info->is_archive()) throw NotFoundError("memory: no live node " + std::to_string(id) + " to archive");
  auto snap = on_get(id);
  if (!snap) throw NotFoundError("memory: no live node " + std::to_string(id) + " to archive");
  snap->archive_of = id;
  snap->updated_time = now_;
  Batch b(*this);
  NodeId aid = on_insert(*snap);
  on_store_archived_tags(aid, tags_of(id));
  if (policy_.max_archives_per_node > 0) {
    std::vector<NodeId> all = archives_of(id);
    auto limit = static_cast<std::size_t>(policy_.max_archives_per_node);
    for (std::size_t i = 0; i + limit < all.size(); ++i) on_erase(all[i]);
  }
  b.commit();
  notify({MemoryEventKind::kArchive, id, info->kind, now_, std::nullopt, aid});
  return aid;
}

std::vector<NodeId> Memory::archives_of(NodeId id) const {
  if (id == 0) return {};
  NodeFilter f;
  f.scope = NodeFilter::Scope::kArchives;
  f.archive_of = id;
  return on_find(f);
}

// ---- triples ------------------------------------------------------------------------------

std::int64_t Memory::add_triple(const Triple& t) {
  if (t.predicate.empty()) throw LogicError("memory: a triple needs a predicate");
  NodeKind skind = NodeKind::kReferenceObject;
  if (t.subject.is_node()) {
    auto m = on_info(t.subject.node);
    if (!m) throw NotFoundError("memory: triple subject " + std::to_string(t.subject.node) + " does not exist");
    if (m->is_archive())
      throw LogicError("memory: archives are read-only; cannot add a triple to " + std::to_string(t.subject.node));
    skind = m->kind;
  } else if (t.subject.text.empty()) {
    throw LogicError("memory: a triple needs a subject node or text");
  }
  if (t.object.is_node() && !on_info(t.object.node))
    throw NotFoundError("memory: triple object " + std::to_string(t.object.node) + " does not exist");
  if (!t.object.is_node() && t.object.text.empty()) throw LogicError("memory: a triple needs an object node or text");
  bool stray_text = (t.subject.is_node() && !t.subject.text.empty()) || (t.object.is_node() && !t.object.text.empty());
  if (!stray_text && !has_subscribers()) return on_add_triple(t);  // the tag hot path: no copy
  Triple stored = t;
  if (stored.subject.is_node()) stored.subject.text.clear();
  if (stored.object.is_node()) stored.object.text.clear();
  stored.id = on_add_triple(stored);
  if (has_subscribers()) notify({MemoryEventKind::kTag, t.subject.node, skind, now_, stored, 0});
  return stored.id;
}

std::size_t Memory::remove_triples(const TripleFilter& f) {
  if (!has_subscribers()) return on_remove_triples(f);
  std::vector<Triple> removed = on_triples(f);
  std::size_t n = on_remove_triples(f);
  for (const auto& t : removed) {
    auto m = t.subject.is_node() ? on_info(t.subject.node) : std::nullopt;
    notify({MemoryEventKind::kUntag, t.subject.node, m ? m->kind : NodeKind::kReferenceObject, now_, t, 0});
  }
  return n;
}

void Memory::tag(NodeId node, const std::string& tag) {
  add_triple({0, TripleTerm::of(node), "has_tag", TripleTerm::of(tag), 1.0});
}

bool Memory::untag(NodeId node, const std::string& tag) {
  return remove_triples({TripleTerm::of(node), std::string("has_tag"), TripleTerm::of(tag)}) > 0;
}

bool Memory::has_triple(NodeId node, const std::string& predicate, const std::string& text) const {
  if (text.empty()) return false;  // text objects are never empty
  return !on_triples({TripleTerm::of(node), predicate, TripleTerm::of(text)}).empty();
}

std::vector<std::string> Memory::tags_of(NodeId node) const {
  std::vector<std::string> out;
  for (const auto& t : on_triples({TripleTerm::of(node), std::string("has_tag"), std::nullopt}))
    if (!t.object.is_node()) out.push_back(t.object.text);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<NodeId> Memory::nodes_with_tag(const std::string& tag) const {
  std::vector<NodeId> out;
  if (tag.empty()) return out;
  for (const auto& t : on_triples({std::nullopt, std::string("has_tag"), TripleTerm::of(tag)}))
    if (t.subject.is_node()) out.push_back(t.subject.node);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

NodeId Memory::named_abstraction(const std::string& name) {
  NodeFilter f;
  f.kind = NodeKind::kNamedAbstraction;
  f.name = name;
  if (NodeId id = first_or_zero(on_find(f))) return id;
  NamedAbstractionNode n;
  n.name = name;
  return add(n);
}

// ---- chats --------------------------------------------------------------------------------

NodeId Memory::add_chat(const std::string& speaker, const std::string& text, double time) {
  // A chat implies no triples and has no position: one stamped insert, built in place (the
  // stored form of ChatNode: speaker in name, text and time in data).
  Node n;
  n.kind = NodeKind::kChat;
  n.name = speaker;
  n.data = nlohmann::json::object({{"text", text}, {"time", time}});
  n.create_time = n.updated_time = n.attended_time = now_;
  NodeId id = on_insert(n);
  if (has_subscribers()) notify({MemoryEventKind::kInsert, id, NodeKind::kChat, now_, std::nullopt, 0});
  return id;
}

std::vector<ChatNode> Memory::recent_chats(std::size_t n) const {
  std::vector<ChatNode> out;
  if (n == 0) return out;
  for (const auto& node : on_recent_chats(n, -std::numeric_limits<double>::infinity(), "")) out.push_back(ChatNode::from_node(node));
  std::reverse(out.begin(), out.end());
  return out;
}

std::optional<ChatNode> Memory::most_recent_incoming_chat(double after) const {
  auto chats = on_recent_chats(1, after, kAgentSpeaker);
  if (chats.empty()) return std::nullopt;
  return ChatNode::from_node(chats.front());
}

// ---- tasks --------------------------------------------------------------------------------

NodeId Memory::task_node(std::int64_t task_id) const {
  NodeFilter f;
  f.kind = NodeKind::kTask;
  f.eid = task_id;
  return first_or_zero(on_find(f));
}

NodeId Memory::upsert_task(const TaskNode& task) {
  Batch b(*this);
  NodeId id = task_node(task.task_id);
  Node n = task.to_node();
  bool finished = task.status == "finished" || task.status == "stopped" || task.status == "failed";
  if (id) {
    n.id = id;
    auto old = get_node(id);
    if (old && old->data.is_object() && old->data.contains("finished_time")) n.data["finished_time"] = old->data["finished_time"];
    if (finished && !n.data.contains("finished_time")) n.data["finished_time"] = now_;
    update_node(n);
  } else {
    if (finished) n.data["finished_time"] = now_;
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
  if (task.parent && on_info(task.parent)) {
    add_triple({0, TripleTerm::of(id), "_has_parent_task", TripleTerm::of(task.parent), 1.0});
    add_triple({0, TripleTerm::of(task.parent), "_has_child_task", TripleTerm::of(id), 1.0});
  }
  b.commit();
  return id;
}

// ---- players and attention ----------------------------------------------------------------

NodeId Memory::player_by_name(const std::string& name) const {
  NodeFilter f;
  f.kind = NodeKind::kPlayer;
  f.name = name;
  return first_or_zero(on_find(f));
}

NodeId Memory::player_by_eid(std::int64_t eid) const {
  NodeFilter f;
  f.kind = NodeKind::kPlayer;
  f.eid = eid;
  return first_or_zero(on_find(f));
}

NodeId Memory::attention_of(NodeId attender) const {
  NodeFilter f;
  f.kind = NodeKind::kAttention;
  f.eid = attender;  // the attention node's eid is its attender: one indexed lookup
  return first_or_zero(on_find(f));
}

NodeId Memory::set_attention(NodeId attender, const Eigen::Vector3d& target, const std::string& how) {
  if (!on_info(attender)) throw NotFoundError("memory: no attender node " + std::to_string(attender));
  AttentionNode a;
  a.attender = attender;
  a.target = target;
  a.how = how;
  Node n = a.to_node();
  n.eid = attender;
  NodeId id = attention_of(attender);
  if (id) {
    n.id = id;
    update_node(n);
    return id;
  }
  return add_node(n);
}

// ---- spatial ------------------------------------------------------------------------------

std::vector<NodeId> Memory::within_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                       const std::vector<NodeKind>& kinds) const {
  std::vector<NodeId> out;
  for (const auto& [id, p] : on_in_box(lo, hi)) {
    if (kinds.empty()) {
      out.push_back(id);
      continue;
    }
    auto m = on_info(id);
    if (m && kind_ok(m->kind, kinds)) out.push_back(id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<NodeId> Memory::within_radius(const Eigen::Vector3d& p, double radius, const std::vector<NodeKind>& kinds) const {
  Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
  std::vector<std::pair<double, NodeId>> hits;
  for (const auto& [id, q] : on_in_box(p - r, p + r)) {
    double d = (q - p).norm();
    if (d > radius) continue;
    if (!kinds.empty()) {
      auto m = on_info(id);
      if (!m || !kind_ok(m->kind, kinds)) continue;
    }
    hits.emplace_back(d, id);
  }
  std::sort(hits.begin(), hits.end());
  std::vector<NodeId> out;
  out.reserve(hits.size());
  for (const auto& h : hits) out.push_back(h.second);
  return out;
}

std::vector<NodeId> Memory::on_nearest(const Eigen::Vector3d& p, std::size_t k, const std::vector<NodeKind>& kinds) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, NodeId>> hits;
  for (const auto& [id, q] : on_in_box(Eigen::Vector3d::Constant(-kInf), Eigen::Vector3d::Constant(kInf))) {
    if (!kinds.empty()) {
      auto m = on_info(id);
      if (!m || !kind_ok(m->kind, kinds)) continue;
    }
    hits.emplace_back((q - p).norm(), id);
  }
  std::size_t keep = std::min(k, hits.size());
  std::partial_sort(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(keep), hits.end());
  std::vector<NodeId> out;
  for (std::size_t i = 0; i < keep; ++i) out.push_back(hits[i].second);
  return out;
}

// ---- acceleration defaults ----------------------------------------------------------------

void Memory::on_move(NodeId id, const Eigen::Vector3d& p) {
  auto n = on_get(id);
  if (!n) throw NotFoundError("memory: no live node " + std::to_string(id) + " to move");
  n->position = p;
  n->updated_time = now_;
  on_replace(*n);
}

void Memory::on_attend(NodeId id) {
  auto n = on_get(id);
  if (!n) throw NotFoundError("memory: no node " + std::to_string(id) + " to attend");
  n->attended_time = now_;
  on_replace(*n);
}

std::vector<Node> Memory::on_recent_chats(std::size_t n, double after, const std::string& skip_speaker) const {
  NodeFilter f;
  f.kind = NodeKind::kChat;
  std::vector<Node> chats;
  for (NodeId id : on_find(f)) {
    auto c = on_get(id);
    if (!c) continue;
    double t = c->data.is_object() ? c->data.value("time", 0.0) : 0.0;
    if (t < after || (!skip_speaker.empty() && c->name == skip_speaker)) continue;
    chats.push_back(std::move(*c));
  }
  auto time_of = [](const Node& c) { return c.data.is_object() ? c.data.value("time", 0.0) : 0.0; };
  std::sort(chats.begin(), chats.end(), [&](const Node& a, const Node& b) {
    double ta = time_of(a), tb = time_of(b);
    return ta != tb ? ta > tb : a.id > b.id;
  });
  if (n > 0 && chats.size() > n) chats.resize(n);
  return chats;
}

std::vector<NodeId> Memory::on_stale(double cutoff) const {
  std::vector<NodeId> out;
  for (NodeId id : on_find(NodeFilter{})) {
    auto m = on_info(id);
    if (!m || !is_reference_object(m->kind) || m->kind == NodeKind::kPlayer || m->kind == NodeKind::kSelf) continue;
    auto n = on_get(id);
    if (n && n->updated_time < cutoff && n->attended_time < cutoff) out.push_back(id);
  }
  return out;
}

std::size_t Memory::apply_forget_policy() {
  std::size_t dropped = 0;
  last_forget_ = now_;
  if (policy_.forget_after > 0) {
    std::vector<NodeId> victims = on_stale(now_ - policy_.forget_after);
    Batch b(*this);
    for (NodeId id : victims) {
      auto m = on_info(id);
      if (!m || id == self_) continue;
      if (!policy_.kinds.empty() && !kind_ok(m->kind, policy_.kinds)) continue;
      if (has_tag(id, "_keep")) continue;
      dropped += 1 + archives_of(id).size();
      remove_node(id);
    }
    b.commit();
  }
  if (policy_.max_archives_per_node > 0) {
    NodeFilter f;
    f.scope = NodeFilter::Scope::kArchives;
    std::map<NodeId, std::vector<NodeId>> by_live;
    for (NodeId a : on_find(f))
      if (auto m = on_info(a)) by_live[m->archive_of].push_back(a);
    auto limit = static_cast<std::size_t>(policy_.max_archives_per_node);
    Batch b(*this);
    for (auto& [live, all] : by_live) {
      for (std::size_t i = 0; i + limit < all.size(); ++i) {
        on_erase(all[i]);
        ++dropped;
      }
    }
    b.commit();
  }
  return dropped;
}

void register_components(ComponentRegistry& registry) {
  auto& memories = registry.of<Memory>("memory");
  memories.add<SqliteMemory>("memory/sqlite",
                         "agent memory over SQLite: nodes, triples, archives, FILTERS queries, R*Tree spatial index",
                         {"memory"});
  memories.add<InMemoryMemory>("memory/in_memory",
                           "agent memory in standard containers (no SQLite): the generic FILTERS engine over the "
                           "storage hooks, transactions rolled back from an undo log",
                           {"memory"});
}

}  // namespace droidlet::memory
