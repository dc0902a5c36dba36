// The canonical HEAD writer, the leaf visitor, span resolution and the scoring key.
#include <algorithm>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"

namespace droidlet::dsl {
namespace {

using json = nlohmann::json;

constexpr std::pair<ActionType, const char*> kActionNames[] = {
    {ActionType::kMove, "MOVE"},       {ActionType::kBuild, "BUILD"},         {ActionType::kDestroy, "DESTROY"},
    {ActionType::kDig, "DIG"},         {ActionType::kFill, "FILL"},           {ActionType::kSpawn, "SPAWN"},
    {ActionType::kFreebuild, "FREEBUILD"}, {ActionType::kDance, "DANCE"},     {ActionType::kGet, "GET"},
    {ActionType::kScout, "SCOUT"},     {ActionType::kStop, "STOP"},           {ActionType::kResume, "RESUME"},
    {ActionType::kUndo, "UNDO"},       {ActionType::kOtherAction, "OTHERACTION"}, {ActionType::kModify, "MODIFY"},
    {ActionType::kDrop, "DROP"},
};

// Whether the schema accepts {"fixed_value": v} at a leaf position.
enum class Wrap { kAllowed, kBare };

class Writer {
 public:
  explicit Writer(JsonStyle style) : style_(style) {}

  json leaf(const Leaf& l, Wrap wrap) const {
    if (style_ == JsonStyle::kSpans) {
      if (l.span) return json::array({l.span->sentence, json::array({l.span->start, l.span->end})});
      if (l.fixed && wrap == Wrap::kAllowed) return json{{"fixed_value", l.text}};
      return l.text;
    }
    if (l.span && l.text.empty() && !l.fixed)
      return json::array({l.span->sentence, json::array({l.span->start, l.span->end})});
    return l.text;
  }

  json attribute(const Attribute& a) const {
    switch (a.kind) {
      case Attribute::Kind::kName: return a.name;
      case Attribute::Kind::kNumBlocks: {
        json n = json::object();
        if (a.block_filters) n["block_filters"] = filters(*a.block_filters);
        return json{{"num_blocks", n}};
      }
      case Attribute::Kind::kLinearExtent: {
        json e = json::object();
        if (a.linear_extent) {
          const LinearExtent& x = *a.linear_extent;
          if (x.relative_direction) e["relative_direction"] = *x.relative_direction;
          if (x.frame) {
            if (x.frame->fixed)
              e["frame"] = x.frame->text;
            else
              e["frame"] = json{{"player_span", leaf(*x.frame, Wrap::kBare)}};
          }
          if (x.has_measure) e["has_measure"] = leaf(*x.has_measure, Wrap::kBare);
          if (x.source) e["source"] = json{{"reference_object", reference_object(*x.source)}};
          if (x.destination) e["destination"] = json{{"reference_object", reference_object(*x.destination)}};
        }
        return json{{"linear_extent", e}};
      }
      case Attribute::Kind::kTaskInfo: {
        json t = json::object();
        if (a.task_info) t["reference_object"] = json{{"attribute", attribute(*a.task_info)}};
        return json{{"task_info", t}};
      }
    }
    return nullptr;
  }

  json triple(const Triple& t) const {
    json j = {{"pred_text", t.pred_text}};
    if (t.obj_text) j["obj_text"] = leaf(*t.obj_text, Wrap::kAllowed);
    if (t.subj_text) j["subj_text"] = leaf(*t.subj_text, Wrap::kAllowed);
    if (t.obj) j["obj"] = filters(*t.obj);
    if (t.subj) j["subj"] = filters(*t.subj);
    return j;
  }

  json triples(const std::vector<Triple>& ts) const {
    json a = json::array();
    for (const auto& t : ts) a.push_back(triple(t));
    return a;
  }

  json value_extractor(const ValueExtractor& v) const {
    if (v.filters) return json{{"filters", filters(*v.filters)}};
    if (v.attribute) return json{{"attribute", attribute(*v.attribute)}};
    if (v.leaf) return leaf(*v.leaf, Wrap::kAllowed);
    return nullptr;
  }

