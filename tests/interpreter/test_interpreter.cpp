// The interpreter against fakes: an Agent with SQLite memory, a FakeMover, a DialogueManager with
// the interpreter's handlers, and hooks that record what they are asked instead of acting.
#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/interpreter/interpreter.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/fake_mover.hpp"

using namespace droidlet;
using nlohmann::json;
using memory::NodeId;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Runs for `steps` steps; counts undos so UNDO can be observed.
class StepsTask : public task::Task {
 public:
  StepsTask(std::string name, int steps, int* undone = nullptr)
      : Task(std::move(name)), steps_(steps), undone_(undone) {}
  bool can_undo() const override { return undone_ != nullptr; }

 protected:
  task::StepStatus on_step(AgentContext&) override {
    return ++done_ >= steps_ ? task::StepStatus::kFinished : task::StepStatus::kRunning;
  }
  Result<void> on_undo(AgentContext&) override {
    ++*undone_;
    return {};
  }

 private:
  int steps_;
  int done_ = 0;
  int* undone_;
};

struct Call {
  std::string what;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  double value = 0;
  bool near = false;
};

struct Fixture {
  Agent agent;
  std::shared_ptr<memory::SqliteMemory> mem = std::make_shared<memory::SqliteMemory>();
  std::shared_ptr<testing::FakeMover> mover = std::make_shared<testing::FakeMover>();
  std::shared_ptr<dialogue::DialogueManager> dm = std::make_shared<dialogue::DialogueManager>();
  std::shared_ptr<interpreter::ActionRegistry> reg = std::make_shared<interpreter::ActionRegistry>();
  std::vector<Call> calls;
  int move_steps = 1;
  int undone = 0;
  NodeId ann = 0;

  Fixture() {
    agent.set_memory(mem);
    agent.set_mover(mover);
    agent.set_controller(dm);
    interpreter::add_common_handlers(*reg);
    auto& h = reg->hooks;
    h.move_to = [this](interpreter::InterpretContext&, const Eigen::Vector3d& p, bool near) {
      calls.push_back({"move_to", p, 0, near});
      return std::make_shared<StepsTask>("move", move_steps);
    };
    h.turn = [this](interpreter::InterpretContext&, double dyaw) {
      calls.push_back({"turn", Eigen::Vector3d::Zero(), dyaw});
      return std::make_shared<StepsTask>("turn", 1);
    };
    h.look_turn = [this](interpreter::InterpretContext&, double dyaw, double dpitch) {
      calls.push_back({"look_turn", Eigen::Vector3d(dyaw, dpitch, 0), dyaw});
      return std::make_shared<StepsTask>("look", 1);
    };
    h.look_at = [this](interpreter::InterpretContext&, const Eigen::Vector3d& p) {
      calls.push_back({"look_at", p});
      return std::make_shared<StepsTask>("look", 1);
    };
    h.point_at = [this](interpreter::InterpretContext&, const Eigen::Vector3d& p) {
      calls.push_back({"point_at", p});
      return std::make_shared<StepsTask>("point", 1);
    };
    h.dance = [this](interpreter::InterpretContext&, const std::string& name) -> std::shared_ptr<task::Task> {
      if (name != "dance" && name != "wave") return nullptr;
      calls.push_back({"dance:" + name});
      return std::make_shared<StepsTask>("dance", 2);
    };
    // An undoable BUILD stand-in, so UNDO has something to reverse.
    reg->add("BUILD", [this](interpreter::InterpretContext&, const json&) -> Result<interpreter::HandlerResult> {
      calls.push_back({"build"});
      interpreter::HandlerResult r;
      r.tasks.push_back(std::make_shared<StepsTask>("build", 2, &undone));
      return r;
    });
    interpreter::install_handlers(*dm, reg);
    // Tasks are mirrored into memory so that "what are you doing" is a memory query.
    agent.tasks().add_listener([this](AgentContext&, const task::Task& t) {
      memory::TaskNode n;
      n.task_id = static_cast<std::int64_t>(t.id());
      n.name = t.name();
      n.status = task::to_string(t.status());
      mem->upsert_task(n);
    });

    memory::PlayerNode p;
    p.name = "ann";
    p.position = {5, 63, 5};
    p.yaw = kPi;  // faces -z: her left is -x
    ann = mem->add(p);
    auto self = mem->get<memory::SelfNode>(mem->self_id());
    REQUIRE(self);
    self->position = {0, 63, 0};
    mem->update(*self);
  }

