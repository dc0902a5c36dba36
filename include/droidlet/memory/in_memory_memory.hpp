#pragma once
/// @file InMemoryMemory: a Memory backend in standard containers (no SQLite). It implements only
/// the storage hooks, so every driver, the generic FILTERS engine and the default acceleration
/// hooks run on it: the reference a new backend is compared with, and a memory for tests that
/// should not depend on SQLite.

#include <memory>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/memory/memory.hpp"

namespace droidlet::memory {

/// Memory in process: nodes in an ordered map, triples with indexes on subject, object and
/// (predicate, object text), and an undo log so a failed transaction leaves nothing behind.
class InMemoryMemory : public Memory {
 public:
  /// Component configuration.
  struct Config {
    std::string agent_name = "agent";  ///< name of the self node
    double forget_after = 0;           ///< ForgetPolicy::forget_after
    int max_archives_per_node = 0;     ///< ForgetPolicy::max_archives_per_node
    /// Reads `agent_name`, `forget_after`, `max_archives_per_node`.
    void load(ConfigReader& r);
  };

  /// An empty memory (apart from its self node).
  InMemoryMemory();
  /// An empty memory with `config`.
  explicit InMemoryMemory(Config config);
  /// Component constructor (registry).
  InMemoryMemory(const ComponentArgs& args, Config config);
  ~InMemoryMemory() override;

  /// Opaque state (defined in src/memory).
  struct Impl;

 protected:
  NodeId on_insert(const Node& node) override;
  void on_replace(const Node& node) override;
  std::optional<Node> on_get(NodeId id) const override;
  std::optional<NodeInfo> on_info(NodeId id) const override;
  void on_erase(NodeId id) override;
  std::vector<NodeId> on_find(const NodeFilter& filter) const override;
  std::size_t on_count() const override;
  std::int64_t on_add_triple(const Triple& triple) override;
  std::vector<Triple> on_triples(const TripleFilter& filter) const override;
  std::size_t on_remove_triples(const TripleFilter& filter) override;
  void on_store_archived_tags(NodeId archive, const std::vector<std::string>& tags) override;
  std::vector<std::string> on_archived_tags(NodeId archive) const override;
  std::vector<std::pair<NodeId, Eigen::Vector3d>> on_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const override;
  /// Starts an undo log.
  void on_begin() override;
  /// Drops the undo log.
  void on_commit() override;
  /// Replays the undo log backwards.
  void on_rollback() override;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::memory
