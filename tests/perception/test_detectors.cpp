#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/sim/renderer.hpp"
#include "frames.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using namespace test_support;

namespace {
const ObjectPercept* best_match(const std::vector<ObjectPercept>& objs, const std::string& label, const Box2& truth, double& best) {
  const ObjectPercept* hit = nullptr;
  best = 0;
  for (const auto& o : objs)
    if (o.label == label && o.box && perception::detail::iou(*o.box, truth) > best) best = perception::detail::iou(*o.box, truth), hit = &o;
  return hit;
}
}  // namespace

TEST_CASE("centernet finds the dog, the bicycle and the truck in darknet's dog photo") {
  REQUIRE_PHOTO(path, "dog.jpg");
  REQUIRE_MODEL("centernet_mobilenetv3");
  CenterNetDetector det(test_support::no_args(), CenterNetDetector::Config{});
  Image img = perception::detail::read_image(path);
  REQUIRE(img.width == 768);
  auto objs = det.detect(img);
  for (const auto& o : objs) UNSCOPED_INFO(o.label << " " << o.confidence << " " << o.box->x0 << "," << o.box->y0 << "," << o.box->x1 << "," << o.box->y1);
  // Boxes drawn by hand on the 768x576 photo.
  double iou = 0;
  CHECK(best_match(objs, "dog", Box2{130, 220, 312, 540}, iou));
  CHECK(iou >= 0.5);
  CHECK(best_match(objs, "bicycle", Box2{125, 125, 570, 425}, iou));
  CHECK(iou >= 0.5);
  const ObjectPercept* truck = best_match(objs, "truck", Box2{468, 82, 688, 170}, iou);
  if (!truck) truck = best_match(objs, "car", Box2{468, 82, 688, 170}, iou);  // COCO often calls a pickup a car
  CHECK(truck);
  CHECK(iou >= 0.5);
}

namespace {
// A red disc (radius 40 at (100, 80)) on a seeded grey-green texture; depth 1.5 m on the disc and
// 3 m behind it. `truth` gets the disc's pixels.
RgbdFrame disc_frame(cv::Mat& truth) {
  RgbdFrame f;
  f.rgb = Image::make(200, 160, 3, PixelType::kU8);
  f.depth = Image::make(200, 160, 1, PixelType::kF32);
  f.intrinsics = {200, 200, 100, 80, 200, 160};
  cv::Mat rgb = perception::detail::as_mat(f.rgb, "t"), depth = perception::detail::as_mat(f.depth, "t");
  cv::RNG rng(7);
  rng.fill(rgb, cv::RNG::UNIFORM, cv::Scalar(90, 110, 80), cv::Scalar(140, 160, 120));
  truth = cv::Mat::zeros(160, 200, CV_8U);
  cv::circle(truth, {100, 80}, 40, cv::Scalar(255), cv::FILLED);
  cv::Mat disc(160, 200, CV_8UC3);
  rng.fill(disc, cv::RNG::UNIFORM, cv::Scalar(190, 20, 20), cv::Scalar(235, 60, 50));  // RGB: red
  disc.copyTo(rgb, truth);
  depth.setTo(3.0f);
  depth.setTo(1.5f, truth);
  return f;
}

double mask_iou(const cv::Mat& a, const cv::Mat& b) {
  double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0;
}
}  // namespace

TEST_CASE("GrabCut cuts a known disc out of its box (IoU >= 0.8), the same mask every time") {
  cv::Mat truth;
  RgbdFrame f = disc_frame(truth);
  const Box2 box{50, 30, 150, 130};  // the disc's bounding box plus 10 px
  Image m = instance_mask(f, box, MaskMethod::kGrabCut);
  REQUIRE(m.width == 100);
  REQUIRE(m.height == 100);
  REQUIRE(m.channels == 1);
  cv::Mat mask = perception::detail::as_mat(m, "t").clone();
  const double iou = mask_iou(mask, truth(cv::Rect(50, 30, 100, 100)));
  INFO("IoU " << iou);
  CHECK(iou >= 0.8);
  Image again = instance_mask(f, box, MaskMethod::kGrabCut);
  CHECK(cv::countNonZero(perception::detail::as_mat(again, "t") != mask) == 0);
  // The depth band keys on the box's median depth: the disc fills under half of this box, so the
  // band picks the wall behind it. GrabCut does not depend on that.
  Image d = instance_mask(f, box, MaskMethod::kDepth);
  REQUIRE(d.width == 100);
  CHECK(mask_iou(perception::detail::as_mat(d, "t"), truth(cv::Rect(50, 30, 100, 100))) < 0.5);
  Image tight = instance_mask(f, Box2{62, 42, 138, 118}, MaskMethod::kDepth);  // mostly disc: the band finds it
  CHECK(mask_iou(perception::detail::as_mat(tight, "t"), truth(cv::Rect(62, 42, 76, 76))) > 0.95);
}

