#pragma once
/// @file Scenario files and run reports (the end-to-end contract behind `droidlet run`): a world,
/// what people say and when, run headless on an example agent, reported from the world and memory.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
}

namespace droidlet::scenario {

/// When an event fires.
enum class When {
  kIdle,        ///< once the agent is idle, or waits for an answer from this speaker (default)
  kAfterSteps,  ///< N agent steps after the previous event fired (or the start)
  kAtStep,      ///< at agent step N
};

/// One scripted event.
struct Event {
  std::optional<std::string> chat;  ///< what the speaker says
  std::string speaker;              ///< who; "" = the world's first player/human
  std::optional<nlohmann::json> logical_form;  ///< bypasses the parser when given
  std::optional<Eigen::Vector3d> look_at;  ///< the speaker looks here first
  std::optional<Eigen::Vector3d> move_to;  ///< the speaker stands here first
  When when = When::kIdle;  ///< when it fires
  std::uint64_t n = 0;      ///< steps for kAfterSteps / kAtStep
};

/// A parsed scenario file.
struct Scenario {
  std::string name;    ///< `name`
  std::string agent = "voxel";  ///< "voxel" | "locobot" | "habitat"
  std::uint64_t seed = 0;       ///< `seed`
  double dt = 0.1;              ///< seconds per step
  std::uint64_t max_steps = 3000;  ///< the run ends here at the latest
  nlohmann::json world = nlohmann::json::object();  ///< agent-specific world description
  std::vector<Event> events;  ///< in firing order
  std::filesystem::path dir;  ///< folder of the file (relative paths in the world)
};

/// Reads a scenario (top level and events; the world is checked by the agent's backend). Throws
/// ConfigError naming the JSON path (`events[2].when.after_steps: expected integer, got string`).
Scenario parse_scenario(const nlohmann::json& doc, const std::filesystem::path& dir = {});
/// Reads a scenario file; unreadable or invalid JSON is a ConfigError too.
Scenario load_scenario(const std::filesystem::path& file);

/// An agent with its simulated world, as a scenario runs it.
class Backend {
 public:
  virtual ~Backend() = default;
  /// The agent.
  virtual Agent& agent() = 0;
  /// Names of the people who can speak, in world order (the first is the default speaker).
  virtual std::vector<std::string> speakers() const = 0;
  /// Applies an event's move_to / look_at to its speaker.
  virtual void apply(const Event& event, const std::string& speaker) = 0;
  /// Advances the world one step (after the agent's step).
  virtual void step_world() = 0;
  /// The report's `world` object (final state).
  virtual nlohmann::json world_report() const = 0;
  /// The report's `memory` object.
  virtual nlohmann::json memory_report() const = 0;
  /// Checks a logical form given in the scenario; throws ConfigError at `path` when invalid.
  virtual void validate_logical_form(const nlohmann::json& lf, const std::string& path) const {}
  /// A logical form as the report shows it: spans resolved to the chat's words, fixed values
  /// unwrapped.
  virtual nlohmann::json report_logical_form(const nlohmann::json& lf, const Chat& chat) const {
    return lf;
  }
};

/// A ConfigError at `path` for a message that starts with a path inside that value
/// ("action_sequence[0].location: ...", as the DSL reader writes them), joined into one path.
ConfigError nested_config_error(const std::string& path, const std::string& message);

/// Builds the backend of one agent kind; throws ConfigError for an invalid world.
using BackendFactory = std::function<std::unique_ptr<Backend>(const Scenario& scenario)>;

/// The backends a run can choose from, by agent kind. A value the caller owns (no global
/// table): the example agents fill one with agents::register_scenario_backends().
class BackendRegistry {
 public:
  /// Adds the backend for `agent` ("voxel", ...), replacing an earlier one.
  void add(const std::string& agent, BackendFactory factory) { factories_[agent] = std::move(factory); }
  /// The factory for `agent`, or nullptr.
  const BackendFactory* find(const std::string& agent) const {
    auto it = factories_.find(agent);
    return it == factories_.end() ? nullptr : &it->second;
  }
  /// The agent kinds that have a backend, sorted.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [k, _] : factories_) out.push_back(k);
    return out;
  }

 private:
  std::map<std::string, BackendFactory> factories_;
};

/// Overrides from the command line.
struct RunOptions {
  std::optional<std::uint64_t> seed;       ///< `--seed`
  std::optional<std::uint64_t> max_steps;  ///< `--max-steps`
};

/// Builds the backend (validating everything first: nothing runs when the scenario is invalid),
/// runs the events and returns the report. Throws ConfigError for invalid scenarios.
nlohmann::json run_scenario(const Scenario& scenario, const BackendRegistry& backends,
                            const RunOptions& options = {});

}  // namespace droidlet::scenario
