#include <catch2/catch.hpp>

#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/testing/scripted_perception.hpp"

using namespace droidlet;

TEST_CASE("scripted perception returns canned outputs by step", "[testing][scripted_perception]") {
  auto reg = ComponentRegistry::with_builtins();
  testing::register_components(reg);
  auto cfg = nlohmann::json::parse(R"({"script": [{"step": 2, "objects": [{"label": "cup", "position": [1, 0, 2], "colour": "red"}],
                                                   "entities": [{"kind": "human", "name": "ann"}]}]})");
  ComponentArgs args;
  args.type = "testing/scripted_perception";
  args.name = "eyes";
  args.logger = Logger("eyes");
  args.json_path = "perception[0].config";
  auto m = reg.of<perception::PerceptionModule>().create("testing/scripted_perception", args, cfg, "perception[0].type");
  Observation obs;
  for (std::uint64_t s = 0; s < 4; ++s) {
    perception::PerceptionContext pc{obs, nullptr, 0.0, s};
    auto out = m->perceive(pc);
    REQUIRE(out.ok());
    if (s == 2) {
      REQUIRE(out->objects.at(0).label == "cup");
      REQUIRE(out->objects.at(0).position.z() == 2.0);
      REQUIRE(out->entities.at(0).name == "ann");
    } else {
      REQUIRE(out->empty());
    }
  }
  auto bad = nlohmann::json::parse(R"({"script": [{"step": 1, "objects": [{"label": "x", "position": [1, 2]}]}]})");
  REQUIRE_THROWS_WITH(reg.of<perception::PerceptionModule>().create("testing/scripted_perception", args, bad, "p"),
                      Catch::Contains("perception[0].config.script[0].objects[0].position: expected 3 numbers"));
}
