// The logical-form reader: canonical HEAD JSON plus the legacy forms (docs/dsl.md), converted to
// HEAD on the way in. Every error names the JSON path of the value that is wrong.
#include <algorithm>
#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/dsl/filters_parts.hpp"
#include "droidlet/dsl/logical_form.hpp"

namespace droidlet::dsl {
namespace {

using json = nlohmann::json;
using Vocab = std::set<std::string>;

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw ParseError(path.empty() ? message : path + ": " + message);
}

std::string at_key(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string at_index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string type_name(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

void expect_object(const json& j, const std::string& path) {
  if (!j.is_object()) fail(path, "expected an object, got " + type_name(j));
}

std::string expect_string(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "expected a string, got " + type_name(j));
  return j.get<std::string>();
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

void check_keys(const json& j, const std::string& path, const Vocab& allowed) {
  for (const auto& [key, value] : j.items())
    if (!allowed.count(key)) fail(at_key(path, key), "unknown key");
}

std::string enum_value(const json& j, const std::string& path, const Vocab& allowed, bool fold_case = false) {
  std::string v = expect_string(j, path);
  if (fold_case) v = upper(v);
  if (!allowed.count(v)) fail(path, "unknown value \"" + j.get<std::string>() + "\"");
  return v;
}

// --- vocabularies -------------------------------------------------------------------------------

const Vocab kSpecialRefs = {"SPEAKER", "AGENT", "SPEAKER_LOOK"};
const Vocab kActionNames = {"BUILD", "CURRENTLY_RUNNING", "DANCE", "DESTROY", "DIG", "FILL", "FREEBUILD", "GET",
                            "MOVE", "RESUME", "SCOUT", "STOP", "SPAWN", "UNDO", "OTHERACTION", "FINISHED"};
const Vocab kTripleValues = {"SELF", "SPEAKER", "AGENT", "CURRENTLY_RUNNING", "FINISHED", "BUILD", "DANCE",
                             "DESTROY", "DIG", "FILL", "FREEBUILD", "GET", "MOVE", "RESUME", "SCOUT", "STOP",
                             "SPAWN", "UNDO", "THIS", "BLOCK"};
const Vocab kAngles = {"-360", "-180", "-135", "-90", "-45", "0", "45", "90", "135", "180", "360"};
const Vocab kOrdinals = {"FIRST"};
const Vocab kAuthors = {"AGENT", "SPEAKER"};
const Vocab kThis = {"THIS"};
const Vocab kDefault = {"DEFAULT"};
const Vocab kFrames = {"SPEAKER", "AGENT", "ABSOLUTE"};
const Vocab kNone = {};

const Vocab kDirections = {"LEFT", "RIGHT", "UP", "DOWN", "FRONT", "BACK", "AWAY", "INSIDE", "NEAR",
                           "OUTSIDE", "AROUND", "BETWEEN", "ANTICLOCKWISE", "CLOCKWISE"};
const Vocab kExtentDirections = {"LEFT", "RIGHT", "UP", "DOWN", "FRONT", "BACK", "AWAY", "INSIDE", "OUTSIDE"};
const Vocab kRepeatDirs = {"LEFT", "RIGHT", "UP", "DOWN", "FRONT", "BACK", "AROUND", "SURROUND"};
const Vocab kCoref = {"yes", "resolved"};
const Vocab kMemoryTypes = {"TASKS", "REFERENCE_OBJECT", "CHAT", "PROGRAM", "ALL"};
const Vocab kSame = {"ALLOWED", "DISALLOWED", "REQUIRED"};
const Vocab kPolarity = {"MAX", "MIN"};
const Vocab kComparisons = {"GREATER_THAN", "LESS_THAN", "GREATER_THAN_EQUAL", "LESS_THAN_EQUAL", "NOT_EQUAL", "EQUAL"};
const Vocab kSetComparisons = {"ANY", "ALL"};
const Vocab kAttributes = {"HEIGHT", "WIDTH", "X", "Y", "Z", "REF_TYPE", "HEAD_PITCH", "HEAD_YAW", "BODY_YAW",
                           "NAME", "BORN_TIME", "MODIFY_TIME", "SPEAKER", "VISIT_TIME", "FINISHED_TIME", "CHAT",
                           "LOGICAL_FORM", "SIZE", "COLOUR", "LOCATION", "TAG", "BLOCK_TYPE", "CURRENT_TIME",
                           "RUN_COUNT"};
const Vocab kConditionTypes = {"NEVER", "TIME", "COMPARATOR", "AND", "OR", "NOT", "MEMORY", "ACTION",
                               "ADJACENT_TO_BLOCK_TYPE"};
const Vocab kTimeEvents = {"SUNSET", "SUNRISE", "DAY", "NIGHT", "RAIN", "SUNNY"};

// --- leaves -------------------------------------------------------------------------------------

int span_int(const json& j, const std::string& path) {
  if (!j.is_number_integer()) fail(path, "expected a span [sentence, [start, end]] of integers");
  return j.get<int>();
}

Span read_span_array(const json& j, const std::string& path) {
  const std::string bad = "expected a span [sentence, [start, end]]";
  if (j.size() != 2) fail(path, bad);
  // [s, [a, b]]
  if (j[0].is_number() && j[1].is_array()) {
    if (j[1].size() != 2) fail(path, bad);
    return Span{span_int(j[0], path), span_int(j[1][0], path), span_int(j[1][1], path)};
  }
  // legacy 2019: [a, b]
  if (j[0].is_number() && j[1].is_number()) return Span{0, span_int(j[0], path), span_int(j[1], path)};
  fail(path, bad);
}

Leaf read_leaf(const json& j, const std::string& path, const Vocab& fixed_vocab) {
  if (j.is_object()) {
    if (j.size() != 1 || !j.contains("fixed_value"))
      fail(path, "expected a span, a text or {\"fixed_value\": ...}");
    const json& v = j["fixed_value"];
    if (v.is_string()) {
      std::string s = v.get<std::string>();
      if (s.size() > 1 && s[0] == '_') s.erase(0, 1);
      return Leaf::of_fixed(s);
    }
    if (v.is_number()) return Leaf::of_fixed(v.dump());
    fail(at_key(path, "fixed_value"), "expected a string, got " + type_name(v));
  }
  if (j.is_array()) {
    // legacy multi-part spans [[a, b], [c, d]] cover first start .. last end
    if (!j.empty() && j[0].is_array() && std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_array(); })) {
      bool pairs = std::all_of(j.begin(), j.end(), [](const json& e) { return e.size() == 2 && e[0].is_number(); });
      if (pairs && !j[0][1].is_array()) {
        Leaf leaf = Leaf::of_span(0, span_int(j.front()[0], path), span_int(j.back()[1], path));
        return leaf;
      }
    }
    Span s = read_span_array(j, path);
    return Leaf{s, "", false};
  }
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (fixed_vocab.count(s)) return Leaf::of_fixed(s);
    // legacy leading underscore ("_SELF")
    if (s.size() > 1 && s[0] == '_' && fixed_vocab.count(s.substr(1))) return Leaf::of_fixed(s.substr(1));
    return Leaf::of_text(s);
  }
  if (j.is_number()) return Leaf::of_text(j.dump());
  fail(path, "expected a span, a text or a fixed value, got " + type_name(j));
}

