#include <catch2/catch.hpp>

#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"
#include "fixture.hpp"

using namespace droidlet;
using namespace droidlet::dialogue;
using namespace dialogue_test;

TEST_CASE("greetings are answered without parsing; NOOP gets a short reply", "[dialogue][manager]") {
  Fixture f;
  f.agent.push_chat(chat("ann", "Hello!"));
  f.agent.run(2);
  REQUIRE(f.said().size() == 1);
  REQUIRE_THAT(f.said()[0], Catch::Matches("(hi there!|hello|hey|hi)"));
  REQUIRE(f.parsed_texts.empty());
  f.agent.push_chat(chat("ann", "the weather is good"));
  f.agent.run(2);
  REQUIRE(f.said().back() == "I don't know how to answer that.");
  REQUIRE(f.dm->parsed().back().logical_form["dialogue_type"] == "NOOP");
  REQUIRE(f.agent.idle());
}

TEST_CASE("unsafe chats are refused politely and cause nothing", "[dialogue][manager][safety]") {
  Fixture f;
  bool handled = false;
  f.dm->set_handler("HUMAN_GIVE_COMMAND", [&](AgentContext&, const Chat& c, const nlohmann::json&) {
    handled = true;
    return std::make_shared<Say>(c.speaker, "doing it");
  });
  f.agent.push_chat(chat("ann", "wave you son of a BITCH"));
  f.agent.run(2);
  REQUIRE(f.said() == std::vector<std::string>{"Please don't be rude."});
  REQUIRE_FALSE(handled);
  REQUIRE(f.parsed_texts.empty());
}

TEST_CASE("every chat of a step is handled, in order", "[dialogue][manager]") {
  Fixture f;
  std::vector<std::string> handled;
  f.dm->set_handler("HUMAN_GIVE_COMMAND", [&](AgentContext&, const Chat& c, const nlohmann::json&) {
    handled.push_back(c.speaker);
    return std::make_shared<Say>(c.speaker, "ok " + c.speaker);
  });
  f.agent.push_chat(chat("ann", "wave"));
  f.agent.push_chat(chat("bob", "wave"));
  f.agent.push_chat(chat("cy", "wave"));
  f.agent.run(5);
  REQUIRE(handled == std::vector<std::string>{"ann", "bob", "cy"});
  REQUIRE(f.said().size() == 3);
  REQUIRE(f.agent.idle());
}

TEST_CASE("a given logical form bypasses the parser; unknown dialogue types get a reply", "[dialogue][manager]") {
  Fixture f;
  Chat c = chat("ann", "xyzzy");
  c.logical_form = nlohmann::json{{"dialogue_type", "GET_CAPABILITIES"}};
  f.agent.push_chat(c);
  f.agent.run(2);
  REQUIRE(f.parsed_texts.empty());
  REQUIRE(f.said().back() == "I don't know how to do that yet.");
}

TEST_CASE("a throwing handler is recorded and answered", "[dialogue][manager]") {
  testing::CapturingLogSink quiet(LogLevel::kOff);
  Fixture f;
  f.dm->set_handler("HUMAN_GIVE_COMMAND",
                    [](AgentContext&, const Chat&, const nlohmann::json&) -> std::shared_ptr<DialogueObject> {
                      throw std::runtime_error("no handler today");
                    });
  f.agent.push_chat(chat("ann", "wave"));
  f.agent.run(2);
  REQUIRE_THAT(f.said().back(), Catch::Contains("no handler today"));
  REQUIRE(f.agent.errors().size() == 1);
}

TEST_CASE("priorities order the queue; objects that run too long are ended", "[dialogue][queue]") {
  struct Forever : DialogueObject {
    explicit Forever(int prio) : DialogueObject("forever", "ann", Config{prio, 3}) {}
    DialogueStep on_step(AgentContext&, const std::optional<Chat>&) override { return {}; }
  };
  Fixture f;
  f.dm->push(std::make_shared<Forever>(0));
  f.dm->push(std::make_shared<Say>("ann", "low"));
  auto hi = std::make_shared<Forever>(5);
  f.dm->push(hi);
  REQUIRE(f.dm->top() == hi);
  f.agent.run(12);
  REQUIRE(f.said() == std::vector<std::string>{"I'm giving up on that, sorry.", "low",
                                               "I'm giving up on that, sorry."});
  REQUIRE(f.agent.idle());
}
