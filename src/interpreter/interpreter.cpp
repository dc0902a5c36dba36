// The interpreter dialogue objects (commands, questions, statements) and the handlers every
// agent shares.
#include "droidlet/interpreter/interpreter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/task/conditions.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::interpreter {

using memory::NodeId;
using nlohmann::json;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string leaf(const json& j) { return leaf_text(j); }
std::string lower(const std::string& s) { return lower_case(s); }

std::string fmt_number(double v) {
  if (std::abs(v - std::round(v)) < 1e-6) return fmt::format("{}", static_cast<long long>(std::llround(v)));
  return fmt::format("{:.2f}", v);
}

std::string fmt_point(const Eigen::Vector3d& p) {
  return "(" + fmt_number(p.x()) + ", " + fmt_number(p.y()) + ", " + fmt_number(p.z()) + ")";
}

// Runs `target`'s undo once confirmed.
class UndoTask : public task::Task {
 public:
  explicit UndoTask(task::TaskId target) : Task("undo"), target_(target) {}

 protected:
  task::StepStatus on_step(AgentContext& ctx) override {
    task::Task* t = ctx.tasks().find(target_);
    if (!t) return fail("the task to undo is gone");
    auto r = t->undo(ctx);
    if (!r.ok()) return fail(r.error().message);
    return task::StepStatus::kFinished;
  }

 private:
  task::TaskId target_;
};

// Re-resolves a moving target and walks to it until the stop condition holds ("follow").
std::shared_ptr<task::Task> follow_task(InterpretContext& ic, const json& location,
                                        std::shared_ptr<task::Condition> stop) {
  const ActionRegistry* reg = &ic.registry();
  std::string speaker = ic.speaker();
  auto rep = std::make_shared<task::Repeat>(
      "move",
      [reg, speaker, location](AgentContext& ctx, int) -> std::shared_ptr<task::Task> {
        InterpretContext inner(ctx, *reg, speaker, "");
        auto p = inner.resolve_location(location);
        if (!p) return nullptr;
        // Following ends on the target's own cell in a voxel world (people and mobs do not
        // block), next to it in a robot world (within 1 cell / 1.5 m either way).
        return reg->hooks.move_to(inner, *p, !reg->hooks.integer_cells);
      },
      -1);
  rep->set_stop_condition(std::move(stop));
  return rep;
}

// A relative direction is read in the speaker's frame (spec/scenario.md); when that is not the
// agent's own, the agent says so ("going 2 m forward from where you face"), so that nobody is
// surprised by which way "left" went. "" when the move has no such direction.
std::string frame_said(InterpretContext& ic, const json& loc) {
  if (!loc.is_object()) return "";
  const std::string dir = leaf(loc.value("relative_direction", json()));
  static const std::map<std::string, std::string> kWords = {
      {"LEFT", "left"}, {"RIGHT", "right"}, {"FRONT", "forward"}, {"BACK", "back"}};
  auto w = kWords.find(dir);
  if (w == kWords.end() || !ic.speaker_node()) return "";
  const auto& hooks = ic.registry().hooks;
  std::string amount;
  if (loc.contains("steps")) {
    amount = leaf(loc["steps"]);
    auto n = parse_number(amount);
    if (n) amount = fmt_number(*n);
    std::string unit = loc.contains("has_measure") ? leaf(loc["has_measure"]) : hooks.integer_cells ? "blocks" : "m";
    // the parsed chat's words are lemmas ("meter"): say the plural a person would
    if (n && *n != 1 && unit.size() > 2 && unit.back() != 's')
      unit = unit == "foot" ? "feet" : unit == "inch" ? "inches" : unit + "s";
    amount += " " + unit;
  } else {
    amount = fmt_number(hooks.default_steps) + (hooks.integer_cells ? " blocks" : " m");
  }
  const json& ro = loc.value("reference_object", json());
  const bool from_self = ro.is_null() || leaf(ro.value("special_reference", json())) == "AGENT";
  if (from_self) return "going " + amount + " " + w->second + " from where you face.";
  return "going " + amount + " " + (dir == "FRONT" ? std::string("in front") : w->second) + " of it, as you face.";
}

