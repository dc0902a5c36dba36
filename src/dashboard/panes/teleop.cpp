// Teleop pane: buttons and keys send one `teleop` command, issued straight to the body (the voxel
// actuator or the robot's base and camera), bypassing the parser.
#include <cmath>

#include "dashboard/pane.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* kCommands = "forward, back, left, right, turn_left, turn_right, up, down, look_up, look_down, stop";

json voxel_teleop(lowlevel::VoxelActuator& v, const std::string& cmd) {
  // Canonical frame: yaw 0 faces +z, counter-clockwise from above; +x is to the left at yaw 0.
  const double yaw = v.yaw();
  const int fx = static_cast<int>(std::lround(std::sin(yaw))), fz = static_cast<int>(std::lround(std::cos(yaw)));
  Eigen::Vector3i at = v.cell();
  if (cmd == "forward") at += Eigen::Vector3i(fx, 0, fz);
  else if (cmd == "back") at -= Eigen::Vector3i(fx, 0, fz);
  else if (cmd == "left") at += Eigen::Vector3i(fz, 0, -fx);
  else if (cmd == "right") at -= Eigen::Vector3i(fz, 0, -fx);
  else if (cmd == "up") at += Eigen::Vector3i(0, 1, 0);
  else if (cmd == "down") at -= Eigen::Vector3i(0, 1, 0);
  else if (cmd == "turn_left") return {{"handle", v.set_look(yaw + kPi / 2, v.pitch()).id}};
  else if (cmd == "turn_right") return {{"handle", v.set_look(yaw - kPi / 2, v.pitch()).id}};
  else if (cmd == "look_up") return {{"handle", v.set_look(yaw, v.pitch() + 0.3).id}};
  else if (cmd == "look_down") return {{"handle", v.set_look(yaw, v.pitch() - 0.3).id}};
  else throw ParseError("unknown teleop command '" + cmd + "' (known: " + kCommands + ")");
  return {{"handle", v.step_to(at).id}, {"to", {at.x(), at.y(), at.z()}}};
}

json robot_teleop(lowlevel::LowLevelMover& m, const std::string& cmd) {
  auto* base = m.base();
  auto* cam = m.camera();
  auto need_base = [&] {
    if (!base) throw ParseError("this body has no base");
    return base;
  };
  if (cmd == "forward") return {{"handle", need_base()->move_relative(0.25, 0, 0).id}};
  if (cmd == "back") return {{"handle", need_base()->move_relative(-0.25, 0, 0).id}};
  if (cmd == "left") return {{"handle", need_base()->move_relative(0, 0.25, 0).id}};
  if (cmd == "right") return {{"handle", need_base()->move_relative(0, -0.25, 0).id}};
  if (cmd == "turn_left") return {{"handle", need_base()->turn(kPi / 8).id}};
  if (cmd == "turn_right") return {{"handle", need_base()->turn(-kPi / 8).id}};
  if (cmd == "look_up" || cmd == "look_down" || cmd == "up" || cmd == "down") {
    if (!cam) throw ParseError("this body has no camera");
    double d = (cmd == "look_up" || cmd == "up") ? 0.15 : -0.15;
    return {{"handle", cam->set_pan_tilt(cam->pan(), cam->tilt() + d).id}};
  }
  throw ParseError("unknown teleop command '" + cmd + "' (known: " + kCommands + ")");
}

}  // namespace

void install_teleop_pane(PaneContext& ctx) {
  Agent* agent = &ctx.agent;
  ctx.server.add_message_handler("teleop", [agent](const json& m) -> json {
    if (!m.contains("command") || !m["command"].is_string()) throw ParseError("needs a string 'command'");
    const std::string cmd = m["command"].get<std::string>();
    auto* mover = agent->mover();
    if (!mover) throw ParseError("this agent has no body");
    if (cmd == "stop") {
      mover->stop();
      return {{"ok", true}, {"command", cmd}};
    }
    json r = mover->voxel() ? voxel_teleop(*mover->voxel(), cmd) : robot_teleop(*mover, cmd);
    r["ok"] = true;
    r["command"] = cmd;
    return r;
  });
}

}  // namespace droidlet::dashboard