  NodeId object(const std::string& name, Eigen::Vector3i at, const std::string& colour = "", int size = 1) {
    memory::VoxelObjectNode v;
    for (int x = 0; x < size; ++x)
      for (int y = 0; y < size; ++y)
        for (int z = 0; z < size; ++z) v.blocks[{at.x() + x, at.y() + y, at.z() + z}] = colour.empty() ? "stone" : colour + " wool";
    v.name = name;
    NodeId id = mem->add(v);
    for (const char* t : {"_block_object", "VOXEL_OBJECT", "_physical_object", "_destructible", "_not_location"}) mem->tag(id, t);
    mem->tag(id, name);
    if (!colour.empty()) mem->add_triple({0, memory::TripleTerm::of(id), "has_colour", memory::TripleTerm::of(colour), 1.0});
    return id;
  }

  void look_at(const Eigen::Vector3d& p) { mem->set_attention(ann, p, "look"); }

  // Says `text` as ann with an explicit logical form (or none: then it is an answer) and runs.
  void say(const std::string& text, const std::optional<json>& lf = std::nullopt, int steps = 6) {
    agent.push_chat(Chat{"ann", text, agent.now(), agent.step_count(), lf});
    agent.run(static_cast<std::uint64_t>(steps));
  }
  std::string last_said() const { return agent.said().empty() ? "" : agent.said().back().text; }
  std::vector<std::string> call_names() const {
    std::vector<std::string> out;
    for (const auto& c : calls) out.push_back(c.what);
    return out;
  }
  const task::Task* task_named(const std::string& name) const {
    const task::Task* found = nullptr;
    for (const task::Task* t : agent.tasks().all())
      if (t->name() == name && t->parent() == 0) found = t;
    return found;
  }
};

json cmd(json action) { return {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", json::array({std::move(action)})}}; }
json named(const std::string& name) {
  return {{"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", name}}}}}}};
}
json move_to_ref(json ref) { return cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", std::move(ref)}}}}); }
json special(const std::string& s) { return {{"special_reference", {{"fixed_value", s}}}}; }
json time_condition(const std::string& n, const std::string& unit) {
  return {{"condition_type", "TIME"},
          {"condition", {{"comparator", {{"comparison_type", "GREATER_THAN"},
                                         {"input_left", {{"value_extractor", "NULL"}}},
                                         {"input_right", {{"value_extractor", n}}},
                                         {"comparison_measure", unit}}}}}};
}
bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-6) { return (a - b).norm() <= tol; }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Reference objects

TEST_CASE("reference objects: name and colour filters pick the right object", "[interpreter][reference]") {
  Fixture f;
  f.object("cube", {8, 63, 8}, "red");
  f.object("cube", {-8, 63, -8}, "blue");
  f.object("tower", {0, 63, 9});
  json ref = named("cube");
  ref["filters"]["triples"].push_back({{"pred_text", "has_colour"}, {"obj_text", "blue"}});
  f.say("go to the blue cube", move_to_ref(ref));
  REQUIRE(f.call_names() == std::vector<std::string>{"move_to"});
  REQUIRE(near(f.calls[0].at, {-8, 63, -8}));
  REQUIRE(f.calls[0].near);  // ends next to an object, not inside it
  f.say("go to the tower", move_to_ref(named("tower")));
  REQUIRE(near(f.calls.back().at, {0, 63, 9}));
}

TEST_CASE("reference objects: SPEAKER, AGENT, SPEAKER_LOOK and coordinates", "[interpreter][reference]") {
  Fixture f;
  f.look_at({3, 62, -4});
  f.say("come here", move_to_ref(special("SPEAKER")));
  REQUIRE(near(f.calls.back().at, {5, 63, 5}));
  f.say("go where I look", move_to_ref(special("SPEAKER_LOOK")));
  REQUIRE(near(f.calls.back().at, {3, 62, -4}));
  f.say("stay", move_to_ref(special("AGENT")));
  REQUIRE(near(f.calls.back().at, {0, 63, 0}));
  f.say("go to -7 63 9", move_to_ref({{"special_reference", {{"coordinates_span", "-7 63 9"}}}}));
  REQUIRE(near(f.calls.back().at, {-7, 63, 9}));
  REQUIRE(f.calls.size() == 4);
}

