#pragma once
/// @file SqliteMemory: the Memory implementation over SQLite (in-memory by default; a file path
/// persists with WAL, and reopening restores every node, triple and archive).

#include <memory>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/query.hpp"

namespace droidlet::memory {

/// Memory over SQLite with prepared statements, triples indexed on subject, predicate and
/// object, and an R*Tree on positions. Implements the storage hooks plus the acceleration
/// hooks its indexes make faster (queries, nearest, moves, recent chats).
class SqliteMemory : public Memory {
 public:
  /// Component configuration.
  struct Config {
    std::string path = ":memory:";  ///< database file, or ":memory:"
    std::string agent_name = "agent";  ///< name of the self node
    double forget_after = 0;        ///< ForgetPolicy::forget_after
    int max_archives_per_node = 0;  ///< ForgetPolicy::max_archives_per_node
    /// Reads `path`, `agent_name`, `forget_after`, `max_archives_per_node`.
    void load(ConfigReader& r);
  };

  /// An in-memory database.
  SqliteMemory();
  /// Opens (or creates) the database at `config.path`.
  explicit SqliteMemory(Config config);
  /// Component constructor (registry).
  SqliteMemory(const ComponentArgs& args, Config config);
  ~SqliteMemory() override;

  /// The database path this memory was opened with.
  const std::string& path() const noexcept;

 /// Opaque state (defined in src/memory; public only so the engine's helpers can name it).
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
  /// Compiles FILTERS to parameterised SQL; nearest-with-tag runs on the R*Tree.
  QueryResult on_execute(const Query& query, const QueryContext& ctx) const override;
  /// Expanding R*Tree boxes, exact after at most one extra box.
  std::vector<NodeId> on_nearest(const Eigen::Vector3d& p, std::size_t k, const std::vector<NodeKind>& kinds) const override;
  /// One UPDATE of the position columns and the R*Tree row.
  void on_move(NodeId id, const Eigen::Vector3d& p) override;
  /// One UPDATE of attended_time.
  void on_attend(NodeId id) override;
  /// The chat-time index, newest first.
  std::vector<Node> on_recent_chats(std::size_t n, double after, const std::string& skip_speaker) const override;
  /// One SELECT over the time columns.
  std::vector<NodeId> on_stale(double cutoff) const override;
  /// BEGIN.
  void on_begin() override;
  /// COMMIT.
  void on_commit() override;
  /// ROLLBACK, then the in-process index is reloaded from the tables.
  void on_rollback() override;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::memory
