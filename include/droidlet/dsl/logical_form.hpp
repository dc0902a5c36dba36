#pragma once
/// @file Typed logical forms of droidlet's DSL (HEAD, July 2021): the structs, the JSON reader
/// (canonical HEAD plus the legacy forms of Jan-2021 data), the canonical writer, span
/// resolution and the comparison used to score parsers.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace droidlet::dsl {

/// A nullable, deep-copying owner: lets the DSL types nest recursively and still copy like values.
template <class T>
class Box {
 public:
  Box() = default;
  /// Holds a copy of `value`.
  Box(T value) : ptr_(std::make_unique<T>(std::move(value))) {}  // NOLINT: implicit on purpose
  Box(const Box& other) : ptr_(other.ptr_ ? std::make_unique<T>(*other.ptr_) : nullptr) {}
  Box(Box&&) noexcept = default;
  Box& operator=(const Box& other) {
    if (this != &other) ptr_ = other.ptr_ ? std::make_unique<T>(*other.ptr_) : nullptr;
    return *this;
  }
  Box& operator=(Box&&) noexcept = default;
  ~Box() = default;
  /// True when a value is held.
  explicit operator bool() const noexcept { return ptr_ != nullptr; }
  /// The held value; the box must not be empty.
  T& operator*() const { return *ptr_; }
  /// Member access to the held value.
  T* operator->() const { return ptr_.get(); }
  /// The held value, creating a default one first when empty.
  T& emplace() {
    if (!ptr_) ptr_ = std::make_unique<T>();
    return *ptr_;
  }
  /// Empties the box.
  void reset() { ptr_.reset(); }

 private:
  std::unique_ptr<T> ptr_;
};

/// Word indices into one pre-processed sentence, both ends inclusive; sentence 0 is the current
/// chat, 1 the one before, and so on.
struct Span {
  int sentence = 0;  ///< dialogue turn, counted back from the most recent
  int start = 0;     ///< first word
  int end = 0;       ///< last word (inclusive)
  friend bool operator==(const Span&, const Span&) = default;
};

/// A leaf value: a span of the chat, free text, or a closed-vocabulary fixed value. After span
/// resolution a span leaf also carries its text.
struct Leaf {
  std::optional<Span> span;  ///< the words it came from, when known
  std::string text;          ///< the words (resolved span), the text, or the fixed value
  bool fixed = false;        ///< a fixed value ("SPEAKER", "-90", "FIRST"), not words of the chat

  /// A span leaf [sentence, [start, end]].
  static Leaf of_span(int sentence, int start, int end) { return Leaf{Span{sentence, start, end}, "", false}; }
  /// A text leaf.
  static Leaf of_text(std::string text) { return Leaf{std::nullopt, std::move(text), false}; }
  /// A fixed-value leaf.
  static Leaf of_fixed(std::string value) { return Leaf{std::nullopt, std::move(value), true}; }
  friend bool operator==(const Leaf&, const Leaf&) = default;
};

struct Filters;
struct ReferenceObject;
struct Location;
struct Condition;
struct Attribute;

/// `linear_extent`: distance in a direction, from a source (and to a destination).
struct LinearExtent {
  std::optional<std::string> relative_direction;  ///< LEFT ... OUTSIDE (AWAY = plain distance)
  std::optional<Leaf> frame;        ///< fixed SPEAKER/AGENT/ABSOLUTE, or a span ({"player_span": ...})
  std::optional<Leaf> has_measure;  ///< unit
  Box<ReferenceObject> source;       ///< `source.reference_object`
  Box<ReferenceObject> destination;  ///< `destination.reference_object`
};

/// An ATTRIBUTE: a named column, or a computed one.
struct Attribute {
  /// Which form the attribute takes.
  enum class Kind { kName, kNumBlocks, kLinearExtent, kTaskInfo };
  Kind kind = Kind::kName;           ///< the form
  std::string name;                  ///< HEIGHT, NAME, RUN_COUNT, ... (kName)
  Box<Filters> block_filters;        ///< `num_blocks.block_filters` (kNumBlocks)
  Box<LinearExtent> linear_extent;   ///< kLinearExtent
  Box<Attribute> task_info;          ///< `task_info.reference_object` (kTaskInfo)
};

