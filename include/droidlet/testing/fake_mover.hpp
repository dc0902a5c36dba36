#pragma once
/// @file A body for tests: implements every facet, records every command, and completes a
/// command after a configurable number of steps of clock time.

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet::testing {

/// One command the fake body received.
struct RecordedCommand {
  std::string name;      ///< "move_absolute", "place_block", "stop", ...
  nlohmann::json args;   ///< its arguments
  double time = 0;       ///< agent time when issued
};

/// A body with base, camera, arm and voxel facets. Each command takes `command_seconds` of
/// agent time (0 = done at the next observe) and then takes effect; stop() cancels the running
/// ones. Pose changes are applied when a command completes. Its voxel facet sees only the
/// blocks its own commands placed (voxel_view()), spawns any of `mob_types`, and picks up the
/// item stacks a test lays down with set_item_stack().
class FakeMover : public lowlevel::LowLevelMover,
                  public lowlevel::BaseFacet,
                  public lowlevel::CameraFacet,
                  public lowlevel::ArmFacet,
                  public lowlevel::VoxelActuator {
 public:
  /// Options.
  struct Config {
    double command_seconds = 0.0;  ///< how long every command takes
    std::vector<std::string> fail_commands;  ///< command names that always fail
    std::vector<std::string> mob_types = {"cow", "pig", "sheep"};  ///< what spawn_mob accepts
    /// Reads `command_seconds`, `fail_commands`, `mob_types`.
    void load(ConfigReader& r);
  };

  /// A fake body.
  FakeMover();
  /// A fake body with options.
  explicit FakeMover(Config config);
  /// Registry constructor.
  FakeMover(const ComponentArgs& args, Config config);

  /// Every command received, in order.
  const std::vector<RecordedCommand>& commands() const noexcept { return commands_; }
  /// Names of the commands received, in order.
  std::vector<std::string> command_names() const;
  /// Lines said through say().
  const std::vector<std::string>& said() const noexcept { return said_; }
  /// Commands still running.
  std::size_t running() const;
  /// Sets the body pose directly.
  void set_pose(const Pose2& pose) noexcept { pose_ = pose; }
  /// Places the voxel body directly.
  void set_cell(const Eigen::Vector3i& cell) noexcept { cell_ = cell; }
  /// Blocks placed (cell → block) by completed place_block commands, minus removed ones.
  const std::map<std::tuple<int, int, int>, std::string>& blocks() const noexcept;
  /// Lays an item stack on the ground at `cell` for pick_up().
  void set_item_stack(const Eigen::Vector3i& cell, const std::string& item, int count);
  /// Mobs spawned by completed spawn_mob commands: (type, cell).
  const std::vector<std::pair<std::string, Eigen::Vector3i>>& spawned() const noexcept { return spawned_; }
  /// Extent of the fake voxel view (inclusive corners); it has no ground.
  static constexpr int kViewRadius = 64;

  lowlevel::BaseFacet* base() override { return this; }
  lowlevel::CameraFacet* camera() override { return this; }
  lowlevel::ArmFacet* arm() override { return this; }
  lowlevel::VoxelActuator* voxel() override { return this; }

  // BaseFacet
  using lowlevel::BaseFacet::move_absolute;
  lowlevel::MoveHandle move_absolute(const Pose2& target) override;
  lowlevel::MoveHandle move_relative(double forward, double left, double dyaw) override;
  lowlevel::MoveHandle turn(double dyaw) override;
  Pose2 base_state() const override { return pose_; }
  // CameraFacet
  lowlevel::MoveHandle look_at(const Eigen::Vector3d& target) override;
  lowlevel::MoveHandle set_pan_tilt(double pan, double tilt) override;
  double pan() const override { return pan_; }
  double tilt() const override { return tilt_; }
  std::optional<RgbdFrame> get_rgb_depth() override { return std::nullopt; }
  // ArmFacet
  lowlevel::MoveHandle point_at(const Eigen::Vector3d& target) override;
  lowlevel::MoveHandle grasp(const Eigen::Vector3d& target) override;
  lowlevel::MoveHandle drop() override;
  std::string holding() const override { return holding_; }
  // VoxelActuator
  lowlevel::MoveHandle step_to(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle place_block(const Eigen::Vector3i& cell, const std::string& block) override;
  lowlevel::MoveHandle remove_block(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle set_look(double yaw, double pitch) override;
  lowlevel::MoveHandle point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) override;
  lowlevel::MoveHandle hold(const std::string& item) override;
  std::shared_ptr<const VoxelView> voxel_view() const override;
  lowlevel::MoveHandle spawn_mob(const std::string& type, const Eigen::Vector3i& cell) override;
  std::vector<std::string> mob_types() const override { return config_.mob_types; }
  lowlevel::MoveHandle pick_up(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle drop_item(const std::string& item, int count, const Eigen::Vector3i& cell) override;
  std::map<std::string, int> inventory() const override { return inventory_; }
  Eigen::Vector3i cell() const override { return cell_; }
  double yaw() const override { return pose_.yaw; }
  double pitch() const override { return pitch_; }

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;
  void on_say(const std::string& text) override { said_.push_back(text); }

 private:
  struct Pending {
    std::string name;
    nlohmann::json args;
    double start = 0;
    lowlevel::CommandState state;
  };
  class View;
  lowlevel::MoveHandle issue(const std::string& name, nlohmann::json args);
  std::string apply(const Pending& p);  // "" or why the command failed

  Config config_;
  double now_ = 0;
  std::uint64_t next_id_ = 1;
  std::map<std::uint64_t, Pending> pending_;
  std::vector<RecordedCommand> commands_;
  std::vector<std::string> said_;
  Pose2 pose_;
  Eigen::Vector3i cell_ = Eigen::Vector3i::Zero();
  double pan_ = 0, tilt_ = 0, pitch_ = 0;
  std::string holding_;
  std::shared_ptr<View> view_;
  std::map<std::tuple<int, int, int>, std::pair<std::string, int>> items_;
  std::map<std::string, int> inventory_;
  std::vector<std::pair<std::string, Eigen::Vector3i>> spawned_;
};

}  // namespace droidlet::testing