TEST_CASE("reference objects: 'it' is the last thing talked about, 'that' is where the speaker looks", "[interpreter][reference][coref]") {
  Fixture f;
  f.object("cube", {8, 63, 8});
  f.object("tower", {-6, 63, -6});
  f.agent.run(3);  // referring happens later than perceiving
  f.say("go to the cube", move_to_ref(named("cube")));
  REQUIRE(near(f.calls.back().at, {8, 63, 8}));
  json coref = {{"filters", {{"contains_coreference", "yes"}}}};
  f.say("go to it", move_to_ref(coref));
  REQUIRE(near(f.calls.back().at, {8, 63, 8}));
  f.look_at({-6, 63, -6});
  f.say("go to that", move_to_ref(coref));
  REQUIRE(near(f.calls.back().at, {-6, 63, -6}));
}

TEST_CASE("reference objects: nothing found is said, not thrown", "[interpreter][reference][errors]") {
  Fixture f;
  f.object("cube", {8, 63, 8});
  f.say("go to the pyramid", move_to_ref(named("pyramid")));
  REQUIRE(f.calls.empty());
  REQUIRE(f.last_said() == "I don't know what you're referring to");
  REQUIRE(f.agent.errors().empty());
  REQUIRE(f.agent.idle());
}

TEST_CASE("reference objects: with no match the agent points at its best guess and asks", "[interpreter][reference][clarify]") {
  Fixture f;
  f.object("cube", {8, 63, 8}, "red");
  json blue_cube = named("cube");
  blue_cube["filters"]["triples"].push_back({{"pred_text", "has_colour"}, {"obj_text", "blue"}});

  SECTION("the name alone matches: yes goes there") {
    f.say("go to the blue cube", move_to_ref(blue_cube));
    REQUIRE(f.last_said() == "I can't find the blue cube. Do you mean the red cube at (8, 63, 8)?");
    REQUIRE(f.call_names() == std::vector<std::string>{"point_at"});
    REQUIRE(near(f.calls[0].at, {8, 63, 8}));
    f.say("yes");
    REQUIRE(f.call_names() == std::vector<std::string>{"point_at", "move_to"});
    REQUIRE(near(f.calls[1].at, {8, 63, 8}));
  }
  SECTION("no: the agent says it does not know and does nothing") {
    f.say("go to the blue cube", move_to_ref(blue_cube));
    f.say("no");
    REQUIRE(f.last_said() == "I don't know what you're referring to");
    REQUIRE(f.call_names() == std::vector<std::string>{"point_at"});
    REQUIRE(f.agent.idle());
  }
  SECTION("an unknown name: what the speaker looks at is offered") {
    f.object("tower", {-6, 63, -6});
    f.look_at({-6, 64, -5});
    f.say("go to the pyramid", move_to_ref(named("pyramid")));
    REQUIRE(f.last_said() == "I can't find the pyramid. Do you mean the tower at (-6, 63, -6)?");
    f.say("yeah");
    REQUIRE(f.call_names().back() == "move_to");
    REQUIRE(near(f.calls.back().at, {-6, 63, -6}));
  }
  SECTION("nothing near the gaze: no question, just not found") {
    f.look_at({40, 63, 40});
    f.say("go to the pyramid", move_to_ref(named("pyramid")));
    REQUIRE(f.last_said() == "I don't know what you're referring to");
    REQUIRE(f.calls.empty());
  }
  REQUIRE(f.agent.errors().empty());
}

// ---------------------------------------------------------------------------------------------
// Locations

TEST_CASE("locations: relative directions are taken in the speaker's frame", "[interpreter][location]") {
  Fixture f;  // ann faces -z, so her left is -x and her front is -z
  auto rel = [](const std::string& dir, const std::string& steps) {
    return cmd({{"action_type", "MOVE"},
                {"location", {{"reference_object", special("AGENT")}, {"relative_direction", dir}, {"steps", steps}}}});
  };
  f.say("go left 3", rel("LEFT", "3"));
  REQUIRE(near(f.calls.back().at, {-3, 63, 0}));
  f.say("go right 2", rel("RIGHT", "2"));
  REQUIRE(near(f.calls.back().at, {2, 63, 0}));
  f.say("go forward 4", rel("FRONT", "4"));
  REQUIRE(near(f.calls.back().at, {0, 63, -4}));
  f.say("go back one", rel("BACK", "one"));
  REQUIRE(near(f.calls.back().at, {0, 63, 1}));
  f.say("go up 2", rel("UP", "2"));
  REQUIRE(near(f.calls.back().at, {0, 65, 0}));
}

