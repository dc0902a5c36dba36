#pragma once
/// @file The simulated robot body (locobot / habitat-like): base, pan/tilt camera and arm facets
/// over a shared sim::RobotWorld, and RobotSimulation, which steps that world. Commands are
/// non-blocking; each simulation step advances every running command by one world step, so the
/// spec's per-step speed limits hold; observe() only senses.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/geometry/occupancy_grid.hpp"
#include "droidlet/lowlevel/explorer.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/sim/renderer.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::sim {

class RobotSimMover;

/// Steps a simulated robot world on its own clock: every body in it advances its running
/// commands by one step, then the world moves on (people walk). Whoever owns the world calls
/// step() once per agent step (Agent::add_world_step); a real robot needs none.
class RobotSimulation {
 public:
  /// A simulation of `world` (shared with whoever reports it).
  explicit RobotSimulation(std::shared_ptr<RobotWorld> world);
  RobotSimulation(const RobotSimulation&) = delete;
  RobotSimulation& operator=(const RobotSimulation&) = delete;
  /// The world.
  const std::shared_ptr<RobotWorld>& world() const noexcept { return world_; }
  /// One world step: RobotSimMover::advance() for every body, then RobotWorld::step().
  void step();

 private:
  friend class RobotSimMover;
  std::shared_ptr<RobotWorld> world_;
  std::vector<RobotSimMover*> bodies_;  // attached by their constructors, detached by destructors
};

/// A lowlevel::LowLevelMover that drives a RobotWorld.
class RobotSimMover : public lowlevel::LowLevelMover, public lowlevel::BaseFacet, public lowlevel::CameraFacet, public lowlevel::ArmFacet,
                      public lowlevel::Explorer {
 public:
  /// Options.
  struct Config {
    bool always_render = false;   ///< render a frame every step even in ground-truth mode
    double map_resolution = 0.05; ///< occupancy map cell size, metres
    int render_threads = 2;       ///< renderer threads
    int image_width = 640;        ///< camera image columns
    int image_height = 480;       ///< camera image rows
    int explore_max_steps = 2000; ///< explore() fails after this many steps
    int max_replans = 20;         ///< a planned move fails after this many blocked replans
    double goal_tolerance = 1.0;  ///< move_near()'s default: a blocked goal may end this close to it
    /// Reads the keys above.
    void load(ConfigReader& r);
  };

  /// A body in the world of `simulation`, which advances its commands.
  RobotSimMover(std::shared_ptr<RobotSimulation> simulation, Config config);
  /// A body for `world` with a simulation of its own (see simulation()).
  explicit RobotSimMover(std::shared_ptr<sim::RobotWorld> world);
  /// A body for `world` with options and a simulation of its own.
  RobotSimMover(std::shared_ptr<sim::RobotWorld> world, Config config);
  ~RobotSimMover() override;

  lowlevel::BaseFacet* base() override { return this; }
  lowlevel::CameraFacet* camera() override { return this; }
  lowlevel::ArmFacet* arm() override { return this; }

  // lowlevel::BaseFacet
  /// Plans on the occupancy map (ground truth: the known world) and drives there; fails at once
  /// with a message when the target is unreachable. A target the base cannot stand on (inside
  /// or too close to an obstacle) is driven towards as far as the nearest free cell within the
  /// base radius and a cell of it, and then the move fails saying what is in the way; farther
  /// from free space it fails at once. A NaN yaw keeps the arrival heading.
  lowlevel::MoveHandle move_absolute(const Pose2& target) override;
  /// As move_absolute(target), at `options.speed` of the top speed, failing "timed out" once
  /// `options.timeout` seconds of agent time passed.
  lowlevel::MoveHandle move_absolute(const Pose2& target, const lowlevel::CommandOptions& options) override;
  /// Drives to a free spot as close as possible to `target` within `within` metres (negative:
  /// the config's goal_tolerance) and succeeds there: "go to the table" gives the table's
  /// position, and the robot stops next to it.
  lowlevel::MoveHandle move_near(const Pose2& target, double within = -1) override;
  /// Straight-line relative move (no planning); fails when blocked.
  lowlevel::MoveHandle move_relative(double forward, double left, double dyaw) override;
  /// Turns in place.
  lowlevel::MoveHandle turn(double dyaw) override;
  /// Current base pose.
  Pose2 base_state() const override;
  /// Frontier exploration: spin to look around, drive to the nearest frontier, repeat until no
  /// reachable unknown space is left.
  lowlevel::MoveHandle explore() override;

  // lowlevel::CameraFacet
  /// Pans and tilts towards a point, turning the base when the pan range is not enough.
  lowlevel::MoveHandle look_at(const Eigen::Vector3d& target) override;
  /// Sets pan and tilt.
  lowlevel::MoveHandle set_pan_tilt(double pan, double tilt) override;
  /// Current pan.
  double pan() const override;
  /// Current tilt.
  double tilt() const override;
  /// Renders the camera now.
  std::optional<RgbdFrame> get_rgb_depth() override;

  // lowlevel::ArmFacet
  /// Points the arm at a point.
  lowlevel::MoveHandle point_at(const Eigen::Vector3d& target) override;
  /// Grasps the object at a point; fails when too far or not graspable.
  lowlevel::MoveHandle grasp(const Eigen::Vector3d& target) override;
  /// Puts the held object down in front of the base.
  lowlevel::MoveHandle drop() override;
  /// Name of the held object, "" for nothing.
  std::string holding() const override;

  /// This body's part of a simulation step: advances every running command by one world step
  /// (RobotSimulation::step() calls it before stepping the world).
  void advance();
  /// The simulation that steps the world.
  const std::shared_ptr<RobotSimulation>& simulation() const noexcept { return simulation_; }
  /// The shared world.
  sim::RobotWorld& world() noexcept { return *world_; }
  /// The occupancy map built from the depth images seen so far.
  const geometry::OccupancyGrid& map() const noexcept { return map_; }
  /// The grid planned on (the known world in ground-truth mode, else map()).
  const geometry::OccupancyGrid& planning_map() const noexcept;
  /// Steps advanced.
  std::uint64_t steps() const noexcept { return steps_; }

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;

 private:
  struct Command;
  lowlevel::MoveHandle issue(std::unique_ptr<Command> command, int slot);
  lowlevel::MoveHandle issue_failed(const std::string& message);
  bool drive_towards(Command& c, const Eigen::Vector2d& target, double tolerance);
  void step_base_command(Command& c);
  void step_camera_command(Command& c);
  void step_arm_command(Command& c);
  void finish(Command& c, lowlevel::CommandStatus status, std::string message = "");
  void integrate_frame(const RgbdFrame& frame);
  bool replan(Command& c);

  std::shared_ptr<RobotSimulation> simulation_;
  std::shared_ptr<sim::RobotWorld> world_;
  Config config_;
  sim::Renderer renderer_;
  geometry::OccupancyGrid map_;
  std::optional<geometry::OccupancyGrid> known_;
  std::map<std::uint64_t, lowlevel::CommandState> states_;
  std::unique_ptr<Command> slots_[3];  // base, camera, arm
  std::uint64_t next_id_ = 1;
  std::uint64_t steps_ = 0;
  std::uint64_t frame_id_ = 0;
  double now_ = 0;  // agent time at the last observe (for command timeouts)
};

/// Registers "robot/sim_mover" (config: `world` = a robot world object, plus Config's keys); the
/// body owns that world and hands its simulation's step to the agent assembly.
void register_robot_sim_mover(ComponentRegistry& registry);

}  // namespace droidlet::sim