// --- the reader ---------------------------------------------------------------------------------

Filters read_filters(const json& j, const std::string& path, const char* same_default);
ReferenceObject read_reference_object(const json& j, const std::string& path);
Location read_location(const json& j, const std::string& path);
Attribute read_attribute(const json& j, const std::string& path);
Condition read_condition(const json& j, const std::string& path);

Triple read_triple(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"pred_text", "pred", "obj_text", "subj_text", "obj", "subj"});
  Triple t;
  if (j.contains("pred_text"))
    t.pred_text = expect_string(j["pred_text"], at_key(path, "pred_text"));
  else if (j.contains("pred"))
    t.pred_text = expect_string(j["pred"], at_key(path, "pred"));
  else
    fail(path, "a triple needs pred_text");
  auto side = [&](const char* text_key, const char* node_key, std::optional<Leaf>& leaf, Box<Filters>& node) {
    if (j.contains(text_key)) leaf = read_leaf(j[text_key], at_key(path, text_key), kTripleValues);
    if (j.contains(node_key)) {
      const json& v = j[node_key];
      if (v.is_object() && v.size() == 1 && v.contains("filters"))  // {"filters": FILTERS}, as a reference object writes it
        node = read_filters(v["filters"], at_key(at_key(path, node_key), "filters"), "DISALLOWED");
      else if (v.is_object() && !v.contains("fixed_value"))
        node = read_filters(v, at_key(path, node_key), "DISALLOWED");
      else
        leaf = read_leaf(v, at_key(path, node_key), kTripleValues);
    }
  };
  side("obj_text", "obj", t.obj_text, t.obj);
  side("subj_text", "subj", t.subj_text, t.subj);
  if (!t.obj_text && !t.subj_text && !t.obj && !t.subj) fail(path, "a triple needs obj_text or subj_text");
  return t;
}

std::vector<Triple> read_triples(const json& j, const std::string& path) {
  if (!j.is_array()) fail(path, "expected a list of triples, got " + type_name(j));
  std::vector<Triple> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(read_triple(j[i], at_index(path, i)));
  return out;
}

LinearExtent read_linear_extent(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"relative_direction", "frame", "has_measure", "source", "destination"});
  LinearExtent e;
  if (j.contains("relative_direction"))
    e.relative_direction = enum_value(j["relative_direction"], at_key(path, "relative_direction"), kExtentDirections);
  if (j.contains("frame")) {
    const json& f = j["frame"];
    const std::string fp = at_key(path, "frame");
    if (f.is_object() && f.contains("player_span")) {
      check_keys(f, fp, {"player_span"});
      e.frame = read_leaf(f["player_span"], at_key(fp, "player_span"), kNone);
    } else if (f.is_string()) {
      e.frame = Leaf::of_fixed(enum_value(f, fp, kFrames));
    } else {
      e.frame = read_leaf(f, fp, kFrames);
      if (!e.frame->fixed || !kFrames.count(e.frame->text)) fail(fp, "expected SPEAKER, AGENT, ABSOLUTE or {\"player_span\": ...}");
    }
  }
  if (j.contains("has_measure")) e.has_measure = read_leaf(j["has_measure"], at_key(path, "has_measure"), kNone);
  for (const char* key : {"source", "destination"}) {
    if (!j.contains(key)) continue;
    const json& v = j[key];
    const std::string kp = at_key(path, key);
    expect_object(v, kp);
    Box<ReferenceObject>& target = std::string(key) == "source" ? e.source : e.destination;
    if (v.contains("reference_object")) {
      check_keys(v, kp, {"reference_object"});
      target = read_reference_object(v["reference_object"], at_key(kp, "reference_object"));
    } else {
      target = read_reference_object(v, kp);  // legacy: the reference object itself
    }
  }
  return e;
}

Attribute read_attribute(const json& j, const std::string& path) {
  Attribute a;
  if (j.is_string()) {
    a.kind = Attribute::Kind::kName;
    a.name = enum_value(j, path, kAttributes, true);
    return a;
  }
  expect_object(j, path);
  check_keys(j, path, {"num_blocks", "linear_extent", "task_info"});
  if (j.size() != 1) fail(path, "expected one of num_blocks, linear_extent, task_info");
  if (j.contains("num_blocks")) {
    const std::string np = at_key(path, "num_blocks");
    const json& n = j["num_blocks"];
    expect_object(n, np);
    check_keys(n, np, {"block_filters"});
    a.kind = Attribute::Kind::kNumBlocks;
    a.block_filters = n.contains("block_filters") ? read_filters(n["block_filters"], at_key(np, "block_filters"), "DISALLOWED")
                                                  : Filters{};
  } else if (j.contains("linear_extent")) {
    a.kind = Attribute::Kind::kLinearExtent;
    a.linear_extent = read_linear_extent(j["linear_extent"], at_key(path, "linear_extent"));
  } else {
    const std::string tp = at_key(path, "task_info");
    const json& t = j["task_info"];
    expect_object(t, tp);
    check_keys(t, tp, {"reference_object"});
    if (!t.contains("reference_object")) fail(tp, "missing reference_object");
    a.kind = Attribute::Kind::kTaskInfo;
    const json& ro = t["reference_object"];
    const std::string rp = at_key(tp, "reference_object");
    if (ro.is_object() && ro.contains("attribute")) {
      check_keys(ro, rp, {"attribute"});
      a.task_info = read_attribute(ro["attribute"], at_key(rp, "attribute"));
    } else {
      a.task_info = read_attribute(ro, rp);
    }
  }
  return a;
}

