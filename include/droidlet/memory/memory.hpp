#pragma once
/// @file Memory: the agent's model of the world, the only channel between perception and the
/// controller. This header is the interface; SqliteMemory implements it.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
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

/// The agent's memory. Reads are const; writes happen on the agent thread only. Nodes have
/// unique ids; deleting a node removes its triples and archives.
class Memory {
 public:
  virtual ~Memory() = default;
  Memory() = default;
  Memory(const Memory&) = delete;
  Memory& operator=(const Memory&) = delete;

  /// Housekeeping once per agent step: takes the agent time, applies the forget policy.
  void housekeeping(AgentContext& ctx) { on_housekeeping(ctx); }

  // ---- time ------------------------------------------------------------------------------
  /// Sets the agent time used to stamp create/updated/attended times.
  virtual void set_time(double now) = 0;
  /// The agent time last set.
  virtual double time() const = 0;

  // ---- nodes -----------------------------------------------------------------------------
  /// Inserts `node` (its id is ignored) stamped with the current time; writes the triples the
  /// kind implies (has_name for named kinds, label/colour/property tags of detected objects).
  virtual NodeId add_node(const Node& node) = 0;
  /// Replaces every field of node `node.id` (keeps create_time); NotFoundError when absent.
  virtual void update_node(const Node& node) = 0;
  /// The node, or nullopt when there is none with that id.
  virtual std::optional<Node> get_node(NodeId id) const = 0;
  /// The kind of node `id`, or nullopt.
  virtual std::optional<NodeKind> kind_of(NodeId id) const = 0;
  /// True when a node (live or archive) has this id.
  bool exists(NodeId id) const { return kind_of(id).has_value(); }
  /// Removes the node, its triples (both sides) and its archives; false when absent.
  virtual bool remove_node(NodeId id) = 0;
  /// Moves a node (hot path for perception); NotFoundError when absent.
  virtual void set_position(NodeId id, const Eigen::Vector3d& position) = 0;
  /// Moves many nodes in one transaction.
  virtual void set_positions(const std::vector<std::pair<NodeId, Eigen::Vector3d>>& moves) = 0;
  /// Marks the node attended now (seen again, referred to).
  virtual void attend(NodeId id) = 0;
  /// Live (non-archive) nodes of `kind`, in id order.
  virtual std::vector<NodeId> nodes_of_kind(NodeKind kind) const = 0;
  /// Number of live nodes (of every kind).
  virtual std::size_t node_count() const = 0;
  /// The agent's own node (created with the memory).
  virtual NodeId self_id() const = 0;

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
  /// throws, everything it wrote is rolled back.
  virtual void transaction(const std::function<void()>& fn) = 0;

  // ---- archives --------------------------------------------------------------------------
  /// Stores a snapshot of node `id` as it is now (fields and tags) and returns the archive id.
  virtual NodeId archive(NodeId id) = 0;
  /// The archives of node `id`, oldest first.
  virtual std::vector<NodeId> archives_of(NodeId id) const = 0;
  /// Tags the node had when archive `archive` was taken.
  virtual std::vector<std::string> archived_tags(NodeId archive) const = 0;

  // ---- triples ---------------------------------------------------------------------------
  /// Adds a triple (a duplicate subject/predicate/object replaces the old confidence) and
  /// returns its id.
  virtual std::int64_t add_triple(const Triple& triple) = 0;
  /// Triples matching `filter`, in insertion order.
  virtual std::vector<Triple> get_triples(const TripleFilter& filter) const = 0;
  /// Removes triples matching `filter`; returns how many.
  virtual std::size_t remove_triples(const TripleFilter& filter) = 0;
  /// Adds a (node, has_tag, text) triple. Backends may override it with a faster path.
  virtual void tag(NodeId node, const std::string& tag) {
    add_triple({0, TripleTerm::of(node), "has_tag", TripleTerm::of(tag), 1.0});
  }
  /// Removes the (node, has_tag, text) triple; true when there was one.
  virtual bool untag(NodeId node, const std::string& tag) {
    return remove_triples({TripleTerm::of(node), std::string("has_tag"), TripleTerm::of(tag)}) > 0;
  }
  /// True when (node, has_tag, text) exists.
  virtual bool has_triple(NodeId node, const std::string& predicate, const std::string& text) const = 0;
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
  virtual std::vector<std::string> tags_of(NodeId node) const = 0;
  /// Live nodes tagged `tag`, in id order.
  virtual std::vector<NodeId> nodes_with_tag(const std::string& tag) const = 0;
  /// Get-or-create the named abstraction `name`.
  virtual NodeId named_abstraction(const std::string& name) = 0;