TEST_CASE("locations: default distance, has_measure units and bad distances", "[interpreter][location]") {
  Fixture f;
  f.say("go left", cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("AGENT")}, {"relative_direction", "LEFT"}}}}));
  REQUIRE(near(f.calls.back().at, {-5, 63, 0}));  // hooks.default_steps
  f.reg->hooks.metres_per_unit = 1.0;
  f.say("go left 200 cm", cmd({{"action_type", "MOVE"},
                               {"location", {{"reference_object", special("AGENT")}, {"relative_direction", "LEFT"},
                                             {"steps", "200"}, {"has_measure", "cm"}}}}));
  REQUIRE(near(f.calls.back().at, {-2, 63, 0}));
  f.say("go left 3 steps", cmd({{"action_type", "MOVE"},
                                {"location", {{"reference_object", special("AGENT")}, {"relative_direction", "LEFT"},
                                              {"steps", "3"}, {"has_measure", "steps"}}}}));
  REQUIRE(near(f.calls.back().at, {-3, 63, 0}));  // steps are cells, not metres
  std::size_t before = f.calls.size();
  f.say("go left far", cmd({{"action_type", "MOVE"},
                            {"location", {{"reference_object", special("AGENT")}, {"relative_direction", "LEFT"}, {"steps", "far"}}}}));
  REQUIRE(f.calls.size() == before);
  REQUIRE(f.last_said() == "how far is 'far'?");
}

TEST_CASE("locations: BETWEEN two objects is their midpoint", "[interpreter][location]") {
  Fixture f;
  f.object("cube", {8, 63, 0});
  f.object("tower", {0, 63, 8});
  f.say("go between the cube and the tower",
        cmd({{"action_type", "MOVE"},
             {"location", {{"relative_direction", "BETWEEN"}, {"reference_object_1", named("cube")}, {"reference_object_2", named("tower")}}}}));
  REQUIRE(near(f.calls.back().at, {4, 63, 4}));
  f.say("go between the cube", cmd({{"action_type", "MOVE"}, {"location", {{"relative_direction", "BETWEEN"}, {"reference_object_1", named("cube")}}}}));
  REQUIRE(f.last_said() == "between what and what?");
}

// ---------------------------------------------------------------------------------------------
// Conditions

TEST_CASE("conditions: NEVER keeps following until stopped", "[interpreter][condition]") {
  Fixture f;
  f.say("follow me", cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}},
                          {"stop_condition", {{"condition_type", "NEVER"}}}}),
        30);
  REQUIRE(f.calls.size() >= 10);  // the target is re-resolved for every leg
  REQUIRE_FALSE(f.agent.idle());
  f.say("stop", cmd({{"action_type", "STOP"}}), 3);
  REQUIRE(f.last_said() == "ok, I stopped.");
}

TEST_CASE("conditions: TIME in seconds and minutes uses the simulated clock", "[interpreter][condition]") {
  Fixture f;  // dt 0.1 s per step
  f.say("follow me for 2 seconds", cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}},
                                        {"stop_condition", time_condition("2", "seconds")}}),
        1);
  double start = f.agent.now();
  REQUIRE(f.agent.run_until([](const Agent& a) { return a.idle(); }, 200));
  REQUIRE(f.agent.now() - start == Approx(2.0).margin(0.35));

  Fixture g;
  g.say("follow me for 0.05 minutes", cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}},
                                           {"stop_condition", time_condition("0.05", "minutes")}}),
        1);
  start = g.agent.now();
  REQUIRE(g.agent.run_until([](const Agent& a) { return a.idle(); }, 200));
  REQUIRE(g.agent.now() - start == Approx(3.0).margin(0.35));
}

