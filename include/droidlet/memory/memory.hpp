#pragma once
/// @file Memory: the agent's model of the world, the only channel between perception and the
/// controller. This header is the interface (drivers over storage hooks); SqliteMemory and
/// InMemoryMemory implement it.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/types.hpp"
#include "droidlet/memory/nodes.hpp"

namespace droidlet {
class AgentContext;
class ComponentRegistry;
}

namespace droidlet::memory {

struct Query;
struct QueryContext;
struct QueryResult;

/// One side (subject or object) of a triple: a node or a text.
struct TripleTerm {
  NodeId node = 0;   ///< the node, when non-zero
  std::string text;  ///< the text, when node is 0
  /// A node term.
  static TripleTerm of(NodeId id) { return {id, {}}; }
  /// A text term.
  static TripleTerm of(std::string text) { return {0, std::move(text)}; }
  /// True when this is a node term.
  bool is_node() const noexcept { return node != 0; }
  /// Same node or same text.
  bool operator==(const TripleTerm&) const = default;
};

/// A stored (subject, predicate, object) fact.
struct Triple {
  std::int64_t id = 0;   ///< row id (0 before insertion)
  TripleTerm subject;    ///< what the fact is about
  std::string predicate; ///< "has_tag", "has_name", "has_colour", ...
  TripleTerm object;     ///< the value
  double confidence = 1.0;  ///< 0..1
};

/// A get_triples / remove_triples filter; unset fields match anything.
struct TripleFilter {
  std::optional<TripleTerm> subject;   ///< subject must be this
  std::optional<std::string> predicate;  ///< predicate must be this
  std::optional<TripleTerm> object;    ///< object must be this
};

/// What changed, for subscribers (dashboard, recorder).
enum class MemoryEventKind {
  kInsert,    ///< a node was added
  kUpdate,    ///< a node's fields changed (position, status, ...)
  kDelete,    ///< a node was removed (forgotten)
  kTag,       ///< a triple was added
  kUntag,     ///< a triple was removed
  kArchive,   ///< a snapshot of a node was taken
};

/// Text name of an event kind ("insert", "update", ...).
const char* to_string(MemoryEventKind kind) noexcept;

/// One change. For tag events `node` is the subject node (0 for a text subject) and `triple`
/// the triple; for archive events `archive` is the new snapshot.
struct MemoryEvent {
  MemoryEventKind kind = MemoryEventKind::kInsert;  ///< what happened
  NodeId node = 0;       ///< node concerned
  NodeKind node_kind = NodeKind::kReferenceObject;  ///< its kind (tag events: subject's kind)
  double time = 0;       ///< agent time
  std::optional<Triple> triple;  ///< for tag / untag
  NodeId archive = 0;    ///< for archive
};

/// Called synchronously on the agent thread after each change.
using MemorySubscriber = std::function<void(const MemoryEvent&)>;

/// Cleanup rules applied by housekeeping().
struct ForgetPolicy {
  /// Reference objects (not self, players or those tagged `_keep`) not attended or updated for
  /// this many seconds are forgotten; <= 0 disables.
  double forget_after = 0;
  /// Kinds the time-based rule applies to (empty: every reference-object kind but self/player).
  std::vector<NodeKind> kinds;
  /// At most this many archives per node (oldest dropped first); <= 0 means unbounded.
  int max_archives_per_node = 0;
};

/// Which nodes Memory::on_find returns. Unset fields match anything.
struct NodeFilter {
  /// Live nodes, or archives (snapshots).
  enum class Scope { kLive, kArchives };
  Scope scope = Scope::kLive;          ///< live nodes (default) or archives
  NodeId archive_of = 0;               ///< with kArchives: only the archives of this node (0: all)
  std::optional<NodeKind> kind;        ///< node kind must be this
  std::optional<std::string> name;     ///< Node::name must be this
  std::optional<std::int64_t> eid;     ///< Node::eid must be this
};

/// What a backend knows about a node without reading it: kind tests and archive checks are on
/// every hot path, so backends answer them from an in-process index.
struct NodeInfo {
  NodeKind kind = NodeKind::kReferenceObject;  ///< its kind
  NodeId archive_of = 0;  ///< the live node when this is an archive, else 0
  /// True for a snapshot.
  bool is_archive() const noexcept { return archive_of != 0; }
};

/// The agent's memory. Reads are const; writes happen on the agent thread only. Nodes have
/// unique ids; deleting a node removes its triples and archives.
///
/// The public functions are non-virtual drivers: they stamp times, write the triples a kind
/// implies, keep one node per task / attender / abstraction, cascade deletes, validate and
/// publish events, all once for every backend. A backend implements the protected storage
/// hooks (`on_*`, pure) and may override the acceleration hooks (virtual with defaults over the
/// storage hooks) where its store has a faster path. docs/writing_a_memory_backend.md.
class Memory {
 public:
  virtual ~Memory() = default;
  Memory() = default;
  Memory(const Memory&) = delete;
  Memory& operator=(const Memory&) = delete;