TEST_CASE("GrabCut masks the dog inside its box in darknet's dog photo") {
  REQUIRE_PHOTO(path, "dog.jpg");
  RgbdFrame f;
  f.rgb = perception::detail::read_image(path);
  const Box2 dog{130, 220, 312, 540};  // drawn by hand on the 768x576 photo
  Image m = instance_mask(f, dog, MaskMethod::kGrabCut);
  REQUIRE(m.width == 182);
  REQUIRE(m.height == 320);
  cv::Mat mask = perception::detail::as_mat(m, "t");
  const double cover = cv::countNonZero(mask) / double(mask.total());
  // A dog fills part of its box, not all of it and not nothing.
  CHECK(cover > 0.3);
  CHECK(cover < 0.9);
  // Its centre is the dog; the box's corners are mostly bicycle, fence and ground.
  cv::Mat centre = mask(cv::Rect(46, 80, 91, 160));
  const double centre_cover = cv::countNonZero(centre) / double(centre.total());
  int corners = 0;
  for (cv::Rect c : {cv::Rect(0, 0, 30, 40), cv::Rect(152, 0, 30, 40), cv::Rect(152, 280, 30, 40)})
    corners += cv::countNonZero(mask(c));
  const double corner_cover = corners / (3.0 * 30 * 40);
  INFO("cover " << cover << " centre " << centre_cover << " corners " << corner_cover);
  CHECK(centre_cover > 0.7);
  CHECK(corner_cover < 0.5 * centre_cover);
}

TEST_CASE("object properties with a GrabCut mask: colour and 3-D extent of the disc") {
  cv::Mat truth;
  RgbdFrame f = disc_frame(truth);
  std::vector<ObjectPercept> objs(1);
  objs[0].box = Box2{50, 30, 150, 130};
  add_object_properties(objs, f, true, MaskMethod::kGrabCut);
  CHECK(objs[0].colour == "red");
  REQUIRE(objs[0].bounds);
  CHECK(objs[0].bounds->sizes().x() == Approx(80 * 1.5 / 200).margin(0.05));  // the disc's 0.6 m, not the box's
  CHECK(objs[0].bounds->min().z() == Approx(1.5).margin(0.01));
  // Without depth the mask still names the colour.
  f.depth = Image{};
  std::vector<ObjectPercept> flat(1);
  flat[0].box = Box2{50, 30, 150, 130};
  add_object_properties(flat, f, true, MaskMethod::kGrabCut);
  CHECK(flat[0].colour == "red");
  CHECK_FALSE(flat[0].bounds);
}

TEST_CASE("instance masks of empty boxes, missing inputs and flat crops are empty, not crashes") {
  cv::Mat truth;
  RgbdFrame f = disc_frame(truth);
  CHECK(instance_mask(f, Box2{300, 300, 400, 400}, MaskMethod::kGrabCut).empty());  // outside the frame
  CHECK(instance_mask(f, Box2{10, 10, 11, 11}, MaskMethod::kGrabCut).empty());      // too small to cut
  RgbdFrame flat;
  flat.rgb = Image::make(64, 64, 3, PixelType::kU8);  // one colour: no foreground model
  Image m = instance_mask(flat, Box2{8, 8, 56, 56}, MaskMethod::kGrabCut);
  CHECK((m.empty() || m.width == 48));
  CHECK(instance_mask(flat, Box2{8, 8, 56, 56}, MaskMethod::kDepth).empty());  // no depth
  // Boxes touching the frame edge still get background samples.
  Image edge = instance_mask(f, Box2{0, 0, 150, 130}, MaskMethod::kGrabCut);
  REQUIRE(edge.width == 150);
  CHECK(cv::countNonZero(perception::detail::as_mat(edge, "t") & truth(cv::Rect(0, 0, 150, 130))) > 0.7 * cv::countNonZero(truth));
}

