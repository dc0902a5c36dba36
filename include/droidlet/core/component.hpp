#pragma once
/// @file What every component gets at construction, and how it describes itself.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "droidlet/core/logging.hpp"

namespace droidlet {

class ComponentRegistry;

/// Construction arguments shared by every component; one struct so adding a field never
/// breaks a user's constructor.
struct ComponentArgs {
  std::string type;      ///< registered type id, e.g. "voxel/heuristic_block_perception"
  std::string name;      ///< instance name (defaults to the type id)
  Logger logger;         ///< a logger named after the instance
  std::uint64_t seed = 0;  ///< seed for the component's own random numbers
  std::filesystem::path base_dir;  ///< directory relative paths in the config refer to
  std::string json_path;  ///< where the component's config sits in the agent JSON
  /// The registry the component was built from, so a composite (perception/async,
  /// perception/tracked) builds its inner parts from the same types, a user's included;
  /// nullptr when built by hand.
  const ComponentRegistry* registry = nullptr;
  /// The agent config's `substitutions` (glob on type id → replacement id), so they reach the
  /// parts a composite builds too.
  nlohmann::json substitutions = nlohmann::json::object();
  /// Hands the assembly a function that steps a world this component simulates itself (a
  /// simulated body built from config owns its world); the agent runs it at the start of every
  /// step, before observing. Empty outside an agent assembly: whoever built the component
  /// steps its world.
  std::function<void(const std::string& name, std::function<void()> step)> add_world_step;
};

/// A registered component type, as listed by `registry.describe()`.
struct ComponentInfo {
  std::string type;     ///< type id
  std::string summary;  ///< one line on what it is
  std::vector<std::string> tags;  ///< "heuristic", "learned", "fake", ...
  nlohmann::json default_config = nlohmann::json::object();  ///< defaults of its Config
};

}  // namespace droidlet