  /// Housekeeping once per agent step: takes the agent time, runs on_housekeeping and applies
  /// the time-based forget rule a few times per forget period (the idle step stays O(1)).
  void housekeeping(AgentContext& ctx);

  // ---- time ------------------------------------------------------------------------------
  /// Sets the agent time used to stamp create/updated/attended times.
  void set_time(double now) noexcept { now_ = now; }
  /// The agent time last set.
  double time() const noexcept { return now_; }

  // ---- nodes -----------------------------------------------------------------------------
  /// Inserts `node` (its id is ignored) stamped with the current time; writes the triples the
  /// kind implies (has_name for named kinds, label/colour/property tags of detected objects).
  NodeId add_node(const Node& node);
  /// Replaces every field of node `node.id` (keeps create_time); NotFoundError when absent.
  void update_node(const Node& node);
  /// The node, or nullopt when there is none with that id.
  std::optional<Node> get_node(NodeId id) const { return on_get(id); }
  /// The kind of node `id`, or nullopt.
  std::optional<NodeKind> kind_of(NodeId id) const;
  /// Kind and archive link of node `id` (live or archive), or nullopt.
  std::optional<NodeInfo> info(NodeId id) const { return on_info(id); }
  /// True when a node (live or archive) has this id.
  bool exists(NodeId id) const { return on_info(id).has_value(); }
  /// Removes the node, its triples (both sides) and its archives; false when absent.
  bool remove_node(NodeId id);
  /// Moves a node (hot path for perception); NotFoundError when absent.
  void set_position(NodeId id, const Eigen::Vector3d& position);
  /// Moves many nodes in one transaction.
  void set_positions(const std::vector<std::pair<NodeId, Eigen::Vector3d>>& moves);
  /// Marks the node attended now (seen again, referred to).
  void attend(NodeId id);
  /// Live (non-archive) nodes of `kind`, in id order.
  std::vector<NodeId> nodes_of_kind(NodeKind kind) const;
  /// Nodes matching `filter`, in id order.
  std::vector<NodeId> find_nodes(const NodeFilter& filter) const { return on_find(filter); }
  /// Number of live nodes (of every kind).
  std::size_t node_count() const { return on_count(); }
  /// The agent's own node (created when the backend opened).
  NodeId self_id() const noexcept { return self_; }

  /// Inserts a typed node.
  template <class T>
  NodeId add(const T& typed) { return add_node(typed.to_node()); }
  /// The typed view of node `id`, or nullopt when absent or of another kind.
  template <class T>
  std::optional<T> get(NodeId id) const {
    auto n = get_node(id);
    if (!n || n->kind != T::kKind) return std::nullopt;
    return T::from_node(*n);
  }
  /// Updates a typed node (its id must be set).
  template <class T>
  void update(const T& typed) {
    Node n = typed.to_node();
    n.id = typed.id;
    update_node(n);
  }

  /// Runs `fn` in one transaction (bulk inserts); nested calls join the outer one. If `fn`
  /// throws, everything it wrote is rolled back (on backends whose on_rollback can).
  void transaction(const std::function<void()>& fn);

  // ---- archives --------------------------------------------------------------------------
  /// Stores a snapshot of node `id` as it is now (fields and tags) and returns the archive id.
  NodeId archive(NodeId id);
  /// The archives of node `id`, oldest first.
  std::vector<NodeId> archives_of(NodeId id) const;
  /// Tags the node had when archive `archive` was taken.
  std::vector<std::string> archived_tags(NodeId archive) const { return on_archived_tags(archive); }

  // ---- triples ---------------------------------------------------------------------------
  /// Adds a triple (a duplicate subject/predicate/object replaces the old confidence) and
  /// returns its id.
  std::int64_t add_triple(const Triple& triple);
  /// Triples matching `filter`, in insertion order.
  std::vector<Triple> get_triples(const TripleFilter& filter) const { return on_triples(filter); }
  /// Removes triples matching `filter`; returns how many.
  std::size_t remove_triples(const TripleFilter& filter);
  /// Adds a (node, has_tag, text) triple.
  void tag(NodeId node, const std::string& tag);
  /// Removes the (node, has_tag, text) triple; true when there was one.
  bool untag(NodeId node, const std::string& tag);
  /// True when (node, predicate, text) exists.
  bool has_triple(NodeId node, const std::string& predicate, const std::string& text) const;
  /// True when the node is tagged `tag`.
  bool has_tag(NodeId node, const std::string& tag) const { return has_triple(node, "has_tag", tag); }
  /// True when the node has `has_name` = name or tag `name` (droidlet's convention).
  bool has_name(NodeId node, const std::string& name) const {
    return has_triple(node, "has_name", name) || has_tag(node, name);
  }
  /// True when the node has `has_colour` = colour or tag `colour`.
  bool has_colour(NodeId node, const std::string& colour) const {
    return has_triple(node, "has_colour", colour) || has_tag(node, colour);
  }
  /// The node's tags (has_tag objects), sorted.
  std::vector<std::string> tags_of(NodeId node) const;
  /// Live nodes tagged `tag`, in id order.
  std::vector<NodeId> nodes_with_tag(const std::string& tag) const;
  /// Get-or-create the named abstraction `name`.
  NodeId named_abstraction(const std::string& name);

