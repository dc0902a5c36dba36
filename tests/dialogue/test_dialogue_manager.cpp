#include <catch2/catch.hpp>

#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"
#include "fixture.hpp"

using namespace droidlet;
using namespace droidlet::dialogue;
using namespace dialogue_test;

TEST_CASE("greetings are answered without parsing, NOOP gets a short reply", "[dialogue][manager]") {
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

TEST_CASE("a given logical form bypasses the parser, unknown dialogue types get a reply", "[dialogue][manager]") {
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

TEST_CASE("priorities order the queue, objects that run too long are ended", "[dialogue][queue]") {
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

namespace {
// "please flatten the wall": tokens please(0) flatten(1) the(2) wall(3); the reading is DESTROY
// of the thing named by token 3.
nlohmann::json destroy_wall() {
  return {{"dialogue_type", "HUMAN_GIVE_COMMAND"},
          {"action_sequence",
           {{{"action_type", "DESTROY"},
             {"reference_object",
              {{"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", {0, {3, 3}}}}}}}}}}}}}};
}

struct LoopFixture : Fixture {
  std::vector<nlohmann::json> handled;
  std::vector<Misparse> sunk;
  LoopFixture() {
    dm->set_handler("HUMAN_GIVE_COMMAND", [this](AgentContext&, const Chat& c, const nlohmann::json& lf) {
      handled.push_back(lf);
      return std::make_shared<Say>(c.speaker, "doing it");
    });
    dm->set_reading_fn([](const std::string& text, const std::vector<std::string>&) -> std::optional<OfferedReading> {
      if (text == "please flatten the wall") return OfferedReading{destroy_wall(), "test reading"};
      return std::nullopt;
    });
    dm->add_misparse_sink([this](AgentContext&, const Misparse& m) { sunk.push_back(m); });
  }
};
}  // namespace

TEST_CASE("an instruction that parses to NOOP is offered back, yes runs the reading", "[dialogue][manager][misparse]") {
  LoopFixture f;
  f.agent.push_chat(chat("ann", "please flatten the wall"));
  f.agent.run(3);
  REQUIRE_THAT(f.said().back(), Catch::EndsWith("Do you want me to destroy the wall?"));
  REQUIRE(f.handled.empty());
  REQUIRE(f.agent.controller()->awaiting_response_from("ann"));
  REQUIRE(f.sunk.size() == 1);
  REQUIRE(f.sunk[0].outcome == "offered");
  REQUIRE(f.sunk[0].reason == "noop");
  REQUIRE(f.sunk[0].reading == destroy_wall());
  REQUIRE(f.sunk[0].instruction);
  f.agent.push_chat(chat("ann", "yes"));
  f.agent.run(4);
  REQUIRE(f.handled == std::vector<nlohmann::json>{destroy_wall()});
  REQUIRE(f.said().back() == "doing it");
  // The sink hears the outcome under the same id; the report's form is what was executed.
  REQUIRE(f.sunk.size() == 2);
  REQUIRE(f.sunk[1].id == f.sunk[0].id);
  REQUIRE(f.sunk[1].outcome == "confirmed");
  REQUIRE(f.dm->misparses().size() == 1);
  REQUIRE(f.dm->misparses()[0].outcome == "confirmed");
  REQUIRE(f.dm->parsed()[0].logical_form == destroy_wall());
  REQUIRE(f.agent.idle());
}

TEST_CASE("no to an offered reading runs nothing and asks how to teach it", "[dialogue][manager][misparse]") {
  LoopFixture f;
  f.agent.push_chat(chat("ann", "please flatten the wall"));
  f.agent.run(3);
  f.agent.push_chat(chat("ann", "no"));
  f.agent.run(4);
  REQUIRE(f.handled.empty());
  REQUIRE_THAT(f.said().back(), Catch::Contains("What did you want me to do?") && Catch::Contains("annotation tool"));
  REQUIRE(f.dm->misparses().back().outcome == "declined");
  REQUIRE(f.agent.idle());
}

TEST_CASE("a new command instead of yes/no ends the offer and is handled", "[dialogue][manager][misparse]") {
  LoopFixture f;
  f.agent.push_chat(chat("ann", "please flatten the wall"));
  f.agent.run(3);
  f.agent.push_chat(chat("ann", "wave"));
  f.agent.run(4);
  REQUIRE(f.handled.size() == 1);
  REQUIRE(f.handled[0]["action_sequence"][0]["action_type"] == "DANCE");
  REQUIRE(f.dm->misparses().back().outcome == "unanswered");
}