TEST_CASE("the mask method is chosen by config, unknown methods name the path") {
  CHECK(parse_mask_method("depth", "$.mask") == MaskMethod::kDepth);
  CHECK(parse_mask_method("grabcut", "$.mask") == MaskMethod::kGrabCut);
  CHECK_THROWS_WITH(parse_mask_method("snake", "perception[0].config.mask"),
                    Catch::Contains("perception[0].config.mask") && Catch::Contains("unknown mask method 'snake'") &&
                        Catch::Contains("grabcut"));
  auto registry = ComponentRegistry::with_builtins();
  register_components(registry);
  auto& r = registry.of<PerceptionModule>();
  ComponentArgs args;
  CHECK_THROWS_WITH(r.create("perception/centernet", args, {{"mask", "snake"}}, "perception[2]"),
                    Catch::Contains("mask") && Catch::Contains("unknown mask method 'snake'"));
}

TEST_CASE("centernet with GrabCut masks finds and colours the dog") {
  REQUIRE_PHOTO(path, "dog.jpg");
  REQUIRE_MODEL("centernet_mobilenetv3");
  CenterNetDetector::Config c;
  c.mask = "grabcut";
  CenterNetDetector det(test_support::no_args(), c);
  Image img = perception::detail::read_image(path);
  auto objs = det.detect(img);
  double iou = 0;
  CHECK(best_match(objs, "dog", Box2{130, 220, 312, 540}, iou));
  CHECK(iou > 0.6);
  Observation o;
  o.rgbd = RgbdFrame{};
  o.rgbd->rgb = img;
  auto out = det.perceive({o});
  REQUIRE(out.ok());
  bool dog_coloured = false;
  for (const auto& p : out.value().objects) dog_coloured |= p.label == "dog" && !p.colour.empty();
  CHECK(dog_coloured);
}

TEST_CASE("the segmentation detector lifts instances to 3-D with colour and label") {
  RgbdFrame f = blank_frame(320, 240, 2);
  f.segmentation = Image::make(320, 240, 1, PixelType::kI32);
  cv::Mat seg = perception::detail::as_mat(f.segmentation, "test"), rgb = perception::detail::as_mat(f.rgb, "test");
  cv::Mat depth = perception::detail::as_mat(f.depth, "test");
  cv::rectangle(seg, {100, 100, 40, 60}, cv::Scalar(5), cv::FILLED);
  cv::rectangle(rgb, {100, 100, 40, 60}, cv::Scalar(20, 40, 220), cv::FILLED);  // blue (RGB)
  cv::rectangle(depth, {100, 100, 40, 60}, cv::Scalar(1.5), cv::FILLED);
  cv::rectangle(seg, {200, 50, 10, 10}, cv::Scalar(9), cv::FILLED);
  SegmentationDetector det(test_support::no_args(), load_config<SegmentationDetector::Config>(nlohmann::json{{"labels", {{"5", "cup"}}}}, "s"));
  auto objs = det.detect(f, nlohmann::json{{"5", "cup"}});
  REQUIRE(objs.size() == 2);
  const auto& cup = objs[0].source_id == 5 ? objs[0] : objs[1];
  CHECK(cup.label == "cup");
  CHECK(cup.colour == "blue");
  // Bottom centre: the x/z centre of the points and the lowest world y (image row 159).
  Eigen::Vector3d low = perception::detail::back_project(f, 120, 159.5, 1.5);
  CHECK(cup.position.y() == Approx(low.y()).margin(0.01));
  Eigen::Vector3d mid = perception::detail::back_project(f, 120, 130, 1.5);
  CHECK(cup.position.x() == Approx(mid.x()).margin(0.01));
  CHECK(cup.position.z() == Approx(mid.z()).margin(0.01));
  const auto& other = objs[0].source_id == 9 ? objs[0] : objs[1];
  CHECK(other.label == "object");
}

TEST_CASE("the colour-blob detector finds a red square and a blue disc") {
  Image img = Image::make(320, 240, 3, PixelType::kU8);
  cv::Mat m = perception::detail::as_mat(img, "test");
  m.setTo(cv::Scalar(128, 128, 128));
  cv::rectangle(m, {30, 40, 60, 50}, cv::Scalar(220, 20, 20), cv::FILLED);
  cv::circle(m, {220, 150}, 30, cv::Scalar(20, 30, 210), cv::FILLED);
  ColourBlobDetector det(test_support::no_args(), ColourBlobDetector::Config{});
  auto objs = det.detect(img);
  REQUIRE(objs.size() == 2);
  std::map<std::string, Box2> by;
  for (const auto& o : objs) by[o.colour] = *o.box;
  REQUIRE(by.count("red"));
  REQUIRE(by.count("blue"));
  CHECK(perception::detail::iou(by["red"], Box2{30, 40, 90, 90}) > 0.9);
  CHECK(perception::detail::iou(by["blue"], Box2{190, 120, 251, 181}) > 0.85);
}

