#pragma once
// Assembly steps every example agent shares: the controller with the interpreter's handlers and
// the default parser (nlu/default), chats and tasks mirrored in memory, scenario logical-form checks.
#include <memory>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "droidlet/agents/sim_agent_config.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/interpreter/interpreter.hpp"

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
namespace memory {
class SqliteMemory;
}
}  // namespace droidlet

namespace droidlet::agents {

/// The core every example agent starts from: an Agent named and seeded by `config` on a
/// simulated clock of `config.dt`, with its SQLite memory (at `config.memory_path`) set.
std::pair<std::unique_ptr<Agent>, std::shared_ptr<memory::SqliteMemory>> make_agent_core(const SimAgentConfig& config);

/// Makes `dialogue` the agent's controller: interpreter handlers for `actions`, the grammar
/// parser (nlu/default) for chats without a logical form, every chat recorded in `memory`, and every task
/// mirrored there (so "what are you doing" is a memory query).
void wire_controller(Agent& agent, const std::shared_ptr<dialogue::DialogueManager>& dialogue,
                     const std::shared_ptr<interpreter::ActionRegistry>& actions,
                     const std::shared_ptr<memory::Memory>& memory);

/// Checks a scenario's logical form with the DSL reader; throws ConfigError at `path` + the
/// path inside the form.
void check_scenario_logical_form(const nlohmann::json& lf, const std::string& path);

}  // namespace droidlet::agents
