// The models pipeline on rendered photo billboards: real pixels through CenterNet, the 3-D lift,
// the class height floors and MoveNet on the person's box.
#include <catch2/catch.hpp>

#include "droidlet/perception/gestures.hpp"
#include "droidlet/perception/model_pipeline.hpp"
#include "droidlet/sim/renderer.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
RgbdFrame billboard_frame(const std::string& path, const std::string& photo, Eigen::Vector2d size) {
  sim::RobotWorld w;
  sim::RobotBillboard b;
  b.photo = photo;
  b.at = {0, 0, 2.0};
  b.size = size;
  b.yaw = 3.14159265358979;  // faces the robot at the origin
  b.image = sim::read_photo(path);
  w.add_billboard(b);
  sim::Renderer r(sim::RenderOptions{640, 480, 1.2, 2, 20});
  return r.render(w);
}

PerceptionOutput run(ModelPipeline& m, const RgbdFrame& f) {
  Observation o;
  o.frame_id = 7;
  o.rgbd = f;
  auto r = m.perceive(PerceptionContext{o, nullptr, 0, 0});
  REQUIRE(r.ok());
  return r.value();
}
}  // namespace

TEST_CASE(
    "models pipeline: darknet's person photo gives a person with MoveNet keypoints on her, and no "
    "gesture") {
  REQUIRE_PHOTO(path, "person.jpg");
  REQUIRE_MODEL("centernet_mobilenetv3");
  REQUIRE_MODEL("movenet_lightning");
  ComponentArgs a;
  a.name = "models";
  ModelPipeline models(a, ModelPipeline::Config{});
  REQUIRE(models.has_poses());
  const auto out = run(models, billboard_frame(path, "person.jpg", {2.0, 1.325}));
  CHECK(out.frame_id == 7);
  const ObjectPercept* person = nullptr;
  for (const auto& o : out.objects) {
    UNSCOPED_INFO(o.label << " box " << o.box->x0 << "," << o.box->y0 << "," << o.box->x1 << ","
                          << o.box->y1);
    if (o.label == "person") person = &o;
  }
  REQUIRE(person);
  REQUIRE(out.poses.size() == 1);
  const auto& pose = out.poses[0];
  REQUIRE(pose.box);
  CHECK(pose.box->x0 == person->box->x0);
  int confident = 0, inside = 0;
  const Box2& b = *person->box;
  for (int k = 0; k < 17; ++k) {
    if (pose.keypoints(k, 2) < 0.3f) continue;
    ++confident;
    const double x = pose.keypoints(k, 0), y = pose.keypoints(k, 1);
    inside += x >= b.x0 - 10 && x <= b.x1 + 10 && y >= b.y0 - 10 && y <= b.y1 + 10;
  }
  CHECK(confident >= 8);
  CHECK(inside == confident);  // mapped back from the crop into the frame, on the person
  const auto g = read_gestures(pose.keypoints);
  CHECK_FALSE(g.waving);
  CHECK_FALSE(out.extra.contains("pointing"));
}

TEST_CASE(
    "models pipeline: a detection below its class's height floor is not kept, the floors come from "
    "config") {
  REQUIRE_PHOTO(path, "dog.jpg");
  REQUIRE_MODEL("centernet_mobilenetv3");
  ComponentArgs a;
  a.name = "models";
  ModelPipeline::Config c;
  c.poses = false;
  c.faces = false;
  const RgbdFrame frame = billboard_frame(path, "dog.jpg", {2.0, 1.5});
  auto has = [](const PerceptionOutput& out, const std::string& label) {
    for (const auto& o : out.objects)
      if (o.label == label) return true;
    return false;
  };
  ModelPipeline defaults(a, c);
  const auto seen = run(defaults, frame);
  REQUIRE(has(seen, "dog"));  // the dog is about 0.9 m tall on the 1.5 m photo: above any floor
  for (const auto& o : seen.objects)
    if (c.min_height.count(o.label)) CHECK(o.bounds->sizes().y() >= c.min_height.at(o.label));
  // A floor above the dog's lifted height drops it, and only it.
  c.min_height["dog"] = 1.2;  // the other floors as they were
  ModelPipeline strict(a, c);
  const auto dropped = run(strict, frame);
  CHECK_FALSE(has(dropped, "dog"));
  for (const auto& o : seen.objects)
    UNSCOPED_INFO("default floors: " << o.label << " " << o.bounds->sizes().y());
  for (const auto& o : dropped.objects)
    UNSCOPED_INFO("dog floor 1.2 m: " << o.label << " " << o.bounds->sizes().y());
  CHECK(dropped.objects.size() == seen.objects.size() - 1);
  CHECK_THROWS_WITH(load_config<ModelPipeline::Config>(
                        nlohmann::json{{"min_height", {{"person", -1}}}}, "models"),
                    Catch::Contains("models.min_height.person"));
  CHECK_THROWS_WITH(load_config<ModelPipeline::Config>(nlohmann::json{{"min_height", 3}}, "models"),
                    Catch::Contains("models.min_height"));
}