/// One triple of a FILTERS query; the object or subject is a leaf or a nested query.
struct Triple {
  std::string pred_text;           ///< has_name, has_tag, has_colour, ...
  std::optional<Leaf> obj_text;    ///< the object as a leaf
  std::optional<Leaf> subj_text;   ///< the subject as a leaf
  Box<Filters> obj;                ///< the object as a nested query
  Box<Filters> subj;               ///< the subject as a nested query
};

/// `selector.return_quantity.argval`.
struct Argval {
  std::optional<std::string> polarity;  ///< MAX or MIN
  std::optional<Leaf> ordinal;          ///< fixed FIRST or a span
  Box<Attribute> quantity;              ///< `quantity.attribute`
};

/// How to choose among the matches of a query.
struct Selector {
  bool all = false;                   ///< `return_quantity: "ALL"`
  std::optional<Leaf> random;         ///< `return_quantity.random` (a count)
  std::optional<Argval> argval;       ///< `return_quantity.argval`
  std::optional<std::string> same;    ///< ALLOWED, DISALLOWED, REQUIRED
  Box<Location> location;             ///< matches restricted to a location
};

/// A value for one side of a comparator.
struct ValueExtractor {
  Box<Filters> filters;        ///< a query's value
  Box<Attribute> attribute;    ///< an attribute of the thing being tested
  std::optional<Leaf> leaf;    ///< a constant: span, text or fixed value
};

/// One side of a comparison; `form` remembers which key held it (HEAD data uses all three).
struct ComparatorInput {
  /// The key the value sat under.
  enum class Form { kValueExtractor, kFilters, kValue };
  Form form = Form::kValueExtractor;  ///< `value_extractor`, `filters` (remove_condition) or `value`
  ValueExtractor value;               ///< the value
};

/// A COMPARATOR: left op right.
struct Comparator {
  std::optional<ComparatorInput> input_left;   ///< left side
  std::optional<ComparatorInput> input_right;  ///< right side
  /// GREATER_THAN ... EQUAL, or CLOSE_TO / MOD_EQUAL / MOD_CLOSE for the dict forms.
  std::optional<std::string> comparison_type;
  std::optional<Leaf> close_tolerance;          ///< CLOSE_TO / MOD_CLOSE: DEFAULT or a span
  std::optional<Leaf> modulus;                  ///< MOD_EQUAL / MOD_CLOSE: DEFAULT or a span
  std::optional<Leaf> comparison_measure;       ///< unit
  std::optional<std::string> set_comparison;    ///< ANY or ALL
};

/// The `output` of a query.
struct Output {
  /// What the query returns.
  enum class Kind { kMemory, kCount, kAttribute };
  Kind kind = Kind::kMemory;  ///< MEMORY, COUNT or an attribute
  Box<Attribute> attribute;   ///< kAttribute
};

/// `repeat` (HEAD keeps only repeat_key ALL and repeat_dir; FOR is converted on reading).
struct Repeat {
  std::optional<std::string> repeat_key;  ///< ALL
  std::optional<std::string> repeat_dir;  ///< LEFT ... AROUND, SURROUND
};

/// FILTERS: a memory query.
struct Filters {
  std::optional<Output> output;                      ///< MEMORY (default), COUNT or an attribute
  std::optional<std::string> memory_type;            ///< TASKS, REFERENCE_OBJECT, CHAT, PROGRAM, ALL
  std::optional<std::string> contains_coreference;   ///< "yes" (refers to context) or "resolved"
  std::vector<Triple> triples;                       ///< compared as a set
  std::optional<Selector> selector;                  ///< choice among matches
  std::vector<Comparator> comparator;                ///< usually one
  std::optional<Leaf> author;                        ///< fixed AGENT/SPEAKER or a span
  std::optional<Leaf> special;                       ///< fixed THIS (remove_condition's RUN_COUNT)
  std::optional<Repeat> repeat;                      ///< legacy; kept when not convertible
};

/// A reference object: a special one, coordinates, or a query.
struct ReferenceObject {
  std::optional<Leaf> special_reference;  ///< fixed SPEAKER, AGENT, SPEAKER_LOOK
  std::optional<Leaf> coordinates_span;   ///< `special_reference.coordinates_span`
  Box<Filters> filters;                   ///< the query
  std::optional<std::string> contains_coreference;  ///< "yes" ("that one"); HEAD data puts it here too
  std::optional<Leaf> text_span;          ///< words it came from
};

