#include <catch2/catch.hpp>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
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

TEST_CASE("a missing zoo model names the fetch command, a bad manifest names its path") {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "droidlet_perception_zoo_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string manifest_path = std::string(DROIDLET_SOURCE_DIR) + "/src/perception/zoo/manifest.json";
  ModelZoo empty(manifest_path, dir / "cache");
  CHECK_FALSE(empty.available("centernet_mobilenetv3"));
  CHECK_THROWS_WITH(empty.path("centernet_mobilenetv3"), Catch::Contains("./droidlet zoo fetch centernet_mobilenetv3"));
  CHECK_THROWS_WITH(empty.entry("yolo"), Catch::Contains("unknown model 'yolo'") && Catch::Contains("movenet_lightning"));
  CHECK_FALSE(empty.verify("faceres").ok);
  {
    std::ofstream(dir / "bad.json") << R"({"version": 1, "models": [{"id": "x", "package": "p", "version": "1",
      "integrity": "sha512-AA", "files": ["a"], "converter": "magic", "output": "x.pb"}]})";
  }
  CHECK_THROWS_WITH(ModelZoo(dir / "bad.json", dir), Catch::Contains("models[0].converter") && Catch::Contains("magic"));
  {
    std::ofstream(dir / "hello.txt") << "hello\n";
  }
  // sha512 of "hello\n", base64: checks our integrity computation against a known value.
  CHECK(file_integrity(dir / "hello.txt") ==
        "sha512-58IrmUxZ2c8rSOVJseJGZmNgRZMNPafBrLKZ0cO3+TH5Sq5B7dosKyB6NuEPi8uNRSI+VIePWzFufOO2vAGWKQ==");
  fs::remove_all(dir);
}

TEST_CASE("every zoo model states its licence question: what is known and, when unclear, what is not") {
  auto zoo = ModelZoo::standard();
  for (const auto& e : zoo.entries()) {
    INFO(e.id);
    CHECK_FALSE(e.licence_known.empty());
    if (e.licence == "unclear") CHECK_FALSE(e.licence_unknown.empty());
  }
  CHECK(zoo.entry("centernet_mobilenetv3").licence == "unclear");
  CHECK(zoo.entry("faceres").licence == "unclear");
  CHECK(zoo.entry("movenet_lightning").licence == "Apache-2.0");
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "droidlet_perception_zoo_licence_test";
  fs::create_directories(dir);
  {
    std::ofstream(dir / "m.json") << R"({"version": 1, "models": [{"id": "x", "package": "p", "version": "1",
      "integrity": "sha512-AA", "files": ["a"], "converter": "copy", "output": "x.onnx", "licence": "unclear"}]})";
  }
  CHECK_THROWS_WITH(ModelZoo(dir / "m.json", dir), Catch::Contains("models[0].licence_unknown"));
  fs::remove_all(dir);
}

TEST_CASE("ChannelScale multiplies each channel plane by its gate, CenterNet's gates use it") {
  perception::detail::register_dnn_layers();
  cv::dnn::LayerParams params;
  params.type = "ChannelScale";
  params.name = "gate";
  cv::Ptr<cv::dnn::Layer> layer = cv::dnn::LayerFactory::createLayerInstance("ChannelScale", params);
  REQUIRE(layer);
  const int xs[] = {1, 3, 2, 2}, ss[] = {1, 3, 1, 1};
  cv::Mat x(4, xs, CV_32F), s(4, ss, CV_32F), y(4, xs, CV_32F);
  for (int i = 0; i < 12; ++i) x.ptr<float>()[i] = static_cast<float>(i + 1);
  const float gates[] = {2.f, 0.f, -0.5f};
  std::copy(gates, gates + 3, s.ptr<float>());
  std::vector<cv::Mat> in{x, s}, out{y}, internals;
  layer->forward(in, out, internals);
  for (int i = 0; i < 12; ++i) CHECK(out[0].ptr<float>()[i] == Approx((i + 1) * gates[i / 4]));
  REQUIRE_MODEL("centernet_mobilenetv3");
  cv::dnn::Net net = perception::detail::read_net(ModelZoo::standard().path("centernet_mobilenetv3").string());
  int gates_found = 0;
  for (const auto& name : net.getLayerNames()) gates_found += net.getLayer(name)->type == "ChannelScale";
  CHECK(gates_found == 9);  // eight squeeze-excite blocks and the head's
}