bool refers_to_object(const json& loc) {
  if (!loc.is_object() || !loc.contains("reference_object")) return false;
  if (loc.contains("relative_direction")) return false;
  const json& ro = loc["reference_object"];
  return ro.is_object() && ro.contains("filters");
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Common handlers

void add_common_handlers(ActionRegistry& reg) {
  reg.add("MOVE", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    const auto& hooks = ic.registry().hooks;
    if (!hooks.move_to) return fail(ErrorCode::kUnsupported, "I can't move");
    json loc = a.value("location", json::object());
    if (a.contains("stop_condition")) {
      auto stop = ic.resolve_condition(a["stop_condition"], "stop_condition");
      HandlerResult r;
      r.tasks.push_back(follow_task(ic, loc, stop));
      return r;
    }
    auto p = ic.resolve_location(loc, "SPEAKER_LOOK");
    if (!p) return p.error();
    HandlerResult r;
    r.tasks.push_back(hooks.move_to(ic, *p, refers_to_object(loc)));
    r.reply = frame_said(ic, loc);
    memory::LocationNode where;
    where.position = ic.registry().hooks.integer_cells ? Eigen::Vector3d(p->array().round()) : *p;
    r.target = ic.memory().add(where);
    return r;
  });
  reg.add("STOP", [](InterpretContext& ic, const json&) -> Result<HandlerResult> {
    std::size_t n = ic.agent().tasks().pause_all(ic.agent());
    if (ic.agent().has_mover()) ic.agent().mover().stop();
    HandlerResult r;
    r.reply = n > 0 ? "ok, I stopped." : "I'm not doing anything.";
    return r;
  });
  reg.add("RESUME", [](InterpretContext& ic, const json&) -> Result<HandlerResult> {
    std::size_t n = ic.agent().tasks().resume_all(ic.agent());
    HandlerResult r;
    r.reply = n > 0 ? "ok, going on." : "there is nothing to resume.";
    return r;
  });
  reg.add("UNDO", [](InterpretContext& ic, const json&) -> Result<HandlerResult> {
    task::Task* t = ic.agent().tasks().last_undoable();
    if (!t) return fail(ErrorCode::kNotFound, "there is nothing I can undo.");
    HandlerResult r;
    r.tasks.push_back(std::make_shared<UndoTask>(t->id()));
    r.confirm = "do you want me to undo the last " + t->name() + "?";
    return r;
  });
  reg.add("OTHERACTION", [](InterpretContext& ic, const json&) -> Result<HandlerResult> {
    // An action outside the DSL: say so, and what can be done instead.
    std::string known;
    for (const auto& n : ic.registry().names())
      if (n != "otheraction") known += (known.empty() ? "" : ", ") + n;
    std::string what = ic.chat().empty() ? std::string("that") : "\"" + ic.chat() + "\"";
    return fail(ErrorCode::kUnsupported, "I can't do " + what + ": it is not one of my actions (I can " + known + ").");
  });
  reg.add("DANCE", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    const auto& hooks = ic.registry().hooks;
    HandlerResult r;
    json dt = a.value("dance_type", json::object());
    auto facing_tasks = [&](const json& f, bool body) -> Result<std::shared_ptr<task::Task>> {
      if (f.contains("relative_yaw")) {
        auto deg = parse_number(leaf(f["relative_yaw"]));
        if (!deg) return fail(ErrorCode::kInvalidArgument, "how far should I turn?");
        double rad = *deg * kPi / 180.0;
        if (body) {
          if (!hooks.turn) return fail(ErrorCode::kUnsupported, "I can't turn");
          return hooks.turn(ic, rad);
        }
        if (!hooks.look_turn) return fail(ErrorCode::kUnsupported, "I can't turn my head");
        return hooks.look_turn(ic, rad, 0.0);
      }
      if (f.contains("relative_pitch")) {
        auto deg = parse_number(leaf(f["relative_pitch"]));
        if (!deg || !hooks.look_turn) return fail(ErrorCode::kInvalidArgument, "I can't look that way");
        return hooks.look_turn(ic, 0.0, *deg * kPi / 180.0);
      }
      if (f.contains("location")) {
        auto p = ic.resolve_location(f["location"], "SPEAKER_LOOK");
        if (!p) return p.error();
        if (!hooks.look_at) return fail(ErrorCode::kUnsupported, "I can't look at things");
        return hooks.look_at(ic, *p);
      }
      return fail(ErrorCode::kInvalidArgument, "which way should I face?");
    };
    if (dt.contains("body_turn")) {
      auto t = facing_tasks(dt["body_turn"], true);
      if (!t) return t.error();
      r.tasks.push_back(*t);
    } else if (dt.contains("look_turn")) {
      auto t = facing_tasks(dt["look_turn"], false);
      if (!t) return t.error();
      r.tasks.push_back(*t);
    } else if (dt.contains("point")) {
      const json& pf = dt["point"];
      Result<Eigen::Vector3d> p = pf.contains("location") ? ic.resolve_location(pf["location"]) : ic.speaker_look();
      if (!p) return p.error();
      if (!hooks.point_at) return fail(ErrorCode::kUnsupported, "I can't point");
      r.tasks.push_back(hooks.point_at(ic, *p));
    } else if (const json loc = a.value("location", json::object());
               loc.is_object() && loc.contains("reference_object") &&
               (a.value("dance_pattern", std::string()) == "MOVE_AROUND" ||
                lower(loc.value("relative_direction", std::string())) == "around" ||
                lower(loc.value("relative_direction", std::string())) == "clockwise" ||
                lower(loc.value("relative_direction", std::string())) == "anticlockwise")) {
      // droidlet's RefObjMovement: "walk around the tower" circles the object once, a step
      // clear of its sides, starting from the point of the circle nearest the agent.
      auto ids = ic.resolve_reference_objects(loc["reference_object"]);
      if (!ids) return ids.error();
      auto centre = ic.position_of(ids->front());
      if (!centre) return centre.error();
      if (!hooks.move_to) return fail(ErrorCode::kUnsupported, "I can't move");
      double half = 0;
      if (auto n = ic.memory().get_node(ids->front()); n && n->bounds)
        half = 0.5 * std::max(n->bounds->sizes().x(), n->bounds->sizes().z());
      const double radius = half + 2.0 * hooks.metres_per_unit * (hooks.integer_cells ? 1.0 : 0.5);
      const bool clockwise = lower(loc.value("relative_direction", std::string())) == "clockwise";
      Eigen::Vector3d from = ic.agent_position() - *centre;
      double start = std::atan2(from.x(), from.z());
      constexpr int kPoints = 8;
      for (int k = 1; k <= kPoints; ++k) {
        // yaw grows to the left (anticlockwise seen from above)
        double ang = start + (clockwise ? -1.0 : 1.0) * 2.0 * kPi * k / kPoints;
        Eigen::Vector3d p(centre->x() + radius * std::sin(ang), ic.agent_position().y(), centre->z() + radius * std::cos(ang));
        r.tasks.push_back(hooks.move_to(ic, p, false));
      }
      r.target = ids->front();
      ic.remember_referent(ids->front());
    } else {
      std::string name = "dance";
      if (dt.contains("filters")) {
        for (const auto& t : dt["filters"].value("triples", json::array()))
          if (t.contains("obj_text")) name = lower(leaf(t["obj_text"]));
      }
      if (!hooks.dance) return fail(ErrorCode::kUnsupported, "I can't dance");
      auto d = hooks.dance(ic, name);
      if (!d) return fail(ErrorCode::kNotFound, "I don't know the dance '" + name + "'");
      if (a.contains("stop_condition")) {
        // "dance for 2 seconds" / "dance until ...": droidlet loops the dance until its stop
        // condition holds, so the dance is repeated rather than ended after one round.
        const ActionRegistry* reg = &ic.registry();
        std::string who = ic.speaker(), chat = ic.chat();
        auto first = std::make_shared<std::shared_ptr<task::Task>>(d);
        d = std::make_shared<task::Repeat>(
            d->name(),
            [reg, who, chat, name, first](AgentContext& c, int i) -> std::shared_ptr<task::Task> {
              if (i == 0) return *first;
              InterpretContext inner(c, *reg, who, chat);
              return reg->hooks.dance ? reg->hooks.dance(inner, name) : nullptr;
            },
            -1);
      }
      r.tasks.push_back(d);
    }
    if (a.contains("stop_condition") && !r.tasks.empty())
      r.tasks.back()->set_stop_condition(ic.resolve_condition(a["stop_condition"], "stop_condition"));
    return r;
  });
}