  json comparator_input(const ComparatorInput& in) const {
    switch (in.form) {
      case ComparatorInput::Form::kFilters:
        if (in.value.filters) return json{{"filters", filters(*in.value.filters)}};
        break;
      case ComparatorInput::Form::kValue:
        if (in.value.leaf) return json{{"value", leaf(*in.value.leaf, Wrap::kBare)}};
        break;
      case ComparatorInput::Form::kValueExtractor:
        break;
    }
    return json{{"value_extractor", value_extractor(in.value)}};
  }

  json comparator(const Comparator& c) const {
    json j = json::object();
    if (c.input_left) j["input_left"] = comparator_input(*c.input_left);
    if (c.input_right) j["input_right"] = comparator_input(*c.input_right);
    if (c.comparison_type) {
      const std::string& t = *c.comparison_type;
      if (t == "CLOSE_TO" || t == "MOD_EQUAL" || t == "MOD_CLOSE") {
        json d = json::object();
        if (c.close_tolerance) d["close_tolerance"] = leaf(*c.close_tolerance, Wrap::kBare);
        if (c.modulus) d["modulus"] = leaf(*c.modulus, Wrap::kBare);
        j["comparison_type"] = d;
      } else {
        j["comparison_type"] = t;
      }
    }
    if (c.comparison_measure) j["comparison_measure"] = leaf(*c.comparison_measure, Wrap::kBare);
    if (c.set_comparison) j["set_comparison"] = *c.set_comparison;
    return j;
  }

  json selector(const Selector& s) const {
    json j = json::object();
    if (s.all) {
      j["return_quantity"] = "ALL";
    } else if (s.random || s.argval) {
      json q = json::object();
      if (s.random) q["random"] = leaf(*s.random, Wrap::kBare);
      if (s.argval) {
        json a = json::object();
        if (s.argval->polarity) a["polarity"] = *s.argval->polarity;
        if (s.argval->ordinal) a["ordinal"] = leaf(*s.argval->ordinal, Wrap::kBare);
        if (s.argval->quantity) a["quantity"] = json{{"attribute", attribute(*s.argval->quantity)}};
        q["argval"] = a;
      }
      j["return_quantity"] = q;
    }
    if (s.same) j["same"] = *s.same;
    if (s.location) j["location"] = location(*s.location);
    return j;
  }

  json filters(const Filters& f) const {
    json j = json::object();
    if (f.output) {
      switch (f.output->kind) {
        case Output::Kind::kMemory: j["output"] = "MEMORY"; break;
        case Output::Kind::kCount: j["output"] = "COUNT"; break;
        case Output::Kind::kAttribute:
          j["output"] = json{{"attribute", f.output->attribute ? attribute(*f.output->attribute) : json(nullptr)}};
          break;
      }
    }
    if (f.memory_type) j["memory_type"] = *f.memory_type;
    if (f.contains_coreference) j["contains_coreference"] = *f.contains_coreference;
    if (!f.triples.empty()) j["triples"] = triples(f.triples);
    if (f.selector) j["selector"] = selector(*f.selector);
    if (f.comparator.size() == 1) {
      j["comparator"] = comparator(f.comparator[0]);
    } else if (!f.comparator.empty()) {
      json a = json::array();
      for (const auto& c : f.comparator) a.push_back(comparator(c));
      j["comparator"] = a;
    }
    if (f.author) j["author"] = leaf(*f.author, Wrap::kAllowed);
    if (f.special) j["special"] = leaf(*f.special, Wrap::kAllowed);
    if (f.repeat) j["repeat"] = repeat(*f.repeat);
    return j;
  }

  json repeat(const Repeat& r) const {
    json j = json::object();
    if (r.repeat_key) j["repeat_key"] = *r.repeat_key;
    if (r.repeat_dir) j["repeat_dir"] = *r.repeat_dir;
    return j;
  }

