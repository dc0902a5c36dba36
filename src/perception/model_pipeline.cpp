// The models pipeline: CenterNet -> 3-D lift -> one percept per object -> face identity.
#include "droidlet/perception/model_pipeline.hpp"

#include <algorithm>
#include <cmath>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/faces.hpp"
#include "droidlet/perception/gestures.hpp"
#include "droidlet/perception/pose.hpp"
#include "droidlet/perception/zoo.hpp"

namespace droidlet::perception {

void ModelPipeline::Config::load(ConfigReader& r) {
  r.get("every", every).get("threshold", threshold).get("ignore_labels", ignore_labels);
  r.get("same_object_distance", same_object_distance)
      .get("faces", faces)
      .get("poses", poses)
      .get("self", self);
  // {"label": metres, ...}, replacing the defaults; read as JSON so the defaults are described too.
  nlohmann::json floors = min_height;
  r.get("min_height", floors);
  const auto path = json_path(r.path(), "min_height");
  if (!floors.is_object())
    throw ConfigError(path, "expected object, got " + json_type_name(floors));
  min_height.clear();
  for (const auto& [label, h] : floors.items())
    min_height[label] = ConfigReader::convert<double>(h, json_path(path, label));
  for (const auto& [label, h] : min_height)
    if (!(h >= 0))
      throw ConfigError(json_path(json_path(r.path(), "min_height"), label), "must be >= 0");
  if (!(same_object_distance >= 0))
    throw ConfigError(json_path(r.path(), "same_object_distance"), "must be >= 0");
}

namespace {
// A detection is kept in 3-D only when depth saw it: a box over the sky has no position.
bool lifted(const ObjectPercept& o) { return o.bounds.has_value() && o.position.allFinite(); }

// A box cut by the image's left or right edge shows part of its object, whose centroid is then
// off by up to half the object: such a view would become a second node, so it is not used.
bool cut_by_side(const ObjectPercept& o, int width) {
  return o.box && (o.box->x0 <= 2.0 || o.box->x1 >= width - 3.0);
}
}  // namespace

struct ModelPipeline::Impl {
  Config config;
  std::unique_ptr<CenterNetDetector> detector;
  std::unique_ptr<FaceRecognizer> faces;  // null when faceres or BlazeFace is not fetched
  std::unique_ptr<MoveNetPose> pose;      // null when MoveNet is not fetched
  Logger log{"perception.models"};

  // The identity of a person: the faceres embedding of the strongest face whose centre lies in
  // the upper half of the person's box (so "that is Mary" follows the face, not the place).
  void add_face_embedding(ObjectPercept& person, const Image& rgb,
                          const std::vector<FacePercept>& frame_faces) {
    const Box2& b = *person.box;
    const FacePercept* best = nullptr;
    for (const auto& f : frame_faces) {
      const double cx = 0.5 * (f.box.x0 + f.box.x1), cy = 0.5 * (f.box.y0 + f.box.y1);
      if (cx < b.x0 || cx > b.x1 || cy < b.y0 || cy > b.y0 + 0.5 * b.height()) continue;
      if (!best || f.confidence > best->confidence) best = &f;
    }
    if (best) person.feature = faces->embed(crop_face(rgb, best->box));
    log.debug("person box {:.0f},{:.0f},{:.0f},{:.0f}: {} faces in the frame, {}", b.x0, b.y0, b.x1,
              b.y1, frame_faces.size(), best ? "identity embedded" : "none on the person");
  }