// ---------------------------------------------------------------------------------------------
// SCOUT

namespace {
std::string describe_reference(const json& ref) {
  std::vector<std::string> name, other;
  for (const auto& t : ref.value("filters", json::object()).value("triples", json::array())) {
    if (!t.is_object() || !t.contains("obj_text")) continue;
    std::string w = leaf(t["obj_text"]);
    if (w.empty() || w[0] == '_') continue;
    (t.value("pred_text", std::string()) == "has_name" ? name : other).push_back(w);
  }
  std::string out;
  for (const auto* part : {&other, &name})
    for (const auto& w : *part) out += (out.empty() ? "" : " ") + w;
  return out.empty() ? "it" : "the " + out;
}

// Says where the scouted thing is, or that it was not found.
class ScoutReportTask : public task::Task {
 public:
  ScoutReportTask(const ActionRegistry* reg, std::string speaker, json ref)
      : Task("scout"), reg_(reg), speaker_(std::move(speaker)), ref_(std::move(ref)) {}

 protected:
  task::StepStatus on_step(AgentContext& ctx) override {
    InterpretContext ic(ctx, *reg_, speaker_, "");
    std::string what = describe_reference(ref_);
    auto found = ic.resolve_reference_objects(ref_);
    if (!found || found->empty()) {
      ctx.say("I looked around but I didn't find " + what + ".");
      return fail("not found: " + what);
    }
    auto p = ic.position_of(found->front());
    ic.remember_referent(found->front());
    ctx.say(p ? "I found " + what + " at " + fmt_point(*p) + "." : "I found " + what + ".");
    return task::StepStatus::kFinished;
  }

 private:
  const ActionRegistry* reg_;
  std::string speaker_;
  json ref_;
};
}  // namespace

Result<std::shared_ptr<task::Task>> scout_for(InterpretContext& ic, const json& ref, std::shared_ptr<task::Task> explore) {
  if (!explore) return fail(ErrorCode::kUnsupported, "I can't explore here");
  if (!ref.is_object() || !ref.contains("filters")) return explore;
  json filters = ref["filters"];
  if (!filters.is_object()) return fail(ErrorCode::kInvalidArgument, "reference_object.filters: expected an object");
  filters.erase("selector");
  json cond = {{"condition_type", "MEMORY"}, {"condition", {{"memory_exists", filters}}}};
  explore->set_stop_condition(ic.resolve_condition(cond, "reference_object"));
  auto report = std::make_shared<ScoutReportTask>(&ic.registry(), ic.speaker(), ref);
  return std::shared_ptr<task::Task>(std::make_shared<task::Sequence>(std::vector<std::shared_ptr<task::Task>>{explore, report}, "scout"));
}

// ---------------------------------------------------------------------------------------------
// Interpreter

Interpreter::Interpreter(std::string speaker, json lf, std::string chat, std::shared_ptr<const ActionRegistry> registry)
    : DialogueObject("interpreter", std::move(speaker)), lf_(std::move(lf)), chat_(std::move(chat)),
      registry_(std::move(registry)) {}

namespace {
// Runs every action's handler; returns the results or the first failure message.
Result<std::vector<HandlerResult>> run_handlers(InterpretContext& ic, const json& actions) {
  std::vector<HandlerResult> out;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const json& a = actions[i];
    std::string type = leaf(a.value("action_type", json()));
    const ActionHandler* h = ic.registry().find(type);
    if (!h) return fail(ErrorCode::kUnsupported, "I don't know how to " + lower(type) + " yet.");
    Result<HandlerResult> r = fail(ErrorCode::kFailed, "");
    try {
      r = (*h)(ic, a);
    } catch (const ParseError& e) {
      return fail(ErrorCode::kInvalidArgument, std::string("I didn't understand that: ") + e.what());
    }
    if (!r) return r.error();
    out.push_back(std::move(*r));
  }
  return out;
}