  json reference_object(const ReferenceObject& r) const {
    json j = json::object();
    if (r.special_reference) {
      j["special_reference"] = style_ == JsonStyle::kSpans ? json{{"fixed_value", r.special_reference->text}}
                                                           : json(r.special_reference->text);
    } else if (r.coordinates_span) {
      j["special_reference"] = json{{"coordinates_span", leaf(*r.coordinates_span, Wrap::kBare)}};
    }
    if (r.filters) j["filters"] = filters(*r.filters);
    if (r.contains_coreference) j["contains_coreference"] = *r.contains_coreference;
    if (r.text_span) j["text_span"] = leaf(*r.text_span, Wrap::kBare);
    return j;
  }

  json location(const Location& l) const {
    if (l.other) return "OTHER";
    json j = json::object();
    if (l.relative_direction) j["relative_direction"] = *l.relative_direction;
    if (l.reference_object) j["reference_object"] = reference_object(*l.reference_object);
    if (l.reference_object_1) j["reference_object_1"] = reference_object(*l.reference_object_1);
    if (l.reference_object_2) j["reference_object_2"] = reference_object(*l.reference_object_2);
    if (l.steps) j["steps"] = leaf(*l.steps, Wrap::kBare);
    if (l.has_measure) j["has_measure"] = leaf(*l.has_measure, Wrap::kAllowed);
    if (l.contains_coreference) j["contains_coreference"] = *l.contains_coreference;
    if (l.text_span) j["text_span"] = leaf(*l.text_span, Wrap::kBare);
    return j;
  }

  json condition(const Condition& c) const {
    json j = {{"condition_type", c.condition_type}};
    if (c.block_type) j["block_type"] = leaf(*c.block_type, Wrap::kBare);
    if (c.condition_type == "TIME") {
      json inner = json::object();
      if (c.comparator) inner["comparator"] = comparator(*c.comparator);
      if (c.special_time_event) inner["special_time_event"] = *c.special_time_event;
      j["condition"] = inner;
    } else if (c.comparator) {
      j["condition"] = comparator(*c.comparator);
    }
    if (c.event) j["event"] = condition(*c.event);
    if (!c.children.empty()) {
      if (c.condition_type == "NOT") {
        j["not_condition"] = condition(c.children[0]);
      } else {
        json a = json::array();
        for (const auto& k : c.children) a.push_back(condition(k));
        j[c.condition_type == "AND" ? "and_condition" : "or_condition"] = a;
      }
    }
    if (c.memory_exists || c.memory_modified) {
      json m = json::object();
      if (c.memory_exists) m["memory_exists"] = filters(*c.memory_exists);
      if (c.memory_modified) m["memory_modified"] = filters(*c.memory_modified);
      j["condition"] = m;
    }
    if (c.action_filters) j["condition"] = filters(*c.action_filters);
    if (c.condition_span) j["condition_span"] = leaf(*c.condition_span, Wrap::kBare);
    return j;
  }

  json facing(const Facing& f) const {
    json j = json::object();
    if (f.text_span) j["text_span"] = leaf(*f.text_span, Wrap::kBare);
    if (f.yaw_pitch) j["yaw_pitch"] = leaf(*f.yaw_pitch, Wrap::kBare);
    if (f.yaw) j["yaw"] = leaf(*f.yaw, Wrap::kBare);
    if (f.pitch) j["pitch"] = leaf(*f.pitch, Wrap::kBare);
    if (f.relative_yaw) j["relative_yaw"] = leaf(*f.relative_yaw, Wrap::kAllowed);
    if (f.relative_pitch) j["relative_pitch"] = leaf(*f.relative_pitch, Wrap::kAllowed);
    if (f.location) j["location"] = location(*f.location);
    return j;
  }