TEST_CASE("conditions: COMPARATOR, AND, OR and NOT", "[interpreter][condition]") {
  Fixture f;
  interpreter::InterpretContext ic(f.agent.context(), *f.reg, "ann", "");
  auto num = [](const std::string& l, const std::string& cmp, const std::string& r) {
    return json{{"condition_type", "COMPARATOR"},
                {"condition", {{"comparison_type", cmp}, {"input_left", {{"value_extractor", l}}}, {"input_right", {{"value_extractor", r}}}}}};
  };
  auto yes = ic.resolve_condition(num("3", "GREATER_THAN", "2"), "c");
  auto no = ic.resolve_condition(num("1", "GREATER_THAN", "2"), "c");
  REQUIRE(yes->check(f.agent.context()));
  REQUIRE_FALSE(no->check(f.agent.context()));
  auto both = ic.resolve_condition({{"condition_type", "AND"}, {"and_condition", {num("3", "GREATER_THAN", "2"), num("1", "GREATER_THAN", "2")}}}, "c");
  auto either = ic.resolve_condition({{"condition_type", "OR"}, {"or_condition", {num("3", "GREATER_THAN", "2"), num("1", "GREATER_THAN", "2")}}}, "c");
  auto neg = ic.resolve_condition({{"condition_type", "NOT"}, {"not_condition", num("1", "GREATER_THAN", "2")}}, "c");
  REQUIRE_FALSE(both->check(f.agent.context()));
  REQUIRE(either->check(f.agent.context()));
  REQUIRE(neg->check(f.agent.context()));
  REQUIRE_FALSE(ic.resolve_condition({{"condition_type", "NEVER"}}, "c")->check(f.agent.context()));
}

TEST_CASE("conditions: a malformed condition is an error message naming the path", "[interpreter][condition][errors]") {
  Fixture f;
  f.say("follow me until pigs fly", cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}},
                                         {"stop_condition", {{"condition_type", "PIGS_FLY"}}}}));
  REQUIRE(f.calls.empty());
  REQUIRE_THAT(f.last_said(), Catch::StartsWith("I didn't understand that") && Catch::Contains("stop_condition.condition_type") &&
                                  Catch::Contains("PIGS_FLY"));
  f.say("follow me for ever", cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}},
                                   {"stop_condition", time_condition("ever", "seconds")}}));
  REQUIRE_THAT(f.last_said(), Catch::Contains("expected a number") && Catch::Contains("ever"));
  REQUIRE(f.agent.errors().empty());
}

// ---------------------------------------------------------------------------------------------
// Repeats and sequences

TEST_CASE("repeats: '3 times' runs the action three times", "[interpreter][repeat]") {
  Fixture f;
  json lf = cmd({{"action_type", "DANCE"}});
  lf["action_sequence"][0]["remove_condition"] = {
      {"condition_type", "COMPARATOR"},
      {"condition", {{"comparison_type", "EQUAL"},
                     {"input_left", {{"value_extractor", {{"filters", {{"output", {{"attribute", "RUN_COUNT"}}}, {"special", {{"fixed_value", "THIS"}}}}}}}}},
                     {"input_right", {{"value_extractor", "3"}}}}}};
  f.say("dance 3 times", lf, 1);
  REQUIRE(f.agent.run_until([](const Agent& a) { return a.idle(); }, 100));
  REQUIRE(f.call_names() == std::vector<std::string>{"dance:dance", "dance:dance", "dance:dance"});
}

TEST_CASE("action sequences run in order", "[interpreter][sequence]") {
  Fixture f;
  f.move_steps = 3;
  json lf = {{"dialogue_type", "HUMAN_GIVE_COMMAND"},
             {"action_sequence", {{{"action_type", "MOVE"}, {"location", {{"reference_object", {{"special_reference", {{"coordinates_span", "1 63 1"}}}}}}}},
                                  {{"action_type", "DANCE"}},
                                  {{"action_type", "DANCE"}, {"dance_type", {{"body_turn", {{"relative_yaw", {{"fixed_value", "90"}}}}}}}}}}};
  f.say("go to 1 63 1, dance and turn left", lf, 1);
  REQUIRE(f.agent.run_until([](const Agent& a) { return a.idle(); }, 100));
  REQUIRE(f.call_names() == std::vector<std::string>{"move_to", "dance:dance", "turn"});
  REQUIRE(f.calls[2].value == Approx(kPi / 2));
  // One sequence runs them; each child ended before the next started.
  const task::Task* move = nullptr;
  const task::Task* dance = nullptr;
  for (const task::Task* t : f.agent.tasks().all()) {
    if (t->name() == "move") move = t;
    if (t->name() == "dance") dance = t;
  }
  REQUIRE(move);
  REQUIRE(dance);
  REQUIRE(move->ended_step() <= dance->created_step() + 1);
}

