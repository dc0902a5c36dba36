// JSON front-end of the FILTERS query IR: droidlet HEAD FILTERS dicts with text leaves.
#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/memory/query.hpp"

namespace droidlet::memory {

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& message) {
  throw ParseError(path + ": " + message);
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// A leaf: bare text, a number, or {"fixed_value": x}.
std::string leaf_text(const nlohmann::json& v, const std::string& path) {
  if (v.is_object() && v.size() == 1 && v.contains("fixed_value")) return leaf_text(v["fixed_value"], path);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    std::ostringstream o;
    o << v.get<double>();
    return o.str();
  }
  bad(path, "expected text, got " + json_type_name(v));
}

double leaf_number(const nlohmann::json& v, const std::string& path) {
  if (v.is_number()) return v.get<double>();
  std::string s = leaf_text(v, path);
  try {
    std::size_t used = 0;
    double d = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return d;
  } catch (const std::exception&) {
    bad(path, "expected a number, got '" + s + "'");
  }
}

std::size_t leaf_count(const nlohmann::json& v, const std::string& path) {
  std::string s = upper(leaf_text(v, path));
  static const std::vector<std::string> kOrdinals = {"FIRST", "SECOND", "THIRD", "FOURTH", "FIFTH",
                                                     "SIXTH", "SEVENTH", "EIGHTH", "NINTH", "TENTH"};
  for (std::size_t i = 0; i < kOrdinals.size(); ++i)
    if (s == kOrdinals[i]) return i + 1;
  static const std::vector<std::string> kWords = {"ONE", "TWO", "THREE", "FOUR", "FIVE",
                                                  "SIX", "SEVEN", "EIGHT", "NINE", "TEN"};
  for (std::size_t i = 0; i < kWords.size(); ++i)
    if (s == kWords[i]) return i + 1;
  double d = leaf_number(v, path);
  if (d < 1 || d != static_cast<double>(static_cast<long long>(d)))
    bad(path, "expected a positive whole number, got '" + leaf_text(v, path) + "'");
  return static_cast<std::size_t>(d);
}

void check_keys(const nlohmann::json& obj, const std::string& path, std::initializer_list<const char*> keys) {
  if (!obj.is_object()) bad(path, "expected an object, got " + json_type_name(obj));
  for (const auto& [k, _] : obj.items()) {
    bool known = false;
    for (const char* key : keys) known = known || k == key;
    if (!known) {
      std::string list;
      for (const char* key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
      bad(json_path(path, k), "unknown key; known keys: " + list);
    }
  }
}

Frame parse_frame(const nlohmann::json& v, const std::string& path) {
  if (v.is_object() && v.contains("player_span")) return Frame::kSpeaker;
  std::string s = upper(leaf_text(v, path));
  if (s == "SPEAKER") return Frame::kSpeaker;
  if (s == "AGENT") return Frame::kAgent;
  if (s == "ABSOLUTE") return Frame::kAbsolute;
  bad(path, "unknown frame '" + s + "' (SPEAKER, AGENT, ABSOLUTE)");
}

const std::set<std::string>& directions() {
  static const std::set<std::string> k = {"LEFT", "RIGHT", "UP", "DOWN", "FRONT", "BACK", "AWAY",
                                          "INSIDE", "NEAR", "OUTSIDE", "AROUND", "BETWEEN"};
  return k;
}

std::string parse_direction(const nlohmann::json& v, const std::string& path) {
  std::string s = upper(leaf_text(v, path));
  if (!directions().count(s)) bad(path, "unknown relative_direction '" + s + "'");
  return s;
}

Eigen::Vector3d parse_coordinates(const nlohmann::json& v, const std::string& path) {
  std::vector<double> xs;
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) xs.push_back(leaf_number(v[i], json_path(path, i)));
  } else {
    std::string s = leaf_text(v, path);
    for (auto& c : s)
      if (c == ',' || c == '(' || c == ')' || c == '[' || c == ']') c = ' ';
    std::istringstream in(s);
    std::string tok;
    while (in >> tok) {
      try {
        std::size_t used = 0;
        xs.push_back(std::stod(tok, &used));
        if (used != tok.size()) throw std::invalid_argument(tok);
      } catch (const std::exception&) {
        bad(path, "expected three numbers, got '" + leaf_text(v, path) + "'");
      }
    }
  }
  if (xs.size() != 3) bad(path, "expected three coordinates, got " + std::to_string(xs.size()));
  return {xs[0], xs[1], xs[2]};
}