  json action(const Action& a) const {
    json j = {{"action_type", to_string(a.action_type)}};
    if (a.location) j["location"] = location(*a.location);
    if (a.reference_object) j["reference_object"] = reference_object(*a.reference_object);
    if (a.schematic) {
      json s = json::object();
      s["filters"] = a.schematic->filters ? filters(*a.schematic->filters) : json::object();
      if (a.schematic->text_span) s["text_span"] = leaf(*a.schematic->text_span, Wrap::kBare);
      if (a.schematic->repeat) s["repeat"] = repeat(*a.schematic->repeat);
      j["schematic"] = s;
    }
    if (a.stop_condition) j["stop_condition"] = condition(*a.stop_condition);
    if (a.remove_condition) j["remove_condition"] = condition(*a.remove_condition);
    if (a.dance_type) {
      json d = json::object();
      if (a.dance_type->filters) d["filters"] = filters(*a.dance_type->filters);
      if (a.dance_type->point) d["point"] = facing(*a.dance_type->point);
      if (a.dance_type->look_turn) d["look_turn"] = facing(*a.dance_type->look_turn);
      if (a.dance_type->body_turn) d["body_turn"] = facing(*a.dance_type->body_turn);
      j["dance_type"] = d;
    }
    if (a.receiver) {
      json r = json::object();
      if (a.receiver->reference_object) r["reference_object"] = reference_object(*a.receiver->reference_object);
      if (a.receiver->location) r["location"] = location(*a.receiver->location);
      j["receiver"] = r;
    }
    if (a.target_action_type) j["target_action_type"] = leaf(*a.target_action_type, Wrap::kAllowed);
    if (a.repeat) j["repeat"] = repeat(*a.repeat);
    if (a.dance_pattern) j["dance_pattern"] = *a.dance_pattern;
    if (a.replace) j["replace"] = *a.replace;
    if (!a.modify_dict.is_null()) j["modify_dict"] = a.modify_dict;
    return j;
  }

  json form(const LogicalForm& lf) const {
    json j = {{"dialogue_type", to_string(lf.dialogue_type)}};
    if (lf.dialogue_type == DialogueType::kHumanGiveCommand) {
      json seq = json::array();
      for (const auto& a : lf.action_sequence) seq.push_back(action(a));
      j["action_sequence"] = seq;
    }
    if (lf.remove_condition) j["remove_condition"] = condition(*lf.remove_condition);
    if (lf.filters) j["filters"] = filters(*lf.filters);
    if (lf.upsert) {
      json m = json::object();
      if (lf.upsert->memory_type) m["memory_type"] = *lf.upsert->memory_type;
      if (lf.upsert->reward_value) m["reward_value"] = *lf.upsert->reward_value;
      if (!lf.upsert->triples.empty()) m["triples"] = triples(lf.upsert->triples);
      j["upsert"] = json{{"memory_data", m}};
    }
    if (lf.replace) j["replace"] = *lf.replace;
    if (lf.capability_action_type) j["action_type"] = *lf.capability_action_type;
    return j;
  }

 private:
  JsonStyle style_;
};

// --- leaf visitor ---------------------------------------------------------------------------------

using LeafFn = std::function<void(Leaf&, const std::string&)>;

std::string at_key(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }
std::string at_index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

struct Visitor {
  const LeafFn& fn;

