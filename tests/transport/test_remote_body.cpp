// RemoteRobotBody and `droidlet run --body remote`: the wire form of observations, and every
// shared locobot scenario (plus the tree's ground-truth habitat ones) run with the body in a
// child robot-server, whose report must be the in-process report.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/transport/remote_body.hpp"
#include "transport/netns.hpp"

namespace fs = std::filesystem;
using droidlet::Observation;
using nlohmann::json;
using namespace droidlet::transport;

namespace {

struct Output {
  int status = -1;
  std::string out;
};

// Runs the command-line program; stdout comes back, stderr goes to `err_file`.
Output run_cli(const std::vector<std::string>& args, const fs::path& err_file) {
  std::string cmd = std::string("'") + DROIDLET_CLI_PATH + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " 2>'" + err_file.string() + "'";
  Output o;
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  const int st = ::pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path shared_locobot_dir() {
  const char* shared = std::getenv("DROIDLET_SHARED_DIR");
  if (!shared)
    FAIL(
        "DROIDLET_SHARED_DIR is not set: export it to the shared project data (./droidlet test "
        "sets it, "
        "default ../shared beside the checkout); these tests run its scenarios/locobot");
  const fs::path dir = fs::path(shared) / "scenarios" / "locobot";
  if (!fs::is_directory(dir))
    FAIL(dir.string()
         << " does not exist: DROIDLET_SHARED_DIR must point at the shared project data");
  return dir;
}

std::vector<fs::path> scenarios_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && name.find(".expect.") == std::string::npos)
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool camera_mode(const fs::path& file) {
  const json doc = json::parse(slurp(file));
  return doc.contains("world") && doc["world"].value("perception", "ground_truth") == "camera";
}

// Both runs of one scenario; the reports must be equal as text (they have no wall-clock field).
void compare_runs(const fs::path& file, int domain) {
  const fs::path err =
      fs::temp_directory_path() / ("droidlet_remote_" + std::to_string(::getpid()) + ".err");
  INFO("scenario " << file.string());
  const Output local = run_cli({"run", file.string()}, err);
  REQUIRE(local.status == 0);
  const Output remote =
      run_cli({"run", file.string(), "--body", "remote", "--domain", std::to_string(domain)}, err);
  INFO("remote stderr: " << slurp(err));
  REQUIRE(remote.status == 0);
  REQUIRE(!local.out.empty());
  CHECK(json::parse(remote.out) == json::parse(local.out));
  CHECK(remote.out == local.out);
  fs::remove(err);
}

}  // namespace

TEST_CASE("observations go over the wire with every bit, NaN and infinity included") {
  Observation o;
  o.frame_id = 42;
  o.time = 0.1 + 0.2;  // not a short decimal
  droidlet::SelfState s;
  s.position = {1.0 / 3.0, 0, -7.181173539531216};
  s.yaw = std::numeric_limits<double>::quiet_NaN();
  s.pan = std::numeric_limits<double>::infinity();
  s.tilt = -std::numeric_limits<double>::infinity();
  s.holding = "toy";
  o.self = s;
  droidlet::EntityState e;
  e.kind = "human";
  e.name = "bob";
  e.eid = 7;
  e.position = {2, 0, 3};
  e.look_target = Eigen::Vector3d(1e-300, 5, 6);
  o.entities.push_back(e);
  o.extra["objects"] = json::array({{{"name", "cup"}}});
  const Observation back = observation_from_json(json::parse(observation_to_json(o).dump()));
  CHECK(back.frame_id == 42);
  CHECK(back.time == o.time);
  REQUIRE(back.self);
  CHECK(back.self->position == s.position);
  CHECK(std::isnan(back.self->yaw));
  CHECK(back.self->pan == s.pan);
  CHECK(back.self->tilt == s.tilt);
  CHECK(back.self->holding == "toy");
  REQUIRE(back.entities.size() == 1);
  CHECK(back.entities[0].name == "bob");
  CHECK(back.entities[0].eid == 7);
  REQUIRE(back.entities[0].look_target);
  CHECK(*back.entities[0].look_target == *e.look_target);
  CHECK(back.extra == o.extra);
}

TEST_CASE("a malformed observation is a ParseError naming the JSON path") {
  json j = observation_to_json(Observation{});
  j["entities"] = json::array({{{"kind", "human"},
                                {"name", "x"},
                                {"eid", 1},
                                {"position", {1, 2}},
                                {"yaw", 0},
                                {"pitch", 0}}});
  CHECK_THROWS_WITH(observation_from_json(j), Catch::Contains("observation.entities[0].position") &&
                                                  Catch::Contains("[x, y, z]"));
  j = observation_to_json(Observation{});
  j["time"] = "soon";
  CHECK_THROWS_AS(observation_from_json(j), droidlet::ParseError);
  CHECK_THROWS_WITH(observation_from_json(json::array()),
                    Catch::Contains("observation: expected an object"));
  CHECK_THROWS_WITH(wire_double(json(true), "x.y"), Catch::Contains("x.y: expected a number"));
}