// Links the task's memory node to what it acts on (task_reference_object) once the task is
// scheduled and mirrored: the link rides on the init condition, checked after mirroring.
void link_target(task::Task& t, NodeId target) {
  if (t.init_condition()) return;  // a task with its own init condition keeps it, unlinked
  auto done = std::make_shared<bool>(false);
  task::Task* raw = &t;
  t.set_init_condition(task::make_condition(
      [done, raw, target](AgentContext& ctx) {
        if (!*done && ctx.has_memory() && raw->id()) {
          NodeId tn = ctx.memory().task_node(static_cast<std::int64_t>(raw->id()));
          if (tn && ctx.memory().exists(target)) {
            ctx.memory().add_triple({0, memory::TripleTerm::of(tn), "task_reference_object", memory::TripleTerm::of(target), 1.0});
            *done = true;
          }
        }
        return true;
      },
      "linked"));
}

std::optional<int> repeat_count(const dsl::LogicalForm& form) {
  // remove_condition "N times": RUN_COUNT EQUAL N, at the top level or on the single action
  // (the reader moves a lone action's condition to the top; both are looked at). droidlet
  // writes the sides as {"filters": ...} / {"value": N}; any of the three keys reads the same.
  const dsl::Condition* rc = nullptr;
  if (form.remove_condition) rc = &*form.remove_condition;
  else if (form.action_sequence.size() == 1 && form.action_sequence[0].remove_condition)
    rc = &*form.action_sequence[0].remove_condition;
  if (!rc || !rc->comparator || !rc->comparator->input_left || !rc->comparator->input_right) return std::nullopt;
  auto is_run_count = [](const dsl::Attribute* a) {
    return a && a->kind == dsl::Attribute::Kind::kName && lower(a->name) == "run_count";
  };
  const dsl::ValueExtractor& left = rc->comparator->input_left->value;
  const bool run_count = is_run_count(left.attribute ? &*left.attribute : nullptr) ||
                         (left.filters && left.filters->output && left.filters->output->attribute &&
                          is_run_count(&*left.filters->output->attribute));
  if (!run_count) return std::nullopt;
  const dsl::ValueExtractor& right = rc->comparator->input_right->value;
  if (!right.leaf) return std::nullopt;
  auto n = parse_number(right.leaf->text);
  if (!n || *n < 1) return std::nullopt;
  return static_cast<int>(*n);
}
}  // namespace

namespace {
// How a clarification names the object it guesses: "the red cube at (8, 63, 8)" (its colour,
// its name or first own tag, where it is, to a tenth); "" when memory knows none of these.
std::string guess_words(InterpretContext& ic, memory::NodeId id) {
  auto node = ic.memory().get_node(id);
  if (!node) return {};
  std::string name = node->name;
  if (name.empty())
    for (const auto& t : ic.memory().tags_of(id))
      if (!t.empty() && t[0] != '_' && t != "VOXEL_OBJECT") {
        name = t;
        break;
      }
  std::string colour;
  memory::TripleFilter f;
  f.subject = memory::TripleTerm::of(id);
  f.predicate = "has_colour";
  for (const auto& t : ic.memory().get_triples(f))
    if (!t.object.is_node() && !t.object.text.empty()) {
      colour = t.object.text;
      break;
    }
  std::string where;
  if (auto p = ic.position_of(id)) {
    auto tenth = [](double v) { return fmt::format("{:g}", std::round(v * 10) / 10 + 0.0); };
    where = " at (" + tenth(p->x()) + ", " + tenth(p->y()) + ", " + tenth(p->z()) + ")";
  }
  if (name.empty() && colour.empty()) return where.empty() ? std::string() : "the thing" + where;
  return "the " + (colour.empty() ? "" : colour + " ") + (name.empty() ? "thing" : name) + where;
}
}  // namespace

