// InMemoryMemory: the storage hooks over standard containers. Every write goes through a few
// store/drop helpers that keep the indexes consistent and, inside a transaction, log their
// inverse, so on_rollback can replay the log backwards.
#include "droidlet/memory/in_memory_memory.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include "droidlet/core/error.hpp"

namespace droidlet::memory {

namespace {

// The identity of a triple: a second add with the same key replaces the confidence.
using TripleKey = std::tuple<NodeId, std::string, std::string, NodeId, std::string>;

TripleKey key_of(const Triple& t) {
  return {t.subject.node, t.subject.is_node() ? std::string() : t.subject.text, t.predicate, t.object.node,
          t.object.is_node() ? std::string() : t.object.text};
}

bool term_matches(const std::optional<TripleTerm>& want, const TripleTerm& have) {
  if (!want) return true;
  if (want->is_node()) return have.node == want->node;
  return !have.is_node() && have.text == want->text;
}

bool triple_matches(const TripleFilter& f, const Triple& t) {
  return term_matches(f.subject, t.subject) && (!f.predicate || *f.predicate == t.predicate) && term_matches(f.object, t.object);
}

}  // namespace

struct InMemoryMemory::Impl {
  Config config;
  std::map<NodeId, Node> nodes;  // live nodes and archives, by id
  NodeId next_id = 1;
  std::size_t live = 0;
  std::map<NodeKind, std::set<NodeId>> live_by_kind;
  std::map<NodeId, std::set<NodeId>> archives;  // live node -> its archives
  std::map<NodeId, Eigen::Vector3d> positions;  // live nodes with a position
  std::map<NodeId, std::vector<std::string>> archived_tags;

  std::map<std::int64_t, Triple> triples;
  std::int64_t next_triple = 1;
  std::map<TripleKey, std::int64_t> by_key;
  std::unordered_map<NodeId, std::set<std::int64_t>> by_subject;
  std::unordered_map<NodeId, std::set<std::int64_t>> by_object;
  std::map<std::string, std::set<std::int64_t>> by_subject_text;
  std::map<std::pair<std::string, std::string>, std::set<std::int64_t>> by_pred_text;

  bool logging = false;
  std::vector<std::function<void()>> undo;

  explicit Impl(Config c) : config(std::move(c)) {}

  void log(std::function<void()> inverse) {
    if (logging) undo.push_back(std::move(inverse));
  }

  void store_node(const Node& n) {
    nodes[n.id] = n;
    if (n.archive_of) {
      archives[n.archive_of].insert(n.id);
      return;
    }
    ++live;
    live_by_kind[n.kind].insert(n.id);
    if (n.position) positions[n.id] = *n.position;
  }

  void drop_node(NodeId id) {
    auto it = nodes.find(id);
    if (it == nodes.end()) return;
    const Node& n = it->second;
    if (n.archive_of) {
      auto a = archives.find(n.archive_of);
      if (a != archives.end()) {
        a->second.erase(id);
        if (a->second.empty()) archives.erase(a);
      }
    } else {
      --live;
      live_by_kind[n.kind].erase(id);
      positions.erase(id);
    }
    nodes.erase(it);
  }

  void store_triple(const Triple& t) {
    triples[t.id] = t;
    by_key[key_of(t)] = t.id;
    if (t.subject.is_node()) by_subject[t.subject.node].insert(t.id);
    else by_subject_text[t.subject.text].insert(t.id);
    if (t.object.is_node()) by_object[t.object.node].insert(t.id);
    else by_pred_text[{t.predicate, t.object.text}].insert(t.id);
  }

  template <class Map, class Key>
  static void erase_from(Map& index, const Key& key, std::int64_t id) {
    auto it = index.find(key);
    if (it == index.end()) return;
    it->second.erase(id);
    if (it->second.empty()) index.erase(it);
  }

  void drop_triple(std::int64_t id) {
    auto it = triples.find(id);
    if (it == triples.end()) return;
    const Triple& t = it->second;
    by_key.erase(key_of(t));
    if (t.subject.is_node()) erase_from(by_subject, t.subject.node, id);
    else erase_from(by_subject_text, t.subject.text, id);
    if (t.object.is_node()) erase_from(by_object, t.object.node, id);
    else erase_from(by_pred_text, std::make_pair(t.predicate, t.object.text), id);
    triples.erase(it);
  }

