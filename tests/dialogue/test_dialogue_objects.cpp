#include <catch2/catch.hpp>

#include <algorithm>

#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "fixture.hpp"

using namespace droidlet;
using namespace droidlet::dialogue;
using namespace dialogue_test;

TEST_CASE("confirmation is a real gate: tasks run only after yes", "[dialogue][confirm]") {
  for (std::string answer : {"yes", "no"}) {
    Fixture f;
    int runs = 0;
    f.dm->set_handler("HUMAN_GIVE_COMMAND", [&](AgentContext&, const Chat& c, const nlohmann::json&) {
      std::vector<std::shared_ptr<task::Task>> tasks{task::make_task("undo", [&](AgentContext&) {
        ++runs;
        return task::StepStatus::kFinished;
      })};
      return std::make_shared<ConfirmTask>(c.speaker, "do you want me to undo that?", std::move(tasks));
    });
    f.agent.push_chat(chat("ann", "wave"));
    f.agent.run(5);
    REQUIRE(f.said() == std::vector<std::string>{"do you want me to undo that?"});
    REQUIRE(runs == 0);
    REQUIRE(f.dm->awaiting_response_from("ann"));
    REQUIRE_FALSE(f.dm->awaiting_response_from("bob"));
    REQUIRE_FALSE(f.agent.idle());
    f.agent.push_chat(chat("ann", answer));
    f.agent.run(5);
    REQUIRE(runs == (answer == "yes" ? 1 : 0));
    REQUIRE(f.parsed_texts.size() == 1);  // the answer went to the question, not the parser
    REQUIRE(f.agent.idle());
  }
}

