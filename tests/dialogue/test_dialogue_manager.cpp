#include <catch2/catch.hpp>

#include "droidlet/core/agent.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"

using namespace droidlet;
using namespace droidlet::dialogue;

namespace {
Chat chat(const std::string& speaker, const std::string& text) { return Chat{speaker, text, 0, 0, std::nullopt}; }

struct Fixture {
  Agent agent;
  std::shared_ptr<DialogueManager> dm = std::make_shared<DialogueManager>();
  std::vector<std::string> parsed_texts;
  Fixture() {
    agent.set_controller(dm);
    dm->set_parser([this](const std::string& text, const std::vector<std::string>&) {
      parsed_texts.push_back(text);
      if (text == "wave")
        return nlohmann::json{{"dialogue_type", "HUMAN_GIVE_COMMAND"},
                              {"action_sequence", {{{"action_type", "DANCE"}}}}};
      return nlohmann::json{{"dialogue_type", "NOOP"}};
    });
  }
  std::vector<std::string> said() const {
    std::vector<std::string> out;
    for (const auto& c : agent.said()) out.push_back(c.text);
    return out;
  }
};
}  // namespace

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

TEST_CASE("capabilities list the actions", "[dialogue][capabilities]") {
  Fixture f;
  f.dm->push(std::make_shared<Capabilities>("ann", std::vector<std::string>{"move", "build", "dance"}));
  f.agent.run(1);
  REQUIRE_THAT(f.said().at(0), Catch::StartsWith("I can move, build and dance."));
}
