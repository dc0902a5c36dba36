#pragma once
// The dialogue tests' agent: a DialogueManager as controller with a stub parser ("wave" is a
// DANCE command, everything else NOOP) that records what it was asked to parse.
#include "droidlet/runtime/agent.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"

namespace dialogue_test {
using namespace droidlet;
using namespace droidlet::dialogue;

inline Chat chat(const std::string& speaker, const std::string& text) { return Chat{speaker, text, 0, 0, std::nullopt}; }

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

}  // namespace dialogue_test
