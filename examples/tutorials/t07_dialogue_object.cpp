// Tutorial 7: a dialogue object that asks a question, and how a chat reaches it: the parser
// gives the chat a dialogue type, and the manager's handler for that type creates the object.
#include <cstdio>
#include <droidlet/dialogue/dialogue_manager.hpp>
#include <droidlet/droidlet.hpp>
#include <droidlet/interpreter/interpreter.hpp>  // parse_number

class AskHowMany : public droidlet::dialogue::DialogueObject {
 public:
  using Factory = std::function<std::shared_ptr<droidlet::task::Task>(int i)>;
  AskHowMany(std::string speaker, std::string question, Factory make, double timeout_s = 60)
      : DialogueObject("ask_how_many", std::move(speaker)),
        question_(std::move(question)),
        make_(std::move(make)),
        timeout_s_(timeout_s) {}

 protected:
  droidlet::dialogue::DialogueStep on_step(droidlet::AgentContext& ctx,
                                           const std::optional<droidlet::Chat>& incoming) override {
    droidlet::dialogue::DialogueStep s;
    if (!asked_) {  // first step: ask and wait
      asked_ = true;
      asked_at_ = ctx.now();
      s.say.push_back(question_);
      s.awaiting_response = true;
      return s;
    }
    if (!incoming) {  // stepped while waiting: no answer yet is not a wrong answer
      if (ctx.now() - asked_at_ < timeout_s_) {
        s.awaiting_response = true;
        return s;
      }
      s.say.push_back("I'll stop waiting for that number.");
      s.finished = true;
      return s;
    }
    auto n = droidlet::interpreter::parse_number(incoming->text);
    if (!n || *n < 1 || *n > 100) {
      if (++retries_ > 1) {  // give up politely instead of looping
        s.say.push_back("never mind then.");
        s.finished = true;
        return s;
      }
      asked_at_ = ctx.now();
      s.say.push_back("sorry, how many? (a number from 1 to 100, please)");
      s.awaiting_response = true;
      return s;
    }
    for (int i = 0; i < static_cast<int>(*n); ++i) s.tasks.push_back(make_(i));
    s.say.push_back("ok");
    s.data = {{"count", static_cast<int>(*n)}};  // for an object below, if any
    s.finished = true;
    return s;
  }

 private:
  std::string question_;
  Factory make_;
  double timeout_s_;
  double asked_at_ = 0;
  bool asked_ = false;
  int retries_ = 0;
};

int main() {
  droidlet::Agent agent;
  auto dm = std::make_shared<droidlet::dialogue::DialogueManager>();
  agent.set_controller(dm);
  int planted = 0;

  // Routing: the parser names a dialogue type of our own; the handler for it makes the object.
  dm->set_parser([](const std::string& text, const std::vector<std::string>&) {
    if (text.rfind("plant flags", 0) == 0) return nlohmann::json{{"dialogue_type", "PLANT_FLAGS"}};
    return nlohmann::json{{"dialogue_type", "NOOP"}};
  });
  dm->set_handler("PLANT_FLAGS", [&planted](droidlet::AgentContext&, const droidlet::Chat& chat,
                                            const nlohmann::json&) {
    return std::make_shared<AskHowMany>(chat.speaker, "how many flags?", [&planted](int) {
      return droidlet::task::make_task("plant", [&planted](droidlet::AgentContext&) {
        ++planted;
        return droidlet::task::StepStatus::kFinished;
      });
    });
  });

  agent.push_chat({"ann", "plant flags", 0, 0, std::nullopt});
  agent.run(50);  // fifty steps without an answer: still waiting, not given up
  const bool still_waiting = dm->awaiting_response_from("ann");
  agent.push_chat({"ann", "lots", 0, 0, std::nullopt});
  agent.run(3);
  agent.push_chat({"ann", "three", 0, 0, std::nullopt});
  agent.run_until([](const droidlet::Agent& a) { return a.idle(); }, 100);
  for (const auto& c : agent.said()) std::printf("agent: %s\n", c.text.c_str());
  std::printf("still waiting after 50 steps: %s, planted %d\n", still_waiting ? "yes" : "no",
              planted);
  return still_waiting && planted == 3 ? 0 : 1;
}