/// A location (or "OTHER").
struct Location {
  bool other = false;                              ///< the string "OTHER"
  std::optional<std::string> relative_direction;   ///< LEFT ... BETWEEN, CLOCKWISE, ANTICLOCKWISE
  Box<ReferenceObject> reference_object;           ///< what it is relative to
  Box<ReferenceObject> reference_object_1;         ///< BETWEEN: first
  Box<ReferenceObject> reference_object_2;         ///< BETWEEN: second
  std::optional<Leaf> steps;                       ///< "3 steps"
  std::optional<Leaf> has_measure;                 ///< unit
  std::optional<std::string> contains_coreference; ///< "yes" for "there", "here"
  std::optional<Leaf> text_span;                   ///< words it came from
};

/// What to build, dig or fill with.
struct Schematic {
  Box<Filters> filters;           ///< triples has_name, has_block_type, ... and count selector
  std::optional<Leaf> text_span;  ///< words it came from
  std::optional<Repeat> repeat;   ///< repeat_dir for "in a row"
};

/// A CONDITION (stop_condition, remove_condition, and nested ones).
struct Condition {
  /// NEVER, TIME, COMPARATOR, AND, OR, NOT, MEMORY, ACTION, ADJACENT_TO_BLOCK_TYPE.
  std::string condition_type;
  std::optional<Leaf> block_type;                 ///< ADJACENT_TO_BLOCK_TYPE
  Box<Comparator> comparator;                     ///< COMPARATOR (`condition`), TIME (`comparator`)
  std::optional<std::string> special_time_event;  ///< TIME: SUNSET, SUNRISE, DAY, NIGHT, RAIN, SUNNY
  Box<Condition> event;                           ///< TIME: starts the clock
  std::vector<Condition> children;                ///< AND/OR (`and_condition`/`or_condition`), NOT
  Box<Filters> memory_exists;                     ///< MEMORY
  Box<Filters> memory_modified;                   ///< MEMORY
  Box<Filters> action_filters;                    ///< ACTION: the task to look for (`condition`)
  std::optional<Leaf> condition_span;             ///< words it came from
};

/// A facing for DANCE's point / look_turn / body_turn.
struct Facing {
  std::optional<Leaf> text_span;       ///< words it came from
  std::optional<Leaf> yaw_pitch;       ///< span
  std::optional<Leaf> yaw;             ///< span
  std::optional<Leaf> pitch;           ///< span
  std::optional<Leaf> relative_yaw;    ///< fixed -360 ... 360 or a span
  std::optional<Leaf> relative_pitch;  ///< fixed -90 ... 90 or a span
  Box<Location> location;              ///< look/point at a location
};

/// DANCE's dance_type: a named dance or a facing.
struct DanceType {
  Box<Filters> filters;             ///< has_name / has_tag naming the dance
  std::optional<Facing> point;      ///< point at
  std::optional<Facing> look_turn;  ///< turn the head
  std::optional<Facing> body_turn;  ///< turn the body
};

/// GET's receiver: a reference object or a location.
struct Receiver {
  Box<ReferenceObject> reference_object;  ///< give to
  Box<Location> location;                 ///< bring to
};

/// The action types of HUMAN_GIVE_COMMAND (DROP is a scenario extension, MODIFY optional).
enum class ActionType {
  kMove, kBuild, kDestroy, kDig, kFill, kSpawn, kFreebuild, kDance, kGet, kScout, kStop,
  kResume, kUndo, kOtherAction, kModify, kDrop,
};

/// "MOVE", "BUILD", ... for an ActionType.
const char* to_string(ActionType type) noexcept;
/// The ActionType named `name` (upper-case DSL name), or nullopt.
std::optional<ActionType> action_type_from_string(std::string_view name) noexcept;

/// One entry of action_sequence; which fields are allowed depends on action_type.
struct Action {
  ActionType action_type = ActionType::kMove;  ///< what to do
  Box<Location> location;                      ///< where (MOVE, BUILD, DIG, DANCE, ...)
  Box<ReferenceObject> reference_object;       ///< what (DESTROY, FILL, GET, copy-BUILD, ...)
  Box<Schematic> schematic;                    ///< BUILD, DIG, FILL
  Box<Condition> stop_condition;               ///< MOVE, DIG, DANCE
  Box<Condition> remove_condition;             ///< in-action placement (multi-action sequences)
  std::optional<DanceType> dance_type;         ///< DANCE
  std::optional<Receiver> receiver;            ///< GET
  std::optional<Leaf> target_action_type;      ///< STOP, RESUME, UNDO
  std::optional<Repeat> repeat;                ///< OTHERACTION, GET, DIG
  std::optional<std::string> dance_pattern;    ///< generator-only DANCE key (MOVE_AROUND)
  std::optional<bool> replace;                 ///< replace the running task
  nlohmann::json modify_dict;                  ///< MODIFY: the spec-only modify_dict, kept verbatim
};