dialogue::DialogueStep Interpreter::on_step(AgentContext& ctx, const std::optional<Chat>&) {
  dialogue::DialogueStep s;
  s.finished = true;
  json actions = lf_.contains("action_sequence") ? lf_["action_sequence"]
                 : lf_.contains("action")        ? json::array({lf_["action"]})
                                                 : json::array();
  if (!actions.is_array() || actions.empty()) {
    s.say.push_back("I thought you wanted me to do something, but now I don't know what.");
    return s;
  }
  if (declined_) {
    s.say.push_back("I don't know what you're referring to");
    return s;
  }
  InterpretContext ic(ctx, *registry_, speaker(), chat_);
  for (const auto& [ref, id] : confirmed_) ic.confirm_referent(ref, id);
  auto results = run_handlers(ic, actions);
  if (!results) {
    // Nothing matched a reference, but something may be what was meant: point at it and ask;
    // this object stays below the question and interprets again with the answer.
    constexpr int kMaxClarifications = 3;
    const auto& guess = ic.provisional();
    if (results.error().code == ErrorCode::kNotFound && guess && clarifications_ < kMaxClarifications) {
      ++clarifications_;
      asked_ = std::make_pair(guess->ref, guess->candidate);
      std::shared_ptr<task::Task> point;
      if (registry_->hooks.point_at)
        if (auto p = ic.position_of(guess->candidate)) point = registry_->hooks.point_at(ic, *p);
      // The question names its guess ("Do you mean the red cube at (8, 63, 8)?"): pointing
      // alone is lost on a speaker who is not looking, or on a robot's user far away.
      const std::string meant = guess_words(ic, guess->candidate);
      std::string question = (guess->description.empty() ? "I can't find that." : "I can't find the " + guess->description + ".") +
                             " Do you mean " + (meant.empty() ? "this" : meant) + "?";
      s.finished = false;
      s.push.push_back(std::make_shared<dialogue::ClarifyReferenceObject>(speaker(), json(guess->candidate), point, question));
      return s;
    }
    s.say.push_back(results.error().message);
    return s;
  }
  std::vector<std::shared_ptr<task::Task>> tasks;
  std::string reply, confirm;
  for (auto& r : *results)
    if (r.target)
      for (auto& t : r.tasks) link_target(*t, r.target);
  for (auto& r : *results) {
    for (auto& t : r.tasks) tasks.push_back(std::move(t));
    if (!r.reply.empty()) reply = r.reply;
    if (!r.confirm.empty()) confirm = r.confirm;
    if (r.dialogue) s.push.push_back(r.dialogue);
  }
  std::optional<int> times;
  try {
    times = repeat_count(dsl::parse_logical_form(lf_));
  } catch (const ParseError&) {
    // the form was read when the chat came in; a part the reader refuses is no count
  }
  if (auto n = times; n && *n > 1 && !tasks.empty()) {
    // Each iteration interprets the actions afresh, so targets are re-resolved.
    auto reg = registry_;
    std::string who = speaker(), chat = chat_;
    json acts = actions;
    std::string name = tasks.front()->name();
    auto first = std::make_shared<std::vector<std::shared_ptr<task::Task>>>(tasks);
    tasks = {std::make_shared<task::Repeat>(
        name,
        [reg, who, chat, acts, first](AgentContext& c, int i) -> std::shared_ptr<task::Task> {
          std::vector<std::shared_ptr<task::Task>> ts;
          if (i == 0) {
            ts = *first;
          } else {
            InterpretContext inner(c, *reg, who, chat);
            auto rs = run_handlers(inner, acts);
            if (!rs) return nullptr;
            for (auto& r : *rs)
              for (auto& t : r.tasks) ts.push_back(t);
          }
          if (ts.empty()) return nullptr;
          return ts.size() == 1 ? ts.front() : std::make_shared<task::Sequence>(ts);
        },
        *n)};
  }
  if (tasks.size() > 1) tasks = {std::make_shared<task::Sequence>(tasks)};
  if (!confirm.empty() && !tasks.empty()) {
    s.push.push_back(std::make_shared<dialogue::ConfirmTask>(speaker(), confirm, std::move(tasks)));
    return s;
  }
  s.tasks = std::move(tasks);
  if (!reply.empty()) s.say.push_back(reply);
  else if (!s.tasks.empty()) s.say.push_back("ok");
  return s;
}

void Interpreter::on_child_finished(AgentContext&, const json& data) {
  if (!asked_) return;
  if (data.value("response", std::string()) == "yes") confirmed_.push_back(*asked_);
  else declined_ = true;
  asked_.reset();
}

// ---------------------------------------------------------------------------------------------
// GET_MEMORY

GetMemoryHandler::GetMemoryHandler(std::string speaker, json lf, std::string chat, std::shared_ptr<const ActionRegistry> registry)
    : DialogueObject("get_memory", std::move(speaker)), lf_(std::move(lf)), chat_(std::move(chat)),
      registry_(std::move(registry)) {}

namespace {
std::string describe_value(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return fmt_number(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_array() && v.size() == 3 && v[0].is_number())
    return fmt_point({v[0].get<double>(), v[1].get<double>(), v[2].get<double>()});
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + describe_value(e);
    return s;
  }
  if (v.is_null()) return "";
  return v.dump();
}

// English for answers: plurals, articles and lists, so that answers are sentences a person says.
std::string plural(const std::string& noun) {
  if (noun.empty()) return noun;
  auto ends = [&](const char* e) {
    std::string x(e);
    return noun.size() >= x.size() && noun.compare(noun.size() - x.size(), x.size(), x) == 0;
  };
  if (ends("s") || ends("x") || ends("z") || ends("ch") || ends("sh")) return noun + "es";
  if (ends("y") && noun.size() > 1 && std::string("aeiou").find(noun[noun.size() - 2]) == std::string::npos)
    return noun.substr(0, noun.size() - 1) + "ies";
  return noun + "s";
}

std::string with_article(const std::string& name) {
  if (name.empty()) return name;
  return (std::string("aeiouAEIOU").find(name[0]) != std::string::npos ? "an " : "a ") + name;
}

std::string list_and(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}