  void leaf(std::optional<Leaf>& l, const std::string& path, const char* key) const {
    if (l) fn(*l, at_key(path, key));
  }
  void attribute(Attribute& a, const std::string& p) const {
    if (a.block_filters) filters(*a.block_filters, at_key(at_key(p, "num_blocks"), "block_filters"));
    if (a.linear_extent) {
      const std::string e = at_key(p, "linear_extent");
      leaf(a.linear_extent->frame, e, "frame");
      leaf(a.linear_extent->has_measure, e, "has_measure");
      if (a.linear_extent->source) reference_object(*a.linear_extent->source, at_key(at_key(e, "source"), "reference_object"));
      if (a.linear_extent->destination)
        reference_object(*a.linear_extent->destination, at_key(at_key(e, "destination"), "reference_object"));
    }
    if (a.task_info) attribute(*a.task_info, at_key(at_key(at_key(p, "task_info"), "reference_object"), "attribute"));
  }
  void triples(std::vector<Triple>& ts, const std::string& p) const {
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const std::string tp = at_index(p, i);
      leaf(ts[i].obj_text, tp, "obj_text");
      leaf(ts[i].subj_text, tp, "subj_text");
      if (ts[i].obj) filters(*ts[i].obj, at_key(tp, "obj"));
      if (ts[i].subj) filters(*ts[i].subj, at_key(tp, "subj"));
    }
  }
  void comparator_input(std::optional<ComparatorInput>& in, const std::string& p) const {
    if (!in) return;
    ValueExtractor& v = in->value;
    const std::string vp = in->form == ComparatorInput::Form::kFilters ? p
                           : in->form == ComparatorInput::Form::kValue ? at_key(p, "value")
                                                                        : at_key(p, "value_extractor");
    if (v.filters) filters(*v.filters, at_key(vp, "filters"));
    if (v.attribute) attribute(*v.attribute, at_key(vp, "attribute"));
    if (v.leaf) fn(*v.leaf, vp);
  }
  void comparator(Comparator& c, const std::string& p) const {
    comparator_input(c.input_left, at_key(p, "input_left"));
    comparator_input(c.input_right, at_key(p, "input_right"));
    leaf(c.close_tolerance, at_key(p, "comparison_type"), "close_tolerance");
    leaf(c.modulus, at_key(p, "comparison_type"), "modulus");
    leaf(c.comparison_measure, p, "comparison_measure");
  }
  void filters(Filters& f, const std::string& p) const {
    if (f.output && f.output->attribute) attribute(*f.output->attribute, at_key(at_key(p, "output"), "attribute"));
    triples(f.triples, at_key(p, "triples"));
    if (f.selector) {
      const std::string sp = at_key(p, "selector");
      const std::string qp = at_key(sp, "return_quantity");
      leaf(f.selector->random, qp, "random");
      if (f.selector->argval) {
        const std::string ap = at_key(qp, "argval");
        leaf(f.selector->argval->ordinal, ap, "ordinal");
        if (f.selector->argval->quantity) attribute(*f.selector->argval->quantity, at_key(at_key(ap, "quantity"), "attribute"));
      }
      if (f.selector->location) location(*f.selector->location, at_key(sp, "location"));
    }
    for (std::size_t i = 0; i < f.comparator.size(); ++i)
      comparator(f.comparator[i], f.comparator.size() == 1 ? at_key(p, "comparator") : at_index(at_key(p, "comparator"), i));
    leaf(f.author, p, "author");
    leaf(f.special, p, "special");
  }
  void reference_object(ReferenceObject& r, const std::string& p) const {
    leaf(r.special_reference, p, "special_reference");
    leaf(r.coordinates_span, at_key(p, "special_reference"), "coordinates_span");
    if (r.filters) filters(*r.filters, at_key(p, "filters"));
    leaf(r.text_span, p, "text_span");
  }
  void location(Location& l, const std::string& p) const {
    if (l.reference_object) reference_object(*l.reference_object, at_key(p, "reference_object"));
    if (l.reference_object_1) reference_object(*l.reference_object_1, at_key(p, "reference_object_1"));
    if (l.reference_object_2) reference_object(*l.reference_object_2, at_key(p, "reference_object_2"));
    leaf(l.steps, p, "steps");
    leaf(l.has_measure, p, "has_measure");
    leaf(l.text_span, p, "text_span");
  }
  void condition(Condition& c, const std::string& p) const {
    leaf(c.block_type, p, "block_type");
    if (c.comparator)
      comparator(*c.comparator, c.condition_type == "TIME" ? at_key(at_key(p, "condition"), "comparator") : at_key(p, "condition"));
    if (c.event) condition(*c.event, at_key(p, "event"));
    const char* list_key = c.condition_type == "AND" ? "and_condition" : c.condition_type == "OR" ? "or_condition" : "not_condition";
    for (std::size_t i = 0; i < c.children.size(); ++i)
      condition(c.children[i], c.condition_type == "NOT" ? at_key(p, list_key) : at_index(at_key(p, list_key), i));
    if (c.memory_exists) filters(*c.memory_exists, at_key(at_key(p, "condition"), "memory_exists"));
    if (c.memory_modified) filters(*c.memory_modified, at_key(at_key(p, "condition"), "memory_modified"));
    if (c.action_filters) filters(*c.action_filters, at_key(p, "condition"));
    leaf(c.condition_span, p, "condition_span");
  }
  void facing(std::optional<Facing>& f, const std::string& p) const {
    if (!f) return;
    leaf(f->text_span, p, "text_span");
    leaf(f->yaw_pitch, p, "yaw_pitch");
    leaf(f->yaw, p, "yaw");
    leaf(f->pitch, p, "pitch");
    leaf(f->relative_yaw, p, "relative_yaw");
    leaf(f->relative_pitch, p, "relative_pitch");
    if (f->location) location(*f->location, at_key(p, "location"));
  }
  void action(Action& a, const std::string& p) const {
    if (a.location) location(*a.location, at_key(p, "location"));
    if (a.reference_object) reference_object(*a.reference_object, at_key(p, "reference_object"));
    if (a.schematic) {
      const std::string sp = at_key(p, "schematic");
      if (a.schematic->filters) filters(*a.schematic->filters, at_key(sp, "filters"));
      leaf(a.schematic->text_span, sp, "text_span");
    }
    if (a.stop_condition) condition(*a.stop_condition, at_key(p, "stop_condition"));
    if (a.remove_condition) condition(*a.remove_condition, at_key(p, "remove_condition"));
    if (a.dance_type) {
      const std::string dp = at_key(p, "dance_type");
      if (a.dance_type->filters) filters(*a.dance_type->filters, at_key(dp, "filters"));
      facing(a.dance_type->point, at_key(dp, "point"));
      facing(a.dance_type->look_turn, at_key(dp, "look_turn"));
      facing(a.dance_type->body_turn, at_key(dp, "body_turn"));
    }
    if (a.receiver) {
      const std::string rp = at_key(p, "receiver");
      if (a.receiver->reference_object) reference_object(*a.receiver->reference_object, at_key(rp, "reference_object"));
      if (a.receiver->location) location(*a.receiver->location, at_key(rp, "location"));
    }
    leaf(a.target_action_type, p, "target_action_type");
  }
  void form(LogicalForm& lf) const {
    for (std::size_t i = 0; i < lf.action_sequence.size(); ++i) action(lf.action_sequence[i], at_index("action_sequence", i));
    if (lf.remove_condition) condition(*lf.remove_condition, "remove_condition");
    if (lf.filters) filters(*lf.filters, "filters");
    if (lf.upsert) triples(lf.upsert->triples, "upsert.memory_data.triples");
  }
};

// --- scoring --------------------------------------------------------------------------------------

json normalise_for_scoring(const json& j) {
  if (j.is_object()) {
    if (j.size() == 1 && j.contains("fixed_value")) return normalise_for_scoring(j["fixed_value"]);
    json out = json::object();
    for (const auto& [key, value] : j.items()) {
      if (key == "text_span") continue;
      json v = normalise_for_scoring(value);
      if (key == "triples" && v.is_array()) {
        std::vector<std::string> dumped;
        for (const auto& t : v) dumped.push_back(t.dump());
        std::sort(dumped.begin(), dumped.end());
        dumped.erase(std::unique(dumped.begin(), dumped.end()), dumped.end());
        json sorted = json::array();
        for (const auto& d : dumped) sorted.push_back(json::parse(d));
        v = sorted;
      }
      out[key] = v;
    }
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& e : j) out.push_back(normalise_for_scoring(e));
    return out;
  }
  return j;
}

