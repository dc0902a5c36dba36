// Resolution helpers of the interpreter: reference objects, locations, conditions, units.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/interpreter/interpreter.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/memory/to_query.hpp"
#include "droidlet/task/conditions.hpp"

namespace droidlet::interpreter {

using memory::NodeId;
using nlohmann::json;

std::string leaf_text(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number()) return j.dump();
  if (j.is_object() && j.contains("fixed_value")) return leaf_text(j["fixed_value"]);
  return "";
}

std::string lower_case(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// ---------------------------------------------------------------------------------------------
// Small parsers

std::optional<double> unit_in_metres(const std::string& raw) {
  std::string u;
  for (char c : raw) u.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return 1.0;
  if (u == "cm" || u == "centimeter" || u == "centimeters" || u == "centimetre" || u == "centimetres") return 0.01;
  if (u == "mm" || u == "millimeters" || u == "millimetres") return 0.001;
  if (u == "ft" || u == "foot" || u == "feet") return 0.3048;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "yd" || u == "yard" || u == "yards") return 0.9144;
  if (u == "km" || u == "kilometers" || u == "kilometres") return 1000.0;
  if (u == "step" || u == "steps" || u == "block" || u == "blocks" || u == "space" || u == "spaces") return -1.0;
  return std::nullopt;
}

