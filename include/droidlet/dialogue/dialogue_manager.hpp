#pragma once
/// @file The controller of the loop: takes every incoming chat, filters unsafe ones, greets,
/// parses the rest into logical forms and hands them to the dialogue object that handles their
/// dialogue type; keeps a priority queue of dialogue objects and steps the top one each step.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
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

/// A reading of a chat that the parser did not answer with (its next-best candidate or a relaxed
/// parse), which the manager offers back to the speaker for confirmation.
struct OfferedReading {
  nlohmann::json logical_form;  ///< span form into the chat's pre-processed tokens
  std::string source;           ///< how the parser found it, in words
};

/// Finds the best reading of a chat the parser answered with NOOP; nullopt when there is none.
using ReadingFn = std::function<std::optional<OfferedReading>(const std::string& text,
                                                              const std::vector<std::string>& history)>;

/// A chat the agent did not understand: a NOOP parse, a form the typed reader rejected, or one
/// whose offered reading the speaker confirmed or declined (a corrected parse). Sinks receive it
/// once when it happens and again, with the same `id`, when its outcome changes.
struct Misparse {
  std::uint64_t id = 0;           ///< per manager, increasing
  std::string speaker;            ///< who said it
  std::string text;               ///< what was said
  nlohmann::json logical_form;    ///< what the parser gave
  std::string reason;             ///< "noop" or "rejected: <what the typed reader said>"
  nlohmann::json reading;         ///< the reading offered (span form), null when none
  std::string reading_source;     ///< how it was found; "" when none
  /// "no reading" (nothing offered), "offered" (waiting for yes/no), "confirmed", "declined",
  /// "unanswered" (the speaker said something else or nothing).
  std::string outcome;
  bool instruction = false;       ///< the chat read as an instruction (looks_like_instruction)
  double time = 0;                ///< agent time of the chat
  std::uint64_t step = 0;         ///< agent step of the chat
};

/// Receives misparses (the dashboard's annotation store, a log).
using MisparseSink = std::function<void(AgentContext& ctx, const Misparse& misparse)>;

/// Teaches the parser a pair (the ground-truth table); throws droidlet::ParseError for a form
/// the typed reader rejects.
using TeachFn = std::function<void(const std::string& text, const nlohmann::json& logical_form)>;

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
    std::string noop_reply = "I don't know how to answer that.";  ///< said to the first NOOP in a row
    /// Offer the parser's best reading of an instruction it answered with NOOP ("Do you want me
    /// to ...?"); false says only that it was not understood.
    bool offer_readings = true;
    /// After this many misses in a row from one speaker the reply says how to teach the agent.
    int teach_hint_after = 2;
    double confirm_timeout_s = 60;  ///< how long an offered reading waits for yes or no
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
  /// Sets where best readings of NOOP chats come from (none: the agent only says it did not understand).
  void set_reading_fn(ReadingFn fn) { reading_fn_ = std::move(fn); }
  /// Adds a receiver of misparses (every one is also kept in misparses()).
  void add_misparse_sink(MisparseSink sink) { sinks_.push_back(std::move(sink)); }
  /// Sets what teach() calls.
  void set_teacher(TeachFn fn) { teacher_ = std::move(fn); }
  /// True when teach() has somewhere to go.
  bool can_teach() const noexcept { return static_cast<bool>(teacher_); }
  /// Teaches the parser `text` → `logical_form` (the next such chat parses to it); LogicError
  /// when no teacher is set, ParseError when the form is rejected.
  void teach(const std::string& text, const nlohmann::json& logical_form);
  /// Every misparse so far, latest outcome, in order.
  const std::vector<Misparse>& misparses() const noexcept { return misparses_; }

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
  void dispatch(AgentContext& ctx, const Chat& chat, const nlohmann::json& lf);
  std::shared_ptr<DialogueObject> build(AgentContext& ctx, const Chat& chat, const nlohmann::json& lf);
  void not_understood(AgentContext& ctx, const Chat& chat, const nlohmann::json& lf, const std::string& reason,
                      const std::vector<std::string>& history);
  void record(AgentContext& ctx, const Misparse& m);
  std::string miss_reply(const std::string& speaker, bool instruction);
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
  ReadingFn reading_fn_;
  TeachFn teacher_;
  std::vector<MisparseSink> sinks_;
  std::vector<Misparse> misparses_;
  std::map<std::string, int> miss_streak_;          // per speaker: chats in a row not understood
  std::map<std::string, std::string> last_reply_;   // per speaker: the last not-understood reply
};

/// Registers "dialogue/manager".
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::dialogue