void collect_coreference(const json& j, const std::string& path, std::vector<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      const std::string p = path.empty() ? key : path + "." + key;
      if (key == "contains_coreference" && value == "yes") out.push_back(p);
      collect_coreference(value, p, out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) collect_coreference(j[i], at_index(path, i), out);
  }
}

}  // namespace

const char* to_string(ActionType type) noexcept {
  for (const auto& [t, name] : kActionNames)
    if (t == type) return name;
  return "?";
}

std::optional<ActionType> action_type_from_string(std::string_view name) noexcept {
  for (const auto& [t, n] : kActionNames)
    if (name == n) return t;
  return std::nullopt;
}

const char* to_string(DialogueType type) noexcept {
  switch (type) {
    case DialogueType::kHumanGiveCommand: return "HUMAN_GIVE_COMMAND";
    case DialogueType::kGetMemory: return "GET_MEMORY";
    case DialogueType::kPutMemory: return "PUT_MEMORY";
    case DialogueType::kNoop: return "NOOP";
    case DialogueType::kGetCapabilities: return "GET_CAPABILITIES";
  }
  return "?";
}

nlohmann::json to_json(const LogicalForm& form, JsonStyle style) { return Writer(style).form(form); }

nlohmann::json to_json(const Filters& filters, JsonStyle style) { return Writer(style).filters(filters); }

