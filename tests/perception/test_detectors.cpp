#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "droidlet/perception/detectors.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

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

TEST_CASE("the mask method is chosen by config; unknown methods name the path") {
  CHECK(parse_mask_method("depth", "$.mask") == MaskMethod::kDepth);
  CHECK(parse_mask_method("grabcut", "$.mask") == MaskMethod::kGrabCut);
  CHECK_THROWS_WITH(parse_mask_method("snake", "perception[0].config.mask"),
                    Catch::Contains("perception[0].config.mask") && Catch::Contains("unknown mask method 'snake'") &&
                        Catch::Contains("grabcut"));
  auto registry = ComponentRegistry::with_builtins();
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
