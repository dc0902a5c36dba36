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
