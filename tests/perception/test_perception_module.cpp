#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <future>
#include <random>

#include "droidlet/perception/perception.hpp"
#include "frames.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using namespace test_support;

TEST_CASE("wrappers and modules build from the registry; bad inner types name their path") {
  auto reg = ComponentRegistry::with_builtins();
  register_components(reg);
  auto& r = reg.of<PerceptionModule>();
  for (const char* t : {"perception/centernet", "perception/laser", "perception/grasp", "perception/async", "perception/tracked",
                        "perception/faces", "perception/face_recognition", "perception/pose", "perception/segmentation"})
    CHECK(r.contains(t));
  ComponentArgs args;
  args.name = "blobs";
  args.json_path = "perception[0].config";
  nlohmann::json cfg = {{"inner", {{"type", "perception/colour_blobs"}}}};
  auto tracked = r.create("perception/tracked", args, cfg, "perception[0]");
  Observation obs;
  obs.frame_id = 1;
  obs.rgbd = blank_frame(160, 120, 3);
  cv::rectangle(perception::detail::as_mat(obs.rgbd->rgb, "t"), {20, 20, 30, 30}, cv::Scalar(230, 20, 20), cv::FILLED);
  auto out = tracked->perceive({obs});
  REQUIRE(out.ok());
  REQUIRE(out.value().objects.size() == 1);
  CHECK(out.value().objects[0].track_id == 1);
  nlohmann::json bad = {{"inner", {{"type", "perception/nope"}}}};
  CHECK_THROWS_WITH(r.create("perception/async", args, bad, "perception[0]"),
                    Catch::Contains("perception[0].config.inner.type") && Catch::Contains("perception/nope"));
}