std::optional<double> parse_number(const std::string& text) {
  static const std::map<std::string, double> kWords = {
      {"zero", 0}, {"a", 1}, {"an", 1}, {"one", 1}, {"two", 2}, {"three", 3}, {"four", 4}, {"five", 5},
      {"six", 6}, {"seven", 7}, {"eight", 8}, {"nine", 9}, {"ten", 10}, {"eleven", 11}, {"twelve", 12},
      {"thirteen", 13}, {"fourteen", 14}, {"fifteen", 15}, {"sixteen", 16}, {"seventeen", 17},
      {"eighteen", 18}, {"nineteen", 19}, {"twenty", 20}, {"thirty", 30}, {"forty", 40}, {"fifty", 50},
      {"hundred", 100}, {"thousand", 1e3}, {"million", 1e6}, {"billion", 1e9}, {"dozen", 12}, {"couple", 2}, {"few", 3}, {"several", 3}, {"once", 1},
      {"twice", 2}, {"thrice", 3}};
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.erase(t.begin());
  if (t.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    double v = std::stod(t, &used);
    if (used == t.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  // "a dozen", "twenty five", "three times"
  std::istringstream in(t);
  std::string w;
  double total = 0;
  bool any = false;
  while (in >> w) {
    if (w == "times" || w == "of" || w == "and") continue;
    auto it = kWords.find(w);
    if (it == kWords.end()) return any ? std::optional<double>(total) : std::nullopt;
    if (w == "hundred" && any) total *= 100;
    else if ((w == "thousand" || w == "million" || w == "billion") && any) total *= it->second;
    else if (w == "dozen" && any) total *= 12;
    else if ((w == "a" || w == "an") && any) continue;
    else total += it->second;
    any = true;
  }
  return any ? std::optional<double>(total) : std::nullopt;
}

std::optional<Eigen::Vector3d> direction_vector(const std::string& d, double yaw) {
  if (d == "LEFT") return left_of(yaw);
  if (d == "RIGHT") return Eigen::Vector3d(-left_of(yaw));
  if (d == "FRONT") return forward_of(yaw);
  if (d == "BACK") return Eigen::Vector3d(-forward_of(yaw));
  if (d == "UP") return Eigen::Vector3d(0, 1, 0);
  if (d == "DOWN") return Eigen::Vector3d(0, -1, 0);
  return std::nullopt;
}

namespace {

std::vector<double> numbers_in(const std::string& text) {
  std::vector<double> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty() && cur != "-" && cur != "." && cur != "-.") {
      try {
        out.push_back(std::stod(cur));
      } catch (const std::exception&) {
      }
    }
    cur.clear();
  };
  for (char c : text) {
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.' || (c == '-' && cur.empty()))
      cur.push_back(c);
    else
      flush();
  }
  flush();
  return out;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// ActionRegistry

void ActionRegistry::add(const std::string& action_type, ActionHandler handler) {
  handlers_[action_type] = std::move(handler);
}

const ActionHandler* ActionRegistry::find(const std::string& action_type) const {
  auto it = handlers_.find(action_type);
  return it == handlers_.end() ? nullptr : &it->second;
}

std::vector<std::string> ActionRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [k, _] : handlers_) {
    if (k == "OTHERACTION" || k == "STOP" || k == "RESUME" || k == "UNDO") continue;
    std::string lower;
    for (char c : k) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    out.push_back(lower);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// InterpretContext

InterpretContext::InterpretContext(AgentContext& ctx, const ActionRegistry& registry, std::string speaker,
                                   std::string chat)
    : ctx_(ctx), registry_(registry), speaker_(std::move(speaker)), chat_(std::move(chat)) {}

memory::Memory& InterpretContext::memory() const { return ctx_.memory(); }

NodeId InterpretContext::speaker_node() const { return memory().player_by_name(speaker_); }

Eigen::Vector3d InterpretContext::speaker_position() const {
  if (NodeId id = speaker_node()) {
    if (auto n = memory().get_node(id); n && n->position) return *n->position;
  }
  return agent_position();
}

double InterpretContext::speaker_yaw() const {
  if (NodeId id = speaker_node()) {
    if (auto n = memory().get_node(id)) return n->yaw;
  }
  return 0.0;
}

Result<Eigen::Vector3d> InterpretContext::speaker_look() const {
  NodeId id = speaker_node();
  if (!id) return fail(ErrorCode::kNotFound, "I don't know who " + speaker_ + " is");
  NodeId att = memory().attention_of(id);
  if (!att) return fail(ErrorCode::kNotFound, "I can't tell where you are looking");
  auto a = memory().get<memory::AttentionNode>(att);
  if (!a) return fail(ErrorCode::kNotFound, "I can't tell where you are looking");
  return a->target;
}

Eigen::Vector3d InterpretContext::agent_position() const {
  if (auto n = memory().get_node(memory().self_id()); n && n->position) return *n->position;
  return Eigen::Vector3d::Zero();
}

double InterpretContext::agent_yaw() const {
  if (auto n = memory().get_node(memory().self_id())) return n->yaw;
  return 0.0;
}

Result<Eigen::Vector3d> InterpretContext::position_of(NodeId id) const {
  auto n = memory().get_node(id);
  if (!n) return fail(ErrorCode::kNotFound, "that is gone");
  if (n->kind == memory::NodeKind::kVoxelObject) {
    auto v = memory::VoxelObjectNode::from_node(*n);
    if (!v.blocks.empty()) return v.position();
  }
  if (n->kind == memory::NodeKind::kAttention) return memory::AttentionNode::from_node(*n).target;
  if (n->position) return *n->position;
  if (n->bounds) return Eigen::Vector3d(n->bounds->center());
  return fail(ErrorCode::kNotFound, "I don't know where that is");
}

void InterpretContext::confirm_referent(const json& ref, NodeId id) { confirmed_[ref.dump()] = id; }

Eigen::Vector3d InterpretContext::attention_anchor() const {
  auto look = speaker_look();
  return look ? *look : speaker_position();
}

NodeId InterpretContext::nearest_to(const std::vector<NodeId>& ids, const Eigen::Vector3d& anchor, double max_dist) const {
  NodeId best = 0;
  double best_d = max_dist * max_dist;
  for (NodeId id : ids) {
    auto p = position_of(id);
    if (!p) continue;
    double d = (*p - anchor).squaredNorm();
    if (d < best_d || (!best && d <= best_d)) best_d = d, best = id;  // ties: the first
  }
  return best;
}

NodeId InterpretContext::guess_referent(const json& filters, const std::vector<std::string>& tags) {
  const bool looking = static_cast<bool>(speaker_look());
  const Eigen::Vector3d anchor = attention_anchor();
  const NodeId speaker = speaker_node();
  // Things a reference can mean; people, the agent, places and gazes are never offered.
  auto nearest = [&](const std::vector<NodeId>& ids, double max_dist) {
    std::vector<NodeId> things;
    for (NodeId id : ids) {
      auto n = memory().get_node(id);
      using memory::NodeKind;
      if (n && id != speaker &&
          (n->kind == NodeKind::kReferenceObject || n->kind == NodeKind::kDetectedObject ||
           n->kind == NodeKind::kVoxelObject || n->kind == NodeKind::kMob || n->kind == NodeKind::kItemStack))
        things.push_back(id);
    }
    return nearest_to(things, anchor, max_dist);
  };
  auto run = [&](const json& f) -> std::vector<NodeId> {
    try {
      return query(f, tags).ids;
    } catch (const ParseError&) {
      return {};
    }
  };
  json relaxed = filters;
  relaxed.erase("selector");
  // "the red cube" when the only cube is blue: the name alone, anywhere.
  if (filters.contains("triples") && filters["triples"].is_array()) {
    json names = json::array();
    for (const auto& t : filters["triples"])
      if (t.is_object() && t.value("pred_text", std::string()) == "has_name") names.push_back(t);
    if (!names.empty() && names.size() < filters["triples"].size()) {
      relaxed["triples"] = names;
      if (NodeId id = nearest(run(relaxed), 1e150)) return id;
    }
  }
  // Else what the speaker is looking at (droidlet's protocol), within a few units of the gaze.
  if (!looking) return 0;
  relaxed.erase("triples");
  constexpr double kLookRadius = 3.0;
  return nearest(run(relaxed), kLookRadius * registry_.hooks.metres_per_unit);
}

NodeId InterpretContext::last_referent() const {
  // The most recently attended reference object that is not a person or the agent.
  NodeId best = 0;
  double best_t = -1e300;
  for (auto kind : {memory::NodeKind::kVoxelObject, memory::NodeKind::kMob, memory::NodeKind::kDetectedObject,
                    memory::NodeKind::kReferenceObject}) {
    for (NodeId id : memory().nodes_of_kind(kind)) {
      auto n = memory().get_node(id);
      if (!n) continue;
      double t = std::max(n->attended_time, n->create_time);
      if (t >= best_t) {
        best_t = t;
        best = id;
      }
    }
  }
  return best;
}

void InterpretContext::remember_referent(NodeId id) {
  if (id && memory().exists(id)) memory().attend(id);
}

memory::QueryResult InterpretContext::query(const json& filters, const std::vector<std::string>& extra_tags) {
  return query(dsl::parse_filters(filters, "filters"), extra_tags);
}

memory::QueryResult InterpretContext::query(const dsl::Filters& filters, const std::vector<std::string>& extra_tags) {
  memory::Query q = memory::to_query(filters, "filters");
  for (const auto& t : extra_tags) {
    memory::TriplePattern p;
    p.pred_text = "has_tag";
    p.obj_text = t;
    q.triples.push_back(p);
  }
  memory::QueryContext qc;
  qc.speaker = speaker_;
  qc.now = ctx_.now();
  qc.seed = ctx_.step();
  memory().set_time(ctx_.now());
  return memory().execute(q, qc);
}

Result<std::vector<NodeId>> InterpretContext::resolve_reference_objects(const json& ref, const ResolveOptions& opt) {
  provisional_.reset();  // a guess belongs to the reference that failed last
  if (!ref.is_object()) return fail(ErrorCode::kInvalidArgument, "I don't understand what you are referring to");
  if (ref.contains("special_reference")) {
    const json& sr = ref["special_reference"];
    std::string s = leaf_text(sr);
    if (s == "SPEAKER") {
      if (NodeId id = speaker_node()) return std::vector<NodeId>{id};
      return fail(ErrorCode::kNotFound, "I don't know where you are");
    }
    if (s == "AGENT") return std::vector<NodeId>{memory().self_id()};
    if (s == "SPEAKER_LOOK") {
      auto look = speaker_look();
      if (!look) return look.error();
      memory::LocationNode loc;
      loc.position = *look;
      return std::vector<NodeId>{memory().add(loc)};
    }
    if (sr.is_object() && sr.contains("coordinates_span")) {
      auto nums = numbers_in(leaf_text(sr["coordinates_span"]));
      if (nums.size() != 3) return fail(ErrorCode::kInvalidArgument, "I need three numbers for a place, x y z");
      memory::LocationNode loc;
      loc.position = {nums[0], nums[1], nums[2]};
      return std::vector<NodeId>{memory().add(loc)};
    }
    return fail(ErrorCode::kInvalidArgument, "I don't know the special reference '" + s + "'");
  }
  if (!confirmed_.empty())
    if (auto it = confirmed_.find(ref.dump()); it != confirmed_.end() && memory().exists(it->second))
      return std::vector<NodeId>{it->second};
  json filters = ref.value("filters", json::object());
  if (filters.is_object() && filters.contains("triples") && filters["triples"].is_array()) {
    // "one of the three cubes": the partitive words are not part of the name
    for (auto& t : filters["triples"]) {
      if (!t.is_object() || t.value("pred_text", std::string()) != "has_name" || !t.contains("obj_text")) continue;
      std::string n = leaf_text(t["obj_text"]);
      std::istringstream in(n);
      std::vector<std::string> w;
      std::string x;
      while (in >> x) w.push_back(x);
      std::size_t k = 0;
      if (k < w.size() && lower_case(w[k]) == "of") ++k;
      if (k > 0 && k < w.size() && (lower_case(w[k]) == "the" || lower_case(w[k]) == "those" || lower_case(w[k]) == "these")) ++k;
      if (k > 0 && k < w.size() && parse_number(w[k])) ++k;
      if (k == 0 || k >= w.size()) continue;
      std::string rest;
      for (std::size_t i = k; i < w.size(); ++i) rest += (rest.empty() ? "" : " ") + w[i];
      t["obj_text"] = rest;
    }
  }
  bool coref = filters.is_object() && filters.value("contains_coreference", std::string()) == "yes";
  std::vector<std::string> tags = opt.extra_tags;
  if (coref) {
    // "it": the thing talked about most recently; "this"/"that": where the speaker looks.
    std::string lower = chat_;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    auto has_word = [&](const std::string& w) {
      std::istringstream in(lower);
      std::string t;
      while (in >> t) {
        while (!t.empty() && !std::isalnum(static_cast<unsigned char>(t.back()))) t.pop_back();
        if (t == w) return true;
      }
      return false;
    };
    filters.erase("contains_coreference");
    if (!has_word("this") && !has_word("that") && !has_word("these") && !has_word("those")) {
      NodeId it = last_referent();
      bool plain = !filters.contains("triples") && !filters.contains("selector");
      if (it && plain) {
        bool ok = true;
        for (const auto& t : tags) ok = ok && memory().has_tag(it, t);
        if (ok) return std::vector<NodeId>{it};
      }
    }
    if (!filters.contains("selector"))
      filters["selector"] = {{"location", {{"reference_object", {{"special_reference", "SPEAKER_LOOK"}}}}}};
  }
  if (opt.ignore_selector) filters.erase("selector");
  memory::QueryResult r;
  try {
    r = query(filters, tags);
  } catch (const ParseError& e) {
    return fail(ErrorCode::kInvalidArgument, std::string("I could not understand that: ") + e.what());
  }
  if (r.ids.empty()) {
    if (NodeId guess = guess_referent(filters, tags)) {
      std::string words;
      if (filters.contains("triples") && filters["triples"].is_array()) {
        std::vector<std::string> name, other;  // "red cube": properties first, the name last
        for (const auto& t : filters["triples"]) {
          if (!t.is_object() || !t.contains("obj_text")) continue;
          std::string w = leaf_text(t["obj_text"]);
          if (w.empty() || w.front() == '_') continue;
          (t.value("pred_text", std::string()) == "has_name" ? name : other).push_back(w);
        }
        for (const auto* part : {&other, &name})
          for (const auto& w : *part) words += (words.empty() ? "" : " ") + w;
      }
      provisional_ = Provisional{ref, guess, words};
    }
    return fail(ErrorCode::kNotFound, "I don't know what you're referring to");
  }
  // Without a selector a reference means one thing; when several match, the one nearest to
  // where the speaker looks (else to the speaker) is meant, as droidlet's paper says.
  if (r.ids.size() > 1 && !filters.contains("selector") && !opt.ignore_selector) {
    NodeId best = nearest_to(r.ids, attention_anchor());
    return std::vector<NodeId>{best ? best : r.ids.front()};
  }
  return r.ids;
}

Result<Eigen::Vector3d> InterpretContext::resolve_location(const json& loc, const std::string& fallback) {
  const AgentHooks& hooks = registry_.hooks;
  json ref;
  if (loc.is_object() && loc.contains("reference_object")) ref = loc["reference_object"];
  std::string reldir = loc.is_object() ? leaf_text(loc.value("relative_direction", json())) : "";
  Eigen::Vector3d base;
  double frame_yaw = speaker_yaw();
  if (reldir == "BETWEEN") {
    std::vector<NodeId> two;
    if (loc.contains("reference_object_1") && loc.contains("reference_object_2")) {
      auto a = resolve_reference_objects(loc["reference_object_1"]);
      if (!a) return a.error();
      auto b = resolve_reference_objects(loc["reference_object_2"]);
      if (!b) return b.error();
      two = {a->front(), b->front()};
    } else if (!ref.is_null()) {
      // "between the two cubes": one reference naming two things; when it names more, the
      // two nearest to where the speaker looks.
      auto all = resolve_reference_objects(ref);
      if (!all) return all.error();
      std::vector<NodeId> ids = *all;
      if (ids.size() < 2) {
        ResolveOptions every;
        every.ignore_selector = true;
        auto more = resolve_reference_objects(ref, every);
        if (more) ids = *more;
      }
      std::vector<NodeId> pool = ids;
      for (int k = 0; k < 2 && !pool.empty(); ++k) {
        NodeId best = ids.size() > 2 ? nearest_to(pool, attention_anchor()) : pool.front();
        if (!best) best = pool.front();
        two.push_back(best);
        pool.erase(std::find(pool.begin(), pool.end(), best));
      }
      if (two.size() < 2) return fail(ErrorCode::kNotFound, "I only know one of those; between it and what?");
    } else {
      return fail(ErrorCode::kInvalidArgument, "between what and what?");
    }
    auto pa = position_of(two[0]);
    auto pb = position_of(two[1]);
    if (!pa) return pa.error();
    if (!pb) return pb.error();
    base = 0.5 * (*pa + *pb);
  } else if (!ref.is_null()) {
    auto r = resolve_reference_objects(ref);
    if (!r) return r.error();
    auto p = position_of(r->front());
    if (!p) return p.error();
    base = *p;
    if (r->front() == memory().self_id() && !reldir.empty()) {
      // "go left" has the agent as reference; directions still follow the speaker's frame.
    }
    remember_referent(r->front());
  } else if (loc.is_object() && loc.value("contains_coreference", std::string()) == "yes") {
    // droidlet's convention: "here" is where the speaker stands, "there"/"that" where they look.
    std::string lower_chat = lower_case(chat_);
    bool here = false;
    std::string w;
    for (char ch : lower_chat + " ") {
      if (std::isalnum(static_cast<unsigned char>(ch))) {
        w.push_back(ch);
      } else {
        here = here || w == "here";
        w.clear();
      }
    }
    if (here) {
      base = speaker_position();
    } else {
      auto look = speaker_look();
      if (!look) return look.error();
      base = *look;
    }
  } else if (fallback == "SPEAKER") {
    base = speaker_position();
  } else if (fallback == "AGENT") {
    base = agent_position();
  } else {
    auto look = speaker_look();
    if (!look) return look.error();
    base = *look;
  }
  if (reldir.empty() || reldir == "BETWEEN" || reldir == "NEAR" || reldir == "INSIDE" || reldir == "AROUND")
    return base;
  double steps = hooks.default_steps;
  if (loc.contains("steps")) {
    auto n = parse_number(leaf_text(loc["steps"]));
    if (!n) return fail(ErrorCode::kInvalidArgument, "how far is '" + leaf_text(loc["steps"]) + "'?");
    steps = *n;
    if (loc.contains("has_measure")) {
      auto m = unit_in_metres(leaf_text(loc["has_measure"]));
      if (m && *m > 0) steps = steps * *m * hooks.metres_per_unit;
    }
  }
  if (reldir == "AWAY") {
    Eigen::Vector3d from = speaker_position();
    Eigen::Vector3d d = base - from;
    d.y() = 0;
    if (d.norm() < 1e-9) d = forward_of(frame_yaw);
    return Eigen::Vector3d(base + d.normalized() * steps);
  }
  auto dir = direction_vector(reldir, frame_yaw);
  if (!dir) return fail(ErrorCode::kUnsupported, "I don't know how to go " + reldir);
  return Eigen::Vector3d(base + *dir * steps);
}

namespace {
// A comparator side, evaluated when the condition is checked.
std::function<std::optional<double>(InterpretContext&)> value_extractor(const json& side, const std::string& measure,
                                                                        const std::string& path, double* start) {
  const json& v = side.is_object() && side.contains("value_extractor") ? side["value_extractor"] : side;
  double scale = 1;
  if (measure == "minutes" || measure == "minute") scale = 60;
  else if (measure == "hours" || measure == "hour") scale = 3600;
  if (v.is_string()) {
    std::string t = v.get<std::string>();
    if (t == "NULL") {
      return [start](InterpretContext& ic) -> std::optional<double> {
        if (*start < 0) *start = ic.agent().now();
        return ic.agent().now() - *start;
      };
    }
    auto n = parse_number(t);
    if (!n) throw ParseError(path + ": expected a number, got \"" + t + "\"");
    double val = *n * scale;
    return [val](InterpretContext&) -> std::optional<double> { return val; };
  }
  if (v.is_number()) {
    double val = v.get<double>() * scale;
    return [val](InterpretContext&) -> std::optional<double> { return val; };
  }
  if (v.is_object() && v.contains("filters")) {
    json f = v["filters"];
    memory::parse_filters(f, json_path(path, "filters"));  // validate now
    return [f](InterpretContext& ic) -> std::optional<double> {
      auto r = ic.query(f);
      for (const auto& val : r.values)
        if (val.is_number()) return val.get<double>();
      return std::nullopt;
    };
  }
  if (v.is_object() && v.contains("attribute") && v["attribute"].is_object() &&
      v["attribute"].contains("linear_extent")) {
    json le = v["attribute"]["linear_extent"];
    return [le](InterpretContext& ic) -> std::optional<double> {
      auto point = [&](const char* key) -> std::optional<Eigen::Vector3d> {
        if (!le.contains(key)) return ic.speaker_position();
        auto r = ic.resolve_reference_objects(le[key].value("reference_object", le[key]));
        if (!r) return std::nullopt;
        auto p = ic.position_of(r->front());
        return p ? std::optional<Eigen::Vector3d>(*p) : std::nullopt;
      };
      auto a = point("source");
      auto b = point("destination");
      if (!a || !b) return std::nullopt;
      return (*a - *b).norm();
    };
  }
  throw ParseError(path + ": unsupported value_extractor " + v.dump());
}
}  // namespace

std::shared_ptr<task::Condition> InterpretContext::resolve_condition(const json& c, const std::string& path) {
  if (!c.is_object()) throw ParseError(path + ": expected a condition object");
  std::string type = leaf_text(c.value("condition_type", json()));
  const std::string speaker = speaker_;
  const ActionRegistry* reg = &registry_;
  if (type == "NEVER") return task::never();
  if (type == "AND" || type == "OR") {
    const char* key = type == "AND" ? "and_condition" : "or_condition";
    json parts = c.contains(key) ? c[key] : c.value("condition", json::array());
    if (!parts.is_array()) throw ParseError(json_path(path, key) + ": expected a list of conditions");
    std::vector<std::shared_ptr<task::Condition>> out;
    for (std::size_t i = 0; i < parts.size(); ++i) out.push_back(resolve_condition(parts[i], json_path(json_path(path, key), i)));
    return type == "AND" ? task::all_of(std::move(out)) : task::any_of(std::move(out));
  }
  if (type == "NOT") {
    json inner = c.contains("not_condition") ? c["not_condition"] : c.value("condition", json());
    return task::negate(resolve_condition(inner, json_path(path, "not_condition")));
  }
  if (type == "TIME" || type == "COMPARATOR") {
    json comp = type == "TIME" ? c.value("condition", json::object()).value("comparator", json()) : c.value("condition", json());
    if (!comp.is_object()) throw ParseError(json_path(path, "condition") + ": expected a comparator");
    std::string cmp_name = leaf_text(comp.value("comparison_type", json("GREATER_THAN")));
    task::Comparison cmp = task::parse_comparison(cmp_name);
    std::string measure = leaf_text(comp.value("comparison_measure", json()));
    auto start = std::make_shared<double>(-1);
    auto left = value_extractor(comp.value("input_left", json("NULL")), type == "TIME" ? "" : measure,
                                json_path(json_path(path, "condition"), "input_left"), start.get());
    auto right = value_extractor(comp.value("input_right", json("0")), measure,
                                 json_path(json_path(path, "condition"), "input_right"), start.get());
    std::shared_ptr<task::Condition> event;
    if (type == "TIME" && c.contains("event")) event = resolve_condition(c["event"], json_path(path, "event"));
    auto fired = std::make_shared<bool>(!event);
    return task::make_condition(
        [=](AgentContext& ctx) {
          InterpretContext ic(ctx, *reg, speaker, "");
          if (!*fired) {
            if (!event->check(ctx)) return false;
            *fired = true;
            *start = ctx.now();
          }
          auto l = left(ic);
          auto r = right(ic);
          if (!l || !r) return false;
          return task::compare(*l, cmp, *r, 1e-6);
        },
        fmt::format("{} {}", type, cmp_name));
  }
  if (type == "MEMORY") {
    // memory_exists: the filters match something; memory_modified: what they match changed
    // (added, removed or updated) since the condition was first checked.
    json cond = c.value("condition", json::object());
    const bool modified = cond.contains("memory_modified");
    json f = modified ? cond["memory_modified"] : cond.value("memory_exists", json());
    if (!f.is_object()) throw ParseError(json_path(path, "condition") + ": expected memory_exists or memory_modified filters");
    memory::parse_filters(f, json_path(json_path(path, "condition"), modified ? "memory_modified" : "memory_exists"));
    auto baseline = std::make_shared<std::optional<std::pair<std::vector<NodeId>, double>>>();
    return task::make_condition(
        [=](AgentContext& ctx) {
          InterpretContext ic(ctx, *reg, speaker, "");
          auto r = ic.query(f);
          if (!modified) return !r.ids.empty();
          double latest = 0;
          for (NodeId id : r.ids)
            if (auto n = ic.memory().get_node(id)) latest = std::max(latest, n->updated_time);
          if (!*baseline) {
            *baseline = std::make_pair(r.ids, latest);
            return false;
          }
          return r.ids != (*baseline)->first || latest > (*baseline)->second;
        },
        modified ? "memory modified" : "memory exists");
  }
  auto custom = registry_.hooks.conditions.find(type);
  if (custom != registry_.hooks.conditions.end()) return custom->second(*this, c, path);
  throw ParseError(json_path(path, "condition_type") + ": unknown value \"" + type + "\"");
}

}  // namespace droidlet::interpreter
