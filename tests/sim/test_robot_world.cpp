#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "droidlet/core/error.hpp"
#include "droidlet/sim/robot_world.hpp"

using namespace droidlet::sim;
using nlohmann::json;

namespace {
std::string load_error(const json& world, bool allow_scene = true) {
  try {
    RobotWorld::from_json(world, "world", {}, allow_scene);
  } catch (const droidlet::ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("robot_world: from_json reads the spec's world with defaults") {
  const json j = json::parse(R"({
    "bounds": [[-5, -4], [6, 7]],
    "obstacles": [{"from": [1, 1], "to": [2, 3], "height": 0.5}],
    "objects": [{"name": "toy", "at": [2, 0, 4], "size": [0.2, 0.2, 0.2], "colour": "yellow",
                 "tags": ["toy"], "graspable": true},
                {"name": "chair", "at": [-2, 0, 2]}],
    "humans": [{"name": "speaker", "at": [-3, 0, 2], "yaw": 1.0, "look_at": [0, 0, 0]}],
    "agent": {"at": [0.5, 0, -1], "yaw": 0.3, "pan": 0.2, "tilt": -0.1},
    "perception": "camera"})");
  RobotWorld w = RobotWorld::from_json(j);
  CHECK(w.bounds_min() == Eigen::Vector2d(-5, -4));
  CHECK(w.obstacles().size() == 1);
  CHECK(w.obstacles()[0].height == 0.5);
  REQUIRE(w.object("toy"));
  CHECK(w.object("toy")->graspable);
  CHECK(w.object("chair")->size == Eigen::Vector3d(0.3, 0.3, 0.3));
  CHECK_FALSE(w.object("chair")->graspable);
  REQUIRE(w.human("speaker"));
  CHECK(w.human("speaker")->look_at->isApprox(Eigen::Vector3d::Zero()));
  CHECK(w.agent().base.x == 0.5);
  CHECK(w.agent().base.yaw == Approx(0.3));
  CHECK(w.agent().pan == Approx(0.2));
  CHECK(w.perception() == PerceptionMode::kCamera);
  CHECK(RobotWorld::from_json(json::object()).perception() == PerceptionMode::kGroundTruth);
  CHECK(w.kind_of(w.object("toy")->id) == "object");
  CHECK(w.name_of(w.human("speaker")->id) == "speaker");
}

TEST_CASE("robot_world: from_json errors name the JSON path") {
  CHECK_THAT(load_error({{"colour", "red"}}), Catch::StartsWith("world.colour: unknown key"));
  CHECK_THAT(load_error({{"objects", {{{"name", "a"}, {"at", {1, 0, 1}}, {"sise", {1, 1, 1}}}}}}),
             Catch::StartsWith("world.objects[0].sise: unknown key"));
  CHECK_THAT(load_error({{"objects", {{{"name", "a"}, {"at", {1, 0}}}}}}),
             Catch::StartsWith("world.objects[0].at: expected 3 numbers"));
  CHECK_THAT(load_error({{"objects", {{{"name", "a"}, {"at", {1, "x", 0}}}}}}),
             Catch::StartsWith("world.objects[0].at[1]: expected a number"));
  CHECK_THAT(load_error({{"objects", {{{"name", "a"}, {"at", {11, 0, 0}}}}}}),
             Catch::StartsWith("world.objects[0].at: (11, 0) is outside the bounds"));
  CHECK_THAT(load_error({{"objects", {{{"at", {1, 0, 0}}}}}}),
             Catch::StartsWith("world.objects[0].name: required key is missing"));
  CHECK_THAT(load_error({{"objects", {{{"name", "a"}, {"at", {1, 0, 1}}, {"graspable", "yes"}}}}}),
             Catch::StartsWith("world.objects[0].graspable: expected boolean"));
  CHECK_THAT(load_error({{"obstacles", {{{"from", {1, 1}}, {"to", {2, 20}}}}}}),
             Catch::StartsWith("world.obstacles[0].to: (2, 20) is outside the bounds"));
  CHECK_THAT(load_error({{"humans", {{{"name", "h"}, {"at", {0, 0, 0}}}, {{"name", "h"}}}}}),
             Catch::StartsWith("world.humans[1].name: duplicate human name 'h'"));
  CHECK_THAT(load_error({{"perception", "lidar"}}), Catch::StartsWith("world.perception: expected \"ground_truth\", \"camera\" or \"models\", got \"lidar\""));
  CHECK_THAT(load_error({{"agent", {{"at", {0, 0, 30}}}}}), Catch::StartsWith("world.agent.at: (0, 30) is outside"));
  CHECK_THAT(load_error({{"bounds", {{0, 0}, {-1, 1}}}}), Catch::StartsWith("world.bounds: the upper corner"));
  CHECK_THAT(load_error({{"scene", "x.obj"}}, false), Catch::StartsWith("world.scene: unknown key"));
  CHECK_THAT(load_error({{"scene", "no/such/file.obj"}}), Catch::StartsWith("world.scene: scene mesh not found"));
}

TEST_CASE("robot_world: the base moves at most 0.25 m and 0.5 rad per step") {
  RobotWorld w;
  auto r = w.step_base(1.0, 0, 2.0);
  CHECK(r.turned == Approx(0.5));
  CHECK(r.moved == Approx(0.25));
  CHECK(w.agent().base.yaw == Approx(0.5));
  CHECK(w.agent().base.x == Approx(0.25 * std::sin(0.5)));
  CHECK(w.agent().base.z == Approx(0.25 * std::cos(0.5)));
}

TEST_CASE("robot_world: moving into a wall stops the base at the wall") {
  RobotWorld w;
  w.add_obstacle({-2, 1}, {2, 1.2}, 1.0);
  BaseStepResult last;
  for (int i = 0; i < 10; ++i) last = w.step_base(0.25, 0, 0);
  CHECK(last.blocked);
  CHECK(last.blocker == "an obstacle");
  CHECK(w.agent().base.z == Approx(0.8).margin(0.011));
  CHECK(w.agent().base.z <= 0.8);
  CHECK(w.base_free(w.agent().base.x, w.agent().base.z));
  // The world's edge also stops it.
  RobotWorld edge;
  edge.set_bounds({-1, -1}, {1, 1});
  for (int i = 0; i < 10; ++i) last = edge.step_base(0.25, 0, 0);
  CHECK(last.blocker == "the world's edge");
  CHECK(edge.agent().base.z == Approx(0.8).margin(0.011));
}

TEST_CASE("robot_world: grasp respects the reach and graspability, the object follows, drop puts it down") {
  RobotWorld w;
  RobotObject toy;
  toy.name = "toy";
  toy.at = {0, 0, 0.9};
  toy.size = {0.2, 0.2, 0.2};
  toy.graspable = true;
  w.add_object(toy);
  RobotObject chair;
  chair.name = "chair";
  chair.at = {-0.7, 0, 0};
  chair.size = {0.4, 0.8, 0.4};
  w.add_object(chair);

  auto far = w.grasp({0, 0.1, 0.9});  // nearest point 0.8 m away
  REQUIRE_FALSE(far.ok());
  CHECK(far.error().code == droidlet::ErrorCode::kOutOfReach);
  CHECK_THAT(far.error().message, Catch::Contains("out of reach"));
  auto heavy = w.grasp({-0.7, 0.4, 0});
  REQUIRE_FALSE(heavy.ok());
  CHECK(heavy.error().message == "the chair cannot be picked up");
  auto nothing = w.grasp({5, 0, 5});
  CHECK(nothing.error().code == droidlet::ErrorCode::kNotFound);

  w.step_base(0.25, 0, 0);  // now 0.55 m from the toy's near face: within 0.6 m
  CHECK(w.reach_distance(*w.object("toy")) == Approx(0.55));
  auto got = w.grasp({0, 0.1, 0.9});
  REQUIRE(got.ok());
  CHECK(*got == "toy");
  CHECK(w.report_json()["agent"]["holding"] == "toy");
  // Carried: it moves with the base and no longer blocks it.
  for (int i = 0; i < 8; ++i) w.step_base(0.25, 0, 0);
  w.step();
  CHECK(w.agent().base.z == Approx(2.25));
  CHECK(w.object("toy")->at.z() == Approx(2.25 + 0.3));
  auto dropped = w.drop();
  REQUIRE(dropped.ok());
  CHECK(w.object("toy")->at.y() == 0);
  CHECK(w.object("toy")->at.z() > 2.25 + 0.2);
  CHECK(w.report_json()["agent"]["holding"].is_null());
  CHECK(w.drop().error().message == "I am not holding anything");
  // Dropped objects block again.
  CHECK_FALSE(w.base_free(w.object("toy")->at.x(), w.object("toy")->at.z()));
}

TEST_CASE("robot_world: report_json lists agent, humans and objects") {
  RobotWorld w;
  RobotHuman h;
  h.name = "speaker";
  h.at = {1, 0, 2};
  w.add_human(h);
  w.move_human("speaker", Eigen::Vector3d(2, 0, 2), Eigen::Vector3d(2, 1, 5));
  const json r = w.report_json();
  CHECK(r["agent"]["at"] == json({0.0, 0.0, 0.0}));
  CHECK(r["humans"][0]["name"] == "speaker");
  CHECK(r["humans"][0]["at"] == json({2.0, 0.0, 2.0}));
  CHECK(w.human("speaker")->yaw == Approx(0.0));
  CHECK_THROWS_WITH(w.move_human("nobody", std::nullopt, std::nullopt), "no human called 'nobody'");
}

TEST_CASE("robot_world: every shared locobot scenario world loads") {
  const char* shared = std::getenv("DROIDLET_SHARED_DIR");
  if (!shared) {
    FAIL("DROIDLET_SHARED_DIR is not set: export it to the shared project data (./droidlet test sets it, default ../shared beside the checkout)");
  }
  const std::filesystem::path dir = std::filesystem::path(shared) / "scenarios" / "locobot";
  int loaded = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".json" || name.find(".expect.") != std::string::npos) continue;
    std::ifstream in(e.path());
    const json scenario = json::parse(in);
    INFO(name);
    const RobotWorld w = RobotWorld::from_json(scenario.value("world", json::object()), "world",
                                               e.path().parent_path(), scenario.value("agent", "") == "habitat");
    CHECK(w.base_free(w.agent().base.x, w.agent().base.z));
    ++loaded;
  }
  CHECK(loaded > 0);
}

