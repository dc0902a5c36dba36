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

TEST_CASE("wrappers and modules build from the registry, bad inner types name their path") {
  auto reg = ComponentRegistry::with_builtins();
  register_components(reg);
  auto& r = reg.of<PerceptionModule>();
  for (const char* t : {"perception/centernet", "perception/laser", "perception/grasp", "perception/async", "perception/tracked",
                        "perception/faces", "perception/face_recognition", "perception/pose", "perception/segmentation"})
    CHECK(r.contains(t));
  ComponentArgs args;
  args.name = "blobs";
  args.json_path = "perception[0].config";
  args.registry = &reg;  // composites build their inner parts from it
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

TEST_CASE("make_perception turns a function into a module that runs at its own rate") {
  int calls = 0;
  auto m = perception::make_perception(
      "counter",
      [&calls](const PerceptionContext& ctx) {
        ++calls;
        PerceptionOutput out;
        ObjectPercept o;
        o.label = "seen at " + std::to_string(ctx.step);
        out.objects.push_back(o);
        return out;
      },
      2);
  CHECK(m->name() == "counter");
  CHECK(m->due(0));
  CHECK_FALSE(m->due(1));
  Observation obs;
  obs.frame_id = 7;
  auto out = m->perceive({obs, nullptr, 0.0, 4});
  REQUIRE(out.ok());
  CHECK(out.value().objects.at(0).label == "seen at 4");
  CHECK(out.value().source == "counter");
  CHECK(out.value().frame_id == 7);
  auto bad = perception::make_perception("bad", [](const PerceptionContext&) -> PerceptionOutput { throw std::runtime_error("no"); });
  CHECK_FALSE(bad->perceive({obs}).ok());
  CHECK(calls == 1);
  CHECK_THROWS_AS(perception::make_perception("none", {}), LogicError);
}