TEST_CASE("run --body remote: every shared locobot scenario gives the in-process report") {
  droidlet::transport::test::enter_private_network();
  const auto files = scenarios_in(shared_locobot_dir());
  REQUIRE(files.size() >= 10);  // the shared set has ten; fewer means a broken checkout
  int domain = 60;
  for (const auto& f : files) {
    if (camera_mode(f))
      FAIL(f.string() << " is a camera-mode scenario, which --body remote does not serve yet");
    compare_runs(f, domain++);
  }
}

TEST_CASE(
    "run --body remote: the ground-truth habitat scenarios (mesh scenes) give the in-process "
    "report") {
  droidlet::transport::test::enter_private_network();
  const char* src = std::getenv("DROIDLET_SOURCE_DIR");
  REQUIRE(src != nullptr);
  int domain = 90, n = 0;
  for (const auto& f : scenarios_in(fs::path(src) / "tests" / "scenarios" / "habitat")) {
    if (camera_mode(f)) continue;  // refused with a message: see the next test
    compare_runs(f, domain++);
    ++n;
  }
  CHECK(n >= 6);
}

TEST_CASE(
    "run --body remote: SCOUT explores with the server's body and gives the in-process report") {
  droidlet::transport::test::enter_private_network();
  const char* src = std::getenv("DROIDLET_SOURCE_DIR");
  REQUIRE(src != nullptr);
  // "find the cup" in a world without one: the body explores its whole map before giving up.
  const fs::path file = fs::path(src) / "tests" / "transport" / "scout_explore.json";
  compare_runs(file, 58);
  const fs::path err =
      fs::temp_directory_path() / ("droidlet_remote_scout_" + std::to_string(::getpid()) + ".err");
  const json report =
      json::parse(run_cli({"run", file.string(), "--body", "remote", "--domain", "59"}, err).out);
  fs::remove(err);
  const auto& last = report.at("chats").back();
  CHECK(last.at("text") == "I looked around but I didn't find the cup.");
  CHECK(last.at("step").get<int>() > 100);  // it explored: the body drove around before giving up
}

TEST_CASE("run --body remote refuses a camera-mode world with a message, and a voxel scenario") {
  droidlet::transport::test::enter_private_network();
  const char* src = std::getenv("DROIDLET_SOURCE_DIR");
  REQUIRE(src != nullptr);
  const fs::path err =
      fs::temp_directory_path() / ("droidlet_remote_cam_" + std::to_string(::getpid()) + ".err");
  const fs::path cam =
      fs::path(src) / "tests" / "scenarios" / "locobot" / "camera-look-left-then-colour-lf.json";
  REQUIRE(fs::exists(cam));
  const Output o = run_cli({"run", cam.string(), "--body", "remote", "--domain", "120"}, err);
  CHECK(o.status == 2);
  CHECK_THAT(slurp(err), Catch::Contains("camera perception is not served by --body sim yet"));
  const auto voxel = scenarios_in(fs::path(src) / "tests" / "scenarios" / "voxel");
  REQUIRE(!voxel.empty());
  const Output v = run_cli({"run", voxel.front().string(), "--body", "remote"}, err);
  CHECK(v.status == 2);
  CHECK_THAT(slurp(err), Catch::Contains("--body remote runs locobot and habitat scenarios"));
  fs::remove(err);
}

TEST_CASE(
    "remote body: a robot-server killed with SIGKILL is a lost body and later calls fail at once") {
  droidlet::transport::test::enter_private_network();
  const char* src = std::getenv("DROIDLET_SOURCE_DIR");
  REQUIRE(src != nullptr);
  const std::string world = (fs::path(src) / "examples" / "ros2_robot" / "world.json").string();
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl(DROIDLET_CLI_PATH, DROIDLET_CLI_PATH, "robot-server", "--world", world.c_str(),
            "--lockstep", "--body", "sim", "--domain", "121", "--max-seconds", "60",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  RemoteRobotBody::Config c;
  c.participant = droidlet::transport::test::loopback(121);
  c.timeout = 1;
  RemoteRobotBody body(c);
  body.connect();
  const auto h = body.move_relative(2, 0, 0);
  body.step(0.0);
  body.step(0.1);
  CHECK(body.base_state().z > 0);  // it moved, as the server said
  CHECK(body.poll(h).status == droidlet::lowlevel::CommandStatus::kRunning);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(body.step(0.2), Catch::Contains("robot-server did not answer 'step'"));
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3));
  CHECK(body.lost());
  const auto t1 = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(body.turn(1.0), Catch::Contains("remote body: lost"));
  CHECK(std::chrono::steady_clock::now() - t1 < std::chrono::milliseconds(100));
}