ValueExtractor read_value_extractor(const json& j, const std::string& path) {
  ValueExtractor v;
  if (j.is_object() && j.contains("filters")) {
    check_keys(j, path, {"filters"});
    v.filters = read_filters(j["filters"], at_key(path, "filters"), "DISALLOWED");
  } else if (j.is_object() && j.contains("attribute")) {
    check_keys(j, path, {"attribute"});
    v.attribute = read_attribute(j["attribute"], at_key(path, "attribute"));
  } else {
    v.leaf = read_leaf(j, path, kNone);
  }
  return v;
}

ComparatorInput read_comparator_input(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"value_extractor", "filters", "value", "attribute"});
  if (j.size() != 1) fail(path, "expected exactly one of value_extractor, filters, value");
  ComparatorInput in;
  if (j.contains("value_extractor")) {
    in.form = ComparatorInput::Form::kValueExtractor;
    in.value = read_value_extractor(j["value_extractor"], at_key(path, "value_extractor"));
  } else if (j.contains("filters")) {
    in.form = ComparatorInput::Form::kFilters;
    in.value.filters = read_filters(j["filters"], at_key(path, "filters"), "DISALLOWED");
  } else if (j.contains("attribute")) {
    in.form = ComparatorInput::Form::kValueExtractor;
    in.value.attribute = read_attribute(j["attribute"], at_key(path, "attribute"));
  } else {
    in.form = ComparatorInput::Form::kValue;
    in.value.leaf = read_leaf(j["value"], at_key(path, "value"), kNone);
  }
  return in;
}

Comparator read_comparator(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"input_left", "input_right", "comparison_type", "comparison_measure", "set_comparison"});
  Comparator c;
  if (j.contains("input_left")) c.input_left = read_comparator_input(j["input_left"], at_key(path, "input_left"));
  if (j.contains("input_right")) c.input_right = read_comparator_input(j["input_right"], at_key(path, "input_right"));
  if (j.contains("comparison_type")) {
    const json& t = j["comparison_type"];
    const std::string tp = at_key(path, "comparison_type");
    if (t.is_string()) {
      c.comparison_type = enum_value(t, tp, kComparisons);
    } else {
      expect_object(t, tp);
      check_keys(t, tp, {"close_tolerance", "modulus"});
      if (t.contains("close_tolerance"))
        c.close_tolerance = read_leaf(t["close_tolerance"], at_key(tp, "close_tolerance"), kDefault);
      if (t.contains("modulus")) c.modulus = read_leaf(t["modulus"], at_key(tp, "modulus"), kDefault);
      if (c.close_tolerance && c.modulus)
        c.comparison_type = "MOD_CLOSE";
      else if (c.modulus)
        c.comparison_type = "MOD_EQUAL";
      else if (c.close_tolerance)
        c.comparison_type = "CLOSE_TO";
      else
        fail(tp, "expected close_tolerance or modulus");
    }
  }
  if (j.contains("comparison_measure"))
    c.comparison_measure = read_leaf(j["comparison_measure"], at_key(path, "comparison_measure"), kNone);
  if (j.contains("set_comparison"))
    c.set_comparison = enum_value(j["set_comparison"], at_key(path, "set_comparison"), kSetComparisons);
  return c;
}

Selector& selector_of(Filters& f) {
  if (!f.selector) f.selector = Selector{};
  return *f.selector;
}

// Legacy `repeat` on a query: ALL → return_quantity ALL, FOR → return_quantity.random + same.
void apply_repeat(const json& j, const std::string& path, Filters& f, const char* same_default,
                  std::optional<Repeat>* keep_dir) {
  expect_object(j, path);
  check_keys(j, path, {"repeat_key", "repeat_count", "repeat_dir", "stop_condition"});
  std::string key = j.contains("repeat_key") ? enum_value(j["repeat_key"], at_key(path, "repeat_key"), {"ALL", "FOR"}) : "";
  if (key == "ALL") {
    selector_of(f).all = true;
  } else if (key == "FOR") {
    if (!j.contains("repeat_count")) fail(path, "repeat FOR needs repeat_count");
    Selector& s = selector_of(f);
    s.random = read_leaf(j["repeat_count"], at_key(path, "repeat_count"), kNone);
    if (!s.same) s.same = same_default;
  }
  if (j.contains("repeat_dir")) {
    Repeat r;
    r.repeat_dir = enum_value(j["repeat_dir"], at_key(path, "repeat_dir"), kRepeatDirs);
    if (keep_dir)
      *keep_dir = r;
    else
      f.repeat = r;
  }
}

Selector read_selector(const json& j, const std::string& path, Selector base) {
  expect_object(j, path);
  check_keys(j, path, {"argval", "location", "return_quantity", "same"});
  Selector s = std::move(base);
  auto read_argval = [&](const json& a, const std::string& ap) {
    expect_object(a, ap);
    check_keys(a, ap, {"polarity", "ordinal", "quantity"});
    Argval v;
    if (a.contains("polarity")) v.polarity = enum_value(a["polarity"], at_key(ap, "polarity"), kPolarity);
    if (a.contains("ordinal")) v.ordinal = read_leaf(a["ordinal"], at_key(ap, "ordinal"), kOrdinals);
    if (a.contains("quantity")) {
      const json& q = a["quantity"];
      const std::string qp = at_key(ap, "quantity");
      if (q.is_object() && q.contains("attribute")) {
        check_keys(q, qp, {"attribute"});
        v.quantity = read_attribute(q["attribute"], at_key(qp, "attribute"));
      } else {
        v.quantity = read_attribute(q, qp);  // legacy: the attribute itself
      }
    }
    return v;
  };
  if (j.contains("argval")) s.argval = read_argval(j["argval"], at_key(path, "argval"));
  if (j.contains("return_quantity")) {
    const json& q = j["return_quantity"];
    const std::string qp = at_key(path, "return_quantity");
    if (q.is_string()) {
      enum_value(q, qp, {"ALL"});
      s.all = true;
    } else {
      expect_object(q, qp);
      check_keys(q, qp, {"random", "argval"});
      if (q.contains("random")) s.random = read_leaf(q["random"], at_key(qp, "random"), kNone);
      if (q.contains("argval")) s.argval = read_argval(q["argval"], at_key(qp, "argval"));
      if (!s.random && !s.argval) fail(qp, "expected \"ALL\", random or argval");
    }
  }
  if (j.contains("same")) s.same = enum_value(j["same"], at_key(path, "same"), kSame);
  if (j.contains("location")) s.location = read_location(j["location"], at_key(path, "location"));
  return s;
}

