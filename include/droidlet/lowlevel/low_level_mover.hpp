#pragma once
/// @file LowLevelMover: the agent's body. Non-blocking: commands return a MoveHandle that tasks
/// poll, so "stop" takes effect within one step. Capabilities come as optional facets (base,
/// camera, arm, voxel actuator); a body returns nullptr for those it lacks.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet {
class AgentContext;
}

namespace droidlet::lowlevel {

/// State of a command.
enum class CommandStatus {
  kRunning,    ///< in progress
  kSucceeded,  ///< done
  kFailed,     ///< could not be done (message says why)
  kCancelled,  ///< stopped before it was done
};

/// Lower-case name of a status.
const char* to_string(CommandStatus status) noexcept;

/// Handle of an issued command; poll it with LowLevelMover::poll().
struct MoveHandle {
  std::uint64_t id = 0;  ///< 0 = invalid
  /// True for a handle a command returned.
  bool valid() const noexcept { return id != 0; }
};

/// What poll() reports.
struct CommandState {
  CommandStatus status = CommandStatus::kRunning;  ///< where the command is
  std::string message;  ///< why it failed, or ""
  /// True once succeeded, failed or cancelled.
  bool done() const noexcept { return status != CommandStatus::kRunning; }
};

/// How to carry out one command. The defaults are what a command without options does, so a
/// body that ignores options behaves as before.
struct CommandOptions {
  /// Seconds of agent time after which a still-running command fails ("timed out"); 0 = none.
  double timeout = 0;
  /// Fraction of the body's top speed, in (0, 1].
  double speed = 1.0;
};

/// Mobile base (robots).
class BaseFacet {
 public:
  virtual ~BaseFacet() = default;
  /// Drives to a world pose (position and final yaw).
  virtual MoveHandle move_absolute(const Pose2& target) = 0;
  /// Drives to a world pose with options (slower, or giving up after a time); default: the
  /// plain move, options ignored (bodies that can honour them override).
  virtual MoveHandle move_absolute(const Pose2& target, const CommandOptions& options) {
    (void)options;
    return move_absolute(target);
  }
  /// Drives to a free spot next to `target` (an object, a person): ending within `within` metres
  /// of it (negative: the body's own tolerance) is arrival. Bodies without such a notion drive
  /// to the target itself.
  virtual MoveHandle move_near(const Pose2& target, double within = -1) {
    (void)within;
    return move_absolute(target);
  }
  /// Drives `forward` and `left` metres in the current base frame, then turns by `dyaw`.
  virtual MoveHandle move_relative(double forward, double left, double dyaw) = 0;
  /// Turns in place by `dyaw` radians (positive = left).
  virtual MoveHandle turn(double dyaw) = 0;
  /// Current base pose.
  virtual Pose2 base_state() const = 0;
};

/// Pan/tilt camera with RGB-D (robots).
class CameraFacet {
 public:
  virtual ~CameraFacet() = default;
  /// Points the camera at a world point (turning the base if pan is not enough).
  virtual MoveHandle look_at(const Eigen::Vector3d& target) = 0;
  /// Sets pan and tilt in radians.
  virtual MoveHandle set_pan_tilt(double pan, double tilt) = 0;
  /// Current pan.
  virtual double pan() const = 0;
  /// Current tilt.
  virtual double tilt() const = 0;
  /// The latest RGB-D frame, if the camera has one.
  virtual std::optional<RgbdFrame> get_rgb_depth() = 0;
};

/// Arm and gripper (robots).
class ArmFacet {
 public:
  virtual ~ArmFacet() = default;
  /// Points the arm at a world point.
  virtual MoveHandle point_at(const Eigen::Vector3d& target) = 0;
  /// Grasps the object at `target` (world point); fails when out of reach or not graspable.
  virtual MoveHandle grasp(const Eigen::Vector3d& target) = 0;
  /// Opens the gripper.
  virtual MoveHandle drop() = 0;
  /// Name of what the gripper holds, "" for nothing.
  virtual std::string holding() const = 0;
};

/// A voxel-world body: moves cell by cell, places and removes blocks.
class VoxelActuator {
 public:
  virtual ~VoxelActuator() = default;
  /// Moves to a neighbouring cell (one of 26), stepping up or down one block.
  virtual MoveHandle step_to(const Eigen::Vector3i& cell) = 0;
  /// Places `block` ("red wool") at `cell`.
  virtual MoveHandle place_block(const Eigen::Vector3i& cell, const std::string& block) = 0;
  /// Removes the block at `cell` (leaves air).
  virtual MoveHandle remove_block(const Eigen::Vector3i& cell) = 0;
  /// Sets body yaw and head pitch.
  virtual MoveHandle set_look(double yaw, double pitch) = 0;
  /// Turns body and head towards a point.
  virtual MoveHandle look_at(const Eigen::Vector3d& target) = 0;
  /// Points at a box of cells (inclusive corners).
  virtual MoveHandle point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) = 0;
  /// Holds an item in hand ("" = empty hand).
  virtual MoveHandle hold(const std::string& item) = 0;