/// The dialogue types.
enum class DialogueType { kHumanGiveCommand, kGetMemory, kPutMemory, kNoop, kGetCapabilities };

/// "HUMAN_GIVE_COMMAND", ... for a DialogueType.
const char* to_string(DialogueType type) noexcept;

/// PUT_MEMORY's `upsert.memory_data`.
struct MemoryData {
  std::optional<std::string> memory_type;   ///< REWARD or TRIPLE
  std::optional<std::string> reward_value;  ///< POSITIVE or NEGATIVE
  std::vector<Triple> triples;              ///< what to write
};

/// A whole logical form.
struct LogicalForm {
  DialogueType dialogue_type = DialogueType::kNoop;  ///< what kind of utterance
  std::vector<Action> action_sequence;               ///< HUMAN_GIVE_COMMAND
  Box<Condition> remove_condition;                   ///< top-level "do it N times"
  Box<Filters> filters;                              ///< GET_MEMORY, PUT_MEMORY
  std::optional<MemoryData> upsert;                  ///< PUT_MEMORY
  std::optional<bool> replace;                       ///< GET_MEMORY, PUT_MEMORY
  std::optional<std::string> capability_action_type; ///< GET_CAPABILITIES `action_type`
};

/// How leaves are written.
enum class JsonStyle {
  kSpans,  ///< spans as [s, [a, b]], fixed values wrapped as {"fixed_value": v}
  kText,   ///< spans as their resolved text, fixed values bare (reports, memory queries)
};

/// Reads a logical form (HEAD, or the legacy forms of docs/dsl.md). Throws droidlet::ParseError
/// whose message starts with the JSON path of the offending value.
LogicalForm parse_logical_form(const nlohmann::json& json);

/// Reads a logical form from JSON text (one line of a `utterance|json` table, a JSONL record);
/// a JSON syntax error is a droidlet::ParseError naming the byte offset.
LogicalForm read_logical_form(std::string_view json_text);

/// Reads a FILTERS dict alone (memory queries); errors name paths under `path`.
Filters parse_filters(const nlohmann::json& json, const std::string& path = "filters");

/// Writes canonical HEAD JSON. kText writes a span leaf that has no text yet as a span.
nlohmann::json to_json(const LogicalForm& form, JsonStyle style = JsonStyle::kSpans);

/// Writes one FILTERS dict.
nlohmann::json to_json(const Filters& filters, JsonStyle style = JsonStyle::kSpans);

/// Where span text comes from.
enum class SpanText {
  kWords,   ///< the chat's own words
  kLemmas,  ///< lemmatised words, except that a span reading "it" keeps the word (droidlet runtime)
};

/// Calls `fn(leaf, path)` for every leaf of the form, in document order.
void for_each_leaf(LogicalForm& form, const std::function<void(Leaf&, const std::string&)>& fn);

/// Fills the text of every span leaf from `sentences` (sentences[i] = tokens of sentence index
/// i, 0 = the current chat). Indices are clamped as droidlet does (start > end → start = end,
/// start < 0 → 0, end past the last word → last word). Throws droidlet::ParseError naming the
/// leaf's path when a span's sentence is not in `sentences`.
void resolve_spans(LogicalForm& form, const std::vector<std::vector<std::string>>& sentences,
                   SpanText mode = SpanText::kWords);

/// JSON paths of every `contains_coreference: "yes"` in the form (left for the interpreter,
/// which needs memory to resolve them).
std::vector<std::string> coreference_paths(const LogicalForm& form);

/// A canonical string for scoring, as droidlet scores: text_span dropped, fixed values
/// unwrapped, triples compared as sets, spans compared as spans when both sides have them.
std::string canonical_key(const LogicalForm& form);

/// canonical_key(a) == canonical_key(b).
bool logical_forms_equal(const LogicalForm& a, const LogicalForm& b);

}  // namespace droidlet::dsl
