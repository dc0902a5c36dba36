// RemotePerceptionModule and `droidlet perception-worker`: a module in another process gives the
// local module's output for the same frame, one frame in flight, dropped frames counted.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/perception/tracking.hpp"
#include "droidlet/transport/remote_perception.hpp"
#include "transport/netns.hpp"

using namespace droidlet;
using namespace droidlet::transport;
using nlohmann::json;

namespace {

// A 160x120 frame: grey, with a saturated red square and depth 2 m everywhere.
RgbdFrame red_square_frame() {
  RgbdFrame f;
  f.rgb = Image::make(160, 120, 3, PixelType::kU8);
  f.depth = Image::make(160, 120, 1, PixelType::kF32);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const bool red = x >= 60 && x < 100 && y >= 40 && y < 80;
      f.rgb.at<std::uint8_t>(x, y, 0) = red ? 220 : 120;
      f.rgb.at<std::uint8_t>(x, y, 1) = red ? 20 : 120;
      f.rgb.at<std::uint8_t>(x, y, 2) = red ? 20 : 120;
      f.depth.at<float>(x, y) = 2.0f;
    }
  f.intrinsics = {100, 100, 80, 60, 160, 120};
  return f;
}

struct Worker {
  pid_t pid = -1;
  Worker(int domain, const std::string& id) {
    pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      const std::string d = std::to_string(domain);
      ::execl(DROIDLET_CLI_PATH, DROIDLET_CLI_PATH, "perception-worker", "--module",
              "perception/colour_blobs", "--id", id.c_str(), "--domain", d.c_str(), "--max-seconds",
              "60", static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Worker() {
    ::kill(pid, SIGTERM);
    ::waitpid(pid, nullptr, 0);
  }
};

}  // namespace

TEST_CASE("perception outputs go over the wire with every field the writer uses") {
  perception::PerceptionOutput o;
  o.frame_id = 9;
  o.source = "blobs";
  perception::ObjectPercept p;
  p.label = "red blob";
  p.confidence = 0.1 + 0.2;
  p.position = {1.0 / 3, 0, 2};
  p.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 3));
  p.box = perception::Box2{1, 2, 3, 4};
  p.colour = "red";
  p.tags = {"_graspable"};
  p.feature = {0.5f, 0.25f};
  p.track_id = 4;
  o.objects.push_back(p);
  EntityState e;
  e.kind = "human";
  e.name = "bob";
  o.entities.push_back(e);
  o.extra["k"] = 1;
  const auto back = perception_output_from_json(json::parse(perception_output_to_json(o).dump()));
  CHECK(back.frame_id == 9);
  CHECK(back.source == "blobs");
  REQUIRE(back.objects.size() == 1);
  CHECK(back.objects[0].label == "red blob");
  CHECK(back.objects[0].confidence == p.confidence);
  CHECK(back.objects[0].position == p.position);
  REQUIRE(back.objects[0].bounds);
  CHECK(back.objects[0].bounds->max() == p.bounds->max());
  REQUIRE(back.objects[0].box);
  CHECK(back.objects[0].box->x1 == 3);
  CHECK(back.objects[0].feature == p.feature);
  CHECK(back.objects[0].track_id == 4);
  REQUIRE(back.entities.size() == 1);
  CHECK(back.entities[0].name == "bob");
  CHECK(back.extra == o.extra);

  json bad = perception_output_to_json(o);
  bad["objects"][0]["tags"] = "red";
  CHECK_THROWS_WITH(perception_output_from_json(bad),
                    Catch::Contains("result.objects[0].tags: expected an array of strings"));
  bad = perception_output_to_json(o);
  bad["entities"][0].erase("eid");
  CHECK_THROWS_WITH(perception_output_from_json(bad),
                    Catch::Contains("result.entities[0].eid: missing"));
  CHECK_THROWS_AS(perception_topic("two words", "result"), ConfigError);
}

TEST_CASE(
    "perception-worker: the remote module gives the local module's output, counting dropped "
    "frames") {
  transport::test::enter_private_network();
  constexpr int kDomain = 131;
  Worker worker(kDomain, "blobs");
  RemotePerceptionModule::Config c;
  c.participant = transport::test::loopback(kDomain);
  c.module = "blobs";
  RemotePerceptionModule remote("remote_blobs", c);

  ComponentRegistry reg = ComponentRegistry::with_builtins();
  perception::register_components(reg);
  ComponentArgs ca;
  ca.registry = &reg;
  ca.name = "local";
  auto local = perception::make_inner_module({{"type", "perception/colour_blobs"}}, ca, "local");

  Observation obs;
  obs.rgbd = red_square_frame();
  const auto expected = local->perceive({obs, nullptr, 0, 0});
  REQUIRE(expected.ok());
  REQUIRE(!expected->objects.empty());  // the local module sees the square: a fair comparison

  // Agent steps: one frame per step, bounded; the worker answers within a few steps.
  std::optional<perception::PerceptionOutput> got;
  std::uint64_t step = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!got && std::chrono::steady_clock::now() < end) {
    obs.frame_id = ++step;
    auto out = remote.perceive({obs, nullptr, 0.1 * step, step});
    REQUIRE(out.ok());
    if (!out->empty())
      got = *out;
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a step's worth of agent time
  }
  REQUIRE(got);
  INFO("worker error: " << remote.last_error());
  CHECK(remote.stats().completed == 1);
  CHECK(remote.stats().failed == 0);
  CHECK(got->frame_id >= 1);
  CHECK(got->frame_id < step);  // computed from an earlier frame: asynchronous
  REQUIRE(got->objects.size() == expected->objects.size());
  for (std::size_t i = 0; i < got->objects.size(); ++i) {
    CHECK(got->objects[i].label == expected->objects[i].label);
    CHECK(got->objects[i].colour == expected->objects[i].colour);
    CHECK(got->objects[i].position.isApprox(expected->objects[i].position));
  }
  // One frame in flight: every frame sent was answered, lost (sent before the worker matched:
  // given up after result_timeout) or is out now; every other step's frame was dropped.
  const auto& st = remote.stats();
  CHECK(st.submitted == st.completed + st.failed + st.lost + (remote.busy() ? 1 : 0));
  CHECK(remote.stats().dropped == step - remote.stats().submitted);
  CHECK(remote.stats().last_latency > 0);
}

TEST_CASE("perception-worker answers a malformed frame with the reason and goes on") {
  transport::test::enter_private_network();
  constexpr int kDomain = 132;
  Worker worker(kDomain, "blobs");
  RemotePerceptionModule::Config c;
  c.participant = transport::test::loopback(kDomain);
  c.module = "blobs";
  RemotePerceptionModule remote("remote_blobs", c);
  Observation obs;
  RgbdFrame f = red_square_frame();
  f.rgb = Image::make(160, 120, 1,
                      PixelType::kU16);  // not rgb8: sent as such, the worker must refuse the size
  obs.rgbd = f;
  std::uint64_t step = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (remote.stats().failed == 0 && std::chrono::steady_clock::now() < end) {
    obs.frame_id = ++step;
    REQUIRE(remote.perceive({obs, nullptr, 0.1 * step, step}).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  CHECK(remote.stats().failed == 1);
  CHECK_THAT(remote.last_error(), Catch::Contains("color: step"));
  // The next good frame is computed.
  obs.rgbd = red_square_frame();
  const std::uint64_t before = remote.stats().completed;
  while (remote.stats().completed == before && std::chrono::steady_clock::now() < end) {
    obs.frame_id = ++step;
    REQUIRE(remote.perceive({obs, nullptr, 0.1 * step, step}).ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  CHECK(remote.stats().completed == before + 1);
}