  // The world as this body sees it. Tasks and planners read blocks only through here, so the
  // same agent runs on the simulator, a game server or a remote body.

  /// The blocks the body knows (the simulator shares its world; a game body keeps a cache that
  /// its observations fill). nullptr for a body that cannot see blocks.
  virtual std::shared_ptr<const VoxelView> voxel_view() const { return nullptr; }
  /// Non-air blocks in the box between two corners (inclusive), as `voxel_view()` sees them.
  virtual std::vector<std::pair<Eigen::Vector3i, std::string>> read_box(const Eigen::Vector3i& lo,
                                                                        const Eigen::Vector3i& hi) const;
  /// Spawns a mob of `type` at `cell`; an invalid handle when this body cannot spawn.
  virtual MoveHandle spawn_mob(const std::string& type, const Eigen::Vector3i& cell) {
    (void)type;
    (void)cell;
    return {};
  }
  /// Mob types `spawn_mob` knows ("cow", "pig", ...); empty when it cannot spawn.
  virtual std::vector<std::string> mob_types() const { return {}; }
  /// Picks up the item stack lying at `cell` into the inventory; invalid when unsupported.
  virtual MoveHandle pick_up(const Eigen::Vector3i& cell) {
    (void)cell;
    return {};
  }
  /// Drops `count` of `item` from the inventory at `cell`; invalid when unsupported.
  virtual MoveHandle drop_item(const std::string& item, int count, const Eigen::Vector3i& cell) {
    (void)item;
    (void)count;
    (void)cell;
    return {};
  }
  /// What the body carries: item name → count.
  virtual std::map<std::string, int> inventory() const { return {}; }
  /// The cell the agent stands in.
  virtual Eigen::Vector3i cell() const = 0;
  /// Body yaw.
  virtual double yaw() const = 0;
  /// Head pitch.
  virtual double pitch() const = 0;
};

/// What a body can do.
struct MoverCapabilities {
  bool base = false;    ///< has base()
  bool camera = false;  ///< has camera()
  bool arm = false;     ///< has arm()
  bool voxel = false;   ///< has voxel()
};

/// The body. Called on the agent thread only.
class LowLevelMover {
 public:
  virtual ~LowLevelMover() = default;
  LowLevelMover() = default;
  LowLevelMover(const LowLevelMover&) = delete;
  LowLevelMover& operator=(const LowLevelMover&) = delete;

  /// The state of a command.
  CommandState poll(MoveHandle handle) const { return on_poll(handle); }
  /// Stops every running command (they end cancelled).
  void stop() { on_stop(); }
  /// Senses the world: fills an observation for this step's perception.
  Observation observe(AgentContext& ctx) { return on_observe(ctx); }
  /// Says a line of chat in the world.
  void say(const std::string& text) { on_say(text); }
  /// The agent made this its body (Agent::set_mover, from_json): connect, power on, subscribe.
  void activate(AgentContext& ctx) { on_activate(ctx); }
  /// The agent let go of this body (another replaced it): stop, release what activate took.
  void deactivate(AgentContext& ctx) { on_deactivate(ctx); }
  /// The agent holding this body is being destroyed: the last call, for closing connections.
  void shutdown() { on_shutdown(); }
  /// What the body can do.
  MoverCapabilities capabilities() const {
    return {base() != nullptr, camera() != nullptr, arm() != nullptr, voxel() != nullptr};
  }

  /// The base facet, or nullptr.
  virtual BaseFacet* base() { return nullptr; }
  /// The base facet, or nullptr.
  const BaseFacet* base() const { return const_cast<LowLevelMover*>(this)->base(); }
  /// The camera facet, or nullptr.
  virtual CameraFacet* camera() { return nullptr; }
  /// The camera facet, or nullptr.
  const CameraFacet* camera() const { return const_cast<LowLevelMover*>(this)->camera(); }
  /// The arm facet, or nullptr.
  virtual ArmFacet* arm() { return nullptr; }
  /// The arm facet, or nullptr.
  const ArmFacet* arm() const { return const_cast<LowLevelMover*>(this)->arm(); }
  /// The voxel actuator facet, or nullptr.
  virtual VoxelActuator* voxel() { return nullptr; }
  /// The voxel actuator facet, or nullptr.
  const VoxelActuator* voxel() const { return const_cast<LowLevelMover*>(this)->voxel(); }

 protected:
  /// Reports a command's state.
  virtual CommandState on_poll(MoveHandle handle) const = 0;
  /// Cancels running commands.
  virtual void on_stop() = 0;
  /// Fills an observation; default: just the time.
  virtual Observation on_observe(AgentContext& ctx);
  /// Sends a chat line; default: nothing (the agent keeps its own record).
  virtual void on_say(const std::string& text) {}
  /// Becomes the agent's body; default: nothing.
  virtual void on_activate(AgentContext& ctx) { (void)ctx; }
  /// Stops being the agent's body; default: nothing (running commands are left as they are).
  virtual void on_deactivate(AgentContext& ctx) { (void)ctx; }
  /// The agent is going away; default: nothing. Must not throw.
  virtual void on_shutdown() {}
};

}  // namespace droidlet::lowlevel