TEST_CASE("dance types: turns, look turns, looking at and pointing", "[interpreter][dance]") {
  Fixture f;
  f.object("cube", {8, 63, 8});
  f.say("turn right", cmd({{"action_type", "DANCE"}, {"dance_type", {{"body_turn", {{"relative_yaw", "-90"}}}}}}));
  REQUIRE(f.calls.back().what == "turn");
  REQUIRE(f.calls.back().value == Approx(-kPi / 2));
  f.say("look up", cmd({{"action_type", "DANCE"}, {"dance_type", {{"look_turn", {{"relative_pitch", "30"}}}}}}));
  REQUIRE(f.calls.back().what == "look_turn");
  REQUIRE(f.calls.back().at.y() == Approx(kPi / 6));
  f.say("look at the cube", cmd({{"action_type", "DANCE"}, {"dance_type", {{"look_turn", {{"location", {{"reference_object", named("cube")}}}}}}}}));
  REQUIRE(f.calls.back().what == "look_at");
  REQUIRE(near(f.calls.back().at, {8, 63, 8}));
  f.say("point at the cube", cmd({{"action_type", "DANCE"}, {"dance_type", {{"point", {{"location", {{"reference_object", named("cube")}}}}}}}}));
  REQUIRE(f.calls.back().what == "point_at");
  REQUIRE(near(f.calls.back().at, {8, 63, 8}));
  f.say("do the tango", cmd({{"action_type", "DANCE"}, {"dance_type", {{"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "tango"}}}}}}}}}));
  REQUIRE(f.last_said() == "I don't know the dance 'tango'");
}

// ---------------------------------------------------------------------------------------------
// STOP, RESUME, UNDO

TEST_CASE("STOP pauses what runs and RESUME continues it", "[interpreter][control]") {
  Fixture f;
  f.move_steps = 50;
  f.say("go to 9 63 9", move_to_ref({{"special_reference", {{"coordinates_span", "9 63 9"}}}}), 3);
  const task::Task* move = f.task_named("move");
  REQUIRE(move);
  REQUIRE(move->status() == task::TaskStatus::kRunning);
  f.say("stop", cmd({{"action_type", "STOP"}}), 3);
  REQUIRE(f.last_said() == "ok, I stopped.");
  REQUIRE(move->status() == task::TaskStatus::kPaused);
  f.say("resume", cmd({{"action_type", "RESUME"}}), 3);
  REQUIRE(f.last_said() == "ok, going on.");
  REQUIRE(f.agent.run_until([](const Agent& a) { return a.idle(); }, 100));
  REQUIRE(move->status() == task::TaskStatus::kFinished);
  f.say("stop", cmd({{"action_type", "STOP"}}), 2);
  REQUIRE(f.last_said() == "I'm not doing anything.");
  f.say("resume", cmd({{"action_type", "RESUME"}}), 2);
  REQUIRE(f.last_said() == "there is nothing to resume.");
}

TEST_CASE("UNDO asks first: yes undoes the last undoable task, no leaves it", "[interpreter][control][undo]") {
  Fixture f;
  f.say("undo", cmd({{"action_type", "UNDO"}}));
  REQUIRE(f.last_said() == "there is nothing I can undo.");
  f.say("build a cube", cmd({{"action_type", "BUILD"}}));
  f.say("undo", cmd({{"action_type", "UNDO"}}));
  REQUIRE(f.last_said() == "do you want me to undo the last build?");
  REQUIRE(f.undone == 0);
  f.say("no");
  REQUIRE(f.undone == 0);
  REQUIRE(f.agent.idle());
  f.say("undo", cmd({{"action_type", "UNDO"}}));
  REQUIRE(f.last_said() == "do you want me to undo the last build?");
  f.say("yes");
  REQUIRE(f.agent.run_until([](const Agent& a) { return a.idle(); }, 50));
  REQUIRE(f.undone == 1);
}

// ---------------------------------------------------------------------------------------------
// GET_MEMORY and PUT_MEMORY

TEST_CASE("GET_MEMORY: counts, attributes and 'what are you doing'", "[interpreter][get_memory]") {
  Fixture f;
  f.object("cube", {8, 63, 8}, "red");
  f.object("cube", {-8, 63, 8}, "red");
  f.object("cube", {0, 63, -8}, "blue");
  f.object("tower", {3, 63, 3}, "green");
  f.say("how many cubes are there",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "cube"}}}}, {"output", "COUNT"}, {"memory_type", "REFERENCE_OBJECT"}}}});
  REQUIRE(f.last_said() == "there are 3 cubes.");  // a count says what it counted
  f.say("what colour is the tower",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "tower"}}}}, {"output", {{"attribute", "COLOUR"}}}}}});
  REQUIRE(f.last_said() == "The tower is green.");
  f.say("how many pyramids are there",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "pyramid"}}}}, {"output", "COUNT"}}}});
  REQUIRE(f.last_said() == "there are no pyramids (0).");
  f.say("what colour is the pyramid",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "pyramid"}}}}, {"output", {{"attribute", "COLOUR"}}}}}});
  REQUIRE(f.last_said() == "I don't know what you're referring to.");

  json doing = {{"dialogue_type", "GET_MEMORY"},
                {"filters", {{"memory_type", "TASKS"}, {"output", {{"attribute", "NAME"}}},
                             {"triples", {{{"pred_text", "has_tag"}, {"obj_text", "CURRENTLY_RUNNING"}}}}}}};
  f.say("what are you doing", doing, 2);
  REQUIRE(f.last_said() == "I am not doing anything right now.");
  f.move_steps = 40;
  f.say("go to 9 63 9", move_to_ref({{"special_reference", {{"coordinates_span", "9 63 9"}}}}), 3);
  f.say("what are you doing", doing, 2);
  REQUIRE_THAT(f.last_said(), Catch::Contains("moving"));
}