bool is_property_key(const std::string& key) { return key.rfind("has_", 0) == 0; }

Filters read_filters(const json& j, const std::string& path, const char* same_default) {
  expect_object(j, path);
  Filters f;
  for (const auto& [key, value] : j.items()) {
    const std::string kp = at_key(path, key);
    if (key == "output") {
      if (value.is_string()) {
        const std::string o = enum_value(value, kp, {"MEMORY", "COUNT"}, true);
        f.output = Output{o == "COUNT" ? Output::Kind::kCount : Output::Kind::kMemory, {}};
      } else {
        expect_object(value, kp);
        check_keys(value, kp, {"attribute"});
        if (!value.contains("attribute")) fail(kp, "expected \"MEMORY\", \"COUNT\" or {\"attribute\": ...}");
        f.output = Output{Output::Kind::kAttribute, read_attribute(value["attribute"], at_key(kp, "attribute"))};
      }
    } else if (key == "memory_type") {
      f.memory_type = enum_value(value, kp, kMemoryTypes);
    } else if (key == "contains_coreference") {
      f.contains_coreference = enum_value(value, kp, kCoref);
    } else if (key == "triples") {
      auto t = read_triples(value, kp);
      f.triples.insert(f.triples.end(), t.begin(), t.end());
    } else if (key == "selector") {
      // merged after the loop so legacy keys may come in any order
    } else if (key == "comparator") {
      if (value.is_array()) {
        for (std::size_t i = 0; i < value.size(); ++i) f.comparator.push_back(read_comparator(value[i], at_index(kp, i)));
      } else {
        f.comparator.push_back(read_comparator(value, kp));
      }
    } else if (key == "author") {
      f.author = read_leaf(value, kp, kAuthors);
    } else if (key == "special") {
      f.special = read_leaf(value, kp, kThis);
    } else if (key == "repeat") {
      apply_repeat(value, kp, f, same_default, nullptr);
    } else if (key == "location") {
      selector_of(f).location = read_location(value, kp);  // legacy filters.location
    } else if (key == "argval") {
      json wrapped = {{"argval", value}};
      f.selector = read_selector(wrapped, path, f.selector ? *f.selector : Selector{});
    } else if (is_property_key(key)) {
      Triple t;  // legacy property directly on the query
      t.pred_text = key;
      t.obj_text = read_leaf(value, kp, kTripleValues);
      f.triples.push_back(std::move(t));
    } else {
      fail(kp, "unknown key");
    }
  }
  if (j.contains("selector")) f.selector = read_selector(j["selector"], at_key(path, "selector"), f.selector ? *f.selector : Selector{});
  return f;
}

ReferenceObject read_reference_object(const json& j, const std::string& path) {
  expect_object(j, path);
  ReferenceObject r;
  json legacy = json::object();  // properties written directly on the reference object (2019)
  for (const auto& [key, value] : j.items()) {
    const std::string kp = at_key(path, key);
    if (key == "special_reference") {
      if (value.is_string()) {
        r.special_reference = Leaf::of_fixed(enum_value(value, kp, kSpecialRefs));
      } else {
        expect_object(value, kp);
        if (value.contains("coordinates_span")) {
          check_keys(value, kp, {"coordinates_span"});
          r.coordinates_span = read_leaf(value["coordinates_span"], at_key(kp, "coordinates_span"), kNone);
        } else {
          check_keys(value, kp, {"fixed_value"});
          if (!value.contains("fixed_value")) fail(kp, "expected {\"fixed_value\": ...} or {\"coordinates_span\": ...}");
          r.special_reference = Leaf::of_fixed(enum_value(value["fixed_value"], at_key(kp, "fixed_value"), kSpecialRefs));
        }
      }
    } else if (key == "filters") {
      // merged below
    } else if (key == "text_span") {
      r.text_span = read_leaf(value, kp, kNone);
    } else if (key == "contains_coreference") {
      r.contains_coreference = enum_value(value, kp, kCoref);
    } else if (is_property_key(key) || key == "repeat" || key == "location" ||
               key == "triples") {
      legacy[key] = value;
    } else {
      fail(kp, "unknown key");
    }
  }
  if (j.contains("filters")) {
    const json& fj = j["filters"];
    expect_object(fj, at_key(path, "filters"));
    json merged = fj;
    for (const auto& [k, v] : legacy.items()) merged[k] = v;
    r.filters = read_filters(merged, at_key(path, "filters"), "DISALLOWED");
  } else if (!legacy.empty()) {
    r.filters = read_filters(legacy, path, "DISALLOWED");
  }
  return r;
}

Location read_location(const json& j, const std::string& path) {
  Location l;
  if (j.is_string()) {
    enum_value(j, path, {"OTHER"});
    l.other = true;
    return l;
  }
  expect_object(j, path);
  check_keys(j, path, {"text_span", "steps", "has_measure", "contains_coreference", "relative_direction",
                       "reference_object", "reference_object_1", "reference_object_2", "location_type",
                       "coordinates"});
  if (j.contains("text_span")) l.text_span = read_leaf(j["text_span"], at_key(path, "text_span"), kNone);
  if (j.contains("steps")) l.steps = read_leaf(j["steps"], at_key(path, "steps"), kNone);
  if (j.contains("has_measure")) l.has_measure = read_leaf(j["has_measure"], at_key(path, "has_measure"), kNone);
  if (j.contains("contains_coreference"))
    l.contains_coreference = enum_value(j["contains_coreference"], at_key(path, "contains_coreference"), kCoref);
  if (j.contains("relative_direction"))
    l.relative_direction = enum_value(j["relative_direction"], at_key(path, "relative_direction"), kDirections);
  if (j.contains("reference_object")) l.reference_object = read_reference_object(j["reference_object"], at_key(path, "reference_object"));
  if (j.contains("reference_object_1")) l.reference_object_1 = read_reference_object(j["reference_object_1"], at_key(path, "reference_object_1"));
  if (j.contains("reference_object_2")) l.reference_object_2 = read_reference_object(j["reference_object_2"], at_key(path, "reference_object_2"));
  if (j.contains("location_type")) {
    // legacy: location_type names the special reference
    const std::string lp = at_key(path, "location_type");
    const std::string t = enum_value(j["location_type"], lp,
                                     {"SPEAKER_LOOK", "AGENT_POS", "SPEAKER_POS", "COORDINATES", "REFERENCE_OBJECT"});
    if (t == "COORDINATES") {
      if (!j.contains("coordinates")) fail(lp, "COORDINATES needs a coordinates span");
      l.reference_object.emplace().coordinates_span = read_leaf(j["coordinates"], at_key(path, "coordinates"), kNone);
    } else if (t != "REFERENCE_OBJECT") {
      const std::string special = t == "SPEAKER_LOOK" ? "SPEAKER_LOOK" : t == "AGENT_POS" ? "AGENT" : "SPEAKER";
      l.reference_object.emplace().special_reference = Leaf::of_fixed(special);
    }
  } else if (j.contains("coordinates")) {
    l.reference_object.emplace().coordinates_span = read_leaf(j["coordinates"], at_key(path, "coordinates"), kNone);
  }
  return l;
}