  // ---- chats -----------------------------------------------------------------------------
  /// Records a chat; returns its node.
  virtual NodeId add_chat(const std::string& speaker, const std::string& text, double time) = 0;
  /// The `n` most recent chats, oldest first.
  virtual std::vector<ChatNode> recent_chats(std::size_t n) const = 0;
  /// The most recent chat not said by the agent (speaker != kAgentSpeaker) at or after
  /// `after`, or nullopt.
  virtual std::optional<ChatNode> most_recent_incoming_chat(double after = -1e300) const = 0;

  // ---- tasks -----------------------------------------------------------------------------
  /// Inserts or updates the mirror of task `task.task_id` and re-tags it CURRENTLY_RUNNING /
  /// PAUSED / FINISHED (and has_name = name); returns its node.
  virtual NodeId upsert_task(const TaskNode& task) = 0;
  /// The node mirroring scheduler task `task_id`, or 0.
  virtual NodeId task_node(std::int64_t task_id) const = 0;

  // ---- players ---------------------------------------------------------------------------
  /// The player/human node named `name`, or 0.
  virtual NodeId player_by_name(const std::string& name) const = 0;
  /// The player/human node with world id `eid`, or 0.
  virtual NodeId player_by_eid(std::int64_t eid) const = 0;
  /// Sets where `attender` looks (one attention node per attender, created on first call).
  virtual NodeId set_attention(NodeId attender, const Eigen::Vector3d& target,
                               const std::string& how = "look") = 0;
  /// The attention node of `attender`, or 0.
  virtual NodeId attention_of(NodeId attender) const = 0;

  // ---- spatial ---------------------------------------------------------------------------
  /// The `k` live nodes nearest `p` (closest first), optionally only of `kinds`.
  virtual std::vector<NodeId> nearest(const Eigen::Vector3d& p, std::size_t k,
                                      const std::vector<NodeKind>& kinds = {}) const = 0;
  /// Live nodes within `radius` of `p` (closest first).
  virtual std::vector<NodeId> within_radius(const Eigen::Vector3d& p, double radius,
                                            const std::vector<NodeKind>& kinds = {}) const = 0;
  /// Live nodes whose position lies in the box [lo, hi], in id order.
  virtual std::vector<NodeId> within_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                         const std::vector<NodeKind>& kinds = {}) const = 0;

  // ---- queries ---------------------------------------------------------------------------
  /// Runs a FILTERS query. Nothing matching is an empty result; a bad query throws ParseError
  /// naming the part that is wrong.
  virtual QueryResult execute(const Query& query, const QueryContext& ctx) const = 0;

  // ---- events and forgetting -------------------------------------------------------------
  /// Adds a subscriber; returns a handle for unsubscribe().
  virtual int subscribe(MemorySubscriber subscriber) = 0;
  /// Removes a subscriber; false when the handle is unknown.
  virtual bool unsubscribe(int handle) = 0;
  /// Sets the cleanup rules used by housekeeping().
  virtual void set_forget_policy(const ForgetPolicy& policy) = 0;
  /// Applies the forget policy now; returns how many nodes and archives were dropped.
  virtual std::size_t apply_forget_policy() = 0;

 protected:
  /// Default: nothing to do.
  virtual void on_housekeeping(AgentContext& ctx) {}
};

/// Registers "memory/sqlite".
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::memory