  // Triple ids that may match `f` (the narrowest index the filter allows), in id order.
  std::vector<std::int64_t> candidates(const TripleFilter& f) const {
    auto from = [](const auto& index, const auto& key) {
      auto it = index.find(key);
      return it == index.end() ? std::vector<std::int64_t>{} : std::vector<std::int64_t>(it->second.begin(), it->second.end());
    };
    if (f.subject && f.subject->is_node()) return from(by_subject, f.subject->node);
    if (f.object && f.object->is_node()) return from(by_object, f.object->node);
    if (f.predicate && f.object) return from(by_pred_text, std::make_pair(*f.predicate, f.object->text));
    if (f.subject) return from(by_subject_text, f.subject->text);
    std::vector<std::int64_t> all;
    all.reserve(triples.size());
    for (const auto& [id, _] : triples) all.push_back(id);
    return all;
  }
};

void InMemoryMemory::Config::load(ConfigReader& r) {
  r.get("agent_name", agent_name).get("forget_after", forget_after).get("max_archives_per_node", max_archives_per_node);
}

InMemoryMemory::InMemoryMemory(Config config) : impl_(std::make_unique<Impl>(std::move(config))) {
  ForgetPolicy policy;
  policy.forget_after = impl_->config.forget_after;
  policy.max_archives_per_node = impl_->config.max_archives_per_node;
  set_forget_policy(policy);
  open(impl_->config.agent_name);
}

InMemoryMemory::InMemoryMemory() : InMemoryMemory(Config{}) {}

InMemoryMemory::InMemoryMemory(const ComponentArgs& args, Config config) : InMemoryMemory(std::move(config)) {}

InMemoryMemory::~InMemoryMemory() = default;

// ---- transactions -------------------------------------------------------------------------

void InMemoryMemory::on_begin() {
  impl_->undo.clear();
  impl_->logging = true;
}

void InMemoryMemory::on_commit() {
  impl_->logging = false;
  impl_->undo.clear();
}

void InMemoryMemory::on_rollback() {
  auto& I = *impl_;
  I.logging = false;
  for (auto it = I.undo.rbegin(); it != I.undo.rend(); ++it) (*it)();
  I.undo.clear();
}

// ---- nodes --------------------------------------------------------------------------------

NodeId InMemoryMemory::on_insert(const Node& node) {
  auto& I = *impl_;
  Node n = node;
  n.id = I.next_id++;
  I.store_node(n);
  NodeId id = n.id;
  I.log([&I, id] { I.drop_node(id); });
  return id;
}

void InMemoryMemory::on_replace(const Node& node) {
  auto& I = *impl_;
  auto it = I.nodes.find(node.id);
  if (it == I.nodes.end()) throw NotFoundError("memory: no node " + std::to_string(node.id) + " to update");
  if (I.logging) I.log([&I, old = it->second] {
    I.drop_node(old.id);
    I.store_node(old);
  });
  I.drop_node(node.id);
  I.store_node(node);
}

std::optional<Node> InMemoryMemory::on_get(NodeId id) const {
  auto it = impl_->nodes.find(id);
  if (it == impl_->nodes.end()) return std::nullopt;
  return it->second;
}

std::optional<NodeInfo> InMemoryMemory::on_info(NodeId id) const {
  auto it = impl_->nodes.find(id);
  if (it == impl_->nodes.end()) return std::nullopt;
  return NodeInfo{it->second.kind, it->second.archive_of};
}

void InMemoryMemory::on_erase(NodeId id) {
  auto& I = *impl_;
  auto it = I.nodes.find(id);
  if (it == I.nodes.end()) return;
  auto tags = I.archived_tags.find(id);
  if (I.logging) {
    std::vector<std::string> kept = tags == I.archived_tags.end() ? std::vector<std::string>{} : tags->second;
    bool had_tags = tags != I.archived_tags.end();
    I.log([&I, old = it->second, kept, had_tags] {
      I.store_node(old);
      if (had_tags) I.archived_tags[old.id] = kept;
    });
  }
  if (tags != I.archived_tags.end()) I.archived_tags.erase(tags);
  I.drop_node(id);
}

std::vector<NodeId> InMemoryMemory::on_find(const NodeFilter& f) const {
  const auto& I = *impl_;
  std::vector<NodeId> out;
  auto keep = [&](NodeId id) {
    if (!f.name && !f.eid && (!f.kind || f.scope == NodeFilter::Scope::kLive)) return true;
    const Node& n = I.nodes.at(id);
    return (!f.kind || n.kind == *f.kind) && (!f.name || n.name == *f.name) && (!f.eid || n.eid == *f.eid);
  };
  if (f.scope == NodeFilter::Scope::kLive) {
    if (f.kind) {
      auto it = I.live_by_kind.find(*f.kind);
      if (it != I.live_by_kind.end())
        for (NodeId id : it->second)
          if (keep(id)) out.push_back(id);
      return out;
    }
    for (const auto& [id, n] : I.nodes)
      if (!n.archive_of && keep(id)) out.push_back(id);
    return out;
  }
  if (f.archive_of) {
    auto it = I.archives.find(f.archive_of);
    if (it != I.archives.end())
      for (NodeId id : it->second)
        if (keep(id)) out.push_back(id);
    return out;
  }
  for (const auto& [id, n] : I.nodes)
    if (n.archive_of && keep(id)) out.push_back(id);
  return out;
}

std::size_t InMemoryMemory::on_count() const { return impl_->live; }

// ---- archives -----------------------------------------------------------------------------

void InMemoryMemory::on_store_archived_tags(NodeId archive, const std::vector<std::string>& tags) {
  auto& I = *impl_;
  std::vector<std::string> sorted = tags;
  std::sort(sorted.begin(), sorted.end());
  I.archived_tags[archive] = std::move(sorted);
  I.log([&I, archive] { I.archived_tags.erase(archive); });
}

std::vector<std::string> InMemoryMemory::on_archived_tags(NodeId archive) const {
  auto it = impl_->archived_tags.find(archive);
  return it == impl_->archived_tags.end() ? std::vector<std::string>{} : it->second;
}

// ---- triples ------------------------------------------------------------------------------

std::int64_t InMemoryMemory::on_add_triple(const Triple& triple) {
  auto& I = *impl_;
  auto found = I.by_key.find(key_of(triple));
  if (found != I.by_key.end()) {
    Triple& t = I.triples.at(found->second);
    I.log([&I, id = t.id, old = t.confidence] { I.triples.at(id).confidence = old; });
    t.confidence = triple.confidence;
    return t.id;
  }
  Triple t = triple;
  t.id = I.next_triple++;
  I.store_triple(t);
  I.log([&I, id = t.id] { I.drop_triple(id); });
  return t.id;
}

std::vector<Triple> InMemoryMemory::on_triples(const TripleFilter& f) const {
  std::vector<Triple> out;
  for (std::int64_t id : impl_->candidates(f)) {
    const Triple& t = impl_->triples.at(id);
    if (triple_matches(f, t)) out.push_back(t);
  }
  return out;
}

std::size_t InMemoryMemory::on_remove_triples(const TripleFilter& f) {
  auto& I = *impl_;
  std::size_t n = 0;
  for (std::int64_t id : I.candidates(f)) {
    const Triple& t = I.triples.at(id);
    if (!triple_matches(f, t)) continue;
    I.log([&I, old = t] { I.store_triple(old); });
    I.drop_triple(id);
    ++n;
  }
  return n;
}

// ---- spatial ------------------------------------------------------------------------------

std::vector<std::pair<NodeId, Eigen::Vector3d>> InMemoryMemory::on_in_box(const Eigen::Vector3d& lo,
                                                                           const Eigen::Vector3d& hi) const {
  std::vector<std::pair<NodeId, Eigen::Vector3d>> out;
  for (const auto& [id, p] : impl_->positions)
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) out.emplace_back(id, p);
  return out;
}

}  // namespace droidlet::memory