// The words of a query's triples that say what it is about ("red cube"): colours and other
// properties first, then the name or tag; "" when the query names nothing.
std::string described(const dsl::Filters& filters) {
  static const std::set<std::string> kSpecial = {"SELF", "SPEAKER", "AGENT", "THIS", "CURRENTLY_RUNNING", "FINISHED",
                                                 "VOXEL_OBJECT"};
  std::vector<std::string> adjectives;
  std::string noun;
  for (const auto& t : filters.triples) {
    if (!t.obj_text) continue;
    const std::string& obj = t.obj_text->text;
    std::string up = obj;
    for (auto& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (obj.empty() || obj[0] == '_' || kSpecial.count(up)) continue;
    if (t.pred_text == "has_name" || (t.pred_text == "has_tag" && noun.empty())) noun = obj;
    else if (t.pred_text != "has_tag") adjectives.push_back(obj);
  }
  std::string out;
  for (const auto& a : adjectives) out += a + " ";
  return noun.empty() ? (adjectives.empty() ? "" : out + "thing") : out + noun;
}

std::string ing(const std::string& verb) {
  static const std::map<std::string, std::string> kIng = {
      {"move", "moving"}, {"build", "building"}, {"destroy", "destroying"}, {"dig", "digging"},
      {"fill", "filling"}, {"spawn", "spawning"}, {"dance", "dancing"}, {"get", "getting"},
      {"drop", "dropping"}, {"undo", "undoing"}, {"point", "pointing"}, {"turn", "turning"},
      {"look", "looking"}, {"copy", "copying"}, {"scout", "scouting"}, {"freebuild", "building"},
      {"modify", "modifying"}};
  auto it = kIng.find(verb);
  return it == kIng.end() ? verb : it->second;
}
}  // namespace