TEST_CASE("robot_world: a base placed overlapping an obstacle may leave it but not enter another") {
  RobotWorld w;
  w.add_obstacle({-1, 0.1}, {1, 0.5}, 1.0);   // overlaps the start disc
  w.add_obstacle({-1, -1.2}, {1, -1.0}, 1.0); // behind
  RobotAgent facing_back;
  facing_back.base.yaw = M_PI;  // facing -z
  w.set_agent(facing_back);
  BaseStepResult r;
  for (int i = 0; i < 8; ++i) r = w.step_base(0.25, 0, 0);
  CHECK(r.blocked);
  CHECK(w.agent().base.z == Approx(-0.8).margin(0.011));
}

namespace {
// Sets an environment variable for one scope and restores it after.
struct ScopedEnv {
  std::string name;
  std::optional<std::string> old;
  ScopedEnv(std::string n, const std::optional<std::string>& value) : name(std::move(n)) {
    if (const char* v = std::getenv(name.c_str())) old = v;
    if (value) setenv(name.c_str(), value->c_str(), 1);
    else unsetenv(name.c_str());
  }
  ~ScopedEnv() {
    if (old) setenv(name.c_str(), old->c_str(), 1);
    else unsetenv(name.c_str());
  }
};

// A folder with one small PNG photo and one file that is not an image.
std::filesystem::path photo_folder() {
  const auto dir = std::filesystem::temp_directory_path() / "droidlet_test_photos";
  std::filesystem::create_directories(dir);
  // A 1 x 1 red PNG, written byte for byte.
  static const unsigned char kPng[] = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
      0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x02, 0x00, 0x00, 0x00, 0x90, 0x77, 0x53, 0xde, 0x00, 0x00, 0x00,
      0x0c, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8, 0xcf, 0xc0, 0x00, 0x00, 0x03, 0x01, 0x01, 0x00, 0xc9,
      0xfe, 0x92, 0xef, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  std::ofstream(dir / "red.png", std::ios::binary).write(reinterpret_cast<const char*>(kPng), sizeof kPng);
  std::ofstream(dir / "notes.jpg") << "not an image";
  return dir;
}
}  // namespace

