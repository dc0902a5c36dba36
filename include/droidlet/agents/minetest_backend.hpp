#pragma once
/// @file The voxel agent in a real Minetest game as a scenario backend (`droidlet run FILE
/// --backend minetest`): the scenario's world is written into the game's map, its players
/// stand in as entities that look where the scenario says, mobs walk their paths as entities,
/// the same agent runs with the game body, and the report is read back from the game.

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/scenario/scenario.hpp"

namespace droidlet::minetest {
class MinetestMover;
}
namespace droidlet::sim {
class VoxelWorld;
}

namespace droidlet::agents {

/// Where the game runs.
struct MinetestBackendOptions {
  /// Connect to a bridge already listening on this port; 0 = start a server of our own on free
  /// loopback ports for each run (stopped with the run).
  int bridge_port = 0;
  /// gameid of a server we start.
  std::string game = "minetest";
};

/// A scenario voxel world written into the game: the box (ground, blocks, objects) through the
/// body's connection, the players as stand-ins looking where the world says, the mobs walking
/// their paths (one point per step()).
class GameWorld {
 public:
  /// Writes `world` into the game `body` is connected to (replacing what the box held).
  GameWorld(minetest::MinetestMover& body, const sim::VoxelWorld& world);
  /// Moves the mobs one point along their paths (queued for the body's next batch).
  void step();
  /// Puts a player at `at` (when given), looking at `look` (when given).
  void set_player(const std::string& name, std::optional<Eigen::Vector3i> at, std::optional<Eigen::Vector3i> look);

 private:
  struct PlayerState {
    Eigen::Vector3i at = Eigen::Vector3i::Zero();
    std::optional<Eigen::Vector3i> look;
  };
  struct MobState {
    std::int64_t eid = 0;
    Eigen::Vector3i at = Eigen::Vector3i::Zero();
    std::vector<Eigen::Vector3i> path;
    bool loop = false;
    std::size_t next = 0;
  };
  minetest::MinetestMover& body_;
  std::map<std::string, PlayerState> players_;
  std::vector<MobState> mobs_;
};

/// Adds a "voxel" backend that runs in the game, replacing the simulated one in `registry`.
void register_minetest_backend(scenario::BackendRegistry& registry, MinetestBackendOptions options = {});

/// A free TCP or UDP port on 127.0.0.1 (the kernel's pick; free when this returns).
int free_loopback_port(bool udp);

}  // namespace droidlet::agents
