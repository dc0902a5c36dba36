// The one lowering of the DSL's typed FILTERS (dsl::Filters) onto the memory query IR, and the
// thin JSON front-end that reads FILTERS with the DSL's reader first. The memory module depends
// on the DSL's value types (both sit on layer 1; dsl includes nothing of memory), so a chat's
// logical form, a JSON query in a test and a binding's dict all take the same path.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/filters_parts.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/memory/to_query.hpp"

namespace droidlet::memory {

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& message) { throw ParseError(path + ": " + message); }

std::string at(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string at(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The words of a leaf; a span whose text was never resolved cannot be queried.
const std::string& text_of(const dsl::Leaf& leaf, const std::string& path) {
  if (leaf.span && leaf.text.empty())
    bad(path, "span [" + std::to_string(leaf.span->sentence) + ", [" + std::to_string(leaf.span->start) + ", " +
                  std::to_string(leaf.span->end) + "]] has no text (resolve spans against the chat first)");
  return leaf.text;
}

std::optional<double> as_number(const std::string& s) {
  try {
    std::size_t used = 0;
    double d = std::stod(s, &used);
    if (used == s.size() && std::isfinite(d)) return d;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

double number_of(const dsl::Leaf& leaf, const std::string& path) {
  const std::string& s = text_of(leaf, path);
  if (auto d = as_number(s)) return *d;
  bad(path, "expected a number, got '" + s + "'");
}

std::size_t count_of(const dsl::Leaf& leaf, const std::string& path) {
  const std::string s = upper(text_of(leaf, path));
  static const char* const kOrdinals[] = {"FIRST", "SECOND", "THIRD", "FOURTH", "FIFTH",
                                          "SIXTH", "SEVENTH", "EIGHTH", "NINTH", "TENTH"};
  static const char* const kWords[] = {"ONE", "TWO", "THREE", "FOUR", "FIVE", "SIX", "SEVEN", "EIGHT", "NINE", "TEN"};
  for (std::size_t i = 0; i < 10; ++i)
    if (s == kOrdinals[i] || s == kWords[i]) return i + 1;
  double d = number_of(leaf, path);
  if (d < 1 || d != std::floor(d) || d > 1e9) bad(path, "expected a positive whole number, got '" + leaf.text + "'");
  return static_cast<std::size_t>(d);
}

Eigen::Vector3d coordinates_of(const dsl::Leaf& leaf, const std::string& path) {
  std::string s = text_of(leaf, path);
  for (auto& c : s)
    if (c == ',' || c == '(' || c == ')' || c == '[' || c == ']') c = ' ';
  std::istringstream in(s);
  std::vector<double> xs;
  std::string tok;
  while (in >> tok) {
    auto d = as_number(tok);
    if (!d) bad(path, "expected three numbers, got '" + leaf.text + "'");
    xs.push_back(*d);
  }
  if (xs.size() != 3) bad(path, "expected three coordinates, got " + std::to_string(xs.size()));
  return {xs[0], xs[1], xs[2]};
}

Frame frame_of(const dsl::Leaf& leaf, const std::string& path) {
  if (!leaf.fixed) return Frame::kSpeaker;  // {"player_span": ...}: the named player's frame is the speaker's
  const std::string s = upper(leaf.text);
  if (s == "SPEAKER") return Frame::kSpeaker;
  if (s == "AGENT") return Frame::kAgent;
  if (s == "ABSOLUTE") return Frame::kAbsolute;
  bad(path, "unknown frame '" + leaf.text + "' (SPEAKER, AGENT, ABSOLUTE)");
}

Query lower(const dsl::Filters& f, const std::string& path);
Attribute lower_attribute(const dsl::Attribute& a, const std::string& path);

std::shared_ptr<Query> nested(const dsl::Filters& f, const std::string& path) {
  return std::make_shared<Query>(lower(f, path));
}

void lower_reference_object(const dsl::ReferenceObject& ro, const std::string& path, LocationRef& out) {
  if (ro.coordinates_span) {
    out.kind = LocationRef::Kind::kCoordinates;
    out.coordinates = coordinates_of(*ro.coordinates_span, at(at(path, "special_reference"), "coordinates_span"));
    return;
  }
  if (ro.special_reference) {
    const std::string s = upper(ro.special_reference->text);
    if (s == "SPEAKER") out.kind = LocationRef::Kind::kSpeaker;
    else if (s == "AGENT") out.kind = LocationRef::Kind::kAgent;
    else if (s == "SPEAKER_LOOK") out.kind = LocationRef::Kind::kSpeakerLook;
    else bad(at(path, "special_reference"), "unknown special_reference '" + s + "' (SPEAKER, AGENT, SPEAKER_LOOK, coordinates_span)");
    return;
  }
  if (ro.filters) {
    out.kind = LocationRef::Kind::kFilters;
    out.filters = nested(*ro.filters, at(path, "filters"));
    return;
  }
  if (ro.contains_coreference)
    bad(at(path, "contains_coreference"), "a coreference (\"that one\") must be resolved by the interpreter before querying");
  bad(path, "needs special_reference or filters");
}

LocationRef lower_location(const dsl::Location& loc, const std::string& path) {
  if (loc.other) bad(path, "\"OTHER\" is not a place a query can measure from");
  LocationRef out;
  if (loc.reference_object) lower_reference_object(*loc.reference_object, at(path, "reference_object"), out);
  else if (loc.reference_object_1) lower_reference_object(*loc.reference_object_1, at(path, "reference_object_1"), out);
  else out.kind = LocationRef::Kind::kSpeakerLook;
  if (loc.reference_object_2) {
    out.second = std::make_shared<LocationRef>();
    lower_reference_object(*loc.reference_object_2, at(path, "reference_object_2"), *out.second);
  }
  if (loc.relative_direction) out.relative_direction = *loc.relative_direction;
  if (loc.steps) out.steps = number_of(*loc.steps, at(path, "steps"));
  if (out.relative_direction == "BETWEEN" && !out.second && out.kind != LocationRef::Kind::kFilters)
    bad(path, "BETWEEN needs reference_object_1 and reference_object_2, or a reference_object whose filters match both");
  return out;
}

std::vector<std::string> block_names(const dsl::Filters& bf, const std::string& path) {
  if (bf.selector || !bf.comparator.empty() || bf.output || bf.memory_type || bf.author)
    bad(path, "block_filters may only name block types by triples (has_name / has_colour ...)");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < bf.triples.size(); ++i) {
    const auto& t = bf.triples[i];
    const std::string tp = at(at(path, "triples"), i);
    if (!t.obj_text) bad(tp, "a block filter triple needs obj_text");
    names.push_back(text_of(*t.obj_text, at(tp, "obj_text")));
  }
  return names;
}

Attribute lower_attribute(const dsl::Attribute& a, const std::string& path) {
  Attribute out;
  switch (a.kind) {
    case dsl::Attribute::Kind::kLinearExtent: {
      out.kind = Attribute::Kind::kLinearExtent;
      const std::string p = at(path, "linear_extent");
      if (!a.linear_extent) return out;
      const dsl::LinearExtent& le = *a.linear_extent;
      if (le.relative_direction) out.relative_direction = *le.relative_direction;
      if (le.frame) out.frame = frame_of(*le.frame, at(p, "frame"));
      if (le.source) {
        LocationRef ref;
        lower_reference_object(*le.source, at(at(p, "source"), "reference_object"), ref);
        out.source = ref;
      }
      if (le.destination)
        bad(at(p, "destination"), "a linear_extent to a destination is not supported by memory queries (give a source)");
      return out;
    }
    case dsl::Attribute::Kind::kNumBlocks:
      out.kind = Attribute::Kind::kNumBlocks;
      if (a.block_filters) out.block_names = block_names(*a.block_filters, at(at(path, "num_blocks"), "block_filters"));
      return out;
    case dsl::Attribute::Kind::kTaskInfo: {
      out.kind = Attribute::Kind::kTaskInfo;
      const std::string p = at(at(path, "task_info"), "reference_object");
      if (!a.task_info) bad(p, "needs an attribute");
      out.inner = std::make_shared<Attribute>(lower_attribute(*a.task_info, p));
      return out;
    }
    case dsl::Attribute::Kind::kName:
      break;
  }
  static const std::pair<const char*, Attribute::Kind> kNames[] = {
      {"X", Attribute::Kind::kX}, {"Y", Attribute::Kind::kY}, {"Z", Attribute::Kind::kZ},
      {"HEIGHT", Attribute::Kind::kHeight}, {"WIDTH", Attribute::Kind::kWidth},
      {"SIZE", Attribute::Kind::kSize}, {"COLOUR", Attribute::Kind::kColour},
      {"COLOR", Attribute::Kind::kColour}, {"NAME", Attribute::Kind::kName},
      {"TAG", Attribute::Kind::kTag}, {"REF_TYPE", Attribute::Kind::kRefType},
      {"HEAD_PITCH", Attribute::Kind::kHeadPitch}, {"HEAD_YAW", Attribute::Kind::kHeadYaw},
      {"BODY_YAW", Attribute::Kind::kHeadYaw}, {"BORN_TIME", Attribute::Kind::kBornTime},
      {"MODIFY_TIME", Attribute::Kind::kModifyTime}, {"VISIT_TIME", Attribute::Kind::kVisitTime},
      {"FINISHED_TIME", Attribute::Kind::kFinishedTime}, {"SPEAKER", Attribute::Kind::kSpeaker},
      {"CHAT", Attribute::Kind::kChat}, {"LOGICAL_FORM", Attribute::Kind::kLogicalForm},
      {"LOCATION", Attribute::Kind::kLocation}, {"RUN_COUNT", Attribute::Kind::kRunCount},
      {"CURRENT_TIME", Attribute::Kind::kCurrentTime}};
  const std::string s = upper(a.name);
  for (const auto& [name, kind] : kNames)
    if (s == name) {
      out.kind = kind;
      return out;
    }
  bad(path, "attribute '" + a.name + "' is not supported by memory queries");
}

ValueExpr lower_value(const dsl::ComparatorInput& in, const std::string& path) {
  const char* key = in.form == dsl::ComparatorInput::Form::kFilters ? "filters"
                    : in.form == dsl::ComparatorInput::Form::kValue ? "value"
                                                                     : "value_extractor";
  std::string p = in.form == dsl::ComparatorInput::Form::kFilters ? path : at(path, key);
  ValueExpr out;
  const dsl::ValueExtractor& v = in.value;
  if (v.filters) {
    out.kind = ValueExpr::Kind::kQuery;
    out.query = nested(*v.filters, at(p, "filters"));
  } else if (v.attribute) {
    out.kind = ValueExpr::Kind::kAttribute;
    out.attribute = lower_attribute(*v.attribute, at(p, "attribute"));
  } else if (v.leaf) {
    const std::string& s = text_of(*v.leaf, p);
    if (auto d = as_number(s)) {
      out.kind = ValueExpr::Kind::kNumber;
      out.number = *d;
    } else {
      out.kind = ValueExpr::Kind::kText;
      out.text = s;
    }
  } else {
    bad(p, "expected a value, an attribute or filters");
  }
  return out;
}

Comparator lower_comparator(const dsl::Comparator& c, const std::string& path) {
  Comparator out;
  if (!c.input_left) bad(at(path, "input_left"), "required key is missing");
  if (!c.input_right) bad(at(path, "input_right"), "required key is missing");
  out.left = lower_value(*c.input_left, at(path, "input_left"));
  out.right = lower_value(*c.input_right, at(path, "input_right"));
  const std::string tp = at(path, "comparison_type");
  const std::string type = c.comparison_type.value_or("EQUAL");
  if (type == "EQUAL") out.op = CompareOp::kEqual;
  else if (type == "NOT_EQUAL") out.op = CompareOp::kNotEqual;
  else if (type == "GREATER_THAN") out.op = CompareOp::kGreater;
  else if (type == "LESS_THAN") out.op = CompareOp::kLess;
  else if (type == "GREATER_THAN_EQUAL") out.op = CompareOp::kGreaterEqual;
  else if (type == "LESS_THAN_EQUAL") out.op = CompareOp::kLessEqual;
  else if (type != "CLOSE_TO" && type != "MOD_EQUAL" && type != "MOD_CLOSE") bad(tp, "unknown comparison_type '" + type + "'");
  auto defaulted = [](const dsl::Leaf& l) { return l.fixed && upper(l.text) == "DEFAULT"; };
  if (c.close_tolerance)
    out.close_tolerance = defaulted(*c.close_tolerance) ? 1.0 : number_of(*c.close_tolerance, at(tp, "close_tolerance"));
  if (c.modulus) {
    out.modulus = defaulted(*c.modulus) ? 2.0 : number_of(*c.modulus, at(tp, "modulus"));
    if (*out.modulus == 0) bad(at(tp, "modulus"), "modulus must not be 0");
  }
  if (c.comparison_measure) out.measure = upper(text_of(*c.comparison_measure, at(path, "comparison_measure")));
  if (c.set_comparison) {
    if (*c.set_comparison != "ANY" && *c.set_comparison != "ALL")
      bad(at(path, "set_comparison"), "expected ANY or ALL, got '" + *c.set_comparison + "'");
    out.set_all = *c.set_comparison == "ALL";
  }
  return out;
}

// A location alone means "the one nearest there" (droidlet's argmin-distance selector).
void nearest_to(Selector& sel) {
  sel.quantity = Selector::Quantity::kArgval;
  sel.polarity_max = false;
  sel.ordinal = 1;
  sel.argval_quantity = Attribute{};
  sel.argval_quantity.kind = Attribute::Kind::kLinearExtent;
  sel.argval_quantity.relative_direction = "AWAY";
  sel.argval_quantity.source = *sel.location;
}

Selector lower_selector(const dsl::Selector& s, const std::string& path) {
  Selector sel;
  if (s.argval) {
    const std::string ap = at(at(path, "return_quantity"), "argval");
    sel.quantity = Selector::Quantity::kArgval;
    if (s.argval->polarity) sel.polarity_max = *s.argval->polarity != "MIN";
    if (s.argval->ordinal) sel.ordinal = count_of(*s.argval->ordinal, at(ap, "ordinal"));
    if (!s.argval->quantity) bad(at(ap, "quantity"), "required key is missing");
    sel.argval_quantity = lower_attribute(*s.argval->quantity, at(at(ap, "quantity"), "attribute"));
  } else if (s.random) {
    sel.quantity = Selector::Quantity::kRandom;
    sel.random_n = count_of(*s.random, at(at(path, "return_quantity"), "random"));
  } else {
    sel.quantity = Selector::Quantity::kAll;
  }
  if (s.same) {
    if (*s.same == "ALLOWED") sel.same = Selector::Same::kAllowed;
    else if (*s.same == "REQUIRED") sel.same = Selector::Same::kRequired;
    else sel.same = Selector::Same::kDisallowed;
  }
  if (s.location) {
    sel.location = lower_location(*s.location, at(path, "location"));
    if (!s.all && !s.argval && !s.random) nearest_to(sel);
  }
  return sel;
}

Query lower(const dsl::Filters& f, const std::string& path) {
  Query q;
  if (f.memory_type) {
    const std::string& s = *f.memory_type;
    if (s == "REFERENCE_OBJECT") q.memory_type = MemoryType::kReferenceObject;
    else if (s == "TASKS" || s == "TASK") q.memory_type = MemoryType::kTasks;
    else if (s == "CHAT") q.memory_type = MemoryType::kChat;
    else if (s == "PROGRAM") q.memory_type = MemoryType::kProgram;
    else if (s == "ALL") q.memory_type = MemoryType::kAll;
    else bad(at(path, "memory_type"), "unknown memory_type '" + s + "' (REFERENCE_OBJECT, TASKS, CHAT, PROGRAM, ALL)");
  }
  if (f.output) {
    const std::string op = at(path, "output");
    switch (f.output->kind) {
      case dsl::Output::Kind::kMemory: q.output.kind = Output::Kind::kMemory; break;
      case dsl::Output::Kind::kCount: q.output.kind = Output::Kind::kCount; break;
      case dsl::Output::Kind::kAttribute:
        q.output.kind = Output::Kind::kAttribute;
        if (!f.output->attribute) bad(op, "expected MEMORY, COUNT or {attribute: ...}");
        q.output.attribute = lower_attribute(*f.output->attribute, at(op, "attribute"));
        break;
    }
  }
  for (std::size_t i = 0; i < f.triples.size(); ++i) {
    const dsl::Triple& t = f.triples[i];
    const std::string tp = at(at(path, "triples"), i);
    TriplePattern pat;
    pat.pred_text = t.pred_text;
    if (t.obj_text) pat.obj_text = text_of(*t.obj_text, at(tp, "obj_text"));
    if (t.obj) pat.obj = nested(*t.obj, at(tp, "obj"));
    if (t.subj_text) pat.subj_text = text_of(*t.subj_text, at(tp, "subj_text"));
    if (t.subj) pat.subj = nested(*t.subj, at(tp, "subj"));
    const bool has_obj = pat.obj_text || pat.obj;
    const bool has_subj = pat.subj_text || pat.subj;
    if (!has_obj && !has_subj) bad(tp, "a triple needs an object or a subject");
    if (has_obj && has_subj) bad(tp, "a triple may give an object or a subject, not both");
    if (pat.pred_text.empty()) bad(tp, "empty pred_text");
    if (pat.pred_text == "has_tag" && pat.obj_text && upper(*pat.obj_text) == "SELF") q.include_self = true;
    q.triples.push_back(std::move(pat));
  }
  for (std::size_t i = 0; i < f.comparator.size(); ++i)
    q.comparators.push_back(lower_comparator(f.comparator[i], at(at(path, "comparator"), i)));
  if (f.author) {
    const std::string& s = text_of(*f.author, at(path, "author"));
    const std::string u = upper(s);
    q.author = (u == "AGENT" || u == "SPEAKER") ? u : s;
  }
  if (f.contains_coreference) q.contains_coreference = true;  // "yes" or "resolved"
  if (f.special)
    bad(at(path, "special"), "THIS names the running task of a remove_condition; a memory query cannot use it");
  if (f.repeat && f.repeat->repeat_dir)
    bad(at(at(path, "repeat"), "repeat_dir"), "a direction of repetition belongs to a schematic, not to a memory query");
  if (f.selector) q.selector = lower_selector(*f.selector, at(path, "selector"));
  return q;
}

}  // namespace

Query to_query(const dsl::Filters& filters, const std::string& json_path) { return lower(filters, json_path); }

Query parse_filters(const nlohmann::json& filters, const std::string& json_path) {
  return to_query(dsl::parse_filters(filters, json_path), json_path);
}

Attribute parse_attribute(const nlohmann::json& attribute, const std::string& json_path) {
  return lower_attribute(dsl::parse_attribute(attribute, json_path), json_path);
}

LocationRef parse_location(const nlohmann::json& location, const std::string& json_path) {
  return lower_location(dsl::parse_location(location, json_path), json_path);
}

}  // namespace droidlet::memory