void parse_reference_object(const nlohmann::json& ro, const std::string& path, LocationRef& out) {
  check_keys(ro, path, {"special_reference", "filters", "text_span"});
  if (const auto it = ro.find("special_reference"); it != ro.end()) {
    std::string p = json_path(path, "special_reference");
    if (it->is_object() && it->contains("coordinates_span")) {
      out.kind = LocationRef::Kind::kCoordinates;
      out.coordinates = parse_coordinates((*it)["coordinates_span"], json_path(p, "coordinates_span"));
      return;
    }
    std::string s = upper(leaf_text(*it, p));
    if (s == "SPEAKER") out.kind = LocationRef::Kind::kSpeaker;
    else if (s == "AGENT") out.kind = LocationRef::Kind::kAgent;
    else if (s == "SPEAKER_LOOK") out.kind = LocationRef::Kind::kSpeakerLook;
    else bad(p, "unknown special_reference '" + s + "' (SPEAKER, AGENT, SPEAKER_LOOK, coordinates_span)");
    return;
  }
  if (const auto it = ro.find("filters"); it != ro.end()) {
    out.kind = LocationRef::Kind::kFilters;
    out.filters = std::make_shared<Query>(parse_filters(*it, json_path(path, "filters")));
    return;
  }
  bad(path, "needs special_reference or filters");
}

std::vector<std::string> block_filter_names(const nlohmann::json& bf, const std::string& path) {
  check_keys(bf, path, {"triples"});
  std::vector<std::string> names;
  const auto it = bf.find("triples");
  if (it == bf.end()) return names;
  if (!it->is_array()) bad(json_path(path, "triples"), "expected a list");
  for (std::size_t i = 0; i < it->size(); ++i) {
    std::string p = json_path(json_path(path, "triples"), i);
    const auto& t = (*it)[i];
    check_keys(t, p, {"pred_text", "obj_text"});
    if (!t.contains("obj_text")) bad(p, "a block filter triple needs obj_text");
    names.push_back(leaf_text(t["obj_text"], json_path(p, "obj_text")));
  }
  return names;
}

ValueExpr parse_value(const nlohmann::json& v, const std::string& path) {
  ValueExpr out;
  const nlohmann::json* inner = &v;
  std::string p = path;
  if (v.is_object() && v.contains("value_extractor")) {
    check_keys(v, path, {"value_extractor"});
    inner = &v["value_extractor"];
    p = json_path(path, "value_extractor");
  }
  const nlohmann::json& e = *inner;
  if (e.is_object() && e.contains("attribute")) {
    out.kind = ValueExpr::Kind::kAttribute;
    check_keys(e, p, {"attribute"});
    out.attribute = parse_attribute(e["attribute"], json_path(p, "attribute"));
    return out;
  }
  if (e.is_object() && e.contains("filters")) {
    out.kind = ValueExpr::Kind::kQuery;
    check_keys(e, p, {"filters"});
    out.query = std::make_shared<Query>(parse_filters(e["filters"], json_path(p, "filters")));
    return out;
  }
  if (e.is_object() && (e.contains("output") || e.contains("triples") || e.contains("memory_type"))) {
    out.kind = ValueExpr::Kind::kQuery;
    out.query = std::make_shared<Query>(parse_filters(e, p));
    return out;
  }
  if (e.is_object() && (e.contains("linear_extent") || e.contains("num_blocks") || e.contains("task_info"))) {
    out.kind = ValueExpr::Kind::kAttribute;
    out.attribute = parse_attribute(e, p);
    return out;
  }
  if (e.is_number()) {
    out.kind = ValueExpr::Kind::kNumber;
    out.number = e.get<double>();
    return out;
  }
  std::string s = leaf_text(e, p);
  try {
    std::size_t used = 0;
    double d = std::stod(s, &used);
    if (used == s.size()) {
      out.kind = ValueExpr::Kind::kNumber;
      out.number = d;
      return out;
    }
  } catch (const std::exception&) {
  }
  out.kind = ValueExpr::Kind::kText;
  out.text = s;
  return out;
}

