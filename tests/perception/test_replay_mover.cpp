#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "droidlet/core/error.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/perception/memory_writer.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/perception/replay_mover.hpp"
#include "droidlet/runtime/agent.hpp"
#include "frames.hpp"
#include "perception/cv_util.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using test_support::blank_frame;

namespace {
namespace fs = std::filesystem;

// Three frames of one box (instance 3) whose pixels widen by a column each frame.
fs::path make_recording(const std::string& name = "droidlet_replay_mover_test") {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  Recorder rec(dir);
  for (int i = 1; i <= 3; ++i) {
    Observation o;
    o.frame_id = static_cast<std::uint64_t>(100 + i);
    o.rgbd = blank_frame(64, 48, static_cast<std::uint32_t>(i));
    o.rgbd->segmentation = Image::make(64, 48, 1, PixelType::kI32);
    cv::rectangle(perception::detail::as_mat(o.rgbd->segmentation, "t"), {10, 10, 8 + i, 8},
                  cv::Scalar(3), cv::FILLED);
    rec.write(o);
  }
  return dir;
}
}  // namespace

TEST_CASE(
    "replay body: an agent built from JSON sees the recording frame by frame, memory through the "
    "registered writer") {
  const fs::path dir = make_recording();
  auto reg = ComponentRegistry::with_builtins();
  perception::register_components(reg);
  REQUIRE(reg.of<lowlevel::LowLevelMover>().contains("perception/replay_mover"));
  REQUIRE(reg.of<OutputWriter>().contains("perception/memory_writer"));
  auto agent = Agent::from_json(
      reg,
      nlohmann::json{
          {"memory", {{"type", "memory/sqlite"}}},
          {"mover",
           {{"type", "perception/replay_mover"},
            {"config", {{"recording", dir.filename().string()}}}}},
          {"perception",
           {{{"type", "perception/segmentation"}, {"config", {{"labels", {{"3", "box"}}}}}}}},
          {"perception_writer",
           {{"type", "perception/memory_writer"}, {"config", {{"dedup", false}}}}}},
      dir.parent_path().string());
  auto* body = dynamic_cast<ReplayMover*>(agent->mover());
  REQUIRE(body);
  CHECK(body->frames() == 3);
  CHECK_FALSE(body->capabilities().base);  // it only observes
  agent->step();
  CHECK(body->position() == 1);
  agent->run(4);  // past the end: the last frame stays
  CHECK(body->finished());
  CHECK(body->position() == 2);
  // The segmentation detector saw instance 3 in every frame; keyed by its id it is one node.
  const auto ids = agent->memory()->nodes_of_kind(memory::NodeKind::kDetectedObject);
  REQUIRE(ids.size() == 1);
  CHECK(agent->memory()->get_node(ids[0])->name == "box");
}

TEST_CASE("replay body: a missing recording or config key is a clear error") {
  CHECK_THROWS_WITH(ReplayMover(ReplayMover::Config{"no/such/recording", false}),
                    Catch::Contains("index"));
  auto reg = ComponentRegistry::with_builtins();
  perception::register_components(reg);
  CHECK_THROWS_WITH(
      Agent::from_json(reg, nlohmann::json::parse(
                                R"({"mover": {"type": "perception/replay_mover", "config": {}}})")),
      Catch::Contains("mover.config.recording"));
  CHECK_THROWS_WITH(
      Agent::from_json(
          reg,
          nlohmann::json::parse(
              R"({"mover": {"type": "perception/replay_mover", "config": {"recording": "x", "lop": true}}})")),
      Catch::Contains("mover.config.lop"));
}

TEST_CASE("replay body loops when asked") {
  const fs::path dir = make_recording();
  ReplayMover body(ReplayMover::Config{dir.string(), true});
  Agent agent;
  for (int i = 0; i < 3; ++i) (void)body.observe(agent.context());
  CHECK(body.position() == 0);
  CHECK_FALSE(body.finished());
  const Observation o = body.observe(agent.context());
  CHECK(o.extra["replay_frame"] == 0);
  REQUIRE(o.rgbd);
  CHECK(o.rgbd->segmentation.at<std::int32_t>(12, 12) == 3);
}

TEST_CASE("replay body and memory writer: the docs' agent config") {
  const fs::path dir = make_recording("my_robot_run");
  auto reg = ComponentRegistry::with_builtins();
  perception::register_components(reg);
  const auto config = nlohmann::json::parse(R"({
    "mover": {"type": "perception/replay_mover", "config": {"recording": "my_robot_run"}},
    "perception_writer": {"type": "perception/memory_writer", "config": {"dedup": true}}
  })");
  auto agent = Agent::from_json(reg, config, dir.parent_path().string());
  agent->run(2);
  CHECK(dynamic_cast<ReplayMover*>(agent->mover())->position() == 2);
}