dialogue::DialogueStep GetMemoryHandler::on_step(AgentContext& ctx, const std::optional<Chat>&) {
  dialogue::DialogueStep s;
  s.finished = true;
  InterpretContext ic(ctx, *registry_, speaker(), chat_);
  // The question is read once by the typed reader; the query runs from the typed FILTERS.
  dsl::Filters filters;
  try {
    dsl::LogicalForm form = dsl::parse_logical_form(lf_);
    if (form.filters) filters = *form.filters;
  } catch (const ParseError& e) {
    s.say.push_back(std::string("I didn't understand the question: ") + e.what());
    return s;
  }
  const std::string mtype = filters.memory_type.value_or("REFERENCE_OBJECT");
  const bool attribute_output = filters.output && filters.output->kind == dsl::Output::Kind::kAttribute && filters.output->attribute;
  // The attribute asked for, lower case ("location", "name"), or "" for a computed one.
  const std::string attr_name = attribute_output && filters.output->attribute->kind == dsl::Attribute::Kind::kName
                                    ? lower(filters.output->attribute->name)
                                    : "";
  memory::QueryResult r;
  bool coreference = false;  // "what is that": answered "that is ..."
  try {
    if (mtype == "TASKS") {
      // A question about tasks asks about root tasks the agent is (or was) doing.
      r = ic.query(filters);
      std::vector<std::string> names;
      for (NodeId id : r.ids)
        if (auto t = ic.memory().get<memory::TaskNode>(id); t && t->parent == 0) names.push_back(t->name);
      bool running = false;
      for (const auto& t : filters.triples)
        running = running || (t.obj_text && t.obj_text->text == "CURRENTLY_RUNNING");
      if (names.empty()) {
        s.say.push_back(running ? "I am not doing anything right now." : "I haven't done anything like that.");
        return s;
      }
      std::string what = ing(lower(names.back()));
      if (attribute_output) {
        const bool task_info = filters.output->attribute->kind == dsl::Attribute::Kind::kTaskInfo;
        if (task_info && !r.values.empty() && !describe_value(r.values.back()).empty()) {
          const json& v = r.values.back();
          const bool point = v.is_array() && v.size() == 3 && v[0].is_number();
          std::string object = point ? "to " + describe_value(v) : v.is_string() ? with_article(describe_value(v)) : describe_value(v);
          s.say.push_back((running ? "I am " : "I was ") + what + " " + object + ".");
          return s;
        }
        if (attr_name == "location" && !r.values.empty()) {
          s.say.push_back("I am going to " + describe_value(r.values.back()) + ".");
          return s;
        }
      }
      s.say.push_back(running ? "I am " + what + "." : "I was " + what + ".");
      return s;
    }
    // "what is that": the coreference is where the speaker looks; questions about things
    // near a place are about physical objects (not the attention or location nodes there).
    if (filters.contains_coreference == std::optional<std::string>("yes")) {
      coreference = true;
      filters.contains_coreference.reset();
      if (!filters.selector) {
        dsl::Location look;
        look.reference_object.emplace().special_reference = dsl::Leaf::of_fixed("SPEAKER_LOOK");
        filters.selector.emplace().location = look;
      }
    }
    std::vector<std::string> extra;
    if (filters.selector && filters.selector->location) extra.push_back("_physical_object");
    // "what do you see": the names of everything near, not of the nearest one alone (a bare
    // location selects the nearest; a person asked what is around lists what is there)
    if (attr_name == "name" && filters.selector && filters.selector->location && !filters.selector->all &&
        !filters.selector->random && !filters.selector->argval) {
      const std::string dir = filters.selector->location->relative_direction.value_or("");
      if (dir == "NEAR" || dir == "AROUND") filters.selector->all = true;
    }
    r = ic.query(filters, extra);
    // nothing within reach of "near": what the agent sees is what it knows is out there
    if (r.ids.empty() && attr_name == "name" && filters.selector && filters.selector->all && filters.selector->location &&
        filters.selector->location->relative_direction.value_or("") != "" &&
        (*filters.selector->location->relative_direction == "NEAR" || *filters.selector->location->relative_direction == "AROUND") &&
        filters.triples.empty()) {
      filters.selector.reset();
      r = ic.query(filters, extra);
    }
  } catch (const ParseError& e) {
    s.say.push_back(std::string("I didn't understand the question: ") + e.what());
    return s;
  }
  const std::string out_kind = !filters.output                                     ? "MEMORY"
                               : filters.output->kind == dsl::Output::Kind::kCount ? "COUNT"
                               : filters.output->kind == dsl::Output::Kind::kMemory ? "MEMORY"
                                                                                    : "ATTRIBUTE";
  for (NodeId id : r.ids) ic.remember_referent(id);
  const std::string about = described(filters);  // "red cube", or "" when the query names nothing
  // What a node is called in an answer: its name, else its first own tag.
  auto name_of = [&](NodeId id) {
    auto n = ic.memory().get_node(id);
    if (!n) return std::string();
    if (!n->name.empty()) return n->name;
    for (const auto& t : ic.memory().tags_of(id))
      if (!t.empty() && t[0] != '_' && t != "VOXEL_OBJECT") return t;
    return std::string();
  };
  auto is_person = [&](NodeId id) {
    auto k = ic.memory().kind_of(id);
    return k == memory::NodeKind::kPlayer || k == memory::NodeKind::kSelf;
  };
  // "I", "you", "the tower": who or what an answer is about.
  auto subject = [&](NodeId id, bool capital) {
    if (id == ic.memory().self_id()) return std::string("I am");
    if (id && id == ic.speaker_node()) return std::string(capital ? "You are" : "you are");
    std::string n = name_of(id);
    if (n.empty()) n = about.empty() ? "it" : about;
    if (is_person(id) || n == "it") return (capital && n == "it" ? std::string("It") : n) + " is";
    return std::string(capital ? "The " : "the ") + n + " is";
  };
  if (out_kind == "COUNT") {
    std::size_t n = r.count;
    if (about.empty()) {
      s.say.push_back(n == 0 ? "there are none (0)." : n == 1 ? "there is 1." : fmt::format("there are {}.", n));
    } else {
      s.say.push_back(n == 0   ? "there are no " + plural(about) + " (0)."
                      : n == 1 ? "there is 1 " + about + "."
                               : fmt::format("there are {} {}.", n, plural(about)));
    }
    return s;
  }
  if (out_kind == "ATTRIBUTE") {
    std::vector<std::string> answers;
    std::vector<NodeId> whose;
    for (std::size_t i = 0; i < r.values.size(); ++i) {
      std::string d = describe_value(r.values[i]);
      if (!d.empty() && std::find(answers.begin(), answers.end(), d) == answers.end()) {
        answers.push_back(d);
        whose.push_back(i < r.ids.size() ? r.ids[i] : 0);
      }
    }
    if (answers.empty()) {
      s.say.push_back(r.ids.empty() ? "I don't know what you're referring to." : "I don't know.");
      return s;
    }
    const std::string& name = attr_name;
    if (name == "name") {
      std::vector<std::string> things;
      for (std::size_t i = 0; i < answers.size(); ++i)
        things.push_back(is_person(whose[i]) ? answers[i] : with_article(answers[i]));
      if (things.size() > 1 || (filters.selector && filters.selector->location && !coreference))
        s.say.push_back("I see " + list_and(things) + ".");
      else
        s.say.push_back((coreference ? "That is " : "It is ") + things.front() + ".");
      return s;
    }
    if (name == "location") {
      std::vector<std::string> parts;
      for (std::size_t i = 0; i < answers.size(); ++i) parts.push_back(subject(whose[i], i == 0) + " at " + answers[i]);
      s.say.push_back(list_and(parts) + ".");
      return s;
    }
    if (name == "colour" || name == "color" || name == "tag") {
      s.say.push_back(subject(whose.front(), true) + " " + list_and(answers) + ".");
      return s;
    }
    if (!name.empty() && answers.size() == 1) {
      std::string attr_words = name;
      std::replace(attr_words.begin(), attr_words.end(), '_', ' ');
      std::string owner = whose.front() == ic.memory().self_id() ? "my " : "its ";
      if (whose.front() != ic.memory().self_id()) {
        std::string n = name_of(whose.front());
        if (n.empty()) n = about;
        if (!n.empty()) owner = (is_person(whose.front()) ? n + "'s " : "the " + n + "'s ");
      }
      std::string line = owner + attr_words + " is " + answers.front() + ".";
      line[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(line[0])));
      s.say.push_back(line);
      return s;
    }
    s.say.push_back(list_and(answers) + ".");
    return s;
  }
  if (r.ids.empty()) {
    s.say.push_back(about.empty() ? "No, I don't see anything like that." : "No, I don't see any " + plural(about) + ".");
    return s;
  }
  std::vector<std::string> names;
  for (NodeId id : r.ids) {
    std::string n = name_of(id);
    if (!n.empty()) names.push_back(is_person(id) ? n : with_article(n));
  }
  if (names.empty()) s.say.push_back("Yes.");
  else if (r.ids.size() == 1) s.say.push_back("Yes, I see " + names.front() + ".");
  else s.say.push_back(fmt::format("Yes, I see {} of them: ", r.ids.size()) + list_and(names) + ".");
  return s;
}

// ---------------------------------------------------------------------------------------------
// PUT_MEMORY

PutMemoryHandler::PutMemoryHandler(std::string speaker, json lf, std::string chat, std::shared_ptr<const ActionRegistry> registry)
    : DialogueObject("put_memory", std::move(speaker)), lf_(std::move(lf)), chat_(std::move(chat)),
      registry_(std::move(registry)) {}