Comparator parse_comparator(const nlohmann::json& c, const std::string& path) {
  check_keys(c, path, {"input_left", "input_right", "comparison_type", "comparison_measure", "set_comparison", "text_span"});
  Comparator out;
  if (!c.contains("input_left")) bad(json_path(path, "input_left"), "required key is missing");
  if (!c.contains("input_right")) bad(json_path(path, "input_right"), "required key is missing");
  out.left = parse_value(c["input_left"], json_path(path, "input_left"));
  out.right = parse_value(c["input_right"], json_path(path, "input_right"));
  std::string tp = json_path(path, "comparison_type");
  if (const auto it = c.find("comparison_type"); it != c.end()) {
    if (it->is_object()) {
      check_keys(*it, tp, {"close_tolerance", "modulus"});
      out.op = CompareOp::kEqual;
      if (it->contains("close_tolerance")) {
        const auto& t = (*it)["close_tolerance"];
        out.close_tolerance = (t.is_string() && upper(t.get<std::string>()) == "DEFAULT")
                                  ? 1.0
                                  : leaf_number(t, json_path(tp, "close_tolerance"));
      }
      if (it->contains("modulus")) {
        const auto& m = (*it)["modulus"];
        out.modulus = (m.is_string() && upper(m.get<std::string>()) == "DEFAULT") ? 2.0 : leaf_number(m, json_path(tp, "modulus"));
        if (*out.modulus == 0) bad(json_path(tp, "modulus"), "modulus must not be 0");
      }
    } else {
      std::string s = upper(leaf_text(*it, tp));
      if (s == "EQUAL") out.op = CompareOp::kEqual;
      else if (s == "NOT_EQUAL") out.op = CompareOp::kNotEqual;
      else if (s == "GREATER_THAN") out.op = CompareOp::kGreater;
      else if (s == "LESS_THAN") out.op = CompareOp::kLess;
      else if (s == "GREATER_THAN_EQUAL") out.op = CompareOp::kGreaterEqual;
      else if (s == "LESS_THAN_EQUAL") out.op = CompareOp::kLessEqual;
      else bad(tp, "unknown comparison_type '" + s + "'");
    }
  }
  if (const auto it = c.find("comparison_measure"); it != c.end())
    out.measure = upper(leaf_text(*it, json_path(path, "comparison_measure")));
  if (const auto it = c.find("set_comparison"); it != c.end()) {
    std::string s = upper(leaf_text(*it, json_path(path, "set_comparison")));
    if (s != "ANY" && s != "ALL") bad(json_path(path, "set_comparison"), "expected ANY or ALL, got '" + s + "'");
    out.set_all = s == "ALL";
  }
  return out;
}

}  // namespace

