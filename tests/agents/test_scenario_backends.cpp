// The example agents as scenario backends, on the misparse-loop scenarios: what the report says
// about chats the agent did not understand (the shared checker has no check for it).
#include <catch2/catch.hpp>
#include <string>

#include "droidlet/agents/scenario_backends.hpp"

using namespace droidlet;
using nlohmann::json;

namespace {
json run_file(const std::string& name) {
  auto scn =
      scenario::load_scenario(std::string(DROIDLET_SOURCE_DIR) + "/tests/scenarios/voxel/" + name);
  return scenario::run_scenario(scn, agents::scenario_backends());
}
}  // namespace

TEST_CASE("a chat the voxel agent cannot read is reported as a misparse",
          "[agents][scenario][misparse]") {
  json r = run_file("nlu_loop_noop_stored.json");
  REQUIRE(r["finished"] == true);
  REQUIRE(r["misparses"].size() == 2);
  for (const auto& m : r["misparses"]) {
    CHECK(m["reason"] == "noop");
    CHECK(m["outcome"] == "no reading");
    CHECK(m["reading"].is_null());
  }
  // Said twice: the second reply is another one, and says how to teach the agent.
  std::vector<std::string> replies;
  for (const auto& c : r["chats"])
    if (c["speaker"] == "agent") replies.push_back(c["text"]);
  REQUIRE(replies.size() == 2);
  CHECK(replies[0] != replies[1]);
  CHECK_THAT(replies[1], Catch::Contains("teach"));
  CHECK(r["tasks"].empty());
}

TEST_CASE("an unknown phrasing is offered back, confirmed and carried out",
          "[agents][scenario][misparse]") {
  json r = run_file("nlu_loop_offer_yes.json");
  REQUIRE(r["finished"] == true);
  REQUIRE(r["misparses"].size() == 1);
  const json& m = r["misparses"][0];
  CHECK(m["reason"] == "noop");
  CHECK(m["outcome"] == "confirmed");
  CHECK_THAT(m["reading_source"].get<std::string>(), Catch::Contains("relaxed rule parse"));
  CHECK(m["reading"]["action_sequence"][0]["action_type"] == "DESTROY");
  // The report's form for the chat is the reading that was run.
  CHECK(r["logical_forms"][0]["logical_form"]["action_sequence"][0]["action_type"] == "DESTROY");
  bool destroyed = false;
  for (const auto& t : r["tasks"]) destroyed |= t["name"] == "destroy" && t["status"] == "finished";
  CHECK(destroyed);
}
