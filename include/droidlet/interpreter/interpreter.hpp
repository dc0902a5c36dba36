#pragma once
/// @file The interpreter: logical forms (droidlet HEAD DSL, text leaves) → memory queries →
/// tasks, answers or clarifications. Agent-agnostic; agents register action handlers and hooks.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/result.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/dialogue/dialogue_object.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::dialogue {
class DialogueManager;
}
namespace droidlet::dsl {
struct Filters;
}

namespace droidlet::interpreter {

class InterpretContext;

/// What an action handler produced.
struct HandlerResult {
  std::vector<std::shared_ptr<task::Task>> tasks;  ///< run in order (chained in a sequence)
  std::string reply;             ///< said when the tasks are scheduled ("" = say nothing)
  std::string confirm;           ///< when set: ask this first; the tasks run only after yes
  std::shared_ptr<dialogue::DialogueObject> dialogue;  ///< a dialogue object to push instead
  /// What the tasks act on (a schematic, an object, a location node); linked to each task's
  /// memory node as `task_reference_object`, so "what are you building" is a memory query.
  memory::NodeId target = 0;
};

/// Handles one action dict (`{"action_type": "BUILD", ...}`). Expected failures (nothing found,
/// out of reach) are failed Results whose message the agent says.
using ActionHandler = std::function<Result<HandlerResult>(InterpretContext& ic, const nlohmann::json& action)>;

/// Builds a condition of an agent-specific type (e.g. ADJACENT_TO_BLOCK_TYPE).
using ConditionFactory = std::function<std::shared_ptr<task::Condition>(InterpretContext& ic,
                                                                       const nlohmann::json& cond,
                                                                       const std::string& path)>;

/// Agent-specific behaviour the generic handlers need.
struct AgentHooks {
  double default_steps = 5.0;  ///< a relative move without a distance (5 cells / 1 m)
  double metres_per_unit = 1.0;  ///< world units per metre (voxel cells are 1 m)
  bool integer_cells = false;  ///< round locations to cells (voxel worlds)
  /// A task that moves the agent to `target` (ending next to it when `near` is true).
  std::function<std::shared_ptr<task::Task>(InterpretContext&, const Eigen::Vector3d& target, bool near)> move_to;
  /// A task that turns the body by `dyaw` radians (positive = left).
  std::function<std::shared_ptr<task::Task>(InterpretContext&, double dyaw)> turn;
  /// A task that turns the head/camera by yaw and pitch deltas (radians).
  std::function<std::shared_ptr<task::Task>(InterpretContext&, double dyaw, double dpitch)> look_turn;
  /// A task that looks at a point.
  std::function<std::shared_ptr<task::Task>(InterpretContext&, const Eigen::Vector3d&)> look_at;
  /// A task that points at a point.
  std::function<std::shared_ptr<task::Task>(InterpretContext&, const Eigen::Vector3d&)> point_at;
  /// A named dance ("wave", "jump"); nullptr when unknown.
  std::function<std::shared_ptr<task::Task>(InterpretContext&, const std::string& name)> dance;
  /// Condition types beyond the generic ones.
  std::map<std::string, ConditionFactory> conditions;
};

/// Action handlers by action type, plus the hooks; shared by every interpreter of an agent.
class ActionRegistry {
 public:
  /// Registers `handler` for `action_type` (replacing an earlier one).
  void add(const std::string& action_type, ActionHandler handler);
  /// The handler for `action_type`, or nullptr.
  const ActionHandler* find(const std::string& action_type) const;
  /// Lower-case names of the actions with handlers, sorted ("build", "move", ...).
  std::vector<std::string> names() const;
  /// Agent hooks.
  AgentHooks hooks;