  // ---- chats -----------------------------------------------------------------------------
  /// Records a chat; returns its node.
  NodeId add_chat(const std::string& speaker, const std::string& text, double time);
  /// The `n` most recent chats, oldest first.
  std::vector<ChatNode> recent_chats(std::size_t n) const;
  /// The most recent chat not said by the agent (speaker != kAgentSpeaker) at or after
  /// `after`, or nullopt.
  std::optional<ChatNode> most_recent_incoming_chat(double after = -1e300) const;

  // ---- tasks -----------------------------------------------------------------------------
  /// Inserts or updates the mirror of task `task.task_id` and re-tags it CURRENTLY_RUNNING /
  /// PAUSED / FINISHED (and has_name = name); returns its node.
  NodeId upsert_task(const TaskNode& task);
  /// The node mirroring scheduler task `task_id`, or 0.
  NodeId task_node(std::int64_t task_id) const;

  // ---- players ---------------------------------------------------------------------------
  /// The player/human node named `name`, or 0.
  NodeId player_by_name(const std::string& name) const;
  /// The player/human node with world id `eid`, or 0.
  NodeId player_by_eid(std::int64_t eid) const;
  /// Sets where `attender` looks (one attention node per attender, created on first call).
  NodeId set_attention(NodeId attender, const Eigen::Vector3d& target, const std::string& how = "look");
  /// The attention node of `attender`, or 0.
  NodeId attention_of(NodeId attender) const;

  // ---- spatial ---------------------------------------------------------------------------
  /// The `k` live nodes nearest `p` (closest first), optionally only of `kinds`.
  std::vector<NodeId> nearest(const Eigen::Vector3d& p, std::size_t k, const std::vector<NodeKind>& kinds = {}) const {
    return k == 0 ? std::vector<NodeId>{} : on_nearest(p, k, kinds);
  }
  /// Live nodes within `radius` of `p` (closest first).
  std::vector<NodeId> within_radius(const Eigen::Vector3d& p, double radius, const std::vector<NodeKind>& kinds = {}) const;
  /// Live nodes whose position lies in the box [lo, hi], in id order.
  std::vector<NodeId> within_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 const std::vector<NodeKind>& kinds = {}) const;

  // ---- queries ---------------------------------------------------------------------------
  /// Runs a FILTERS query. Nothing matching is an empty result; a bad query throws ParseError
  /// naming the part that is wrong.
  QueryResult execute(const Query& query, const QueryContext& ctx) const;

  // ---- events and forgetting -------------------------------------------------------------
  /// Adds a subscriber; returns a handle for unsubscribe().
  int subscribe(MemorySubscriber subscriber);
  /// Removes a subscriber; false when the handle is unknown.
  bool unsubscribe(int handle);
  /// Sets the cleanup rules used by housekeeping().
  void set_forget_policy(const ForgetPolicy& policy) { policy_ = policy; }
  /// The cleanup rules in force.
  const ForgetPolicy& forget_policy() const noexcept { return policy_; }
  /// Applies the forget policy now; returns how many nodes and archives were dropped.
  std::size_t apply_forget_policy();

 protected:
  /// Finds the self node, or creates it named `agent_name`. A backend's constructor calls it
  /// once its storage is ready (the base constructor cannot call hooks).
  void open(const std::string& agent_name);
  /// Calls every subscriber with `event` (for backends that change nodes outside the drivers).
  void notify(const MemoryEvent& event) const;
  /// True when someone listens (build events only then).
  bool has_subscribers() const noexcept { return !subscribers_.empty(); }