TEST_CASE("object properties use a depth mask: the object's colour and extent, not the box's") {
  RgbdFrame f = blank_frame(320, 240, 9);
  cv::Mat rgb = perception::detail::as_mat(f.rgb, "t"), depth = perception::detail::as_mat(f.depth, "t");
  depth.setTo(3.0f);
  // A green object 1.5 m away fills the left 60% of a loose box; the rest is far grey wall.
  cv::rectangle(rgb, {100, 80, 60, 80}, cv::Scalar(30, 200, 40), cv::FILLED);
  cv::rectangle(depth, {100, 80, 60, 80}, cv::Scalar(1.5), cv::FILLED);
  std::vector<ObjectPercept> objs(1);
  objs[0].box = Box2{100, 80, 200, 160};
  add_object_properties(objs, f);
  CHECK(objs[0].colour == "green");
  REQUIRE(objs[0].bounds);
  CHECK(objs[0].bounds->sizes().x() == Approx(60 * 1.5 / 500).margin(0.01));  // 0.18 m, not the box's 0.30 m
  CHECK(objs[0].bounds->min().z() == Approx(objs[0].bounds->max().z()).margin(0.01));  // all at 1.5 m
  CHECK(objs[0].properties == std::vector<std::string>{"medium"});
}

TEST_CASE("the colour-blob detector keeps full-resolution boxes on large frames") {
  Image img = Image::make(640, 480, 3, PixelType::kU8);
  cv::Mat m = perception::detail::as_mat(img, "test");
  m.setTo(cv::Scalar(128, 128, 128));
  cv::rectangle(m, {101, 61, 120, 80}, cv::Scalar(240, 200, 20), cv::FILLED);  // yellow
  ColourBlobDetector det(test_support::no_args(), ColourBlobDetector::Config{});
  auto objs = det.detect(img);
  REQUIRE(objs.size() == 1);
  CHECK(objs[0].colour == "yellow");
  CHECK(perception::detail::iou(*objs[0].box, Box2{101, 61, 221, 141}) > 0.95);
}

TEST_CASE("centernet finds the dog on a photo billboard in a rendered robot world, where depth places it") {
  REQUIRE_PHOTO(path, "dog.jpg");
  REQUIRE_MODEL("centernet_mobilenetv3");
  sim::RobotWorld w;
  sim::RobotBillboard b;
  b.photo = "dog.jpg";
  b.at = {0, 0, 2.0};
  b.size = {2.0, 1.5};       // the photo's 4:3
  b.yaw = 3.14159265358979;  // faces the robot at the origin
  b.image = sim::read_photo(path);
  w.add_billboard(b);
  sim::Renderer r(sim::RenderOptions{640, 480, 1.2, 2, 20});
  const RgbdFrame frame = r.render(w);
  CenterNetDetector det(test_support::no_args(), CenterNetDetector::Config{});
  auto objs = det.detect(frame.rgb);
  add_object_properties(objs, frame);
  for (const auto& o : objs)
    UNSCOPED_INFO(o.label << " " << o.confidence << " box " << o.box->x0 << "," << o.box->y0 << "," << o.box->x1 << ","
                          << o.box->y1 << " at " << o.position.transpose());
  // Where the photo's dog lands in the frame: its hand-drawn box in the photo, mapped through
  // the billboard's corners (photo x runs along the billboard's left, which is the viewer's right).
  const auto cam = r.agent_camera(w);
  auto to_pixel = [&](double px, double py) {
    const Eigen::Vector3d p(1.0 - 2.0 * px / 768.0, 1.5 * (1 - py / 576.0), 2.0);
    return *cam.world_to_pixel(p);
  };
  const auto tl = to_pixel(130, 220), br = to_pixel(312, 540);
  double iou = 0;
  const ObjectPercept* dog = best_match(objs, "dog", Box2{tl.u, tl.v, br.u, br.v}, iou);
  REQUIRE(dog);
  CHECK(iou >= 0.5);
  // Lifted by depth: on the billboard's plane, below its top edge, on its left half as seen.
  CHECK(dog->position.z() == Approx(2.0).margin(0.15));
  CHECK(dog->position.x() > 0.2);   // the dog's part of the photo spans x 0.19 ... 0.66
  CHECK(dog->position.x() < 0.7);
}
