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

TEST_CASE("a missing zoo model names the fetch command; a bad manifest names its path") {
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
