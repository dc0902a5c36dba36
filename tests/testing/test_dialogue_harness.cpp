#include <catch2/catch.hpp>

#include "droidlet/dialogue/dialogue_objects.hpp"
#include "droidlet/task/task.hpp"
#include "droidlet/testing/dialogue_harness.hpp"

using namespace droidlet;
using dialogue::DialogueStep;
using task::StepStatus;

namespace {
// A user's dialogue object: asks for a name, then greets it.
class AskName : public dialogue::DialogueObject {
 public:
  explicit AskName(std::string speaker) : DialogueObject("ask_name", std::move(speaker)) {}

 protected:
  DialogueStep on_step(AgentContext&, const std::optional<Chat>& incoming) override {
    DialogueStep s;
    if (!incoming) {
      s.say.push_back("what is your name?");
      s.awaiting_response = true;
      return s;
    }
    s.say.push_back("hello " + incoming->text);
    s.finished = true;
    return s;
  }
};
}  // namespace

TEST_CASE("the harness steps one dialogue object with scripted replies", "[testing][dialogue_harness]") {
  testing::DialogueHarness h(std::make_shared<AskName>("ann"));
  h.step();
  CHECK(h.object().awaiting_response());
  CHECK_FALSE(h.can_step());  // nothing scripted yet
  CHECK_THROWS_WITH(h.step(), Catch::Contains("awaits a reply and none is scripted"));
  h.reply("bob");
  CHECK(h.run());
  CHECK(h.said() == std::vector<std::string>{"what is your name?", "hello bob"});
  CHECK(h.steps() == 2);
  CHECK_THROWS_WITH(h.step(), Catch::Contains("has finished"));
}

TEST_CASE("the harness runs what the object pushes, or holds it for the test", "[testing][dialogue_harness]") {
  auto make = [] {
    std::vector<std::shared_ptr<task::Task>> tasks{task::make_task("wave", [](AgentContext&) { return StepStatus::kFinished; })};
    return std::make_shared<dialogue::ConfirmTask>("ann", "shall I wave?", tasks);
  };
  {  // The confirmation's AwaitResponse is stepped with the scripted "yes"; the task is asked for.
    testing::DialogueHarness h(make());
    h.reply("yes");
    CHECK(h.run());
    CHECK(h.said().front() == "shall I wave?");
    CHECK(h.said().back() == "ok");
    REQUIRE(h.tasks().size() == 1);
    CHECK(h.tasks()[0]->name() == "wave");
    CHECK(h.replies_left() == 0);
  }
  {  // "no": nothing is scheduled.
    testing::DialogueHarness h(make());
    h.reply("no");
    CHECK(h.run());
    CHECK(h.tasks().empty());
    CHECK(h.said().back() == "ok, I won't do it.");
  }
  {  // Held: the test answers for the pushed object.
    testing::DialogueHarness h(make());
    h.hold_children();
    h.step();
    REQUIRE(h.pending_children().size() == 1);
    CHECK_FALSE(h.can_step());
    CHECK_THROWS_WITH(h.step(), Catch::Contains("finish_child"));
    h.finish_child({{"response", "yes"}});
    CHECK(h.run());
    CHECK(h.tasks().size() == 1);
  }
}
