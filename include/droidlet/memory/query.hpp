#pragma once
/// @file The typed query IR for droidlet's FILTERS grammar (HEAD), its JSON front-end, and
/// results. The DSL module builds Query values from logical forms; tests build them here.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "droidlet/memory/nodes.hpp"

namespace droidlet::memory {

struct Query;

/// What to search (FILTERS memory_type).
enum class MemoryType { kReferenceObject, kTasks, kChat, kProgram, kAll };

/// Frame for linear_extent directions.
enum class Frame { kSpeaker, kAgent, kAbsolute };

/// A place a query refers to (reference_object of a location, or a linear_extent source).
struct LocationRef {
  /// How the reference point is given.
  enum class Kind {
    kSpeaker,      ///< the speaker's position
    kAgent,        ///< the agent's position
    kSpeakerLook,  ///< where the speaker looks (their attention node)
    kCoordinates,  ///< fixed coordinates
    kFilters,      ///< the (first) result of a nested query
  };
  Kind kind = Kind::kAgent;  ///< how
  Eigen::Vector3d coordinates = Eigen::Vector3d::Zero();  ///< for kCoordinates
  std::shared_ptr<Query> filters;  ///< for kFilters
  std::string relative_direction;  ///< LEFT, RIGHT, FRONT, BACK, UP, DOWN, AWAY, NEAR, ... or ""
  double steps = 0;                ///< distance moved in relative_direction (0: none given)
  Frame frame = Frame::kSpeaker;   ///< frame of relative_direction
  /// BETWEEN: the second reference (this one is the first); the point is their midpoint.
  std::shared_ptr<LocationRef> second;
};

/// An attribute of a candidate node (FILTERS ATTRIBUTE).
struct Attribute {
  /// Which attribute.
  enum class Kind {
    kX, kY, kZ, kHeight, kWidth, kSize, kColour, kName, kTag, kRefType, kHeadPitch, kHeadYaw,
    kBornTime, kModifyTime, kVisitTime, kFinishedTime, kSpeaker, kChat, kLogicalForm, kLocation,
    kRunCount, kCurrentTime,
    kLinearExtent,  ///< signed extent along a direction from a source, in a frame
    kNumBlocks,     ///< number of blocks, optionally of block types matching block_filters
    kTaskInfo,      ///< an attribute of the task's reference object
  };
  Kind kind = Kind::kX;  ///< which
  // linear_extent
  std::string relative_direction = "AWAY";  ///< LEFT RIGHT UP DOWN FRONT BACK AWAY
  Frame frame = Frame::kAbsolute;           ///< frame of the direction
  std::optional<LocationRef> source;        ///< from where (default: the agent)
  // num_blocks
  std::vector<std::string> block_names;     ///< block names counted (empty: all)
  // task_info
  std::shared_ptr<Attribute> inner;         ///< attribute of the task's reference object
};

/// One triple pattern; `*_text` or nested queries, plus a predicate.
struct TriplePattern {
  std::string pred_text = "has_tag";         ///< predicate
  std::optional<std::string> obj_text;       ///< object text
  std::shared_ptr<Query> obj;                ///< object as nested FILTERS
  std::optional<std::string> subj_text;      ///< subject text
  std::shared_ptr<Query> subj;               ///< subject as nested FILTERS
};

/// Comparison operators (with close_tolerance and modulus as modifiers).
enum class CompareOp { kEqual, kNotEqual, kGreater, kLess, kGreaterEqual, kLessEqual };

/// One side of a comparator.
struct ValueExpr {
  /// What the value is.
  enum class Kind {
    kNumber,     ///< a fixed number
    kText,       ///< a fixed text
    kAttribute,  ///< an attribute of the candidate being tested
    kQuery,      ///< the value of a nested query with an attribute output (first value)
  };
  Kind kind = Kind::kNumber;      ///< which
  double number = 0;              ///< for kNumber
  std::string text;               ///< for kText
  Attribute attribute;            ///< for kAttribute
  std::shared_ptr<Query> query;   ///< for kQuery
};

/// FILTERS comparator.
struct Comparator {
  ValueExpr left;              ///< input_left
  ValueExpr right;             ///< input_right
  CompareOp op = CompareOp::kEqual;  ///< comparison_type
  std::optional<double> close_tolerance;  ///< |l - r| <= tol counts as equal
  std::optional<double> modulus;          ///< compare l mod m with r
  std::string measure;         ///< comparison_measure unit ("seconds", "minutes", "hours", ...)
  /// set_comparison ALL: every element of a list-valued side must compare true (ANY: one).
  bool set_all = false;
};

/// FILTERS selector.
struct Selector {
  /// return_quantity.
  enum class Quantity { kAll, kRandom, kArgval };
  /// same: may one node be returned more than once.
  enum class Same { kAllowed, kDisallowed, kRequired };
  Quantity quantity = Quantity::kAll;  ///< how many
  std::size_t random_n = 1;            ///< for kRandom
  Same same = Same::kDisallowed;       ///< for kRandom
  bool polarity_max = true;            ///< for kArgval: MAX or MIN
  std::size_t ordinal = 1;             ///< for kArgval: 1 = FIRST
  Attribute argval_quantity;           ///< for kArgval: over what
  std::optional<LocationRef> location; ///< nearest to / in a direction of a location
};

/// What the query returns.
struct Output {
  /// output kind.
  enum class Kind { kMemory, kCount, kAttribute };
  Kind kind = Kind::kMemory;  ///< which
  Attribute attribute;        ///< for kAttribute
};

/// A typed FILTERS query.
struct Query {
  MemoryType memory_type = MemoryType::kReferenceObject;  ///< where to search
  Output output;                            ///< what to return
  std::vector<TriplePattern> triples;       ///< all must hold (as a set)
  std::vector<Comparator> comparators;      ///< all must hold
  std::optional<Selector> selector;         ///< how to choose
  std::optional<std::string> author;        ///< "AGENT", "SPEAKER" or a player name
  bool contains_coreference = false;        ///< refers to dialogue context
  bool include_self = false;                ///< set by has_tag SELF; otherwise SELF is excluded
};

/// Who is asking and when; resolves SPEAKER / AGENT / SPEAKER_LOOK.
struct QueryContext {
  std::string speaker;     ///< speaker's player name ("" when unknown)
  double now = 0;          ///< agent time, for time attributes
  std::uint64_t seed = 0;  ///< seeds random selectors (deterministic)
};

/// What a query produced. "Nothing matched" is an empty result, not an error.
struct QueryResult {
  std::vector<NodeId> ids;      ///< matched nodes (for MEMORY; also filled for the others)
  std::vector<NodeKind> kinds;  ///< their kinds, parallel to ids
  std::size_t count = 0;        ///< number of matches (for COUNT, and always)
  std::vector<nlohmann::json> values;  ///< attribute values, parallel to ids (for attribute)
  /// True when nothing matched.
  bool empty() const noexcept { return ids.empty(); }
};

/// Reads a droidlet HEAD FILTERS dict whose leaves are already text. Throws ParseError naming
/// the JSON path of the wrong part (`filters.selector.return_quantity: ...`).
Query parse_filters(const nlohmann::json& filters, const std::string& json_path = "filters");
/// Reads an ATTRIBUTE (a name like "HEIGHT" or a dict: linear_extent, num_blocks, task_info).
Attribute parse_attribute(const nlohmann::json& attribute, const std::string& json_path);
/// Reads a location dict (reference_object, relative_direction, steps).
LocationRef parse_location(const nlohmann::json& location, const std::string& json_path);

}  // namespace droidlet::memory
