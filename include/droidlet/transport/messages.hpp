#pragma once
/// @file ROS 2 message types as plain C++ structs (no DDS headers). Field names and order follow
/// the .msg files of common_interfaces, so a struct maps one to one onto its ROS 2 wire type
/// (`kTypeName`), and a reader of ROS 2 documentation knows what each field means.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace droidlet::transport::msg {

/// builtin_interfaces/Time.
struct Time {
  std::int32_t sec = 0;       ///< seconds
  std::uint32_t nanosec = 0;  ///< nanoseconds within the second
  /// Seconds as a double (what the agent's clock uses).
  double seconds() const noexcept { return sec + nanosec * 1e-9; }
  /// A time from seconds (negative clamps to zero: ROS stamps are not negative in practice).
  static Time from_seconds(double s) noexcept;
  static constexpr const char* kTypeName = "builtin_interfaces::msg::dds_::Time_";  ///< DDS type
};

/// std_msgs/Header.
struct Header {
  Time stamp;            ///< acquisition time
  std::string frame_id;  ///< coordinate frame of the data
  static constexpr const char* kTypeName = "std_msgs::msg::dds_::Header_";  ///< DDS type
};

/// std_msgs/String: also the carrier of droidlet's own JSON traffic (chat, events).
struct String {
  std::string data;  ///< the text
  static constexpr const char* kTypeName = "std_msgs::msg::dds_::String_";  ///< DDS type
};

/// geometry_msgs/Vector3.
struct Vector3 {
  double x = 0, y = 0, z = 0;  ///< components
  static constexpr const char* kTypeName = "geometry_msgs::msg::dds_::Vector3_";  ///< DDS type
};

/// geometry_msgs/Point.
struct Point {
  double x = 0, y = 0, z = 0;  ///< coordinates
};

/// geometry_msgs/Quaternion (identity by default, as in ROS).
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;  ///< components
};

/// geometry_msgs/Pose.
struct Pose {
  Point position;          ///< metres
  Quaternion orientation;  ///< rotation
};

/// geometry_msgs/PoseWithCovariance.
struct PoseWithCovariance {
  Pose pose;                            ///< the estimate
  std::array<double, 36> covariance{};  ///< row-major 6x6 (x, y, z, rot x, rot y, rot z)
};

/// geometry_msgs/Twist: what `cmd_vel` carries.
struct Twist {
  Vector3 linear;   ///< m/s
  Vector3 angular;  ///< rad/s
  static constexpr const char* kTypeName = "geometry_msgs::msg::dds_::Twist_";  ///< DDS type
};

/// geometry_msgs/TwistWithCovariance.
struct TwistWithCovariance {
  Twist twist;                          ///< the estimate
  std::array<double, 36> covariance{};  ///< row-major 6x6
};

/// geometry_msgs/Transform.
struct Transform {
  Vector3 translation;  ///< metres
  Quaternion rotation;  ///< rotation
};

/// geometry_msgs/TransformStamped: parent frame in header.frame_id.
struct TransformStamped {
  Header header;               ///< stamp and parent frame
  std::string child_frame_id;  ///< the frame this transform places
  Transform transform;         ///< parent_from_child
  static constexpr const char* kTypeName = "geometry_msgs::msg::dds_::TransformStamped_";  ///< DDS type
};

/// nav_msgs/Odometry: the base's pose (header frame) and velocity (child frame).
struct Odometry {
  Header header;                ///< stamp and odometry frame ("odom")
  std::string child_frame_id;   ///< the base frame ("base_link")
  PoseWithCovariance pose;      ///< in header.frame_id
  TwistWithCovariance twist;    ///< in child_frame_id
  static constexpr const char* kTypeName = "nav_msgs::msg::dds_::Odometry_";  ///< DDS type
};

/// sensor_msgs/RegionOfInterest.
struct RegionOfInterest {
  std::uint32_t x_offset = 0, y_offset = 0;  ///< top-left corner
  std::uint32_t height = 0, width = 0;       ///< size (0 = full image)
  bool do_rectify = false;                   ///< whether to rectify the region
};

/// sensor_msgs/Image. `data` keeps its capacity when a Subscriber reuses the struct, so a
/// stream of frames costs no allocation per frame.
struct Image {
  Header header;                  ///< stamp and optical frame
  std::uint32_t height = 0;       ///< rows
  std::uint32_t width = 0;        ///< columns
  std::string encoding;           ///< "rgb8", "bgr8", "32FC1", "16UC1", ...
  std::uint8_t is_bigendian = 0;  ///< byte order of multi-byte pixels
  std::uint32_t step = 0;         ///< bytes per row
  std::vector<std::uint8_t> data; ///< step * height bytes
  static constexpr const char* kTypeName = "sensor_msgs::msg::dds_::Image_";  ///< DDS type
};

/// sensor_msgs/CameraInfo.
struct CameraInfo {
  Header header;                ///< stamp and optical frame
  std::uint32_t height = 0;     ///< calibrated rows
  std::uint32_t width = 0;      ///< calibrated columns
  std::string distortion_model; ///< "plumb_bob", ...
  std::vector<double> d;        ///< distortion parameters
  std::array<double, 9> k{};    ///< intrinsics, row-major 3x3 (fx 0 cx; 0 fy cy; 0 0 1)
  std::array<double, 9> r{};    ///< rectification, row-major 3x3
  std::array<double, 12> p{};   ///< projection, row-major 3x4
  std::uint32_t binning_x = 0;  ///< horizontal binning
  std::uint32_t binning_y = 0;  ///< vertical binning
  RegionOfInterest roi;         ///< captured window
  static constexpr const char* kTypeName = "sensor_msgs::msg::dds_::CameraInfo_";  ///< DDS type
};

/// sensor_msgs/JointState: arrays are parallel (or empty).
struct JointState {
  Header header;                  ///< stamp
  std::vector<std::string> name;  ///< joint names
  std::vector<double> position;   ///< rad or m
  std::vector<double> velocity;   ///< rad/s or m/s
  std::vector<double> effort;     ///< Nm or N
  static constexpr const char* kTypeName = "sensor_msgs::msg::dds_::JointState_";  ///< DDS type
};

/// tf2_msgs/TFMessage: what `/tf` carries.
struct TFMessage {
  std::vector<TransformStamped> transforms;  ///< transforms of this instant
  static constexpr const char* kTypeName = "tf2_msgs::msg::dds_::TFMessage_";  ///< DDS type
};

/// droidlet's lock-step clock: "advance the body by dt" (with an optional JSON command).
struct Step {
  std::uint64_t seq = 0;  ///< increasing per agent
  double dt = 0;          ///< seconds to advance
  std::string command;    ///< JSON command for the body ("" = none)
  static constexpr const char* kTypeName = "droidlet_msgs::msg::dds_::Step_";  ///< DDS type
};

/// The body's answer to a Step, sent after that step's sensor messages.
struct StepDone {
  std::uint64_t seq = 0;  ///< the Step answered
  double time = 0;        ///< the body's clock after the step
  std::string status;     ///< JSON: command results ("" = none)
  static constexpr const char* kTypeName = "droidlet_msgs::msg::dds_::StepDone_";  ///< DDS type
};

}  // namespace droidlet::transport::msg