Attribute parse_attribute(const nlohmann::json& a, const std::string& path) {
  // droidlet wraps an attribute as {"attribute": ATTRIBUTE} in argval.quantity and
  // task_info.reference_object (the typed DSL writer emits that form too).
  if (a.is_object() && a.size() == 1 && a.contains("attribute"))
    return parse_attribute(a["attribute"], json_path(path, "attribute"));
  Attribute out;
  if (a.is_object() && !a.contains("fixed_value")) {
    if (a.size() != 1) bad(path, "expected one of linear_extent, num_blocks, task_info");
    if (a.contains("linear_extent")) {
      out.kind = Attribute::Kind::kLinearExtent;
      const auto& le = a["linear_extent"];
      std::string p = json_path(path, "linear_extent");
      check_keys(le, p, {"relative_direction", "frame", "has_measure", "source", "destination"});
      if (le.contains("relative_direction")) out.relative_direction = parse_direction(le["relative_direction"], json_path(p, "relative_direction"));
      if (le.contains("frame")) out.frame = parse_frame(le["frame"], json_path(p, "frame"));
      if (le.contains("source")) {
        const auto& s = le["source"];
        std::string sp = json_path(p, "source");
        LocationRef ref;
        if (s.is_object() && s.contains("reference_object")) {
          check_keys(s, sp, {"reference_object"});
          parse_reference_object(s["reference_object"], json_path(sp, "reference_object"), ref);
        } else {
          parse_reference_object(s, sp, ref);
        }
        out.source = ref;
      }
      return out;
    }
    if (a.contains("num_blocks")) {
      out.kind = Attribute::Kind::kNumBlocks;
      std::string p = json_path(path, "num_blocks");
      check_keys(a["num_blocks"], p, {"block_filters"});
      if (a["num_blocks"].contains("block_filters"))
        out.block_names = block_filter_names(a["num_blocks"]["block_filters"], json_path(p, "block_filters"));
      return out;
    }
    if (a.contains("task_info")) {
      out.kind = Attribute::Kind::kTaskInfo;
      std::string p = json_path(path, "task_info");
      check_keys(a["task_info"], p, {"reference_object"});
      if (!a["task_info"].contains("reference_object")) bad(p, "needs reference_object");
      out.inner = std::make_shared<Attribute>(parse_attribute(a["task_info"]["reference_object"], json_path(p, "reference_object")));
      return out;
    }
    bad(path, "unknown attribute; expected a name or linear_extent, num_blocks, task_info");
  }
  std::string s = upper(leaf_text(a, path));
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
  for (const auto& [name, kind] : kNames)
    if (s == name) {
      out.kind = kind;
      return out;
    }
  bad(path, "unknown attribute '" + s + "'");
}

LocationRef parse_location(const nlohmann::json& loc, const std::string& path) {
  check_keys(loc, path, {"reference_object", "reference_object_1", "reference_object_2", "relative_direction", "steps",
                         "has_measure", "contains_coreference", "text_span", "frame"});
  LocationRef out;
  if (loc.contains("reference_object")) parse_reference_object(loc["reference_object"], json_path(path, "reference_object"), out);
  else if (loc.contains("reference_object_1")) parse_reference_object(loc["reference_object_1"], json_path(path, "reference_object_1"), out);
  else out.kind = LocationRef::Kind::kSpeakerLook;
  if (loc.contains("reference_object_2")) {
    out.second = std::make_shared<LocationRef>();
    parse_reference_object(loc["reference_object_2"], json_path(path, "reference_object_2"), *out.second);
  }
  if (loc.contains("relative_direction")) out.relative_direction = parse_direction(loc["relative_direction"], json_path(path, "relative_direction"));
  if (loc.contains("steps")) out.steps = leaf_number(loc["steps"], json_path(path, "steps"));
  if (loc.contains("frame")) out.frame = parse_frame(loc["frame"], json_path(path, "frame"));
  if (out.relative_direction == "BETWEEN" && !out.second)
    bad(path, "BETWEEN needs reference_object_1 and reference_object_2");
  return out;
}