TEST_CASE("GET_MEMORY answers are sentences: who is where, what is seen, what exists", "[interpreter][get_memory]") {
  Fixture f;
  f.object("cube", {8, 63, 8}, "red");
  f.object("ball", {-8, 63, 8}, "blue");
  f.object("apple", {0, 63, -8}, "green");
  f.say("where are you",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_tag"}, {"obj_text", "SELF"}}}}, {"output", {{"attribute", "LOCATION"}}}}}});
  REQUIRE_THAT(f.last_said(), Catch::StartsWith("I am at ("));
  f.say("where is the ball",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "ball"}}}}, {"output", {{"attribute", "LOCATION"}}}}}});
  REQUIRE_THAT(f.last_said(), Catch::StartsWith("The ball is at ("));
  // every thing's name: a list with articles, "an" before a vowel
  f.say("what are the names of the things",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_tag"}, {"obj_text", "_physical_object"}}}}, {"output", {{"attribute", "NAME"}}}}}});
  REQUIRE_THAT(f.last_said(), Catch::StartsWith("I see "));
  REQUIRE_THAT(f.last_said(), Catch::Contains("a cube") && Catch::Contains("a ball") && Catch::Contains("an apple") && Catch::Contains(" and "));
  f.say("is there a red cube",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "cube"}}, {{"pred_text", "has_colour"}, {"obj_text", "red"}}}}}}});
  REQUIRE(f.last_said() == "Yes, I see a cube.");
  f.say("is there a blue cube",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "cube"}}, {{"pred_text", "has_colour"}, {"obj_text", "blue"}}}}}}});
  REQUIRE(f.last_said() == "No, I don't see any blue cubes.");
  f.say("how many boxes are there",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "box"}}}}, {"output", "COUNT"}}}});
  REQUIRE(f.last_said() == "there are no boxes (0).");  // plural of -x
  f.say("how many balls are there",
        json{{"dialogue_type", "GET_MEMORY"},
             {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "ball"}}}}, {"output", "COUNT"}}}});
  REQUIRE(f.last_said() == "there is 1 ball.");
}

