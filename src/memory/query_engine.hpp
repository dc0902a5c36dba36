#pragma once
// The FILTERS engine every backend shares: validation, locations and frames, author,
// comparators, attributes, selectors and output, over the public Memory drivers. Candidate
// sets come from a few virtual primitives; SqliteMemory's engine (sqlite_query.cpp) overrides
// them with SQL over its indexes and adds its fast paths. Private to the memory module.
#include <Eigen/Core>

#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/query.hpp"

namespace droidlet::memory::detail {

/// Node kinds (as ints, inclusive) a memory_type searches.
using KindRange = std::pair<int, int>;
/// The kinds `t` searches.
KindRange kind_range(MemoryType t);
/// has_* predicates other than has_tag also match tags (droidlet's convention).
bool pred_matches_tags(const std::string& pred);
/// has_tag SELF / SPEAKER: resolved to a node, not looked up as text.
bool is_special_tag(const TriplePattern& p);
/// Unit vector of a relative direction in a frame of yaw `yaw`, or nullopt (AWAY, NEAR, ...).
std::optional<Eigen::Vector3d> direction_of(const std::string& dir, double yaw);
/// Upper-case copy.
std::string upper(std::string s);

/// Evaluates one Query (and its nested queries) against a memory.
class QueryEngine {
 public:
  /// An engine for one execute() call; nodes read are cached for its length.
  QueryEngine(const Memory& mem, const QueryContext& ctx) : mem_(mem), ctx_(ctx) {}
  virtual ~QueryEngine() = default;
  QueryEngine(const QueryEngine&) = delete;
  QueryEngine& operator=(const QueryEngine&) = delete;

  /// Runs `q`; errors name `path` (e.g. "filters.selector").
  QueryResult run(const Query& q, const std::string& path);

 protected:
  // ---- primitives: generic defaults over get_triples / find_nodes -------------------------
  /// Live nodes in `range` that are the subject of (?, pred, object) (or of has_tag object when
  /// tags_too), sorted, unique.
  virtual std::vector<NodeId> subjects_with(const std::string& pred, const TripleTerm& object, bool tags_too, KindRange range);
  /// Live nodes in `range` that are the object of (subject, pred, ?), sorted, unique.
  virtual std::vector<NodeId> objects_of(const TripleTerm& subject, const std::string& pred, KindRange range);
  /// Every live node in `range`, in id order.
  virtual std::vector<NodeId> all_in_range(KindRange range);
  /// The first (oldest) text object of (id, pred, ?), or "".
  virtual std::string first_text(NodeId id, const std::string& pred);
  /// The first (oldest) node object of (id, pred, ?), or 0.
  virtual NodeId first_object(NodeId id, const std::string& pred);
  /// True when block type `block` is described by `want` (its tags, colour, name).
  virtual bool block_type_matches(const std::string& block, const std::string& want);
  /// A backend's shortcut for the whole query (after validation), or nullopt.
  virtual std::optional<QueryResult> fast_path(const Query& q, const std::string& path) { return std::nullopt; }

  // ---- shared helpers ----------------------------------------------------------------------
  const Node* node(NodeId id);
  NodeId speaker_id();
  double frame_yaw(Frame f);
  std::optional<Eigen::Vector3d> position_of(NodeId id);
  std::optional<Eigen::Vector3d> reference_point(const LocationRef& l, const std::string& path);
  // The two ends of a BETWEEN location: two references, or one whose query matches both.
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> between_ends(const LocationRef& l, const std::string& path);
  std::optional<Eigen::Vector3d> location_point(const LocationRef& l, const std::string& path);
  bool in_range(NodeId id, KindRange range);
  bool passes(const Query& q, NodeId id, const std::string& path);
  static bool wants_self(const Query& q);
  /// NEAR / AROUND: within this many units (between bounding boxes).
  static constexpr double kNearDistance = 3.0;
  /// True for a relative direction that restricts candidates (anything but none and AWAY).
  static bool restricting(const std::string& d) { return !d.empty() && d != "AWAY"; }
  QueryResult output(const Query& q, std::vector<NodeId>& ids, const std::string& path);

  const Memory& mem_;      ///< the memory searched
  const QueryContext& ctx_;  ///< who asks, when, seed

 private:
  void validate(const Query& q, const std::string& path);
  void validate_attribute(const Attribute& a, const std::string& path);
  void validate_location(const LocationRef& l, const std::string& path);
  void validate_value(const ValueExpr& v, const std::string& path);
  std::vector<NodeId> pattern(const TriplePattern& t, KindRange range, const std::string& path);
  std::vector<NodeId> triple_candidates(const Query& q, const std::string& path);
  bool author_ok(const Query& q, NodeId id);
  std::vector<NodeId> filtered_candidates(const Query& q, const std::string& path);
  bool block_matches(const std::string& block, const std::string& want);
  nlohmann::json attribute(const Attribute& a, NodeId id, const std::string& path);
  nlohmann::json value(const ValueExpr& v, NodeId id, double scale, const std::string& path);
  bool compare(const Comparator& c, NodeId id, const std::string& path);
  bool compare_values(const Comparator& c, const nlohmann::json& l, const nlohmann::json& r);
  std::optional<Eigen::AlignedBox3d> reference_box(const LocationRef& l, const std::string& path);
  bool direction_ok(const LocationRef& l, const Eigen::Vector3d& ref, NodeId id, const std::string& path);
  std::vector<NodeId> select(const Query& q, std::vector<NodeId> ids, const std::string& path);

  std::unordered_map<NodeId, Node> cache_;
  std::unordered_map<std::string, bool> block_cache_;
};

}  // namespace droidlet::memory::detail
