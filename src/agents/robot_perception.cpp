// The robot agents' perception: what the world shows as ground truth or through the camera.
#include "agents/robot_perception.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <string>
#include <unordered_map>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::agents {

using nlohmann::json;

// Everything comes from the observation: the body's ground-truth object list and the people it
// sees, so the module works on any body that reports them, not only on the simulator.
perception::PerceptionOutput GroundTruthPerception::on_perceive(const perception::PerceptionContext& ctx) {
  perception::PerceptionOutput out;
  const Observation& obs = ctx.observation;
  out.self = obs.self;  // proprioception: without it "forward" starts from the origin
  const auto objects = obs.extra.find("objects");
  if (objects == obs.extra.end() || !objects->is_array())
    throw Error("ground-truth perception needs the body's extra.objects (a robot world in ground_truth mode)");
  for (const auto& o : *objects) {
    const auto at = o.at("at").get<std::array<double, 3>>();
    const auto size = o.at("size").get<std::array<double, 3>>();
    const Eigen::Vector3d p_at(at[0], at[1], at[2]);
    perception::ObjectPercept p;
    p.label = o.at("name").get<std::string>();
    p.position = p_at;
    p.bounds = Eigen::AlignedBox3d(p_at - Eigen::Vector3d(size[0] / 2, 0, size[2] / 2),
                                   p_at + Eigen::Vector3d(size[0] / 2, size[1], size[2] / 2));
    p.colour = o.at("colour").get<std::string>();
    p.tags = o.at("tags").get<std::vector<std::string>>();
    if (o.at("graspable").get<bool>()) p.tags.push_back("_graspable");
    p.source_id = o.at("id").get<std::int64_t>();
    out.objects.push_back(std::move(p));
  }
  for (const auto& h : obs.entities) {
    if (h.kind != "human") continue;
    EntityState e = h;
    if (!e.look_target) e.look_target = h.position + Eigen::Vector3d(0, 1.5, 0) + 3.0 * forward_of(h.yaw);
    out.entities.push_back(std::move(e));
  }
  return out;
}

perception::PerceptionOutput CameraPerception::on_perceive(const perception::PerceptionContext& ctx) {
  perception::PerceptionOutput out;
  out.self = ctx.observation.self;
  if (!ctx.observation.rgbd) return out;
  json labels = json::object();
  std::unordered_map<std::int64_t, const sim::RobotObject*> objects;
  std::unordered_map<std::int64_t, const sim::RobotHuman*> humans;
  for (const auto& o : world_->objects()) {
    labels[std::to_string(o.id)] = o.name;
    objects[o.id] = &o;
  }
  for (const auto& h : world_->humans()) {
    labels[std::to_string(h.id)] = h.name;
    humans[h.id] = &h;
  }
  for (auto& d : detector_.detect(*ctx.observation.rgbd, labels)) {
    if (auto h = humans.find(d.source_id); h != humans.end()) {
      EntityState e;
      e.kind = "human";
      e.name = h->second->name;
      e.eid = h->second->id;
      e.position = Eigen::Vector3d(d.position.x(), 0, d.position.z());
      e.yaw = h->second->yaw;
      e.look_target = h->second->look_at ? *h->second->look_at
                                          : e.position + Eigen::Vector3d(0, 1.5, 0) + 3.0 * forward_of(h->second->yaw);
      out.entities.push_back(std::move(e));
    } else if (auto o = objects.find(d.source_id); o != objects.end()) {
      if (world_->agent().holding && *world_->agent().holding == o->second->id) continue;  // reported below
      d.tags = o->second->tags;
      if (o->second->graspable) d.tags.push_back("_graspable");
      d.source_id = -1;  // identity is the writer's de-duplication, not the simulator's id
      out.objects.push_back(std::move(d));
    }  // walls, obstacles and scene parts are not objects
  }
  // What the gripper holds is known by proprioception, not sight: it moves with the robot.
  if (const auto held = world_->agent().holding) {
    for (const auto& o : world_->objects()) {
      if (o.id != *held) continue;
      perception::ObjectPercept p;
      p.label = o.name;
      p.position = o.at;
      p.tags = {kHeldTag};
      out.objects.push_back(std::move(p));
    }
  }
  return out;
}

}  // namespace droidlet::agents
