#include <catch2/catch.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "droidlet/testing/scripted_perception.hpp"

using namespace droidlet;

namespace {
ComponentRegistry make_registry() {
  auto r = ComponentRegistry::with_builtins();
  testing::register_components(r);
  return r;
}
}  // namespace

TEST_CASE("an unknown type id is an error that lists the known ids", "[core][registry]") {
  auto reg = make_registry();
  auto cfg = nlohmann::json::parse(R"({"mover": {"type": "testing/fake_mover_x"}})");
  REQUIRE_THROWS_WITH(Agent::from_json(reg, cfg),
                      Catch::Contains("mover.type: unknown mover type 'testing/fake_mover_x'") &&
                          Catch::Contains("known types: ") && Catch::Contains("testing/fake_mover"));
}

TEST_CASE("an unknown config key names its JSON path and the known keys", "[core][registry]") {
  auto reg = make_registry();
  auto cfg = nlohmann::json::parse(
      R"({"perception": [{"type": "testing/scripted_perception"},
                         {"type": "testing/scripted_perception", "config": {"evry": 2}}]})");
  try {
    Agent::from_json(reg, cfg);
    FAIL("expected a ConfigError");
  } catch (const ConfigError& e) {
    REQUIRE(e.path() == "perception[1].config.evry");
    REQUIRE_THAT(e.what(), Catch::Contains("known keys: every, script"));
  }
}

TEST_CASE("a wrong type names the expected one", "[core][registry]") {
  auto reg = make_registry();
  auto cfg = nlohmann::json::parse(R"({"mover": {"type": "testing/fake_mover", "config": {"command_seconds": "slow"}}})");
  REQUIRE_THROWS_WITH(Agent::from_json(reg, cfg),
                      Catch::Contains("mover.config.command_seconds: expected number, got string"));
}

TEST_CASE("unknown top-level keys and part keys are rejected", "[core][registry]") {
  auto reg = make_registry();
  REQUIRE_THROWS_WITH(Agent::from_json(reg, nlohmann::json::parse(R"({"movr": {}})")),
                      Catch::Contains("movr: unknown key"));
  REQUIRE_THROWS_WITH(
      Agent::from_json(reg, nlohmann::json::parse(R"({"mover": {"type": "testing/fake_mover", "cfg": {}}})")),
      Catch::Contains("mover.cfg: unknown key"));
  REQUIRE_THROWS_WITH(Agent::from_json(reg, nlohmann::json::parse(R"({"mover": {}})")),
                      Catch::Contains("mover.type: required key is missing"));
}

TEST_CASE("substitutions swap components by glob before they are built", "[core][registry]") {
  auto reg = make_registry();
  bool built = false;
  reg.of<perception::PerceptionModule>().add(
      "fake/null_perception",
      [&built](const ComponentArgs& a, const nlohmann::json&) -> std::unique_ptr<perception::PerceptionModule> {
        built = true;
        return std::make_unique<testing::ScriptedPerception>(a.name, std::map<std::uint64_t, perception::PerceptionOutput>{});
      });
  auto cfg = nlohmann::json::parse(R"({
    "perception": [{"type": "locobot/learned_detector", "name": "det"}],
    "substitutions": {"locobot/learned_*": "fake/null_perception"}})");
  auto agent = Agent::from_json(reg, cfg);
  REQUIRE(built);
  REQUIRE(agent->perception().size() == 1);
  REQUIRE(agent->perception()[0]->name() == "det");
}

TEST_CASE("registering a type twice is a logic error", "[core][registry]") {
  auto reg = make_registry();
  REQUIRE_THROWS_AS(testing::register_components(reg), LogicError);
}

TEST_CASE("describe() lists types with their default config", "[core][registry]") {
  auto reg = make_registry();
  auto infos = reg.of<lowlevel::LowLevelMover>().describe();
  REQUIRE(infos.size() >= 1);
  auto it = std::find_if(infos.begin(), infos.end(), [](const auto& i) { return i.type == "testing/fake_mover"; });
  REQUIRE(it != infos.end());
  REQUIRE(it->default_config["command_seconds"] == 0.0);
  REQUIRE(it->tags == std::vector<std::string>{"fake"});
}

TEST_CASE("glob matching", "[core][registry]") {
  REQUIRE(glob_match("locobot/*", "locobot/detector"));
  REQUIRE(glob_match("*/learned_*", "voxel/learned_parser"));
  REQUIRE(glob_match("a?c", "abc"));
  REQUIRE_FALSE(glob_match("a?c", "abbc"));
  REQUIRE_FALSE(glob_match("locobot/*", "voxel/x"));
  REQUIRE(glob_match("*", ""));
}

TEST_CASE("a full agent from JSON runs with a simulated clock", "[core][registry]") {
  auto reg = make_registry();
  auto cfg = nlohmann::json::parse(R"({"clock": {"type": "simulated", "dt": 0.5},
                                      "mover": {"type": "testing/fake_mover"}})");
  auto agent = Agent::from_json(reg, cfg);
  agent->run(3);
  REQUIRE(agent->now() == Approx(1.5));
  REQUIRE(agent->mover() != nullptr);
  REQUIRE_THROWS_WITH(Agent::from_json(reg, nlohmann::json::parse(R"({"clock": {"type": "sundial"}})")),
                      Catch::Contains("clock.type: unknown clock 'sundial'"));
}
