#pragma once
/// @file VoxelSimMover: the voxel agent's body in a simulated VoxelWorld, and VoxelSimulation,
/// which steps that world. Commands are queued and carried out at the next world step (at most
/// one move and one block change per step), so tasks poll handles exactly as with a real game
/// connection; the body never steps the world itself.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet {
class ComponentRegistry;
}
namespace droidlet::sim {

class VoxelWorld;
class VoxelSimMover;

/// Steps a simulated voxel world on its own clock: every body in it carries out its queued
/// commands (one move, one block change each), then the world moves on (mobs walk). Whoever
/// owns the world calls step() once per agent step (Agent::add_world_step); a game server or a
/// remote body has its own clock and needs none.
class VoxelSimulation {
 public:
  /// A simulation of `world` (shared with whoever reports it).
  explicit VoxelSimulation(std::shared_ptr<VoxelWorld> world);
  VoxelSimulation(const VoxelSimulation&) = delete;
  VoxelSimulation& operator=(const VoxelSimulation&) = delete;
  /// The world.
  const std::shared_ptr<VoxelWorld>& world() const noexcept { return world_; }
  /// One world step: the bodies' queued commands, then VoxelWorld::step().
  void step();
  /// Bodies living in the world.
  std::size_t bodies() const noexcept { return bodies_.size(); }

 private:
  friend class VoxelSimMover;
  std::shared_ptr<VoxelWorld> world_;
  std::vector<VoxelSimMover*> bodies_;  // attached by their constructors, detached by destructors
};

/// A lowlevel::LowLevelMover with the lowlevel::VoxelActuator facet over a shared VoxelWorld.
/// Commands wait for the simulation's next step; observe() only senses. The states of the last
/// kKeptStates finished commands stay pollable; older handles read as failed ("unknown command
/// handle"). Spawning is carried out at once (the game's summon command). pick_up / drop_item
/// move the world's item stacks into and out of the body's inventory, within kReach cells.
class VoxelSimMover : public lowlevel::LowLevelMover, public lowlevel::VoxelActuator {
 public:
  /// Options (registry config).
  struct Config {
    /// The world, as a scenario's `world` object (used only by the registry constructor).
    nlohmann::json world = nlohmann::json::object();
    /// Reads `world`.
    void load(ConfigReader& r);
  };

  /// Mob types spawn_mob() knows.
  static const std::vector<std::string>& known_mob_types();

  /// A body in the world of `simulation`, which carries out its commands.
  explicit VoxelSimMover(std::shared_ptr<VoxelSimulation> simulation);
  /// A body in `world` with a simulation of its own (see simulation()).
  explicit VoxelSimMover(std::shared_ptr<sim::VoxelWorld> world);
  /// Registry constructor: builds its own world from `config.world` and hands its simulation's
  /// step to the agent assembly (ComponentArgs::add_world_step).
  VoxelSimMover(const ComponentArgs& args, Config config);
  ~VoxelSimMover() override;

  /// Finished command states kept for polling.
  static constexpr std::size_t kKeptStates = 65536;
  /// The world this body lives in.
  const std::shared_ptr<sim::VoxelWorld>& world() const noexcept { return world_; }
  /// The simulation that steps the world and carries out this body's commands.
  const std::shared_ptr<VoxelSimulation>& simulation() const noexcept { return simulation_; }
  /// Commands not yet carried out.
  std::size_t queued() const noexcept { return moves_.size() + edits_.size() + looks_.size(); }

  lowlevel::VoxelActuator* voxel() override { return this; }

  // lowlevel::VoxelActuator
  lowlevel::MoveHandle step_to(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle place_block(const Eigen::Vector3i& cell, const std::string& block) override;
  lowlevel::MoveHandle remove_block(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle set_look(double yaw, double pitch) override;
  lowlevel::MoveHandle look_at(const Eigen::Vector3d& target) override;
  lowlevel::MoveHandle point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) override;
  lowlevel::MoveHandle hold(const std::string& item) override;
  /// Takes the stack at `cell` into the inventory; fails when none lies there or it is farther
  /// than kReach cells (Chebyshev) from the agent.
  lowlevel::MoveHandle pick_up(const Eigen::Vector3i& cell) override;
  /// Puts `count` (≤ 0: all) of `item` from the inventory on the ground at `cell` (the first
  /// free cell at or above it), within kReach cells; fails when not carried.
  lowlevel::MoveHandle drop_item(const std::string& item, int count, const Eigen::Vector3i& cell) override;
  /// The body's inventory.
  std::map<std::string, int> inventory() const override;
  /// How far (Chebyshev cells) the body reaches to pick up or drop items.
  static constexpr int kReach = 2;
  /// The shared world itself (no copy).
  std::shared_ptr<const VoxelView> voxel_view() const override;
  /// Spawns at once; fails outside the world or for an unknown type.
  lowlevel::MoveHandle spawn_mob(const std::string& type, const Eigen::Vector3i& cell) override;
  std::vector<std::string> mob_types() const override { return known_mob_types(); }
  Eigen::Vector3i cell() const override;
  double yaw() const override;
  double pitch() const override;

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;
  void on_say(const std::string& text) override;

 private:
  enum class Kind { kStep, kPlace, kRemove, kLook, kLookAt, kPoint, kHold, kPickUp, kDrop };
  struct Command {
    std::uint64_t id = 0;
    Kind kind = Kind::kStep;
    Eigen::Vector3i cell = Eigen::Vector3i::Zero();
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    std::string block;
    double yaw = 0, pitch = 0;
    int count = 0;
  };
  friend class VoxelSimulation;
  void carry_out();  // the simulation's part for this body: one move, one edit, every look
  lowlevel::MoveHandle issue(Command c, std::deque<Command>& queue);
  lowlevel::MoveHandle failed(const std::string& message);
  void finish(const Command& c, lowlevel::CommandStatus status, std::string message = "");
  void execute(const Command& c);

  std::shared_ptr<VoxelSimulation> simulation_;
  std::shared_ptr<sim::VoxelWorld> world_;
  std::uint64_t next_id_ = 1;
  std::deque<Command> moves_, edits_, looks_;
  std::unordered_map<std::uint64_t, lowlevel::CommandState> states_;
  std::deque<std::uint64_t> finished_;  // ids of done commands, oldest first, for pruning
  std::size_t change_cursor_ = 0;
  std::uint64_t frame_ = 0;
};


/// Registers "voxel/sim_mover" (called by register_components).
void register_voxel_sim_mover(ComponentRegistry& registry);

/// Registers the simulated bodies ("voxel/sim_mover", "robot/sim_mover"); src/sim/register.cpp.
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::sim
