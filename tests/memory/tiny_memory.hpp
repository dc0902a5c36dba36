// The smallest complete Memory backend: the thirteen storage hooks over two standard
// containers, with linear scans. Every driver, the generic FILTERS engine and the default
// acceleration hooks run on top of it. (docs/writing_a_memory_backend.md shows this file.)
#pragma once
#include <droidlet/memory/memory.hpp>

#include <algorithm>
#include <map>

class TinyMemory : public droidlet::memory::Memory {
 public:
  using Node = droidlet::memory::Node;
  using NodeId = droidlet::memory::NodeId;
  using Triple = droidlet::memory::Triple;
  using TripleFilter = droidlet::memory::TripleFilter;

  explicit TinyMemory(const std::string& agent_name = "agent") { open(agent_name); }

 protected:
  NodeId on_insert(const Node& node) override {
    Node n = node;
    n.id = next_id_++;
    nodes_[n.id] = n;
    return n.id;
  }
  void on_replace(const Node& node) override { nodes_.at(node.id) = node; }
  std::optional<Node> on_get(NodeId id) const override {
    auto it = nodes_.find(id);
    return it == nodes_.end() ? std::nullopt : std::optional<Node>(it->second);
  }
  std::optional<droidlet::memory::NodeInfo> on_info(NodeId id) const override {
    auto it = nodes_.find(id);
    if (it == nodes_.end()) return std::nullopt;
    return droidlet::memory::NodeInfo{it->second.kind, it->second.archive_of};
  }
  void on_erase(NodeId id) override {
    nodes_.erase(id);
    archived_tags_.erase(id);
  }
  std::vector<NodeId> on_find(const droidlet::memory::NodeFilter& f) const override {
    bool live = f.scope == droidlet::memory::NodeFilter::Scope::kLive;
    std::vector<NodeId> out;
    for (const auto& [id, n] : nodes_) {
      if (live ? n.archive_of != 0 : (n.archive_of == 0 || (f.archive_of && n.archive_of != f.archive_of))) continue;
      if ((f.kind && n.kind != *f.kind) || (f.name && n.name != *f.name) || (f.eid && n.eid != *f.eid)) continue;
      out.push_back(id);
    }
    return out;
  }
  std::size_t on_count() const override {
    return std::count_if(nodes_.begin(), nodes_.end(), [](const auto& e) { return e.second.archive_of == 0; });
  }
  std::int64_t on_add_triple(const Triple& t) override {
    for (auto& [id, old] : triples_)
      if (old.subject == t.subject && old.predicate == t.predicate && old.object == t.object) {
        old.confidence = t.confidence;
        return id;
      }
    Triple stored = t;
    stored.id = next_triple_++;
    triples_[stored.id] = stored;
    return stored.id;
  }
  std::vector<Triple> on_triples(const TripleFilter& f) const override {
    std::vector<Triple> out;
    for (const auto& [id, t] : triples_)
      if (matches(f, t)) out.push_back(t);
    return out;
  }
  std::size_t on_remove_triples(const TripleFilter& f) override {
    return std::erase_if(triples_, [&](const auto& e) { return matches(f, e.second); });
  }
  void on_store_archived_tags(NodeId archive, const std::vector<std::string>& tags) override {
    archived_tags_[archive] = tags;  // tags_of() hands them over sorted
  }
  std::vector<std::string> on_archived_tags(NodeId archive) const override {
    auto it = archived_tags_.find(archive);
    return it == archived_tags_.end() ? std::vector<std::string>{} : it->second;
  }
  std::vector<std::pair<NodeId, Eigen::Vector3d>> on_in_box(const Eigen::Vector3d& lo,
                                                            const Eigen::Vector3d& hi) const override {
    std::vector<std::pair<NodeId, Eigen::Vector3d>> out;
    for (const auto& [id, n] : nodes_)
      if (n.archive_of == 0 && n.position && (n.position->array() >= lo.array()).all() &&
          (n.position->array() <= hi.array()).all())
        out.emplace_back(id, *n.position);
    return out;
  }

 private:
  static bool matches(const TripleFilter& f, const Triple& t) {
    return (!f.subject || *f.subject == t.subject) && (!f.predicate || *f.predicate == t.predicate) &&
           (!f.object || *f.object == t.object);
  }
  std::map<NodeId, Node> nodes_;
  std::map<std::int64_t, Triple> triples_;
  std::map<NodeId, std::vector<std::string>> archived_tags_;
  NodeId next_id_ = 1;
  std::int64_t next_triple_ = 1;
};
