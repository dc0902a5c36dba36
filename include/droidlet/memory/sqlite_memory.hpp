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
/// object, and an R*Tree on positions.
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

  void set_time(double now) override;
  double time() const override;
  NodeId add_node(const Node& node) override;
  void update_node(const Node& node) override;
  std::optional<Node> get_node(NodeId id) const override;
  std::optional<NodeKind> kind_of(NodeId id) const override;
  bool remove_node(NodeId id) override;
  void set_position(NodeId id, const Eigen::Vector3d& position) override;
  void set_positions(const std::vector<std::pair<NodeId, Eigen::Vector3d>>& moves) override;
  void attend(NodeId id) override;
  std::vector<NodeId> nodes_of_kind(NodeKind kind) const override;
  std::size_t node_count() const override;
  NodeId self_id() const override;
  void transaction(const std::function<void()>& fn) override;
  NodeId archive(NodeId id) override;
  std::vector<NodeId> archives_of(NodeId id) const override;
  std::vector<std::string> archived_tags(NodeId archive) const override;
  std::int64_t add_triple(const Triple& triple) override;
  std::vector<Triple> get_triples(const TripleFilter& filter) const override;
  std::size_t remove_triples(const TripleFilter& filter) override;
  void tag(NodeId node, const std::string& tag) override;
  bool untag(NodeId node, const std::string& tag) override;
  bool has_triple(NodeId node, const std::string& predicate, const std::string& text) const override;
  std::vector<std::string> tags_of(NodeId node) const override;
  std::vector<NodeId> nodes_with_tag(const std::string& tag) const override;
  NodeId named_abstraction(const std::string& name) override;
  NodeId add_chat(const std::string& speaker, const std::string& text, double time) override;
  std::vector<ChatNode> recent_chats(std::size_t n) const override;
  std::optional<ChatNode> most_recent_incoming_chat(double after = -1e300) const override;
  NodeId upsert_task(const TaskNode& task) override;
  NodeId task_node(std::int64_t task_id) const override;
  NodeId player_by_name(const std::string& name) const override;
  NodeId player_by_eid(std::int64_t eid) const override;
  NodeId set_attention(NodeId attender, const Eigen::Vector3d& target, const std::string& how = "look") override;
  NodeId attention_of(NodeId attender) const override;
  std::vector<NodeId> nearest(const Eigen::Vector3d& p, std::size_t k,
                              const std::vector<NodeKind>& kinds = {}) const override;
  std::vector<NodeId> within_radius(const Eigen::Vector3d& p, double radius,
                                    const std::vector<NodeKind>& kinds = {}) const override;
  std::vector<NodeId> within_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 const std::vector<NodeKind>& kinds = {}) const override;
  QueryResult execute(const Query& query, const QueryContext& ctx) const override;
  int subscribe(MemorySubscriber subscriber) override;
  bool unsubscribe(int handle) override;
  void set_forget_policy(const ForgetPolicy& policy) override;
  std::size_t apply_forget_policy() override;

  /// The database path this memory was opened with.
  const std::string& path() const noexcept;

 /// Opaque state (defined in src/memory; public only so the engine's helpers can name it).
  struct Impl;

 protected:
  void on_housekeeping(AgentContext& ctx) override;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::memory
