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

// The blocks the fake body placed, as a voxel view; shared so a view outlives a step.
class FakeMover::View : public VoxelView {
 public:
  std::map<std::tuple<int, int, int>, std::string> blocks;
  std::string block_at(const Eigen::Vector3i& c) const override {
    auto it = blocks.find({c.x(), c.y(), c.z()});
    return it == blocks.end() ? "air" : it->second;
  }
  Eigen::Vector3i bounds_min() const override { return Eigen::Vector3i::Constant(-kViewRadius); }
  Eigen::Vector3i bounds_max() const override { return Eigen::Vector3i::Constant(kViewRadius - 1); }
  int ground_top() const override { return -kViewRadius - 1; }
};

void FakeMover::Config::load(ConfigReader& r) {
  r.get("command_seconds", command_seconds).get("fail_commands", fail_commands).get("mob_types", mob_types);
  if (command_seconds < 0) throw ConfigError(json_path(r.path(), "command_seconds"), "must be >= 0");
}

FakeMover::FakeMover() : FakeMover(Config{}) {}
FakeMover::FakeMover(Config config) : config_(std::move(config)), view_(std::make_shared<View>()) {}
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
    std::string why = apply(p);
    p.state = {why.empty() ? CommandStatus::kSucceeded : CommandStatus::kFailed, why};
  }
  pending_.emplace(id, std::move(p));
  return MoveHandle{id};
}

const std::map<std::tuple<int, int, int>, std::string>& FakeMover::blocks() const noexcept { return view_->blocks; }

void FakeMover::set_item_stack(const Eigen::Vector3i& c, const std::string& item, int count) {
  if (count <= 0) items_.erase({c.x(), c.y(), c.z()});
  else items_[{c.x(), c.y(), c.z()}] = {item, count};
}

std::shared_ptr<const VoxelView> FakeMover::voxel_view() const { return view_; }

std::string FakeMover::apply(const Pending& p) {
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
    view_->blocks[{c.x(), c.y(), c.z()}] = a["block"];
  } else if (p.name == "remove_block") {
    auto c = vec3i(a["cell"]);
    view_->blocks.erase({c.x(), c.y(), c.z()});
  } else if (p.name == "set_look") {
    pose_.yaw = a["yaw"];
    pitch_ = a["pitch"];
  } else if (p.name == "hold") {
    holding_ = a["item"];
  } else if (p.name == "spawn_mob") {
    const std::string type = a["type"];
    if (std::find(config_.mob_types.begin(), config_.mob_types.end(), type) == config_.mob_types.end())
      return "spawn_mob: unknown mob type '" + type + "'";
    spawned_.emplace_back(type, vec3i(a["cell"]));
  } else if (p.name == "pick_up") {
    auto c = vec3i(a["cell"]);
    auto it = items_.find({c.x(), c.y(), c.z()});
    if (it == items_.end()) return "pick_up: no item stack there";
    inventory_[it->second.first] += it->second.second;
    items_.erase(it);
  } else if (p.name == "drop_item") {
    const std::string item = a["item"];
    const int count = a["count"];
    auto it = inventory_.find(item);
    if (count <= 0) return "drop_item: count must be positive";
    if (it == inventory_.end() || it->second < count) return "drop_item: not carrying " + std::to_string(count) + " " + item;
    if ((it->second -= count) == 0) inventory_.erase(it);
    auto c = vec3i(a["cell"]);
    auto& stack = items_[{c.x(), c.y(), c.z()}];
    if (stack.first != item) stack = {item, 0};
    stack.second += count;
  }
  return "";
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
MoveHandle FakeMover::spawn_mob(const std::string& type, const Eigen::Vector3i& c) {
  return issue("spawn_mob", {{"type", type}, {"cell", {c.x(), c.y(), c.z()}}});
}
MoveHandle FakeMover::pick_up(const Eigen::Vector3i& c) { return issue("pick_up", {{"cell", {c.x(), c.y(), c.z()}}}); }
MoveHandle FakeMover::drop_item(const std::string& item, int count, const Eigen::Vector3i& c) {
  return issue("drop_item", {{"item", item}, {"count", count}, {"cell", {c.x(), c.y(), c.z()}}});
}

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
      std::string why = apply(p);
      p.state = {why.empty() ? CommandStatus::kSucceeded : CommandStatus::kFailed, why};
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