Query parse_filters(const nlohmann::json& f, const std::string& path) {
  check_keys(f, path, {"output", "memory_type", "triples", "selector", "comparator", "author",
                       "contains_coreference", "text_span", "location"});
  Query q;
  if (const auto it = f.find("memory_type"); it != f.end()) {
    std::string p = json_path(path, "memory_type");
    std::string s = upper(leaf_text(*it, p));
    if (s == "REFERENCE_OBJECT") q.memory_type = MemoryType::kReferenceObject;
    else if (s == "TASKS" || s == "TASK") q.memory_type = MemoryType::kTasks;
    else if (s == "CHAT") q.memory_type = MemoryType::kChat;
    else if (s == "PROGRAM") q.memory_type = MemoryType::kProgram;
    else if (s == "ALL") q.memory_type = MemoryType::kAll;
    else bad(p, "unknown memory_type '" + s + "' (REFERENCE_OBJECT, TASKS, CHAT, PROGRAM, ALL)");
  }
  if (const auto it = f.find("output"); it != f.end()) {
    std::string p = json_path(path, "output");
    if (it->is_object()) {
      check_keys(*it, p, {"attribute"});
      if (!it->contains("attribute")) bad(p, "expected MEMORY, COUNT or {attribute: ...}");
      q.output.kind = Output::Kind::kAttribute;
      q.output.attribute = parse_attribute((*it)["attribute"], json_path(p, "attribute"));
    } else {
      std::string s = upper(leaf_text(*it, p));
      if (s == "MEMORY") q.output.kind = Output::Kind::kMemory;
      else if (s == "COUNT") q.output.kind = Output::Kind::kCount;
      else bad(p, "unknown output '" + s + "' (MEMORY, COUNT or {attribute: ...})");
    }
  }
  if (const auto it = f.find("triples"); it != f.end()) {
    std::string p = json_path(path, "triples");
    if (!it->is_array()) bad(p, "expected a list, got " + json_type_name(*it));
    for (std::size_t i = 0; i < it->size(); ++i) {
      std::string tp = json_path(p, i);
      const auto& t = (*it)[i];
      check_keys(t, tp, {"pred_text", "pred", "obj_text", "obj", "subj_text", "subj"});
      TriplePattern pat;
      if (t.contains("pred_text")) pat.pred_text = leaf_text(t["pred_text"], json_path(tp, "pred_text"));
      else if (t.contains("pred")) pat.pred_text = leaf_text(t["pred"], json_path(tp, "pred"));
      auto side = [&](const char* text_key, const char* node_key, std::optional<std::string>& text,
                      std::shared_ptr<Query>& nested) {
        if (t.contains(text_key)) {
          const auto& v = t[text_key];
          if (v.is_object() && v.contains("filters"))
            nested = std::make_shared<Query>(parse_filters(v["filters"], json_path(json_path(tp, text_key), "filters")));
          else
            text = leaf_text(v, json_path(tp, text_key));
        }
        if (t.contains(node_key)) {
          const auto& v = t[node_key];
          std::string np = json_path(tp, node_key);
          if (v.is_object() && v.contains("filters") && v.size() == 1)
            nested = std::make_shared<Query>(parse_filters(v["filters"], json_path(np, "filters")));
          else if (v.is_object())
            nested = std::make_shared<Query>(parse_filters(v, np));
          else
            text = leaf_text(v, np);
        }
      };
      side("obj_text", "obj", pat.obj_text, pat.obj);
      side("subj_text", "subj", pat.subj_text, pat.subj);
      bool has_obj = pat.obj_text || pat.obj;
      bool has_subj = pat.subj_text || pat.subj;
      if (!has_obj && !has_subj) bad(tp, "a triple needs an object or a subject");
      if (has_obj && has_subj) bad(tp, "a triple may give an object or a subject, not both");
      if (pat.pred_text.empty()) bad(tp, "empty pred_text");
      if (pat.pred_text == "has_tag" && pat.obj_text && upper(*pat.obj_text) == "SELF") q.include_self = true;
      q.triples.push_back(std::move(pat));
    }
  }
  if (const auto it = f.find("comparator"); it != f.end()) {
    std::string p = json_path(path, "comparator");
    if (it->is_array()) {
      for (std::size_t i = 0; i < it->size(); ++i) q.comparators.push_back(parse_comparator((*it)[i], json_path(p, i)));
    } else {
      q.comparators.push_back(parse_comparator(*it, p));
    }
  }
  if (const auto it = f.find("author"); it != f.end()) {
    std::string s = leaf_text(*it, json_path(path, "author"));
    std::string u = upper(s);
    q.author = (u == "AGENT" || u == "SPEAKER") ? u : s;
  }
  if (const auto it = f.find("contains_coreference"); it != f.end()) {
    std::string s = leaf_text(*it, json_path(path, "contains_coreference"));
    q.contains_coreference = (s == "yes" || s == "resolved" || s == "true");
  }
  if (const auto it = f.find("selector"); it != f.end()) {
    std::string p = json_path(path, "selector");
    check_keys(*it, p, {"return_quantity", "same", "location", "ordinal"});
    Selector sel;
    bool explicit_quantity = false;
    if (const auto rq = it->find("return_quantity"); rq != it->end()) {
      explicit_quantity = true;
      std::string rp = json_path(p, "return_quantity");
      if (rq->is_object()) {
        if (rq->contains("random")) {
          check_keys(*rq, rp, {"random"});
          sel.quantity = Selector::Quantity::kRandom;
          sel.random_n = leaf_count((*rq)["random"], json_path(rp, "random"));
        } else if (rq->contains("argval")) {
          check_keys(*rq, rp, {"argval"});
          const auto& av = (*rq)["argval"];
          std::string ap = json_path(rp, "argval");
          check_keys(av, ap, {"polarity", "ordinal", "quantity"});
          sel.quantity = Selector::Quantity::kArgval;
          if (av.contains("polarity")) {
            std::string pol = upper(leaf_text(av["polarity"], json_path(ap, "polarity")));
            if (pol == "MAX") sel.polarity_max = true;
            else if (pol == "MIN") sel.polarity_max = false;
            else bad(json_path(ap, "polarity"), "expected MAX or MIN, got '" + pol + "'");
          }
          if (av.contains("ordinal")) sel.ordinal = leaf_count(av["ordinal"], json_path(ap, "ordinal"));
          if (!av.contains("quantity")) bad(json_path(ap, "quantity"), "required key is missing");
          sel.argval_quantity = parse_attribute(av["quantity"], json_path(ap, "quantity"));
        } else {
          bad(rp, "expected ALL, {random: N} or {argval: ...}");
        }
      } else {
        std::string s = upper(leaf_text(*rq, rp));
        if (s != "ALL") bad(rp, "expected ALL, {random: N} or {argval: ...}, got '" + s + "'");
        sel.quantity = Selector::Quantity::kAll;
      }
    }
    if (const auto sm = it->find("same"); sm != it->end()) {
      std::string s = upper(leaf_text(*sm, json_path(p, "same")));
      if (s == "ALLOWED") sel.same = Selector::Same::kAllowed;
      else if (s == "DISALLOWED") sel.same = Selector::Same::kDisallowed;
      else if (s == "REQUIRED") sel.same = Selector::Same::kRequired;
      else bad(json_path(p, "same"), "expected ALLOWED, DISALLOWED or REQUIRED, got '" + s + "'");
    }
    if (const auto o = it->find("ordinal"); o != it->end()) sel.ordinal = leaf_count(*o, json_path(p, "ordinal"));
    if (const auto loc = it->find("location"); loc != it->end()) {
      sel.location = parse_location(*loc, json_path(p, "location"));
      // A location alone means "the one nearest there" (droidlet's argmin-distance selector).
      if (!explicit_quantity) {
        sel.quantity = Selector::Quantity::kArgval;
        sel.polarity_max = false;
        sel.argval_quantity.kind = Attribute::Kind::kLinearExtent;
        sel.argval_quantity.relative_direction = "AWAY";
        sel.argval_quantity.source = *sel.location;
      }
    }
    q.selector = sel;
  }
  if (const auto it = f.find("location"); it != f.end()) {
    // Legacy filters.location: converted to a nearest-to selector, as droidlet's interpreter does.
    if (!q.selector) q.selector = Selector{};
    Selector& sel = *q.selector;
    sel.location = parse_location(*it, json_path(path, "location"));
    if (sel.quantity == Selector::Quantity::kAll) {
      sel.quantity = Selector::Quantity::kArgval;
      sel.polarity_max = false;
      sel.argval_quantity.kind = Attribute::Kind::kLinearExtent;
      sel.argval_quantity.relative_direction = "AWAY";
      sel.argval_quantity.source = *sel.location;
    }
  }
  return q;
}

}  // namespace droidlet::memory