dialogue::DialogueStep PutMemoryHandler::on_step(AgentContext& ctx, const std::optional<Chat>&) {
  dialogue::DialogueStep s;
  s.finished = true;
  InterpretContext ic(ctx, *registry_, speaker(), chat_);
  // What to write is read once by the typed reader; the target is resolved from its FILTERS.
  dsl::LogicalForm form;
  try {
    form = dsl::parse_logical_form(lf_);
  } catch (const ParseError& e) {
    s.say.push_back(std::string("I didn't understand that: ") + e.what());
    return s;
  }
  const dsl::MemoryData data = form.upsert.value_or(dsl::MemoryData{});
  const std::string type = data.memory_type.value_or("");
  if (type == "REWARD") {
    std::string value = data.reward_value.value_or("POSITIVE");
    memory::Node n;
    n.kind = memory::NodeKind::kReward;
    n.data = {{"value", value}, {"speaker", speaker()}};
    ic.memory().add_node(n);
    s.say.push_back(value == "NEGATIVE" ? "I'll try to do better in the future." : "Thank you!");
    return s;
  }
  if (type != "TRIPLE") {
    s.say.push_back(type.empty() ? "I don't know how to remember that: upsert.memory_data.memory_type is missing."
                                 : "I don't know how to remember that.");
    return s;
  }
  json ref = {{"filters", lf_.value("filters", json::object())}};
  auto targets = ic.resolve_reference_objects(ref, {{"_physical_object"}, false, false});
  if (!targets) {
    s.say.push_back(targets.error().message);
    return s;
  }
  NodeId target = targets->front();
  auto kind = ic.memory().kind_of(target);
  if (kind == memory::NodeKind::kLocation || kind == memory::NodeKind::kSelf) {
    s.say.push_back("I don't know what you're referring to.");
    return s;
  }
  std::string what;
  for (const dsl::Triple& t : data.triples) {
    const std::string pred = t.pred_text.empty() ? "has_tag" : t.pred_text;
    const std::string obj = t.obj_text ? t.obj_text->text : "";
    if (obj.empty()) continue;
    // The speaker's word on a colour replaces what perception guessed from the blocks.
    if (pred == "has_colour")
      ic.memory().remove_triples({memory::TripleTerm::of(target), std::string("has_colour"), std::nullopt});
    ic.memory().add_triple({0, memory::TripleTerm::of(target), pred, memory::TripleTerm::of(obj), 1.0});
    if (pred != "has_tag") ic.memory().tag(target, obj);
    what += (what.empty() ? "" : ", ") + obj;
  }
  if (what.empty()) {
    s.say.push_back("What should I remember about it?");
    return s;
  }
  ic.remember_referent(target);
  s.say.push_back("OK, I'm tagging this as '" + what + "'.");
  return s;
}

// ---------------------------------------------------------------------------------------------

namespace {
bool is_span(const json& j) {
  return j.is_array() && j.size() == 2 && j[0].is_number_integer() && j[1].is_array() && j[1].size() == 2 &&
         j[1][0].is_number_integer() && j[1][1].is_number_integer();
}

json leaves(const json& j, const std::vector<std::string>& words) {
  if (is_span(j)) {
    if (words.empty()) return "";
    long n = static_cast<long>(words.size());
    long l = std::clamp<long>(j[1][0].get<long>(), 0, n - 1), r = std::clamp<long>(j[1][1].get<long>(), 0, n - 1);
    if (r < l) r = l;
    std::string out;
    for (long i = l; i <= r; ++i) out += (out.empty() ? "" : " ") + words[static_cast<std::size_t>(i)];
    return out;
  }
  if (j.is_object()) {
    if (j.size() == 1 && j.contains("fixed_value")) return leaves(j["fixed_value"], words);
    json out = json::object();
    for (const auto& [k, v] : j.items()) out[k] = leaves(v, words);
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(leaves(v, words));
    return out;
  }
  return j;
}
}  // namespace

json text_leaves(const json& lf, const Chat& chat, bool lemmas) {
  std::vector<std::string> words;
  if (chat.logical_form) {
    std::string w;
    for (char c : chat.text) {
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!w.empty()) words.push_back(std::move(w));
        w.clear();
      } else {
        w.push_back(c);
      }
    }
    if (!w.empty()) words.push_back(std::move(w));
  } else {
    words = dsl::tokenize(chat.text);
  }
  try {
    dsl::LogicalForm form = dsl::parse_logical_form(lf);
    dsl::resolve_spans(form, {words}, lemmas ? dsl::SpanText::kLemmas : dsl::SpanText::kWords);
    return dsl::to_json(form, dsl::JsonStyle::kText);
  } catch (const ParseError&) {
    return leaves(lf, words);  // not a valid form: read it as leniently as droidlet does
  }
}

void install_handlers(dialogue::DialogueManager& dm, std::shared_ptr<const ActionRegistry> reg) {
  dm.set_handler("HUMAN_GIVE_COMMAND", [reg](AgentContext&, const Chat& c, const json& lf) {
    return std::make_shared<Interpreter>(c.speaker, text_leaves(lf, c), c.text, reg);
  });
  dm.set_handler("GET_MEMORY", [reg](AgentContext&, const Chat& c, const json& lf) {
    return std::make_shared<GetMemoryHandler>(c.speaker, text_leaves(lf, c), c.text, reg);
  });
  dm.set_handler("PUT_MEMORY", [reg](AgentContext&, const Chat& c, const json& lf) {
    return std::make_shared<PutMemoryHandler>(c.speaker, text_leaves(lf, c), c.text, reg);
  });
  dm.set_handler("GET_CAPABILITIES", [reg](AgentContext&, const Chat& c, const json&) {
    return std::make_shared<dialogue::Capabilities>(c.speaker, reg->names());
  });
}

}  // namespace droidlet::interpreter
