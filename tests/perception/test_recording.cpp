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

TEST_CASE("record and replay keep pixels, pose and chats, modules run on the recording") {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "droidlet_perception_rec_test";
  fs::remove_all(dir);
  {
    Recorder rec(dir);
    for (int i = 1; i <= 3; ++i) {
      Observation o;
      o.frame_id = static_cast<std::uint64_t>(i);
      o.time = 0.1 * i;
      o.rgbd = blank_frame(64, 48, i);
      o.rgbd->segmentation = Image::make(64, 48, 1, PixelType::kI32);
      cv::rectangle(perception::detail::as_mat(o.rgbd->segmentation, "t"), {10, 10, 8 + i, 8}, cv::Scalar(3), cv::FILLED);
      o.self = SelfState{{1, 0, 2}, 0.5, 0.1, 0.2, -0.3, "cup"};
      o.entities.push_back({"human", "bob", 42, {3, 0, 1}, 1.0, 0.0, Eigen::Vector3d(1, 0, 1)});
      o.extra["chats"] = {{{"speaker", "bob"}, {"text", "look at the cup"}}};
      rec.write(o);
    }
    CHECK(rec.written() == 3);
  }
  Replayer rp(dir);
  REQUIRE(rp.size() == 3);
  Observation back = rp.read(1);
  CHECK(back.frame_id == 2);
  CHECK(back.time == Approx(0.2));
  REQUIRE(back.rgbd);
  RgbdFrame orig = blank_frame(64, 48, 2);
  CHECK(cv::norm(perception::detail::as_mat(back.rgbd->rgb, "t"), perception::detail::as_mat(orig.rgb, "t"), cv::NORM_INF) == 0);
  CHECK(back.rgbd->depth.at<float>(5, 5) == 2.0f);
  CHECK(back.rgbd->segmentation.at<std::int32_t>(12, 12) == 3);
  CHECK((back.rgbd->world_from_camera.matrix() - y_up_pose().matrix()).norm() < 1e-12);
  CHECK(back.rgbd->intrinsics.fx == 500);
  REQUIRE(back.self);
  CHECK(back.self->holding == "cup");
  CHECK(back.self->tilt == -0.3);
  REQUIRE(back.entities.size() == 1);
  CHECK(back.entities[0].name == "bob");
  REQUIRE(back.entities[0].look_target);
  CHECK(back.extra["chats"][0]["text"] == "look at the cup");
  SegmentationDetector det(test_support::no_args(), SegmentationDetector::Config{});
  std::vector<int> widths;
  rp.run({&det}, [&](const Observation&, const PerceptionOutput& out) {
    REQUIRE(out.objects.size() == 1);
    widths.push_back(static_cast<int>(out.objects[0].box->width()));
  });
  CHECK(widths == std::vector<int>{9, 10, 11});
  CHECK_THROWS_WITH(Replayer(dir / "nowhere"), Catch::Contains("index.jsonl missing"));
  fs::remove_all(dir);
}
