#pragma once
/// @file VoxelSimMover: the voxel agent's body in a simulated VoxelWorld. Commands are queued
/// and carried out at the next world step (at most one move and one block change per step), so
/// tasks poll handles exactly as with a real game connection.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <deque>
#include <unordered_map>
#include <memory>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet {
class ComponentRegistry;
}
namespace droidlet::sim {

class VoxelWorld;

/// A lowlevel::LowLevelMover with the lowlevel::VoxelActuator facet over a shared VoxelWorld. The world advances
/// one step per observe() (configurable), which carries out the queued commands first. The
/// states of the last kKeptStates finished commands stay pollable; older handles read as
/// failed ("unknown command handle").
class VoxelSimMover : public lowlevel::LowLevelMover, public lowlevel::VoxelActuator {
 public:
  /// Options (registry config).
  struct Config {
    /// The world, as a scenario's `world` object (used only by the registry constructor).
    nlohmann::json world = nlohmann::json::object();
    /// Advance the world one step in every observe(); off when the caller steps it.
    bool step_world = true;
    /// Reads `world`, `step_world`.
    void load(ConfigReader& r);
  };

  /// A body in `world` (shared with whoever runs and reports it).
  explicit VoxelSimMover(std::shared_ptr<sim::VoxelWorld> world);
  /// A body in `world` with options.
  VoxelSimMover(std::shared_ptr<sim::VoxelWorld> world, Config config);
  /// Registry constructor: builds its own world from `config.world`.
  VoxelSimMover(const ComponentArgs& args, Config config);
  ~VoxelSimMover() override;

  /// Finished command states kept for polling.
  static constexpr std::size_t kKeptStates = 65536;
  /// The world this body lives in.
  const std::shared_ptr<sim::VoxelWorld>& world() const noexcept { return world_; }
  /// Carries out queued commands (one move, one block change), then steps the world. observe()
  /// calls this when `step_world` is on.
  void advance();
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
  Eigen::Vector3i cell() const override;
  double yaw() const override;
  double pitch() const override;

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;
  void on_say(const std::string& text) override;

 private:
  enum class Kind { kStep, kPlace, kRemove, kLook, kLookAt, kPoint, kHold };
  struct Command {
    std::uint64_t id = 0;
    Kind kind = Kind::kStep;
    Eigen::Vector3i cell = Eigen::Vector3i::Zero();
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    std::string block;
    double yaw = 0, pitch = 0;
  };
  lowlevel::MoveHandle issue(Command c, std::deque<Command>& queue);
  lowlevel::MoveHandle failed(const std::string& message);
  void finish(const Command& c, lowlevel::CommandStatus status, std::string message = "");
  void execute(const Command& c);

  std::shared_ptr<sim::VoxelWorld> world_;
  Config config_;
  std::uint64_t next_id_ = 1;
  std::deque<Command> moves_, edits_, looks_;
  std::unordered_map<std::uint64_t, lowlevel::CommandState> states_;
  std::deque<std::uint64_t> finished_;  // ids of done commands, oldest first, for pruning
  std::size_t change_cursor_ = 0;
  std::uint64_t frame_ = 0;
};

/// A voxel body over `world`, for code that owns the world (the scenario runner).
std::unique_ptr<VoxelSimMover> make_voxel_sim_mover(std::shared_ptr<sim::VoxelWorld> world,
                                                    bool step_world = true);

/// Registers "voxel/sim_mover" (called by register_components).
void register_voxel_sim_mover(ComponentRegistry& registry);

/// Registers the simulated bodies ("voxel/sim_mover", "robot/sim_mover"); src/sim/register.cpp.
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::sim