  // MoveNet on a square crop around the person's box (single-pose MoveNet wants one person,
  // centred), keypoints mapped back to the frame's pixels; the pointing arm's world direction.
  void add_pose(const ObjectPercept& person, const RgbdFrame& frame, PerceptionOutput& out) {
    const Box2& b = *person.box;
    constexpr double kMargin = 0.1;
    const double side = std::max(b.width(), b.height()) * (1 + 2 * kMargin);
    const double x0 = std::max(0.0, std::floor(0.5 * (b.x0 + b.x1) - side / 2)),
                 y0 = std::max(0.0, std::floor(0.5 * (b.y0 + b.y1) - side / 2));
    auto est = pose->estimate(crop_face(frame.rgb, b, kMargin));
    if (!est) return;  // nobody MoveNet is sure of: no pose rather than a guess
    HumanPosePercept p = std::move(est.value());
    for (int k = 0; k < 17; ++k)
      p.keypoints(k, 0) += static_cast<float>(x0), p.keypoints(k, 1) += static_cast<float>(y0);
    p.box = b;
    p.position = person.position;
    if (const auto g = read_gestures(p.keypoints); g.pointing)
      if (auto ray = pointing_ray(p.keypoints, *g.pointing, frame))
        out.extra["pointing"][std::to_string(out.poses.size())] = {
            {"from", {ray->from.x(), ray->from.y(), ray->from.z()}},
            {"direction", {ray->direction.x(), ray->direction.y(), ray->direction.z()}}};
    out.poses.push_back(std::move(p));
  }
};

ModelPipeline::ModelPipeline(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "models" : args.name,
                       PerceptionModule::Config{config.every}),
      impl_(std::make_unique<Impl>()) {
  impl_->config = std::move(config);
  ComponentArgs a;
  a.type = "perception/centernet";
  a.name = "centernet";
  a.logger = Logger("perception.centernet");
  CenterNetDetector::Config c;
  c.threshold = impl_->config.threshold;
  impl_->detector = std::make_unique<CenterNetDetector>(a, c);  // NotFoundError names `zoo fetch`
  // Faces are an addition: without their models the agent still sees people, without identity.
  const auto zoo = ModelZoo::standard();
  if (impl_->config.faces && zoo.available("faceres") && zoo.available("blazeface_front")) {
    ComponentArgs f;
    f.type = "perception/face_recognition";
    f.name = "faces";
    f.logger = Logger("perception.faces");
    FaceRecognizer::Config fc;
    fc.backend = "faceres";
    fc.detector.backend = "blazeface";
    impl_->faces = std::make_unique<FaceRecognizer>(f, fc);
  }
  if (impl_->config.poses && zoo.available("movenet_lightning")) {
    ComponentArgs p;
    p.type = "perception/pose";
    p.name = "pose";
    p.logger = Logger("perception.pose");
    impl_->pose = std::make_unique<MoveNetPose>(p, MoveNetPose::Config{});
  }
}

ModelPipeline::~ModelPipeline() = default;
bool ModelPipeline::has_faces() const noexcept { return impl_->faces != nullptr; }
bool ModelPipeline::has_poses() const noexcept { return impl_->pose != nullptr; }

PerceptionOutput ModelPipeline::on_perceive(const PerceptionContext& ctx) {
  auto& I = *impl_;
  PerceptionOutput out;
  out.frame_id = ctx.observation.frame_id;
  if (I.config.self) out.self = ctx.observation.self;
  const auto& frame = ctx.observation.rgbd;
  if (!frame || frame->rgb.empty()) return out;
  auto found = I.detector->detect(frame->rgb);
  add_object_properties(found, *frame, true, MaskMethod::kDepth);
  // Strongest first: a weaker detection of the same label whose 3-D centre is near a kept one is
  // a second peak of the same object.
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.confidence > b.confidence; });
  std::vector<FacePercept> frame_faces;
  bool faces_found = false;
  const auto& ignore = I.config.ignore_labels;
  for (auto& o : found) {
    if (std::find(ignore.begin(), ignore.end(), o.label) != ignore.end() || !lifted(o) ||
        cut_by_side(o, frame->rgb.width))
      continue;
    if (auto h = I.config.min_height.find(o.label);
        h != I.config.min_height.end() && o.bounds->sizes().y() < h->second) {
      I.log.debug("{} {:.2f} m tall: below the class's {:.2f} m, not kept", o.label,
                  o.bounds->sizes().y(), h->second);
      continue;
    }
    const bool duplicate =
        std::any_of(out.objects.begin(), out.objects.end(), [&](const ObjectPercept& k) {
          return k.label == o.label &&
                 (k.bounds->center() - o.bounds->center()).norm() < I.config.same_object_distance;
        });
    if (duplicate) continue;
    o.tags.push_back(o.label);
    if (o.label == "person") {
      o.tags.push_back("human");
      if (I.faces) {
        if (!faces_found) frame_faces = I.faces->detector().detect(frame->rgb), faces_found = true;
        I.add_face_embedding(o, frame->rgb, frame_faces);
      }
      if (I.pose) I.add_pose(o, *frame, out);
    }
    out.objects.push_back(std::move(o));
  }
  return out;
}

}  // namespace droidlet::perception
