// FakeMover: records commands and applies their effect when they complete.
#include "droidlet/testing/fake_mover.hpp"

#include <algorithm>
#include <cmath>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"

namespace droidlet::testing {

using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::MoveHandle;

void FakeMover::Config::load(ConfigReader& r) {
  r.get("command_seconds", command_seconds).get("fail_commands", fail_commands);
  if (command_seconds < 0) throw ConfigError(json_path(r.path(), "command_seconds"), "must be >= 0");
}

FakeMover::FakeMover() : FakeMover(Config{}) {}
FakeMover::FakeMover(Config config) : config_(std::move(config)) {}
FakeMover::FakeMover(const ComponentArgs&, Config config) : FakeMover(std::move(config)) {}

std::vector<std::string> FakeMover::command_names() const {
  std::vector<std::string> out;
  for (const auto& c : commands_) out.push_back(c.name);
  return out;
}

std::size_t FakeMover::running() const {
  return static_cast<std::size_t>(std::count_if(pending_.begin(), pending_.end(), [](const auto& p) {
    return p.second.state.status == CommandStatus::kRunning;
  }));
}

MoveHandle FakeMover::issue(const std::string& name, nlohmann::json args) {
  commands_.push_back({name, args, now_});
  std::uint64_t id = next_id_++;
  Pending p{name, std::move(args), now_, {}};
  if (std::find(config_.fail_commands.begin(), config_.fail_commands.end(), name) !=
      config_.fail_commands.end()) {
    p.state = {CommandStatus::kFailed, name + " is configured to fail"};
  } else if (config_.command_seconds <= 0) {
    apply(p);
    p.state = {CommandStatus::kSucceeded, ""};
  }
  pending_.emplace(id, std::move(p));
  return MoveHandle{id};
}

void FakeMover::apply(const Pending& p) {
  const auto& a = p.args;
  auto vec3i = [](const nlohmann::json& j) { return Eigen::Vector3i(j[0], j[1], j[2]); };
  if (p.name == "move_absolute") {
    pose_ = {a["x"], a["z"], a["yaw"]};
  } else if (p.name == "move_relative") {
    double f = a["forward"], l = a["left"], dy = a["dyaw"];
    Eigen::Vector3d d = forward_of(pose_.yaw) * f + left_of(pose_.yaw) * l;
    pose_.x += d.x();
    pose_.z += d.z();
    pose_.yaw = wrap_angle(pose_.yaw + dy);
  } else if (p.name == "turn") {
    pose_.yaw = wrap_angle(pose_.yaw + a["dyaw"].get<double>());
  } else if (p.name == "set_pan_tilt") {
    pan_ = a["pan"];
    tilt_ = a["tilt"];
  } else if (p.name == "grasp") {
    holding_ = "object";
  } else if (p.name == "drop") {
    holding_.clear();
  } else if (p.name == "step_to") {
    cell_ = vec3i(a["cell"]);
  } else if (p.name == "place_block") {
    auto c = vec3i(a["cell"]);
    blocks_[{c.x(), c.y(), c.z()}] = a["block"];
  } else if (p.name == "remove_block") {
    auto c = vec3i(a["cell"]);
    blocks_.erase({c.x(), c.y(), c.z()});
  } else if (p.name == "set_look") {
    pose_.yaw = a["yaw"];
    pitch_ = a["pitch"];
  } else if (p.name == "hold") {
    holding_ = a["item"];
  }
}

MoveHandle FakeMover::move_absolute(const Pose2& t) {
  return issue("move_absolute", {{"x", t.x}, {"z", t.z}, {"yaw", t.yaw}});
}
MoveHandle FakeMover::move_relative(double forward, double left, double dyaw) {
  return issue("move_relative", {{"forward", forward}, {"left", left}, {"dyaw", dyaw}});
}
MoveHandle FakeMover::turn(double dyaw) { return issue("turn", {{"dyaw", dyaw}}); }
MoveHandle FakeMover::look_at(const Eigen::Vector3d& t) {
  return issue("look_at", {{"target", {t.x(), t.y(), t.z()}}});
}
MoveHandle FakeMover::set_pan_tilt(double pan, double tilt) {
  return issue("set_pan_tilt", {{"pan", pan}, {"tilt", tilt}});
}
MoveHandle FakeMover::point_at(const Eigen::Vector3d& t) {
  return issue("point_at", {{"target", {t.x(), t.y(), t.z()}}});
}
MoveHandle FakeMover::grasp(const Eigen::Vector3d& t) {
  return issue("grasp", {{"target", {t.x(), t.y(), t.z()}}});
}
MoveHandle FakeMover::drop() { return issue("drop", nlohmann::json::object()); }
MoveHandle FakeMover::step_to(const Eigen::Vector3i& c) {
  return issue("step_to", {{"cell", {c.x(), c.y(), c.z()}}});
}
MoveHandle FakeMover::place_block(const Eigen::Vector3i& c, const std::string& block) {
  return issue("place_block", {{"cell", {c.x(), c.y(), c.z()}}, {"block", block}});
}
MoveHandle FakeMover::remove_block(const Eigen::Vector3i& c) {
  return issue("remove_block", {{"cell", {c.x(), c.y(), c.z()}}});
}
MoveHandle FakeMover::set_look(double yaw, double pitch) {
  return issue("set_look", {{"yaw", yaw}, {"pitch", pitch}});
}
MoveHandle FakeMover::point_at(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return issue("point_at_box", {{"from", {a.x(), a.y(), a.z()}}, {"to", {b.x(), b.y(), b.z()}}});
}
MoveHandle FakeMover::hold(const std::string& item) { return issue("hold", {{"item", item}}); }

CommandState FakeMover::on_poll(MoveHandle h) const {
  auto it = pending_.find(h.id);
  if (it == pending_.end()) return {CommandStatus::kFailed, "unknown command handle"};
  return it->second.state;
}

void FakeMover::on_stop() {
  commands_.push_back({"stop", nlohmann::json::object(), now_});
  for (auto& [_, p] : pending_)
    if (p.state.status == CommandStatus::kRunning) p.state = {CommandStatus::kCancelled, "stopped"};
}

Observation FakeMover::on_observe(AgentContext& ctx) {
  now_ = ctx.now();
  for (auto& [_, p] : pending_) {
    if (p.state.status == CommandStatus::kRunning && now_ - p.start >= config_.command_seconds - 1e-9) {
      apply(p);
      p.state = {CommandStatus::kSucceeded, ""};
    }
  }
  Observation obs;
  obs.frame_id = ctx.step();
  obs.time = now_;
  SelfState s;
  s.position = {pose_.x, 0.0, pose_.z};
  s.yaw = pose_.yaw;
  s.pan = pan_;
  s.tilt = tilt_;
  s.pitch = pitch_;
  s.holding = holding_;
  obs.self = s;
  return obs;
}

}  // namespace droidlet::testing