TEST_CASE("repeated misses never get the same reply twice and then say how to teach", "[dialogue][manager][misparse]") {
  LoopFixture f;
  std::vector<std::string> replies;
  for (const char* text : {"zorp the blick", "zorp the blick", "zorp the blick", "the sky is zorp", "the sky is zorp"}) {
    f.agent.push_chat(chat("ann", text));
    f.agent.run(2);
    replies.push_back(f.said().back());
  }
  for (std::size_t i = 1; i < replies.size(); ++i) REQUIRE(replies[i] != replies[i - 1]);
  REQUIRE_THAT(replies[0], !Catch::Contains("teach"));
  REQUIRE_THAT(replies[1], Catch::Contains("teach"));
  REQUIRE_THAT(replies[2], Catch::Contains("teach"));
  // Every one is a misparse with no reading to offer.
  REQUIRE(f.dm->misparses().size() == 5);
  REQUIRE(f.dm->misparses()[0].outcome == "no reading");
  REQUIRE(f.dm->misparses()[0].instruction);
  REQUIRE_FALSE(f.dm->misparses()[3].instruction);
  // A chat that is understood resets the streak: the next miss is a first miss again.
  f.agent.push_chat(chat("ann", "wave"));
  f.agent.run(2);
  f.agent.push_chat(chat("ann", "the sky is zorp"));
  f.agent.run(2);
  REQUIRE_THAT(f.said().back(), !Catch::Contains("teach"));
}

TEST_CASE("a form the typed reader rejects is a misparse, not an action", "[dialogue][manager][misparse]") {
  LoopFixture f;
  f.dm->set_parser([](const std::string&, const std::vector<std::string>&) {
    return nlohmann::json{{"dialogue_type", "HUMAN_GIVE_COMMAND"},
                          {"action_sequence", {{{"action_type", "MOVE"}, {"location", {{"bogus", 1}}}}}}};
  });
  f.agent.push_chat(chat("ann", "jump over there"));
  f.agent.run(2);
  REQUIRE(f.handled.empty());
  REQUIRE(f.dm->misparses().size() == 1);
  REQUIRE_THAT(f.dm->misparses()[0].reason, Catch::StartsWith("rejected: "));
  REQUIRE_THAT(f.dm->misparses()[0].reason, Catch::Contains("bogus"));
}

TEST_CASE("teach goes to the teacher, without one it is a clear error", "[dialogue][manager][misparse]") {
  Fixture f;
  REQUIRE_FALSE(f.dm->can_teach());
  REQUIRE_THROWS_WITH(f.dm->teach("x", destroy_wall()), Catch::Contains("no teacher"));
  std::vector<std::string> taught;
  f.dm->set_teacher([&](const std::string& t, const nlohmann::json&) { taught.push_back(t); });
  f.dm->teach("please flatten the wall", destroy_wall());
  REQUIRE(taught == std::vector<std::string>{"please flatten the wall"});
}

TEST_CASE("offering readings can be turned off", "[dialogue][manager][misparse]") {
  DialogueManager::Config c;
  c.offer_readings = false;
  LoopFixture f;
  f.dm = std::make_shared<DialogueManager>(c);
  f.agent.set_controller(f.dm);
  f.dm->set_reading_fn([](const std::string&, const std::vector<std::string>&) -> std::optional<OfferedReading> {
    return OfferedReading{destroy_wall(), "test"};
  });
  f.agent.push_chat(chat("ann", "please flatten the wall"));
  f.agent.run(2);
  REQUIRE_THAT(f.said().back(), !Catch::Contains("Do you want me"));
  REQUIRE(f.dm->misparses().back().outcome == "no reading");
}

TEST_CASE("a dialogue type of the user's own is dispatched to its handler, not judged by the DSL reader",
          "[dialogue][manager][misparse]") {
  LoopFixture f;
  f.dm->set_parser([](const std::string&, const std::vector<std::string>&) {
    return nlohmann::json{{"dialogue_type", "PLANT_FLAGS"}};
  });
  f.dm->set_handler("PLANT_FLAGS", [](AgentContext&, const Chat& c, const nlohmann::json&) {
    return std::make_shared<Say>(c.speaker, "planting");
  });
  f.agent.push_chat(chat("ann", "plant flags"));
  f.agent.run(2);
  REQUIRE(f.said().back() == "planting");
  REQUIRE(f.dm->misparses().empty());
}
