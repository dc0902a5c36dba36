#include <catch2/catch.hpp>

#include "droidlet/perception/coco_export.hpp"

using namespace droidlet;
using namespace droidlet::perception;

TEST_CASE("annotations round-trip through COCO JSON") {
  AnnotatedImage im{"dog.jpg", 768, 576, {}, {}};
  ObjectPercept dog;
  dog.label = "dog";
  dog.box = Box2{130, 220, 312, 540};
  dog.colour = "brown";
  dog.confidence = 0.5;
  ObjectPercept bike = dog;
  bike.label = "bicycle";
  bike.box = Box2{125, 125, 570, 425};
  im.objects = {dog, bike};
  HumanPosePercept p;
  for (int k = 0; k < 17; ++k) p.keypoints.row(k) << 10.0f + k, 20.0f + k, k % 2 ? 0.9f : 0.1f;
  p.box = Box2{5, 5, 50, 60};
  im.poses = {p};
  auto coco = to_coco({im});
  REQUIRE(coco["annotations"].size() == 3);
  CHECK(coco["categories"].size() == 3);
  CHECK(coco["annotations"][0]["bbox"] == nlohmann::json({130.0, 220.0, 182.0, 320.0}));
  CHECK(coco["annotations"][2]["num_keypoints"] == 8);
  auto back = from_coco(coco);
  REQUIRE(back.size() == 1);
  CHECK(back[0].file_name == "dog.jpg");
  REQUIRE(back[0].objects.size() == 2);
  CHECK(back[0].objects[1].label == "bicycle");
  CHECK(back[0].objects[1].box->x1 == 570);
  CHECK(back[0].objects[0].colour == "brown");
  REQUIRE(back[0].poses.size() == 1);
  CHECK(back[0].poses[0].keypoints(3, 0) == 13.0f);
  CHECK(back[0].poses[0].keypoints(2, 2) == 0.0f);
  nlohmann::json bad = coco;
  bad["annotations"][1]["category_id"] = 99;
  CHECK_THROWS_WITH(from_coco(bad), Catch::Contains("annotations[1]") && Catch::Contains("category_id 99"));

  // With a list for the bad records, each is named with its reason and the rest is read.
  bad["annotations"][2]["image_id"] = 1e300;  // was an undefined float-to-int cast
  bad["images"].push_back({{"id", 7}, {"file_name", 3}});
  bad["annotations"].push_back("not an object");
  std::vector<std::string> skipped;
  auto rest = from_coco(bad, &skipped);
  REQUIRE(skipped.size() == 4);
  CHECK(skipped[0] == "images[1].file_name: expected string");
  CHECK_THAT(skipped[1], Catch::StartsWith("annotations[1]: unknown category_id 99"));
  CHECK_THAT(skipped[2], Catch::StartsWith("annotations[2].image_id: expected an integer, got 1e+300"));
  CHECK(skipped[3] == "annotations[3]: expected object");
  REQUIRE(rest.size() == 1);
  CHECK(rest[0].objects.size() == 1);
  CHECK(rest[0].poses.empty());
  CHECK_THROWS_WITH(from_coco(nlohmann::json::array(), &skipped), Catch::Contains("coco: expected a COCO JSON object"));
  CHECK_THROWS_WITH(from_coco(nlohmann::json{{"images", 1}}, &skipped), Catch::Contains("coco.categories: expected an array"));
}