Condition read_condition(const json& j, const std::string& path) {
  Condition c;
  if (j.is_string()) {  // bare-string condition ("NEVER")
    c.condition_type = enum_value(j, path, kConditionTypes);
    return c;
  }
  expect_object(j, path);
  check_keys(j, path, {"condition_type", "condition", "block_type", "comparator", "special_time_event", "event",
                       "and_condition", "or_condition", "not_condition", "memory_exists", "memory_modified",
                       "condition_span"});
  if (!j.contains("condition_type")) fail(path, "missing condition_type");
  c.condition_type = enum_value(j["condition_type"], at_key(path, "condition_type"), kConditionTypes);
  const std::string& t = c.condition_type;
  auto only = [&](const char* key, bool allowed) {
    if (j.contains(key) && !allowed) fail(at_key(path, key), "not allowed in a " + t + " condition");
  };
  only("block_type", t == "ADJACENT_TO_BLOCK_TYPE");
  only("comparator", t == "TIME");
  only("special_time_event", t == "TIME");
  only("event", t == "TIME");
  only("and_condition", t == "AND");
  only("or_condition", t == "OR");
  only("not_condition", t == "NOT");
  only("memory_exists", t == "MEMORY");
  only("memory_modified", t == "MEMORY");
  only("condition", t == "COMPARATOR" || t == "MEMORY" || t == "ACTION" || t == "TIME");
  if (j.contains("block_type")) c.block_type = read_leaf(j["block_type"], at_key(path, "block_type"), kNone);
  if (j.contains("condition_span")) c.condition_span = read_leaf(j["condition_span"], at_key(path, "condition_span"), kNone);
  if (t == "COMPARATOR") {
    if (!j.contains("condition")) fail(path, "a COMPARATOR condition needs condition");
    c.comparator = read_comparator(j["condition"], at_key(path, "condition"));
  }
  if (t == "TIME") {
    if (j.contains("comparator")) c.comparator = read_comparator(j["comparator"], at_key(path, "comparator"));
    if (j.contains("condition")) {  // HEAD data nests it: condition.comparator
      const json& inner = j["condition"];
      const std::string ip = at_key(path, "condition");
      expect_object(inner, ip);
      check_keys(inner, ip, {"comparator", "special_time_event"});
      if (inner.contains("comparator")) c.comparator = read_comparator(inner["comparator"], at_key(ip, "comparator"));
      if (inner.contains("special_time_event"))
        c.special_time_event = enum_value(inner["special_time_event"], at_key(ip, "special_time_event"), kTimeEvents);
    }
    if (j.contains("special_time_event"))
      c.special_time_event = enum_value(j["special_time_event"], at_key(path, "special_time_event"), kTimeEvents);
    if (j.contains("event")) c.event = read_condition(j["event"], at_key(path, "event"));
    if (!c.comparator && !c.special_time_event) fail(path, "a TIME condition needs comparator or special_time_event");
  }
  if (t == "AND" || t == "OR" || t == "NOT") {
    const std::string key = t == "AND" ? "and_condition" : t == "OR" ? "or_condition" : "not_condition";
    if (!j.contains(key)) fail(path, "a " + t + " condition needs " + key);
    const json& v = j[key];
    const std::string kp = at_key(path, key);
    if (v.is_array()) {
      for (std::size_t i = 0; i < v.size(); ++i) c.children.push_back(read_condition(v[i], at_index(kp, i)));
    } else {
      c.children.push_back(read_condition(v, kp));
    }
    if (t == "NOT" && c.children.size() != 1) fail(kp, "NOT takes exactly one condition");
    if (t != "NOT" && c.children.empty()) fail(kp, "expected at least one condition");
  }
  if (t == "MEMORY") {
    json m = j.contains("condition") ? j["condition"] : j;
    const std::string mp = j.contains("condition") ? at_key(path, "condition") : path;
    expect_object(m, mp);
    if (m.contains("memory_exists")) c.memory_exists = read_filters(m["memory_exists"], at_key(mp, "memory_exists"), "DISALLOWED");
    if (m.contains("memory_modified")) c.memory_modified = read_filters(m["memory_modified"], at_key(mp, "memory_modified"), "DISALLOWED");
    if (j.contains("condition")) check_keys(m, mp, {"memory_exists", "memory_modified"});
    if (!c.memory_exists && !c.memory_modified) fail(path, "a MEMORY condition needs memory_exists or memory_modified");
  }
  if (t == "ACTION") {
    if (!j.contains("condition")) fail(path, "an ACTION condition needs condition");
    c.action_filters = read_filters(j["condition"], at_key(path, "condition"), "DISALLOWED");
  }
  return c;
}

