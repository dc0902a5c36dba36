#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "droidlet/task/task_scheduler.hpp"

using namespace droidlet;
using namespace droidlet::scenario;

namespace {
// A world of one speaker on a line; "walk" starts a task that takes 5 steps.
class LineBackend : public Backend {
 public:
  explicit LineBackend(const Scenario&) {
    auto dm = std::make_shared<dialogue::DialogueManager>();
    dm->set_parser([](const std::string& t, const std::vector<std::string>&) {
      if (t == "walk")
        return nlohmann::json{{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", {{{"action_type", "DANCE"}}}}};
      return nlohmann::json{{"dialogue_type", "NOOP"}};
    });
    dm->set_handler("HUMAN_GIVE_COMMAND", [this](AgentContext&, const Chat& c, const nlohmann::json&) {
      auto left = std::make_shared<int>(5);
      auto obj = std::make_shared<dialogue::Say>(c.speaker, "walking");
      agent_.tasks().add(agent_.context(), task::make_task("move", [this, left](AgentContext&) {
        ++x_;
        return --*left == 0 ? task::StepStatus::kFinished : task::StepStatus::kRunning;
      }));
      return obj;
    });
    agent_.set_controller(dm);
  }
  Agent& agent() override { return agent_; }
  std::vector<std::string> speakers() const override { return {"ann", "bob"}; }
  void apply(const Event& e, const std::string&) override {
    if (e.move_to) speaker_x_ = e.move_to->x();
  }
  void step_world() override { ++world_steps_; }
  nlohmann::json world_report() const override {
    return {{"agent", {{"at", {x_, 0, 0}}}}, {"speaker_x", speaker_x_}, {"world_steps", world_steps_}};
  }
  nlohmann::json memory_report() const override { return {{"reference_objects", nlohmann::json::array()}}; }
  void validate_logical_form(const nlohmann::json& lf, const std::string& path) const override {
    if (!lf.contains("dialogue_type")) throw ConfigError(path, "needs a dialogue_type");
  }

 private:
  Agent agent_;
  int x_ = 0;
  double speaker_x_ = 0;
  int world_steps_ = 0;
};

BackendRegistry line_backend() {
  BackendRegistry r;
  r.add("line", [](const Scenario& s) { return std::make_unique<LineBackend>(s); });
  return r;
}

nlohmann::json run(const char* text) { return run_scenario(parse_scenario(nlohmann::json::parse(text)), line_backend()); }
}  // namespace

TEST_CASE("events fire when idle and the run ends idle", "[scenario]") {
  auto r = run(R"({"name": "t", "agent": "line", "events": [{"chat": "walk"}, {"chat": "hi", "move_to": [3, 0, 0]}]})");
  REQUIRE(r["finished"] == true);
  REQUIRE(r["world"]["agent"]["at"][0] == 5);
  REQUIRE(r["world"]["speaker_x"] == 3.0);
  REQUIRE(r["tasks"].size() == 1);
  REQUIRE(r["tasks"][0]["name"] == "move");
  REQUIRE(r["tasks"][0]["status"] == "finished");
  // chats: walk (step 0), agent "walking", hi (after the walk ended), agent reply
  REQUIRE(r["chats"][0] == nlohmann::json({{"step", 0}, {"speaker", "ann"}, {"text", "walk"}}));
  REQUIRE(r["chats"][1]["speaker"] == "agent");
  REQUIRE(r["chats"][2]["text"] == "hi");
  REQUIRE(r["chats"][2]["step"].get<int>() >= 5);
  REQUIRE(r["logical_forms"].size() == 1);  // "hi" is a greeting: answered, not parsed
  REQUIRE(r["logical_forms"][0]["chat"] == "walk");
  REQUIRE(r["errors"].empty());
  REQUIRE(r["time"].get<double>() == Approx(r["steps"].get<double>() * 0.1));
}

TEST_CASE("after_steps interrupts a running task, max_steps ends an unfinished run", "[scenario]") {
  auto r = run(R"({"agent": "line", "events": [{"chat": "walk"}, {"chat": "hi", "when": {"after_steps": 2}}]})");
  REQUIRE(r["chats"][2]["text"] == "hi");
  REQUIRE(r["chats"][2]["step"] == 2);
  auto m = run(R"({"agent": "line", "max_steps": 3, "events": [{"chat": "walk"}]})");
  REQUIRE(m["finished"] == false);
  REQUIRE(m["steps"] == 3);
  auto at = run(R"({"agent": "line", "events": [{"chat": "hi", "speaker": "bob", "when": {"step": 4}}]})");
  REQUIRE(at["chats"][0]["step"] == 4);
  REQUIRE(at["chats"][0]["speaker"] == "bob");
}

TEST_CASE("invalid scenarios name the JSON path and run nothing", "[scenario]") {
  auto bad = [](const char* text) {
    try {
      run(text);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  REQUIRE(bad(R"({"agent": "line", "evnts": []})") == "evnts: unknown key; known keys: agent, dt, events, max_steps, name, seed, world");
  REQUIRE(bad(R"({"agent": "line", "events": [{"chat": 3}]})") == "events[0].chat: expected string, got integer");
  REQUIRE(bad(R"({"agent": "line", "events": [{"chat": "x", "look_at": [1, 2]}]})") == "events[0].look_at: expected 3 numbers, got [1,2]");
  REQUIRE(bad(R"({"agent": "line", "events": [{"chat": "x", "when": "later"}]})").rfind("events[0].when: unknown value \"later\"", 0) == 0);
  REQUIRE(bad(R"({"agent": "line", "events": [{"chat": "x", "when": {"after_steps": "two"}}]})") == "events[0].when.after_steps: expected integer, got string");
  REQUIRE(bad(R"({"agent": "line", "events": [{"chat": "x", "speaker": "zed"}]})") == "events[0].speaker: unknown speaker \"zed\"; known: ann, bob");
  REQUIRE(bad(R"({"agent": "line", "events": [{"speaker": "ann"}]})") == "events[0]: an event needs at least one of chat, look_at, move_to");
  REQUIRE(bad(R"({"agent": "line", "events": [{"chat": "x", "logical_form": {"x": 1}}]})") == "events[0].logical_form: needs a dialogue_type");
  REQUIRE(bad(R"({"agent": "robot"})").rfind("agent: unknown agent \"robot\"; known:", 0) == 0);
  REQUIRE(bad(R"({"agent": "line", "dt": 0})") == "dt: must be positive");
  REQUIRE(bad(R"([1, 2])") == "a scenario must be a JSON object, got array");
}