  // ---- storage hooks: every backend implements these ------------------------------------
  /// Stores `node` as given (times stamped, id ignored) under a fresh id and returns it.
  /// `node.archive_of != 0` marks an archive: skipped by live lookups, on_count and on_in_box.
  virtual NodeId on_insert(const Node& node) = 0;
  /// Overwrites every field of the stored node `node.id` (the driver checked it exists and
  /// kept its create/attended times and archive link).
  virtual void on_replace(const Node& node) = 0;
  /// The stored node, or nullopt.
  virtual std::optional<Node> on_get(NodeId id) const = 0;
  /// Kind and archive link of a stored node, or nullopt; must be cheap (an index, not a read).
  virtual std::optional<NodeInfo> on_info(NodeId id) const = 0;
  /// Forgets node `id` and what the backend keeps under it (position entry, archived tags);
  /// the driver already removed its triples and archives.
  virtual void on_erase(NodeId id) = 0;
  /// Nodes matching `filter`, in id order.
  virtual std::vector<NodeId> on_find(const NodeFilter& filter) const = 0;
  /// Number of live nodes.
  virtual std::size_t on_count() const = 0;
  /// Stores a validated triple (subject and object exist, subject is live); a triple with the
  /// same subject, predicate and object is replaced (new confidence, same id). Returns its id.
  virtual std::int64_t on_add_triple(const Triple& triple) = 0;
  /// Triples matching `filter`, in id (insertion) order.
  virtual std::vector<Triple> on_triples(const TripleFilter& filter) const = 0;
  /// Removes the triples matching `filter`; returns how many.
  virtual std::size_t on_remove_triples(const TripleFilter& filter) = 0;
  /// Keeps the tags a node had when archive `archive` was taken.
  virtual void on_store_archived_tags(NodeId archive, const std::vector<std::string>& tags) = 0;
  /// The tags kept for archive `archive`, sorted.
  virtual std::vector<std::string> on_archived_tags(NodeId archive) const = 0;
  /// Live nodes with a position inside the box [lo, hi], with that position, in any order.
  virtual std::vector<std::pair<NodeId, Eigen::Vector3d>> on_in_box(const Eigen::Vector3d& lo,
                                                                    const Eigen::Vector3d& hi) const = 0;

  // ---- acceleration hooks: defaults over the storage hooks ------------------------------
  /// Runs a FILTERS query. Default: the generic engine, which evaluates the query over the
  /// public drivers (triples, nodes, spatial hooks); SqliteMemory compiles it to SQL instead.
  virtual QueryResult on_execute(const Query& query, const QueryContext& ctx) const;
  /// The `k` (>= 1) nearest live nodes of `kinds` (empty: any), closest first. Default: every
  /// positioned node, partially sorted.
  virtual std::vector<NodeId> on_nearest(const Eigen::Vector3d& p, std::size_t k, const std::vector<NodeKind>& kinds) const;
  /// Moves live node `id` to `p`, stamping updated_time = time(). Default: read, replace.
  virtual void on_move(NodeId id, const Eigen::Vector3d& p);
  /// Stamps attended_time = time() on node `id`. Default: read, replace.
  virtual void on_attend(NodeId id);
  /// Up to `n` chats (n == 0: all) at or after time `after` whose speaker is not `skip_speaker`
  /// (empty: skip none), newest first (by chat time, then id). Default: every chat, sorted.
  virtual std::vector<Node> on_recent_chats(std::size_t n, double after, const std::string& skip_speaker) const;
  /// Live reference objects other than self and players, neither updated nor attended since
  /// `cutoff`, in id order (the forget rule's candidates). Default: a scan of the live nodes.
  virtual std::vector<NodeId> on_stale(double cutoff) const;
  /// Opens a transaction (outermost driver or transaction() call only). Default: nothing.
  virtual void on_begin() {}
  /// Commits the open transaction. Default: nothing.
  virtual void on_commit() {}
  /// Undoes everything since on_begin (a driver or transaction() body threw). Default: nothing,
  /// so a backend without rollback keeps partial writes.
  virtual void on_rollback() {}
  /// Per-step maintenance after the time is taken. Keep it cheap: it runs every step.
  virtual void on_housekeeping(AgentContext& ctx) {}

  /// Joins the running transaction or opens one; rolls back unless commit() is called.
  class Batch {
   public:
    /// Opens (or joins) a transaction on `memory`.
    explicit Batch(Memory& memory);
    /// Rolls back an outermost batch that was not committed.
    ~Batch();
    /// Commits when this batch is the outermost.
    void commit();
    Batch(const Batch&) = delete;
    Batch& operator=(const Batch&) = delete;

   private:
    Memory& m_;
    bool own_;
    bool done_ = false;
  };

 private:
  double now_{0};
  NodeId self_{0};
  int tx_depth_{0};
  ForgetPolicy policy_;
  double last_forget_ = -1e300;
  std::map<int, MemorySubscriber> subscribers_;
  int next_handle_ = 1;
};

/// The triples a node of this kind implies when written (predicate, object text): has_name for
/// named kinds, the tags that let FILTERS find players, self, mobs, detected objects, ...
std::vector<std::pair<std::string, std::string>> implied_triples(const Node& node);

/// Registers "memory/sqlite" and "memory/in_memory".
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::memory