void for_each_leaf(LogicalForm& form, const std::function<void(Leaf&, const std::string&)>& fn) {
  Visitor{fn}.form(form);
}

void resolve_spans(LogicalForm& form, const std::vector<std::vector<std::string>>& sentences, SpanText mode) {
  // The words a span covers, clamped as droidlet clamps.
  auto words_of = [&](const Span& s, const std::string& path) {
    if (s.sentence < 0 || static_cast<std::size_t>(s.sentence) >= sentences.size())
      throw ParseError(path + ": span refers to sentence " + std::to_string(s.sentence) + " but the dialogue has " +
                       std::to_string(sentences.size()));
    const auto& words = sentences[static_cast<std::size_t>(s.sentence)];
    if (words.empty()) return std::string();
    const int last = static_cast<int>(words.size()) - 1;
    int lo = s.start;
    int hi = s.end;
    if (lo > hi) lo = hi;
    lo = std::clamp(lo, 0, last);
    hi = std::clamp(hi, 0, last);
    std::string original;
    std::string lemmas;
    for (int i = lo; i <= hi; ++i) {
      if (i > lo) {
        original += ' ';
        lemmas += ' ';
      }
      original += words[static_cast<std::size_t>(i)];
      lemmas += lemmatize(words[static_cast<std::size_t>(i)]);
    }
    // droidlet keeps the word for a span reading "it" (its lemmatiser turned pronouns into -PRON-)
    return (mode == SpanText::kWords || original == "it") ? original : lemmas;
  };
  for_each_leaf(form, [&](Leaf& leaf, const std::string& path) {
    if (!leaf.span) return;
    leaf.text = words_of(*leaf.span, path);
  });
  // MODIFY's modify_dict is kept as JSON (droidlet leaves it outside the typed grammar); its
  // spans ("make the cube [red]") become their words too, so handlers read text.
  std::function<void(nlohmann::json&, const std::string&)> walk = [&](nlohmann::json& j, const std::string& path) {
    const bool span = j.is_array() && j.size() == 2 && j[0].is_number_integer() && j[1].is_array() && j[1].size() == 2 &&
                      j[1][0].is_number_integer() && j[1][1].is_number_integer();
    if (span) {
      j = words_of(Span{j[0].get<int>(), j[1][0].get<int>(), j[1][1].get<int>()}, path);
    } else if (j.is_object()) {
      for (auto& [k, v] : j.items()) walk(v, path + "." + k);
    } else if (j.is_array()) {
      for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], path + "[" + std::to_string(i) + "]");
    }
  };
  for (std::size_t i = 0; i < form.action_sequence.size(); ++i)
    if (!form.action_sequence[i].modify_dict.is_null())
      walk(form.action_sequence[i].modify_dict, "action_sequence[" + std::to_string(i) + "].modify_dict");
}

std::vector<std::string> coreference_paths(const LogicalForm& form) {
  std::vector<std::string> out;
  collect_coreference(to_json(form, JsonStyle::kSpans), "", out);
  return out;
}

std::string canonical_key(const LogicalForm& form) { return normalise_for_scoring(to_json(form, JsonStyle::kSpans)).dump(); }

bool logical_forms_equal(const LogicalForm& a, const LogicalForm& b) { return canonical_key(a) == canonical_key(b); }

}  // namespace droidlet::dsl
