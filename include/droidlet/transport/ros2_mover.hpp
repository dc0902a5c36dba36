#pragma once
/// @file A body on ROS 2 topics: drives a real (or simulated) robot by publishing `cmd_vel`
/// and closing its move commands from `odom`; reads the camera (Image + CameraInfo) and the
/// joint states. Registered as "ros2/mover". Everything it knows about the robot (topic names,
/// frames, speed limits) is in its JSON config.
///
/// Frames: ROS's odometry frame has X forward and Y left (Z up); libdroidlet's Pose2 has z
/// forward and x left (y up) with the same counter-clockwise yaw. So Pose2{x, z, yaw} is the
/// ROS pose (X = z, Y = x, yaw).

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

#include "droidlet/core/config.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/lowlevel/body_link.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/transport/messages.hpp"
#include "droidlet/transport/transport.hpp"

namespace droidlet::transport {

/// Where `droidlet robot-server` publishes its world's objects and people (std_msgs String,
/// JSON `{objects, humans}`, transient local): a simulator's oracle, as Habitat's semantic sensor.
inline constexpr const char* kGroundTruthTopic = "/droidlet/ground_truth";

/// A lowlevel::LowLevelMover over ROS 2 topics.
class Ros2Mover : public lowlevel::LowLevelMover,
                  public lowlevel::BaseFacet,
                  public lowlevel::CameraFacet,
                  public lowlevel::ArmFacet,
                  public lowlevel::BodyLink {
 public:
  /// Options (all keys optional).
  struct Config {
    ParticipantConfig participant;          ///< `participant`: domain, peers, ...
    std::string cmd_vel = "/cmd_vel";       ///< Twist out
    std::string odom = "/odom";             ///< Odometry in
    std::string rgb = "/camera/color/image_raw";       ///< Image in (rgb8 or bgr8); "" = no camera
    std::string depth = "/camera/depth/image_raw";     ///< Image in (32FC1 metres or 16UC1)
    std::string camera_info = "/camera/color/camera_info";  ///< CameraInfo in
    std::string joint_states = "/joint_states";        ///< JointState in; "" = no arm facet
    std::string pan_tilt_command = "/pan_tilt_command";///< JointState out (pan, tilt positions)
    std::string pan_joint = "pan";          ///< joint name of the camera pan
    std::string tilt_joint = "tilt";        ///< joint name of the camera tilt
    std::string base_frame = "base_link";   ///< frame of cmd_vel
    bool sensor_best_effort = true;         ///< images best effort (ROS drivers' sensor profile)
    double max_linear = 0.5;                ///< m/s
    double max_angular = 1.0;               ///< rad/s
    double max_linear_accel = 1.0;          ///< m/s²
    double max_angular_accel = 2.0;         ///< rad/s²
    double position_tolerance = 0.05;       ///< m: a move has arrived
    double yaw_tolerance = 0.05;            ///< rad: a turn has arrived
    double heading_gain = 2.0;              ///< angular speed per radian of heading error
    double distance_gain = 1.0;             ///< linear speed per metre to go
    double move_timeout = 60;               ///< s of agent time before a base command fails
    /// s without odometry during a move (wall time) after which the body counts as lost, for
    /// robots whose odometry writer has no liveliness lease (ROS 2's default is infinite).
    double odom_timeout = 1.0;
    /// s (wall time) between cmd_vel messages during a move (50 Hz, a base controller's
    /// rate): the agent's loop may run at kHz, and bases stop when cmd_vel goes quiet. Starting
    /// and stopping are sent at once.
    double cmd_vel_period = 0.02;
    /// Ground truth of a simulated robot (kGroundTruthTopic) put into each observation's
    /// `extra.objects` and entities, as the in-process simulated body does; "" = none (a real robot).
    std::string ground_truth;
    double depth_scale = 0.001;             ///< metres per unit of 16UC1 depth
    bool lockstep = false;                  ///< step a `robot-server --lockstep` body once per agent step
    double step_timeout = 5;                ///< s to wait for a lock-step answer
    /// Reads the keys above.
    void load(ConfigReader& r);
  };

  /// Joins the DDS domain and subscribes; does not wait for the robot.
  explicit Ros2Mover(Config config);
  ~Ros2Mover() override;  ///< publishes a zero Twist

  lowlevel::BaseFacet* base() override { return this; }
  lowlevel::CameraFacet* camera() override;
  lowlevel::ArmFacet* arm() override;

  // lowlevel::BaseFacet
  /// Drives to the pose: turn towards it, drive with the heading corrected, turn to the yaw
  /// (NaN keeps the heading of arrival).
  lowlevel::MoveHandle move_absolute(const Pose2& target) override;
  /// Drives `forward`/`left` metres in the base frame, then turns by `dyaw`.
  lowlevel::MoveHandle move_relative(double forward, double left, double dyaw) override;
  /// Turns in place.
  lowlevel::MoveHandle turn(double dyaw) override;
  /// The latest odometry pose (zero before the first message).
  Pose2 base_state() const override;

  // lowlevel::CameraFacet
  /// Pans towards a point (pan only; tilt from the height difference).
  lowlevel::MoveHandle look_at(const Eigen::Vector3d& target) override;
  /// Publishes a pan/tilt command; succeeds when the joint states report it (or at once
  /// without joint states).
  lowlevel::MoveHandle set_pan_tilt(double pan, double tilt) override;
  /// Pan from the joint states (else the last command).
  double pan() const override;
  /// Tilt from the joint states (else the last command).
  double tilt() const override;
  /// The newest RGB (+ depth when it has the same size) frame received, in libdroidlet's
  /// image types; nullopt before the first one or for an unsupported encoding.
  std::optional<RgbdFrame> get_rgb_depth() override;

  // lowlevel::ArmFacet (reads joint states; this body has no arm command topics)
  /// Fails: no arm command interface is configured.
  lowlevel::MoveHandle point_at(const Eigen::Vector3d& target) override;
  /// Fails: no arm command interface is configured.
  lowlevel::MoveHandle grasp(const Eigen::Vector3d& target) override;
  /// Fails: no arm command interface is configured.
  lowlevel::MoveHandle drop() override;
  /// Always "".
  std::string holding() const override { return {}; }
  /// The latest joint states.
  std::optional<msg::JointState> joint_state() const;

  /// True while the odometry publisher is alive (matched and not lost).
  bool body_alive() const noexcept;
  /// lowlevel::BodyLink: body_alive().
  bool link_up() const override { return body_alive(); }
  /// lowlevel::BodyLink: which topic went quiet.
  std::string link_down_reason() const override;
  /// How often the body was lost.
  std::uint64_t body_lost_count() const noexcept;
  /// The last velocity sent (zero after stop, pause, loss).
  msg::Twist last_command() const;
  /// Why the last ground-truth message could not be used ("" = fine).
  std::string ground_truth_error() const;
  /// Why the last image could not be used ("" = fine).
  std::string image_error() const;

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Registers "ros2/mover".
void register_components(ComponentRegistry& registry);

/// ROS pose (X forward, Y left) of a libdroidlet Pose2, and back.
Pose2 pose_from_ros(double x, double y, double yaw) noexcept;
/// Yaw of a ROS quaternion (rotation about Z).
double yaw_of(const msg::Quaternion& q) noexcept;
/// Quaternion of a yaw about Z.
msg::Quaternion quaternion_of_yaw(double yaw) noexcept;

}  // namespace droidlet::transport