 private:
  std::map<std::string, ActionHandler> handlers_;
};

/// Adds the handlers every agent shares: MOVE (incl. follow), STOP, RESUME, UNDO, DANCE,
/// OTHERACTION.
void add_common_handlers(ActionRegistry& registry);

/// SCOUT with a target: `explore` runs until memory knows something matching `reference_object`
/// (a stop condition), then the agent says where it found it, or that it did not. Without a
/// filters target, `explore` alone. The registry must outlive the task.
Result<std::shared_ptr<task::Task>> scout_for(InterpretContext& ic, const nlohmann::json& reference_object,
                                              std::shared_ptr<task::Task> explore);

/// Options of reference-object resolution.
struct ResolveOptions {
  std::vector<std::string> extra_tags;  ///< candidates must also carry these tags
  bool allow_locations = true;  ///< special references may yield location nodes
  bool ignore_selector = false;  ///< return every candidate
};

/// Everything a handler needs: the agent, memory, who spoke, and resolution helpers.
class InterpretContext {
 public:
  /// A context for a chat of `speaker`.
  InterpretContext(AgentContext& ctx, const ActionRegistry& registry, std::string speaker, std::string chat);

  /// The agent context.
  AgentContext& agent() const { return ctx_; }
  /// The memory.
  memory::Memory& memory() const;
  /// The handlers and hooks.
  const ActionRegistry& registry() const { return registry_; }
  /// Who spoke.
  const std::string& speaker() const { return speaker_; }
  /// What they said.
  const std::string& chat() const { return chat_; }

  /// The speaker's node (0 when unknown).
  memory::NodeId speaker_node() const;
  /// The speaker's position (the agent's when unknown).
  Eigen::Vector3d speaker_position() const;
  /// The speaker's yaw (0 when unknown).
  double speaker_yaw() const;
  /// Where the speaker looks, or a failure when unknown.
  Result<Eigen::Vector3d> speaker_look() const;
  /// The agent's position and yaw.
  Eigen::Vector3d agent_position() const;
  /// The agent's yaw.
  double agent_yaw() const;
  /// Position of a node (centroid for voxel objects).
  Result<Eigen::Vector3d> position_of(memory::NodeId id) const;

  /// Nodes a reference_object dict refers to (not found → failed Result saying so).
  Result<std::vector<memory::NodeId>> resolve_reference_objects(const nlohmann::json& ref,
                                                                const ResolveOptions& options = {});
  /// The point a location dict refers to. `fallback` is used when the dict has no
  /// reference object ("SPEAKER_LOOK", "SPEAKER", "AGENT").
  Result<Eigen::Vector3d> resolve_location(const nlohmann::json& location,
                                           const std::string& fallback = "SPEAKER_LOOK");
  /// A stop/remove/init condition; throws ParseError naming `path` when malformed.
  std::shared_ptr<task::Condition> resolve_condition(const nlohmann::json& condition, const std::string& path);
  /// Runs a FILTERS dict (text leaves) with this speaker: read by the DSL's reader, then the
  /// typed overload.
  memory::QueryResult query(const nlohmann::json& filters, const std::vector<std::string>& extra_tags = {});
  /// Runs a typed FILTERS (leaves with text) with this speaker, lowered by memory::to_query.
  memory::QueryResult query(const dsl::Filters& filters, const std::vector<std::string>& extra_tags = {});

  /// The node most recently referred to in dialogue (for "it"), or 0.
  memory::NodeId last_referent() const;
  /// Records a referent.
  void remember_referent(memory::NodeId id);

  /// A guess offered when a reference matched nothing: the interpreter asks "do you mean this?".
  struct Provisional {
    nlohmann::json ref;       ///< the reference_object dict that matched nothing
    memory::NodeId candidate = 0;  ///< what the speaker may have meant
    std::string description;  ///< the words of the reference ("red cube"; "" when none)
  };
  /// Makes `ref` (as a dict, compared by value) resolve to `id`: the speaker confirmed it.
  void confirm_referent(const nlohmann::json& ref, memory::NodeId id);
  /// The guess of the last reference that matched nothing, if there was one.
  const std::optional<Provisional>& provisional() const { return provisional_; }
  /// Cell boxes (lowest, highest corner) that earlier actions of this interpretation will fill,
  /// so that "copy this and build a cube" does not put the cube on the copy.
  std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3i>>& claimed() { return claimed_; }

 private:
  // The object the speaker probably meant by `filters` that matched nothing: one that matches
  // the name alone (nearest to where they look, else to them), else the object they look at.
  memory::NodeId guess_referent(const nlohmann::json& filters, const std::vector<std::string>& tags);
  // Where the speaker looks, else where they are: what "the one I mean" is nearest to.
  Eigen::Vector3d attention_anchor() const;
  // The node of `ids` nearest to `anchor` within `max_dist` (0 when none has a position there).
  memory::NodeId nearest_to(const std::vector<memory::NodeId>& ids, const Eigen::Vector3d& anchor,
                            double max_dist = 1e150) const;