Schematic read_schematic(const json& j, const std::string& path) {
  expect_object(j, path);
  Schematic s;
  json legacy = json::object();
  for (const auto& [key, value] : j.items()) {
    const std::string kp = at_key(path, key);
    if (key == "filters" || key == "repeat") continue;
    if (key == "text_span") {
      s.text_span = read_leaf(value, kp, kNone);
    } else if (key == "triples" || is_property_key(key)) {
      legacy[key] = value;  // legacy schematic triples
    } else {
      fail(kp, "unknown key");
    }
  }
  json merged = j.contains("filters") ? j["filters"] : json::object();
  expect_object(merged, at_key(path, "filters"));
  for (const auto& [k, v] : legacy.items()) {
    if (k == "triples" && merged.contains("triples") && merged["triples"].is_array() && v.is_array())
      for (const auto& t : v) merged["triples"].push_back(t);
    else
      merged[k] = v;
  }
  Filters f = read_filters(merged, at_key(path, "filters"), "ALLOWED");
  if (j.contains("repeat")) apply_repeat(j["repeat"], at_key(path, "repeat"), f, "ALLOWED", &s.repeat);
  s.filters = std::move(f);
  return s;
}

std::optional<Leaf> read_angle(const json& j, const std::string& path) {
  if (j.is_object() && j.contains("angle")) {  // legacy {"angle": x}
    check_keys(j, path, {"angle"});
    Leaf l = read_leaf(j["angle"], at_key(path, "angle"), kAngles);
    l.fixed = true;
    return l;
  }
  if (j.is_object() && j.contains("yaw_span")) {  // legacy {"yaw_span": s}
    check_keys(j, path, {"yaw_span"});
    return read_leaf(j["yaw_span"], at_key(path, "yaw_span"), kNone);
  }
  if (j.is_object() && j.contains("pitch_span")) {
    check_keys(j, path, {"pitch_span"});
    return read_leaf(j["pitch_span"], at_key(path, "pitch_span"), kNone);
  }
  return read_leaf(j, path, kAngles);
}

Facing read_facing(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"text_span", "yaw_pitch", "yaw", "pitch", "relative_yaw", "relative_pitch", "location"});
  Facing f;
  if (j.contains("text_span")) f.text_span = read_leaf(j["text_span"], at_key(path, "text_span"), kNone);
  if (j.contains("yaw_pitch")) f.yaw_pitch = read_leaf(j["yaw_pitch"], at_key(path, "yaw_pitch"), kNone);
  if (j.contains("yaw")) f.yaw = read_leaf(j["yaw"], at_key(path, "yaw"), kNone);
  if (j.contains("pitch")) f.pitch = read_leaf(j["pitch"], at_key(path, "pitch"), kNone);
  if (j.contains("relative_yaw")) f.relative_yaw = read_angle(j["relative_yaw"], at_key(path, "relative_yaw"));
  if (j.contains("relative_pitch")) f.relative_pitch = read_angle(j["relative_pitch"], at_key(path, "relative_pitch"));
  if (j.contains("location")) f.location = read_location(j["location"], at_key(path, "location"));
  return f;
}

DanceType read_dance_type(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"filters", "point", "look_turn", "body_turn", "dance_type_name", "dance_type_tag",
                       "dance_type_span"});
  DanceType d;
  json filters = j.contains("filters") ? j["filters"] : json::object();
  expect_object(filters, at_key(path, "filters"));
  auto add_triple = [&](const char* key, const char* pred) {
    if (!j.contains(key)) return;
    if (!filters.contains("triples")) filters["triples"] = json::array();
    filters["triples"].push_back({{"pred_text", pred}, {"obj_text", j[key]}});
  };
  add_triple("dance_type_name", "has_name");
  add_triple("dance_type_span", "has_name");
  add_triple("dance_type_tag", "has_tag");
  if (j.contains("filters") || !filters.empty()) d.filters = read_filters(filters, at_key(path, "filters"), "DISALLOWED");
  if (j.contains("point")) d.point = read_facing(j["point"], at_key(path, "point"));
  if (j.contains("look_turn")) d.look_turn = read_facing(j["look_turn"], at_key(path, "look_turn"));
  if (j.contains("body_turn")) d.body_turn = read_facing(j["body_turn"], at_key(path, "body_turn"));
  return d;
}

// Keys each action type accepts (besides action_type); legacy keys are converted before this check.
const Vocab& allowed_action_keys(ActionType t) {
  static const Vocab kMove = {"location", "stop_condition", "remove_condition", "replace"};
  static const Vocab kBuild = {"location", "schematic", "reference_object", "replace", "repeat"};
  static const Vocab kDestroy = {"reference_object", "replace"};
  static const Vocab kDig = {"location", "schematic", "stop_condition", "repeat", "replace"};
  static const Vocab kFill = {"schematic", "reference_object", "replace"};
  static const Vocab kSpawn = {"reference_object", "location", "replace", "repeat"};
  static const Vocab kFreebuild = {"reference_object", "location", "replace"};
  static const Vocab kDance = {"location", "dance_type", "stop_condition", "remove_condition", "replace", "dance_pattern"};
  static const Vocab kGet = {"reference_object", "receiver", "repeat", "replace"};
  static const Vocab kScout = {"reference_object", "location", "replace"};
  static const Vocab kControl = {"target_action_type", "replace"};
  static const Vocab kOther = {"reference_object", "location", "repeat", "replace"};
  static const Vocab kModify = {"reference_object", "modify_dict", "location", "replace"};
  static const Vocab kDrop = {"reference_object", "location", "replace"};
  switch (t) {
    case ActionType::kMove: return kMove;
    case ActionType::kBuild: return kBuild;
    case ActionType::kDestroy: return kDestroy;
    case ActionType::kDig: return kDig;
    case ActionType::kFill: return kFill;
    case ActionType::kSpawn: return kSpawn;
    case ActionType::kFreebuild: return kFreebuild;
    case ActionType::kDance: return kDance;
    case ActionType::kGet: return kGet;
    case ActionType::kScout: return kScout;
    case ActionType::kStop:
    case ActionType::kResume:
    case ActionType::kUndo: return kControl;
    case ActionType::kOtherAction: return kOther;
    case ActionType::kModify: return kModify;
    case ActionType::kDrop: return kDrop;
  }
  return kOther;
}