TEST_CASE("robot_world: billboards load their photo from the photo folder, bad ones name the JSON path") {
  const auto dir = photo_folder();
  ScopedEnv env("DROIDLET_PHOTO_DIR", dir.string());
  const json ok = json::parse(R"({
    "billboards": [{"photo": "red.png", "at": [1, 0, 2], "size": [0.8, 1.2], "yaw": 3.0}]
  })");
  const RobotWorld w = RobotWorld::from_json(ok);
  REQUIRE(w.billboards().size() == 1);
  const RobotBillboard& b = w.billboards()[0];
  CHECK(b.image.width == 1);
  CHECK(b.image.at<std::uint8_t>(0, 0, 0) == 255);  // red stays red: the photo is RGB, not BGR
  CHECK(b.image.at<std::uint8_t>(0, 0, 2) == 0);
  CHECK(b.size.y() == 1.2);
  CHECK(w.kind_of(b.id) == "billboard");
  // It stands in the way of the base.
  CHECK_FALSE(w.base_free(1, 2));

  auto with = [](const char* entry) { return json::parse(std::string(R"({"billboards": [)") + entry + "]}"); };
  CHECK_THAT(load_error(with(R"({"photo": "missing.jpg", "at": [0, 0, 1], "size": [1, 1]})")),
             Catch::Contains("world.billboards[0].photo") && Catch::Contains("not in the photo folder"));
  CHECK_THAT(load_error(with(R"({"photo": "notes.jpg", "at": [0, 0, 1], "size": [1, 1]})")),
             Catch::Contains("world.billboards[0].photo") && Catch::Contains("cannot read the photo"));
  CHECK_THAT(load_error(with(R"({"photo": "../red.png", "at": [0, 0, 1], "size": [1, 1]})")),
             Catch::Contains("world.billboards[0].photo") && Catch::Contains("inside the photo folder"));
  CHECK_THAT(load_error(with(R"({"photo": "red.png", "at": [0, 0, 1], "size": [1, 0]})")),
             Catch::Contains("world.billboards[0].size") && Catch::Contains("width and height"));
  CHECK_THAT(load_error(with(R"({"photo": "red.png", "at": [0, 0, 1], "size": [1, 1, 1]})")),
             Catch::Contains("world.billboards[0].size") && Catch::Contains("expected 2 numbers"));
  CHECK_THAT(load_error(with(R"({"photo": "red.png", "at": [0, 0, 1]})")),
             Catch::Contains("world.billboards[0].size") && Catch::Contains("required"));
  CHECK_THAT(load_error(with(R"({"photo": "red.png", "at": [0, 0, 1], "size": [1, 1], "scale": 2})")),
             Catch::Contains("world.billboards[0].scale"));
  CHECK_THAT(load_error(with(R"({"photo": "red.png", "at": [50, 0, 1], "size": [1, 1]})")),
             Catch::Contains("world.billboards[0].at"));
  {
    ScopedEnv unset("DROIDLET_PHOTO_DIR", std::nullopt);
    CHECK_THAT(load_error(with(R"({"photo": "red.png", "at": [0, 0, 1], "size": [1, 1]})")),
               Catch::Contains("DROIDLET_PHOTO_DIR") && Catch::Contains("not set"));
    CHECK(load_error(json::parse(R"({"billboards": []})")) == "no error");  // no billboard, no folder needed
  }
  CHECK_THAT(load_error(json::parse(R"({"perception": "eyes"})")), Catch::Contains("\"models\""));
  CHECK(RobotWorld::from_json(json::parse(R"({"perception": "models"})")).perception() == PerceptionMode::kModels);
}