TEST_CASE("a chat that is no yes/no ends the question and is handled as a new chat", "[dialogue][confirm]") {
  Fixture f;
  int runs = 0;
  f.dm->set_handler("HUMAN_GIVE_COMMAND", [&](AgentContext&, const Chat& c, const nlohmann::json&) {
    std::vector<std::shared_ptr<task::Task>> tasks{task::make_task("undo", [&](AgentContext&) {
      ++runs;
      return task::StepStatus::kFinished;
    })};
    return std::make_shared<ConfirmTask>(c.speaker, "undo that?", std::move(tasks));
  });
  f.dm->set_handler("GET_MEMORY", [&](AgentContext&, const Chat& c, const nlohmann::json&) {
    return std::make_shared<Say>(c.speaker, "there are 2 cubes");
  });
  f.dm->set_parser([&](const std::string& text, const std::vector<std::string>&) {
    f.parsed_texts.push_back(text);
    if (text == "wave")
      return nlohmann::json{{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", {{{"action_type", "DANCE"}}}}};
    return nlohmann::json{{"dialogue_type", "GET_MEMORY"},
                          {"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "cube"}}}}}}};
  });
  f.agent.push_chat(chat("ann", "wave"));
  f.agent.run(3);
  REQUIRE(f.said() == std::vector<std::string>{"undo that?"});
  f.agent.push_chat(chat("ann", "how many cubes are there"));
  f.agent.run(5);
  // Answered as a question; the confirmation ended without "ok, I won't do it." and without running.
  REQUIRE(f.said() == std::vector<std::string>{"undo that?", "there are 2 cubes"});
  REQUIRE(f.parsed_texts == std::vector<std::string>{"wave", "how many cubes are there"});
  REQUIRE(runs == 0);
  REQUIRE_FALSE(f.dm->awaiting_response_from("ann"));
  REQUIRE(f.agent.idle());
  // A later "yes" is a new chat too (the question is over), not a late confirmation.
  f.agent.push_chat(chat("ann", "yes"));
  f.agent.run(3);
  REQUIRE(runs == 0);
}

TEST_CASE("await response times out on the agent clock", "[dialogue][await]") {
  Fixture f;
  f.dm->push(std::make_shared<AwaitResponse>("ann", 1.0));
  f.agent.run(5);
  REQUIRE_FALSE(f.agent.idle());
  f.agent.run(10);
  REQUIRE(f.said().back() == "Okay! I'll stop waiting for you to answer that.");
  REQUIRE(f.agent.idle());
}

TEST_CASE("clarification yes and no reach the asking object", "[dialogue][clarify]") {
  struct Asker : DialogueObject {
    nlohmann::json got;
    bool asked = false;
    Asker() : DialogueObject("asker", "ann") {}
    DialogueStep on_step(AgentContext&, const std::optional<Chat>&) override {
      DialogueStep s;
      if (!asked) {
        asked = true;
        s.push.push_back(std::make_shared<ClarifyReferenceObject>("ann", nlohmann::json{{"memid", 7}}));
      } else if (!got.is_null()) {
        s.finished = true;
      }
      return s;
    }
    void on_child_finished(AgentContext&, const nlohmann::json& d) override { got = d; }
  };
  for (std::string answer : {"yes please", "nope", "banana"}) {
    Fixture f;
    auto a = std::make_shared<Asker>();
    f.dm->push(a);
    f.agent.run(4);
    REQUIRE(f.said() == std::vector<std::string>{"do you mean this?"});
    f.agent.push_chat(chat("ann", answer));
    f.agent.run(4);
    std::string expect = answer == "yes please" ? "yes" : answer == "nope" ? "no" : "unknown";
    REQUIRE(a->got["response"] == expect);
    REQUIRE(a->got["candidate"]["memid"] == 7);
    REQUIRE(f.agent.idle());
  }
}

TEST_CASE("capabilities list the actions", "[dialogue][capabilities]") {
  Fixture f;
  f.dm->push(std::make_shared<Capabilities>("ann", std::vector<std::string>{"move", "build", "dance"}));
  f.agent.run(1);
  REQUIRE_THAT(f.said().at(0), Catch::StartsWith("I can move, build and dance."));
}

TEST_CASE("a question unanswered for longer than max_steps ends by its own timeout, not as a failure", "[dialogue][await]") {
  Fixture f;
  auto clarify = std::make_shared<ClarifyReferenceObject>("ann", nlohmann::json(7), nullptr, "do you mean this?", 60.0);
  nlohmann::json got;
  struct Parent : DialogueObject {
    std::shared_ptr<DialogueObject> child;
    nlohmann::json* out;
    bool pushed = false;
    Parent(std::shared_ptr<DialogueObject> c, nlohmann::json* o) : DialogueObject("parent", "ann"), child(std::move(c)), out(o) {}
    DialogueStep on_step(AgentContext&, const std::optional<Chat>&) override {
      DialogueStep s;
      if (!pushed) {
        pushed = true;
        s.push.push_back(child);
        return s;
      }
      s.finished = true;
      return s;
    }
    void on_child_finished(AgentContext&, const nlohmann::json& data) override { *out = data; }
  };
  f.dm->push(std::make_shared<Parent>(clarify, &got));
  // 60 s at the agent's default 0.1 s per step is 600 steps: more than max_steps (500).
  f.agent.run(700);
  CHECK(f.agent.errors().empty());
  CHECK(got.value("response", std::string()) == "unknown");
  const auto said = f.said();
  CHECK(std::find(said.begin(), said.end(), "Okay! I'll stop waiting for you to answer that.") != said.end());
  CHECK(std::find(said.begin(), said.end(), "I'm giving up on that, sorry.") == said.end());
}

TEST_CASE("a reading is said back in the chat's own words", "[dialogue][confirm_reading]") {
  // "could you flatten the big garden wall near the house": spans into these tokens.
  std::vector<std::string> t = {"could", "you", "flatten", "the", "big", "garden", "wall", "near", "the", "house"};
  nlohmann::json ref = {{"filters",
                         {{"triples",
                           {{{"pred_text", "has_size"}, {"obj_text", {0, {4, 4}}}},
                            {{"pred_text", "has_name"}, {"obj_text", {0, {5, 6}}}}}}}}};
  nlohmann::json destroy = {{"dialogue_type", "HUMAN_GIVE_COMMAND"},
                            {"action_sequence", {{{"action_type", "DESTROY"}, {"reference_object", ref}}}}};
  REQUIRE(describe_reading(destroy, t) == "destroy the big garden wall");
  REQUIRE(reading_question(destroy, t) == "Do you want me to destroy the big garden wall?");
  nlohmann::json move = {
      {"dialogue_type", "HUMAN_GIVE_COMMAND"},
      {"action_sequence",
       {{{"action_type", "MOVE"},
         {"location", {{"reference_object", {{"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", {0, {9, 9}}}}}}}}}}}}}}}};
  REQUIRE(describe_reading(move, t) == "go near the house");
  nlohmann::json come = {{"dialogue_type", "HUMAN_GIVE_COMMAND"},
                         {"action_sequence",
                          {{{"action_type", "MOVE"}, {"location", {{"reference_object", {{"special_reference", "SPEAKER"}}}}}}}}};
  REQUIRE(describe_reading(come, t) == "go to you");
  REQUIRE(describe_reading({{"dialogue_type", "GET_CAPABILITIES"}}, t) == "tell you what I can do");
  // Nothing sayable: a generic question, never an empty one.
  REQUIRE(describe_reading({{"dialogue_type", "NOOP"}}, t).empty());
  REQUIRE_THAT(reading_question({{"dialogue_type", "NOOP"}}, t), Catch::EndsWith("?"));
  REQUIRE(describe_reading(nlohmann::json::array(), t).empty());
}

TEST_CASE("ConfirmReading: yes pushes the accepted object, no says how to teach", "[dialogue][confirm_reading]") {
  for (const char* answer : {"yes", "no"}) {
    DYNAMIC_SECTION(answer) {
      Agent agent;
      auto dm = std::make_shared<DialogueManager>();
      agent.set_controller(dm);
      std::vector<std::string> outcomes;
      dm->push(std::make_shared<ConfirmReading>(
          "ann", "Do you want me to dance?",
          [](AgentContext&) { return std::make_shared<Say>("ann", "dancing"); },
          [&](AgentContext&, const std::string& o) { outcomes.push_back(o); }));
      agent.run(2);
      REQUIRE(agent.said().back().text == "Do you want me to dance?");
      agent.push_chat(Chat{"ann", answer, 0, 0, std::nullopt});
      agent.run(4);
      if (std::string(answer) == "yes") {
        REQUIRE(agent.said().back().text == "dancing");
        REQUIRE(outcomes == std::vector<std::string>{"confirmed"});
      } else {
        REQUIRE_THAT(agent.said().back().text, Catch::Contains("annotation tool"));
        REQUIRE(outcomes == std::vector<std::string>{"declined"});
      }
      REQUIRE(agent.idle());
    }
  }
}