Action read_action(json j, const std::string& path) {
  expect_object(j, path);
  if (!j.contains("action_type")) fail(path, "missing action_type");
  const std::string tp = at_key(path, "action_type");
  std::string name = expect_string(j["action_type"], tp);
  if (name == "COPY") {  // legacy: BUILD with a reference object
    name = "BUILD";
  }
  auto type = action_type_from_string(name);
  if (!type) fail(tp, "unknown value \"" + j["action_type"].get<std::string>() + "\"");
  Action a;
  a.action_type = *type;
  j.erase("action_type");

  // legacy conversions
  if (a.action_type == ActionType::kFill && (j.contains("triples") || j.contains("has_block_type"))) {
    json& s = j["schematic"];
    if (!s.is_object()) s = json::object();
    if (j.contains("triples")) {
      s["triples"] = j["triples"];
      j.erase("triples");
    }
    if (j.contains("has_block_type")) {
      s["has_block_type"] = j["has_block_type"];
      j.erase("has_block_type");
    }
  }
  if (j.contains("dance_type_name") || j.contains("dance_type_tag") || j.contains("dance_type_span")) {
    json& d = j["dance_type"];
    if (!d.is_object()) d = json::object();
    for (const char* k : {"dance_type_name", "dance_type_tag", "dance_type_span"})
      if (j.contains(k)) {
        d[k] = j[k];
        j.erase(k);
      }
  }
  if ((a.action_type == ActionType::kFill || a.action_type == ActionType::kDestroy) && j.contains("location")) {
    // legacy: the location of a FILL/DESTROY restricts its reference object
    json& r = j["reference_object"];
    if (!r.is_object()) r = json::object();
    if (!r.contains("filters")) r["filters"] = json::object();
    if (r["filters"].is_object()) r["filters"]["location"] = j["location"];
    j.erase("location");
  }
  std::optional<json> legacy_repeat;
  if (j.contains("repeat") && j["repeat"].is_object() && j["repeat"].contains("repeat_key") &&
      (j["repeat"]["repeat_key"] == "FOR" || j["repeat"]["repeat_key"] == "ALL")) {
    legacy_repeat = j["repeat"];
    j.erase("repeat");
  }

  const Vocab& allowed = allowed_action_keys(a.action_type);
  for (const auto& [key, value] : j.items()) {
    if (!allowed.count(key)) {
      static const Vocab kKnown = {"location", "reference_object", "schematic", "stop_condition", "remove_condition",
                                   "dance_type", "receiver", "target_action_type", "repeat", "dance_pattern",
                                   "replace", "modify_dict"};
      fail(at_key(path, key), kKnown.count(key) ? std::string("not allowed in a ") + to_string(a.action_type) + " action"
                                                : std::string("unknown key"));
    }
  }
  if (j.contains("location")) a.location = read_location(j["location"], at_key(path, "location"));
  if (j.contains("reference_object")) a.reference_object = read_reference_object(j["reference_object"], at_key(path, "reference_object"));
  if (j.contains("schematic")) a.schematic = read_schematic(j["schematic"], at_key(path, "schematic"));
  if (j.contains("stop_condition")) a.stop_condition = read_condition(j["stop_condition"], at_key(path, "stop_condition"));
  if (j.contains("remove_condition")) a.remove_condition = read_condition(j["remove_condition"], at_key(path, "remove_condition"));
  if (j.contains("dance_type")) a.dance_type = read_dance_type(j["dance_type"], at_key(path, "dance_type"));
  if (j.contains("receiver")) {
    const json& r = j["receiver"];
    const std::string rp = at_key(path, "receiver");
    expect_object(r, rp);
    check_keys(r, rp, {"reference_object", "location"});
    if (r.size() != 1) fail(rp, "expected exactly one of reference_object, location");
    Receiver rec;
    if (r.contains("reference_object")) rec.reference_object = read_reference_object(r["reference_object"], at_key(rp, "reference_object"));
    if (r.contains("location")) rec.location = read_location(r["location"], at_key(rp, "location"));
    a.receiver = std::move(rec);
  }
  if (j.contains("target_action_type")) a.target_action_type = read_leaf(j["target_action_type"], at_key(path, "target_action_type"), kActionNames);
  if (j.contains("repeat")) {
    const json& r = j["repeat"];
    const std::string rp = at_key(path, "repeat");
    expect_object(r, rp);
    check_keys(r, rp, {"repeat_key", "repeat_dir"});
    Repeat rep;
    if (r.contains("repeat_key")) rep.repeat_key = enum_value(r["repeat_key"], at_key(rp, "repeat_key"), {"ALL"});
    if (r.contains("repeat_dir")) rep.repeat_dir = enum_value(r["repeat_dir"], at_key(rp, "repeat_dir"), kRepeatDirs);
    a.repeat = rep;
  }
  if (j.contains("dance_pattern")) a.dance_pattern = expect_string(j["dance_pattern"], at_key(path, "dance_pattern"));
  if (j.contains("replace")) {
    if (!j["replace"].is_boolean()) fail(at_key(path, "replace"), "expected a boolean, got " + type_name(j["replace"]));
    a.replace = j["replace"].get<bool>();
  }
  if (j.contains("modify_dict")) {
    expect_object(j["modify_dict"], at_key(path, "modify_dict"));
    a.modify_dict = j["modify_dict"];
  }

  if (legacy_repeat) {
    const std::string rp = at_key(path, "repeat");
    const json& r = *legacy_repeat;
    const bool is_for = r["repeat_key"] == "FOR";
    if (is_for && (a.action_type == ActionType::kMove || a.action_type == ActionType::kDance)) {
      // counted MOVE/DANCE → remove_condition RUN_COUNT == n
      if (!r.contains("repeat_count")) fail(rp, "repeat FOR needs repeat_count");
      Condition c;
      c.condition_type = "COMPARATOR";
      Comparator cmp;
      cmp.comparison_type = "EQUAL";
      ComparatorInput left;
      left.form = ComparatorInput::Form::kFilters;
      Filters run;
      run.output = Output{Output::Kind::kAttribute, Attribute{Attribute::Kind::kName, "RUN_COUNT", {}, {}, {}}};
      run.special = Leaf::of_fixed("THIS");
      left.value.filters = std::move(run);
      ComparatorInput right;
      right.form = ComparatorInput::Form::kValue;
      right.value.leaf = read_leaf(r["repeat_count"], at_key(rp, "repeat_count"), kNone);
      cmp.input_left = std::move(left);
      cmp.input_right = std::move(right);
      c.comparator = std::move(cmp);
      a.remove_condition = std::move(c);
    } else if (a.schematic && a.action_type == ActionType::kBuild) {
      Schematic& s = *a.schematic;
      apply_repeat(r, rp, s.filters.emplace(), "ALLOWED", &s.repeat);
    } else {
      ReferenceObject& ro = a.reference_object.emplace();
      std::optional<Repeat> dir;
      apply_repeat(r, rp, ro.filters.emplace(), "DISALLOWED", &dir);
      if (dir) a.repeat = dir;
    }
  }
  return a;
}