  AgentContext& ctx_;
  const ActionRegistry& registry_;
  std::string speaker_;
  std::string chat_;
  std::map<std::string, memory::NodeId> confirmed_;
  std::optional<Provisional> provisional_;
  std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3i>> claimed_;
};

/// The text of a leaf of a text-form logical form (a string, a number, or a wrapped fixed value).
std::string leaf_text(const nlohmann::json& leaf);
/// ASCII lower case.
std::string lower_case(std::string text);
/// Metres per unit name ("m", "meters", "cm", "feet", "inches", "yards", "steps", "blocks").
std::optional<double> unit_in_metres(const std::string& unit);
/// A number in text ("3", "-2.5", "three", "a dozen"), or nullopt.
std::optional<double> parse_number(const std::string& text);
/// The unit vector of a relative direction in a frame of yaw `yaw` (LEFT, RIGHT, FRONT, BACK,
/// UP, DOWN); nullopt for others.
std::optional<Eigen::Vector3d> direction_vector(const std::string& direction, double yaw);

/// The logical form of `chat` with text leaves, as the interpreter reads it: spans replaced by
/// the words they cover (lemmatised when `lemmas`, as droidlet does at run time; the chat's own
/// words for reports), fixed values unwrapped. Spans of a logical form given with the chat
/// index its whitespace tokens; those of a parsed chat index the pre-processed tokens.
nlohmann::json text_leaves(const nlohmann::json& logical_form, const Chat& chat, bool lemmas = true);

/// The HUMAN_GIVE_COMMAND dialogue object: runs each action of the sequence through its handler.
/// When a reference matches nothing but a guess exists, it points at the guess, asks "do you
/// mean this?" (a ClarifyReferenceObject above it) and, on yes, interprets again with it.
class Interpreter : public dialogue::DialogueObject {
 public:
  /// Interprets `logical_form` (text leaves) said by `speaker` as `chat`.
  Interpreter(std::string speaker, nlohmann::json logical_form, std::string chat,
              std::shared_ptr<const ActionRegistry> registry);

 protected:
  dialogue::DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;
  void on_child_finished(AgentContext& ctx, const nlohmann::json& data) override;

 private:
  nlohmann::json lf_;
  std::string chat_;
  std::shared_ptr<const ActionRegistry> registry_;
  std::vector<std::pair<nlohmann::json, memory::NodeId>> confirmed_;  // answered "yes"
  std::optional<std::pair<nlohmann::json, memory::NodeId>> asked_;    // awaiting the answer
  bool declined_ = false;  // the speaker said no (or did not answer)
  int clarifications_ = 0;
};

/// Answers a GET_MEMORY question from memory (counts, names, colours, locations, sizes, tags,
/// what the agent is doing).
class GetMemoryHandler : public dialogue::DialogueObject {
 public:
  /// Answers `logical_form` for `speaker`.
  GetMemoryHandler(std::string speaker, nlohmann::json logical_form, std::string chat,
                   std::shared_ptr<const ActionRegistry> registry);

 protected:
  dialogue::DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;

 private:
  nlohmann::json lf_;
  std::string chat_;
  std::shared_ptr<const ActionRegistry> registry_;
};

/// PUT_MEMORY: tags what the speaker refers to, or records a reward.
class PutMemoryHandler : public dialogue::DialogueObject {
 public:
  /// Writes `logical_form` for `speaker`.
  PutMemoryHandler(std::string speaker, nlohmann::json logical_form, std::string chat,
                   std::shared_ptr<const ActionRegistry> registry);

 protected:
  dialogue::DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override;

 private:
  nlohmann::json lf_;
  std::string chat_;
  std::shared_ptr<const ActionRegistry> registry_;
};

/// Connects HUMAN_GIVE_COMMAND, GET_MEMORY, PUT_MEMORY and GET_CAPABILITIES of a dialogue
/// manager to these objects.
void install_handlers(dialogue::DialogueManager& manager, std::shared_ptr<const ActionRegistry> registry);

}  // namespace droidlet::interpreter
