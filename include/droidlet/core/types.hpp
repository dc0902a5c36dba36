#pragma once
/// @file Small value types shared by every module, in the one canonical frame: y up, yaw in
/// radians counter-clockwise seen from above, yaw 0 facing +z. Backends convert at their boundary.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace droidlet {

/// The direction a yaw faces: (sin yaw, 0, cos yaw).
inline Eigen::Vector3d forward_of(double yaw) { return {std::sin(yaw), 0.0, std::cos(yaw)}; }
/// The left of a yaw: (cos yaw, 0, -sin yaw).
inline Eigen::Vector3d left_of(double yaw) { return {std::cos(yaw), 0.0, -std::sin(yaw)}; }
/// The yaw that faces the horizontal direction (dx, dz).
inline double yaw_towards(double dx, double dz) { return std::atan2(dx, dz); }
/// An angle wrapped into [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

/// A planar pose on the floor: position (x, z) and yaw.
struct Pose2 {
  double x = 0;    ///< metres (or cells) along +x
  double z = 0;    ///< metres (or cells) along +z
  double yaw = 0;  ///< radians, counter-clockwise from above, 0 faces +z
};

/// One line of conversation, in or out.
struct Chat {
  std::string speaker;  ///< player/human name; the agent's own chats use "agent"
  std::string text;     ///< what was said
  double time = 0;      ///< agent time when it was said
  std::uint64_t step = 0;  ///< agent step when it was said
  /// A logical form given with the chat (scenario `logical_form`): the parser is bypassed.
  std::optional<nlohmann::json> logical_form;
};

/// The speaker name the agent uses for its own chats.
inline constexpr const char* kAgentSpeaker = "agent";

}  // namespace droidlet