bool is_composite(const json& j) {
  return j.is_object() && j.contains("action_type") && j["action_type"] == "COMPOSITE_ACTION";
}

MemoryData read_memory_data(const json& j, const std::string& path) {
  expect_object(j, path);
  check_keys(j, path, {"memory_type", "reward_value", "triples"});
  MemoryData m;
  if (j.contains("memory_type")) m.memory_type = enum_value(j["memory_type"], at_key(path, "memory_type"), {"REWARD", "TRIPLE"});
  if (j.contains("reward_value")) m.reward_value = enum_value(j["reward_value"], at_key(path, "reward_value"), {"POSITIVE", "NEGATIVE"});
  if (j.contains("triples")) m.triples = read_triples(j["triples"], at_key(path, "triples"));
  return m;
}

}  // namespace

LogicalForm read_logical_form(std::string_view json_text) {
  std::string error;
  auto j = try_parse_json(json_text, error);
  if (!j) throw ParseError("invalid JSON" + std::string(error.rfind("at byte ", 0) == 0 ? " " : ": ") + error);
  return parse_logical_form(*j);
}

Attribute parse_attribute(const nlohmann::json& json, const std::string& path) {
  check_json_depth(json, path);
  if (json.is_object() && json.size() == 1 && json.contains("attribute"))
    return read_attribute(json["attribute"], at_key(path, "attribute"));
  return read_attribute(json, path);
}

Location parse_location(const nlohmann::json& json, const std::string& path) {
  check_json_depth(json, path);
  return read_location(json, path);
}

Filters parse_filters(const nlohmann::json& json, const std::string& path) {
  check_json_depth(json, path);  // the reader recurses once per level
  return read_filters(json, path, "DISALLOWED");
}

LogicalForm parse_logical_form(const nlohmann::json& j) {
  expect_object(j, "");
  check_json_depth(j, "");  // the reader recurses once per level: a tree built elsewhere is bounded here
  if (!j.contains("dialogue_type")) fail("dialogue_type", "missing");
  const std::string dt = enum_value(j["dialogue_type"], "dialogue_type",
                                    {"HUMAN_GIVE_COMMAND", "GET_MEMORY", "PUT_MEMORY", "NOOP", "GET_CAPABILITIES",
                                     "BOT_CAPABILITIES"});
  LogicalForm lf;
  if (dt == "HUMAN_GIVE_COMMAND") {
    lf.dialogue_type = DialogueType::kHumanGiveCommand;
    check_keys(j, "", {"dialogue_type", "action_sequence", "action", "remove_condition"});
    if (j.contains("action_sequence") && j.contains("action")) fail("action", "not allowed next to action_sequence");
    if (j.contains("action_sequence")) {
      const json& seq = j["action_sequence"];
      if (!seq.is_array()) fail("action_sequence", "expected a list of actions, got " + type_name(seq));
      if (seq.empty()) fail("action_sequence", "expected at least one action");
      for (std::size_t i = 0; i < seq.size(); ++i) {
        const std::string p = at_index("action_sequence", i);
        if (is_composite(seq[i])) fail(at_key(p, "action_type"), "COMPOSITE_ACTION cannot nest");
        lf.action_sequence.push_back(read_action(seq[i], p));
      }
    } else if (j.contains("action")) {
      // legacy single action (or COMPOSITE_ACTION holding a sequence)
      const json& a = j["action"];
      if (is_composite(a)) {
        if (!a.contains("action_sequence") || !a["action_sequence"].is_array())
          fail("action.action_sequence", "COMPOSITE_ACTION needs a list of actions");
        for (std::size_t i = 0; i < a["action_sequence"].size(); ++i)
          lf.action_sequence.push_back(read_action(a["action_sequence"][i], at_index("action.action_sequence", i)));
      } else {
        lf.action_sequence.push_back(read_action(a, "action"));
      }
    } else {
      fail("action_sequence", "missing");
    }
    if (j.contains("remove_condition")) lf.remove_condition = read_condition(j["remove_condition"], "remove_condition");
    // canonical placement: a lone action's remove_condition sits at the top level
    if (lf.action_sequence.size() == 1 && lf.action_sequence[0].remove_condition && !lf.remove_condition) {
      lf.remove_condition = std::move(lf.action_sequence[0].remove_condition);
      lf.action_sequence[0].remove_condition.reset();
    }
  } else if (dt == "GET_MEMORY" || dt == "PUT_MEMORY") {
    const bool get = dt == "GET_MEMORY";
    lf.dialogue_type = get ? DialogueType::kGetMemory : DialogueType::kPutMemory;
    if (get)
      check_keys(j, "", {"dialogue_type", "filters", "replace"});
    else
      check_keys(j, "", {"dialogue_type", "filters", "upsert", "replace"});
    if (j.contains("filters")) lf.filters = read_filters(j["filters"], "filters", "DISALLOWED");
    if (j.contains("replace")) {
      if (!j["replace"].is_boolean()) fail("replace", "expected a boolean, got " + type_name(j["replace"]));
      lf.replace = j["replace"].get<bool>();
    }
    if (j.contains("upsert")) {
      const json& u = j["upsert"];
      expect_object(u, "upsert");
      check_keys(u, "upsert", {"memory_data"});
      if (!u.contains("memory_data")) fail("upsert", "missing memory_data");
      lf.upsert = read_memory_data(u["memory_data"], "upsert.memory_data");
    }
    if (get && !lf.filters) fail("filters", "missing");
  } else if (dt == "NOOP") {
    lf.dialogue_type = DialogueType::kNoop;
    check_keys(j, "", {"dialogue_type"});
  } else {
    lf.dialogue_type = DialogueType::kGetCapabilities;
    check_keys(j, "", {"dialogue_type", "action_type"});
    if (j.contains("action_type"))
      lf.capability_action_type = enum_value(j["action_type"], "action_type", {"UNKNOWN", "ANY", "BUILD", "PUT_MEMORY", "GET_MEMORY"});
  }
  return lf;
}

}  // namespace droidlet::dsl
