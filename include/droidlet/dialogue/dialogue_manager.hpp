#pragma once
/// @file The controller of the loop: takes every incoming chat, filters unsafe ones, greets,
/// parses the rest into logical forms and hands them to the dialogue object that handles their
/// dialogue type; keeps a priority queue of dialogue objects and steps the top one each step.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/controller.hpp"
#include "droidlet/dialogue/dialogue_object.hpp"
#include "droidlet/dialogue/safety.hpp"

namespace droidlet {
class ComponentRegistry;
}

namespace droidlet::dialogue {

/// Text → logical form (droidlet HEAD JSON, spans or text leaves). `history` holds earlier chats
/// of the same speaker, most recent last.
using ParseFn =
    std::function<nlohmann::json(const std::string& text, const std::vector<std::string>& history)>;

/// Builds the dialogue object that handles one parsed chat; returns nullptr when it has nothing
/// to do. Registered per dialogue type ("HUMAN_GIVE_COMMAND", "GET_MEMORY", ...).
using DialogueHandler = std::function<std::shared_ptr<DialogueObject>(
    AgentContext& ctx, const Chat& chat, const nlohmann::json& logical_form)>;

/// Called for every chat in or out, so the agent can record it in memory.
using ChatRecorder = std::function<void(AgentContext& ctx, const Chat& chat)>;

/// The dialogue manager (registered as "dialogue/manager").
class DialogueManager : public Controller {
 public:
  /// Options.
  struct Config {
    /// Extra phrases refused as unsafe, on top of the default list (unless replace_safety).
    std::vector<std::string> safety_phrases;
    bool replace_safety = false;  ///< use only safety_phrases, not the default list
    std::string safety_reply = "Please don't be rude.";  ///< said to an unsafe chat
    bool greetings = true;        ///< answer "hello", "bye", ...
    std::string noop_reply = "I don't know how to answer that.";  ///< said to NOOP
    int max_queue = 50;  ///< dialogue objects beyond this are refused with a message
    std::uint64_t seed = 0;  ///< picks among equivalent replies
    /// Reads the fields above.
    void load(ConfigReader& r);
  };

  /// A manager with default options.
  DialogueManager();
  /// A manager with options.
  explicit DialogueManager(Config config);
  /// Registry constructor.
  DialogueManager(const ComponentArgs& args, Config config);
  ~DialogueManager() override;

  /// Sets the parser used for chats that carry no logical form.
  void set_parser(ParseFn parser) { parser_ = std::move(parser); }
  /// Sets the handler of a dialogue type (replacing any earlier one).
  void set_handler(const std::string& dialogue_type, DialogueHandler handler);
  /// True when a handler is set for the dialogue type.
  bool has_handler(const std::string& dialogue_type) const { return handlers_.count(dialogue_type) > 0; }
  /// Sets the recorder for chats in and out (memory).
  void set_chat_recorder(ChatRecorder recorder) { recorder_ = std::move(recorder); }

  /// Puts a dialogue object on the queue (on top among its priority).
  void push(std::shared_ptr<DialogueObject> object);
  /// The queued objects, top first.
  std::vector<std::shared_ptr<DialogueObject>> queue() const;
  /// The object that will be stepped next, or nullptr.
  std::shared_ptr<DialogueObject> top() const;
  /// Drops every queued object (e.g. after "stop talking").
  void clear();
  /// The safety filter in use.
  const SafetyFilter& safety() const noexcept { return safety_; }

  /// Logical forms of the chats handled so far (chat text, speaker, step, logical form).
  struct ParsedChat {
    Chat chat;               ///< the chat
    nlohmann::json logical_form;  ///< as parsed or given
  };
  /// Every chat that was parsed (or carried a logical form), in order.
  const std::vector<ParsedChat>& parsed() const noexcept { return parsed_; }

 protected:
  void on_step(AgentContext& ctx, std::vector<Chat> incoming) override;
  bool on_idle() const override { return queue_.empty(); }
  bool on_awaiting(const std::string& speaker) const override;

 private:
  void handle_chat(AgentContext& ctx, const Chat& chat);
  void apply(AgentContext& ctx, const std::shared_ptr<DialogueObject>& obj, DialogueStep step);
  std::string pick(const std::vector<std::string>& options);

  Config config_;
  SafetyFilter safety_;
  ParseFn parser_;
  ChatRecorder recorder_;
  std::map<std::string, DialogueHandler> handlers_;
  // Ordered bottom → top; stable by priority, later pushes above earlier ones.
  std::vector<std::shared_ptr<DialogueObject>> queue_;
  std::map<DialogueObject*, Chat> pending_response_;
  std::map<std::string, std::vector<std::string>> history_;
  std::vector<ParsedChat> parsed_;
  std::uint64_t rng_state_;
};

/// Registers "dialogue/manager".
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::dialogue
