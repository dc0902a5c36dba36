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
#include "droidlet/perception/zoo.hpp"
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

namespace {
// Classes the agent keeps: COCO's, minus those a floor world shows as its own structure.
bool kept_label(const std::string& label) { return label != "dining table" && label != "bed"; }

// A detection is kept in 3-D only when depth saw it: a box over the sky has no position.
bool lifted(const perception::ObjectPercept& o) { return o.bounds.has_value() && o.position.allFinite(); }

// A box cut by the image's left or right edge shows part of its object, whose centroid is then
// off by up to half the object: such a view would become a second node, so it is not used.
bool cut_by_side(const perception::ObjectPercept& o, int width) {
  return o.box && (o.box->x0 <= 2.0 || o.box->x1 >= width - 3.0);
}
}  // namespace

ModelPerception::ModelPerception(int every) : PerceptionModule("model_perception"), every_(std::max(1, every)) {
  ComponentArgs a;
  a.type = "perception/centernet";
  a.name = "centernet";
  a.logger = Logger("perception.centernet");
  perception::CenterNetDetector::Config c;
  c.threshold = 0.35;
  detector_ = std::make_unique<perception::CenterNetDetector>(a, c);  // NotFoundError names `zoo fetch`
  // Faces are an addition: without their models the agent still sees people, without identity.
  const auto zoo = perception::ModelZoo::standard();
  if (zoo.available("faceres") && zoo.available("blazeface_front")) {
    ComponentArgs f;
    f.type = "perception/face_recognition";
    f.name = "faces";
    f.logger = Logger("perception.faces");
    perception::FaceRecognizer::Config fc;
    fc.backend = "faceres";
    fc.detector.backend = "blazeface";
    faces_ = std::make_unique<perception::FaceRecognizer>(f, fc);
  }
}

ModelPerception::~ModelPerception() = default;

// The identity of a person: the faceres embedding of the strongest face whose centre lies in the
// upper half of the person's box (so "that is Mary" can follow the face, not the place).
void ModelPerception::add_face_embedding(perception::ObjectPercept& person, const Image& rgb) {
  const perception::Box2& b = *person.box;
  const perception::FacePercept* best = nullptr;
  if (frame_faces_id_ != frame_id_) {
    frame_faces_ = faces_->detector().detect(rgb);
    frame_faces_id_ = frame_id_;
  }
  for (const auto& f : frame_faces_) {
    const double cx = 0.5 * (f.box.x0 + f.box.x1), cy = 0.5 * (f.box.y0 + f.box.y1);
    if (cx < b.x0 || cx > b.x1 || cy < b.y0 || cy > b.y0 + 0.5 * b.height()) continue;
    if (!best || f.confidence > best->confidence) best = &f;
  }
  if (best) person.feature = faces_->embed(perception::crop_face(rgb, best->box));
  log_.debug("person box {:.0f},{:.0f},{:.0f},{:.0f}: {} faces in the frame, {}", b.x0, b.y0, b.x1, b.y1, frame_faces_.size(),
             best ? "identity embedded" : "none on the person");
}

perception::PerceptionOutput ModelPerception::on_perceive(const perception::PerceptionContext& ctx) {
  perception::PerceptionOutput out;
  out.self = ctx.observation.self;
  const auto& frame = ctx.observation.rgbd;
  if (!frame || frame->rgb.empty() || ctx.observation.frame_id % static_cast<std::uint64_t>(every_) != 0) return out;
  frame_id_ = ctx.observation.frame_id + 1;  // + 1: never the "no faces yet" id 0
  auto found = detector_->detect(frame->rgb);
  perception::add_object_properties(found, *frame, true, perception::MaskMethod::kDepth);
  // CenterNet has no NMS: one object may give two peaks of its class. Strongest first, a weaker
  // detection of the same label whose 3-D centre is within 0.4 m of a kept one is the same object.
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.confidence > b.confidence; });
  for (auto& o : found) {
    if (!kept_label(o.label) || !lifted(o) || cut_by_side(o, frame->rgb.width)) continue;
    const bool duplicate = std::any_of(out.objects.begin(), out.objects.end(), [&](const perception::ObjectPercept& k) {
      return k.label == o.label && (k.bounds->center() - o.bounds->center()).norm() < 0.4;
    });
    if (duplicate) continue;
    o.tags.push_back(o.label);
    if (o.label == "person") {
      o.tags.push_back("human");
      if (faces_) add_face_embedding(o, frame->rgb);
    }
    out.objects.push_back(std::move(o));
  }
  return out;
}

}  // namespace droidlet::agents