TEST_CASE("PUT_MEMORY: tagging what the speaker looks at, then using the tag, and rewards", "[interpreter][put_memory]") {
  Fixture f;
  NodeId cube = f.object("cube", {8, 63, 8});
  f.object("tower", {-8, 63, -8});
  f.look_at({8, 63, 8});
  json tag_lf = {{"dialogue_type", "PUT_MEMORY"}};
  tag_lf["filters"]["selector"]["location"]["reference_object"] = special("SPEAKER_LOOK");
  tag_lf["upsert"]["memory_data"]["memory_type"] = "TRIPLE";
  tag_lf["upsert"]["memory_data"]["triples"] = json::array({{{"pred_text", "has_tag"}, {"obj_text", "precious"}}});
  f.say("that is precious", tag_lf);
  REQUIRE(f.last_said() == "OK, I'm tagging this as 'precious'.");
  REQUIRE(f.mem->has_tag(cube, "precious"));
  f.look_at({-8, 63, -8});
  f.say("go to the precious thing", move_to_ref({{"filters", {{"triples", {{{"pred_text", "has_tag"}, {"obj_text", "precious"}}}}}}}));
  REQUIRE(near(f.calls.back().at, {8, 63, 8}));

  f.say("good job", json{{"dialogue_type", "PUT_MEMORY"}, {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", "POSITIVE"}}}}}});
  REQUIRE(f.last_said() == "Thank you!");
  f.say("bad job", json{{"dialogue_type", "PUT_MEMORY"}, {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", "NEGATIVE"}}}}}});
  REQUIRE(f.last_said() == "I'll try to do better in the future.");
  REQUIRE(f.mem->nodes_of_kind(memory::NodeKind::kReward).size() == 2);
}

// ---------------------------------------------------------------------------------------------
// Error paths

TEST_CASE("error paths are answered, never thrown", "[interpreter][errors]") {
  Fixture f;
  f.say("juggle", cmd({{"action_type", "JUGGLE"}}));
  REQUIRE(f.last_said() == "I don't know how to juggle yet.");
  f.say("do something", json{{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", json::array()}});
  REQUIRE(f.last_said() == "I thought you wanted me to do something, but now I don't know what.");
  // An action outside the DSL: said plainly, with what the agent can do instead.
  f.say("sing a song", cmd({{"action_type", "OTHERACTION"}}));
  REQUIRE(f.last_said() == "I can't do \"sing a song\": it is not one of my actions (I can build, dance, move).");
  f.say("remember this", json{{"dialogue_type", "PUT_MEMORY"}, {"upsert", {{"memory_data", {{"memory_type", "SET"}}}}}});
  // Read by the typed reader: an unknown memory_type is named by its JSON path.
  REQUIRE(f.last_said() == "I didn't understand that: upsert.memory_data.memory_type: unknown value \"SET\"");
  // No hook for a capability the agent lacks: a clear refusal.
  f.reg->hooks.point_at = nullptr;
  f.look_at({1, 62, 1});
  f.say("point there", cmd({{"action_type", "DANCE"}, {"dance_type", {{"point", json::object()}}}}));
  REQUIRE(f.last_said() == "I can't point");
  f.reg->hooks.move_to = nullptr;
  f.say("go to 1 63 1", move_to_ref({{"special_reference", {{"coordinates_span", "1 63 1"}}}}));
  REQUIRE(f.last_said() == "I can't move");
  REQUIRE(f.agent.errors().empty());
  REQUIRE(f.agent.idle());
}

// ---------------------------------------------------------------------------------------------
// Ambiguity and memory conditions

TEST_CASE("an ambiguous reference means the match nearest to where the speaker looks", "[interpreter][reference]") {
  Fixture f;
  f.object("cube", {10, 63, 0});
  f.object("cube", {-10, 63, 0});
  f.look_at({-9, 63, 1});
  f.say("go to the cube", move_to_ref(named("cube")));
  REQUIRE(f.call_names() == std::vector<std::string>{"move_to"});
  REQUIRE(f.calls[0].at.x() < 0);
  f.calls.clear();
  f.look_at({11, 63, 1});
  f.say("go to the cube", move_to_ref(named("cube")));
  REQUIRE(f.calls.at(0).at.x() > 0);
}

TEST_CASE("MEMORY conditions: memory_exists holds once something matches", "[interpreter][conditions]") {
  Fixture f;
  f.move_steps = 1000;
  json cond = {{"condition_type", "MEMORY"},
               {"condition", {{"memory_exists", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "pig"}}}}}}}}};
  json lf = cmd({{"action_type", "MOVE"}, {"location", {{"reference_object", special("SPEAKER")}}}, {"stop_condition", cond}});
  f.say("follow me until there is a pig", lf, 10);
  REQUIRE(f.task_named("move"));
  REQUIRE(f.task_named("move")->status() == task::TaskStatus::kRunning);
  f.object("pig", {3, 63, 3});
  f.agent.run(3);
  REQUIRE(f.task_named("move")->status() == task::TaskStatus::kFinished);
  json bad = cmd({{"action_type", "MOVE"}, {"stop_condition", {{"condition_type", "MEMORY"}, {"condition", {{"memory_existz", 1}}}}}});
  f.say("follow me until", bad);
  REQUIRE_THAT(f.last_said(), Catch::Contains("expected memory_exists or memory_modified"));
}
