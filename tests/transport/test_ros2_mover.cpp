// Ros2Mover against a real `droidlet robot-server` child process over DDS (loopback, private
// network namespace): lock-step moves and turns, stop, camera frames, liveliness loss when the
// server is killed with SIGKILL, bad images and bad configuration.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <chrono>
#include <functional>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/core/clock.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/transport/ros2_mover.hpp"
#include "netns.hpp"

using namespace droidlet;
using namespace droidlet::transport;
using lowlevel::CommandStatus;
using WallClock = std::chrono::steady_clock;

namespace {

// A robot-server child on `domain`; killed (SIGKILL) and reaped when the object goes.
struct ServerProcess {
  pid_t pid = -1;
  ServerProcess(int domain, std::vector<std::string> extra, const std::string& log = "") {
    const auto dir = std::filesystem::temp_directory_path() / ("droidlet_ros2_mover_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto world = dir / ("world_" + std::to_string(domain) + ".json");
    std::ofstream(world) << R"({"agent": {"at": [0, 0, 0], "yaw": 0},
                               "objects": [{"name": "cube", "at": [0, 0, 3], "size": [1, 2, 1], "colour": "red"}]})";
    std::vector<std::string> argv = {DROIDLET_CLI_PATH, "robot-server", "--world", world.string(), "--domain",
                                     std::to_string(domain), "--max-seconds", "60"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (!log.empty() && !std::freopen(log.c_str(), "w", stderr)) ::_exit(126);
      std::vector<char*> c;
      for (auto& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      ::execv(c[0], c.data());
      ::_exit(127);
    }
  }
  int kill9() {
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
    return status;
  }
  ~ServerProcess() {
    if (pid > 0) kill9();
  }
};

Ros2Mover::Config config(int domain, bool lockstep) {
  Ros2Mover::Config c;
  c.participant.domain = domain;
  c.lockstep = lockstep;
  return c;
}

// Steps the agent until the command ends (bounded); the number of steps.
int run(runtime::Agent& agent, Ros2Mover& m, lowlevel::MoveHandle h, int max_steps = 400) {
  for (int i = 1; i <= max_steps; ++i) {
    agent.step();
    if (m.poll(h).done()) return i;
  }
  return -1;
}

bool wait_alive(Ros2Mover& m, double timeout) {
  auto start = WallClock::now();
  while (!m.body_alive()) {
    if (std::chrono::duration<double>(WallClock::now() - start).count() > timeout) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace

TEST_CASE("lock-step: a relative move and a turn arrive within tolerance, stop sends zero") {
  test::enter_private_network();
  ServerProcess server(31, {"--lockstep", "--lease", "0.3"});
  auto mover = std::make_shared<Ros2Mover>(config(31, true));
  runtime::Agent agent;
  agent.set_mover(mover);
  agent.step();  // the first step waits for the server and reads its first odometry
  REQUIRE(wait_alive(*mover, 10));
  auto h = mover->move_relative(1.0, 0.5, 0);
  const int steps = run(agent, *mover, h);
  INFO(mover->poll(h).message);
  REQUIRE(mover->poll(h).status == CommandStatus::kSucceeded);
  // Pose2: x is the left of yaw 0, z its forward.
  CHECK(std::hypot(mover->base_state().z - 1.0, mover->base_state().x - 0.5) < 0.06);
  CHECK(steps > 10);  // 1.1 m at <= 0.5 m/s and 0.1 s steps needs more than 20 steps
  auto t = mover->turn(M_PI / 2);
  const double yaw0 = mover->base_state().yaw;
  REQUIRE(run(agent, *mover, t) > 0);
  CHECK(mover->poll(t).status == CommandStatus::kSucceeded);
  CHECK(std::abs(std::remainder(mover->base_state().yaw - yaw0 - M_PI / 2, 2 * M_PI)) < 0.06);
  CHECK(mover->last_command().angular.z == 0);

  auto far = mover->move_relative(5, 0, 0);
  for (int i = 0; i < 5; ++i) agent.step();
  CHECK(mover->last_command().linear.x > 0);
  mover->stop();
  CHECK(mover->poll(far).status == CommandStatus::kCancelled);
  CHECK(mover->last_command().linear.x == 0);
  const Pose2 before = mover->base_state();
  agent.step();
  agent.step();
  CHECK(std::abs(mover->base_state().z - before.z) < 1e-9);
}

TEST_CASE("lock-step camera: RGB + depth frames with the server's intrinsics") {
  test::enter_private_network();
  ServerProcess server(32, {"--lockstep", "--camera", "--size", "64x48"});
  auto mover = std::make_shared<Ros2Mover>(config(32, true));
  runtime::Agent agent;
  agent.set_mover(mover);
  REQUIRE(mover->camera() != nullptr);
  std::optional<RgbdFrame> f;
  for (int i = 0; i < 50 && !f; ++i) {
    agent.step();
    f = mover->get_rgb_depth();
  }
  INFO(mover->image_error());
  REQUIRE(f);
  CHECK(f->rgb.width == 64);
  CHECK(f->rgb.height == 48);
  REQUIRE(!f->depth.empty());
  CHECK(f->intrinsics.fx > 0);
  // The red box (front face 2.5 m ahead, 2 m tall) fills the image centre.
  const int r = f->rgb.at<std::uint8_t>(32, 24, 0), g = f->rgb.at<std::uint8_t>(32, 24, 1), b = f->rgb.at<std::uint8_t>(32, 24, 2);
  INFO("centre pixel " << r << " " << g << " " << b);
  CHECK(r > g + 40);
  CHECK(r > b + 40);
  CHECK(f->depth.at<float>(32, 24) == Approx(2.5).margin(0.15));
}

TEST_CASE("liveliness: killing the robot-server during a move zeroes velocity within a second") {
  test::enter_private_network();
  ServerProcess server(33, {"--rate", "50", "--lease", "0.3"});
  auto mover = std::make_shared<Ros2Mover>(config(33, false));
  runtime::Agent agent;
  agent.set_mover(mover);
  REQUIRE(wait_alive(*mover, 10));
  auto h = mover->move_relative(10, 0, 0);
  for (int i = 0; i < 200 && mover->last_command().linear.x <= 0; ++i) {
    agent.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(mover->last_command().linear.x > 0);
  server.kill9();
  const auto killed = WallClock::now();
  while (mover->last_command().linear.x != 0 && std::chrono::duration<double>(WallClock::now() - killed).count() < 5)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double noticed = std::chrono::duration<double>(WallClock::now() - killed).count();
  INFO("zero velocity after " << noticed << " s");
  CHECK(mover->last_command().linear.x == 0);
  CHECK(noticed < 1.0);
  CHECK_FALSE(mover->body_alive());
  agent.step();
  CHECK(mover->poll(h).status == CommandStatus::kFailed);
  CHECK_THAT(mover->poll(h).message, Catch::Contains("lost the body"));
  CHECK(mover->body_lost_count() == 1);
}

namespace {
bool said(const runtime::Agent& a, const std::string& part) {
  for (const auto& c : a.said())
    if (c.text.find(part) != std::string::npos) return true;
  return false;
}
// Steps `agent` every 5 ms until `done` or `timeout` s; the longest step (s) through `longest`.
bool step_until(runtime::Agent& agent, const std::function<bool()>& done, double timeout, double* longest = nullptr) {
  const auto start = WallClock::now();
  while (!done()) {
    if (std::chrono::duration<double>(WallClock::now() - start).count() > timeout) return false;
    const auto t0 = WallClock::now();
    agent.step();
    const double d = std::chrono::duration<double>(WallClock::now() - t0).count();
    if (longest) *longest = std::max(*longest, d);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}
}  // namespace

TEST_CASE("kill -9 during a move: the agent stops, pauses and says so, and a restarted robot-server is driven again after resume") {
  test::enter_private_network();
  auto server = std::make_unique<ServerProcess>(36, std::vector<std::string>{"--rate", "50", "--lease", "0.3"});
  Ros2Mover::Config c = config(36, false);
  c.rgb = "";
  c.ground_truth = kGroundTruthTopic;
  auto mover = std::make_shared<Ros2Mover>(c);
  REQUIRE(wait_alive(*mover, 10));
  agents::RobotAgent robot(mover, agents::RobotAgentConfig{});
  runtime::Agent& agent = robot.agent();
  agent.set_clock(std::make_shared<SteadyClock>());
  auto task = std::make_shared<agents::BodyCommandTask>(
      "forward", [](lowlevel::LowLevelMover& m) { return m.base()->move_relative(20, 0, 0); });
  agent.tasks().add(agent.context(), task);
  REQUIRE(step_until(agent, [&] { return mover->base_state().z > 0.05; }, 10));
  REQUIRE(mover->last_command().linear.x > 0);

  server->kill9();
  const auto killed = WallClock::now();
  double longest = 0;
  REQUIRE(step_until(agent, [&] { return said(agent, "I lost contact with my body"); }, 5, &longest));
  const double noticed = std::chrono::duration<double>(WallClock::now() - killed).count();
  INFO("noticed after " << noticed << " s; longest agent step " << longest << " s");
  CHECK(noticed < 1.0);
  CHECK(longest < 0.1);  // the agent never waits on the network
  CHECK(mover->last_command().linear.x == 0);
  CHECK(mover->last_command().angular.z == 0);
  CHECK(task->status() == task::TaskStatus::kPaused);
  CHECK(said(agent, "paused what I was doing"));
  CHECK(said(agent, "odometry on /odom stopped"));

  // Nobody there: the agent goes on stepping at its rate, the task stays paused.
  longest = 0;
  step_until(agent, [] { return false; }, 0.3, &longest);
  CHECK(longest < 0.1);
  CHECK(task->status() == task::TaskStatus::kPaused);

  server = std::make_unique<ServerProcess>(36, std::vector<std::string>{"--rate", "50", "--lease", "0.3"});
  REQUIRE(step_until(agent, [&] { return said(agent, "My body is back"); }, 20));
  CHECK(said(agent, "Say \"resume\" to go on"));
  CHECK(mover->body_alive());
  step_until(agent, [] { return false; }, 0.2);
  CHECK(task->status() == task::TaskStatus::kPaused);  // it waits to be told
  CHECK(mover->last_command().linear.x == 0);

  Chat resume;
  resume.speaker = "speaker";
  resume.text = "resume";
  agent.push_chat(resume);
  REQUIRE(step_until(agent, [&] { return mover->last_command().linear.x > 0; }, 5));
  CHECK(task->status() == task::TaskStatus::kRunning);
  CHECK(said(agent, "going on"));
  // The restarted robot moves again under the resumed command.
  const double z0 = mover->base_state().z;
  CHECK(step_until(agent, [&] { return mover->base_state().z > z0 + 0.05; }, 5));
}

TEST_CASE("a second publisher on cmd_vel flooding 10,000 messages/s is dropped with a log line while the agent keeps its loop rate") {
  test::enter_private_network();
  const std::string log = (std::filesystem::temp_directory_path() / ("droidlet_flood_" + std::to_string(::getpid()) + ".log")).string();
  ServerProcess server(37, {"--rate", "50", "--lease", "0.3"}, log);
  Ros2Mover::Config c = config(37, false);
  c.rgb = "";
  c.ground_truth = kGroundTruthTopic;
  auto mover = std::make_shared<Ros2Mover>(c);
  REQUIRE(wait_alive(*mover, 10));
  agents::RobotAgent robot(mover, agents::RobotAgentConfig{});
  runtime::Agent& agent = robot.agent();
  agent.set_clock(std::make_shared<SteadyClock>());
  agent.tasks().add(agent.context(), std::make_shared<agents::BodyCommandTask>(
      "forward", [](lowlevel::LowLevelMover& m) { return m.base()->move_relative(20, 0, 0); }));
  REQUIRE(step_until(agent, [&] { return mover->base_state().z > 0.05; }, 10));
  // The agent's loop rate before the flood (5 ms sleeps between steps, as above).
  auto rate = [&](double seconds, double* longest) {
    const auto t0 = WallClock::now();
    int steps = 0;
    step_until(agent, [&] { ++steps; return false; }, seconds, longest);
    return steps / std::chrono::duration<double>(WallClock::now() - t0).count();
  };
  double calm_longest = 0;
  const double calm = rate(0.5, &calm_longest);

  // A rogue node: spins the base at full speed, 10,000 times a second for a second.
  std::atomic<bool> done{false};
  std::atomic<int> sent{0};
  std::thread rogue([&] {
    Participant p(test::loopback(37));
    Publisher<msg::Twist> out(p, "/cmd_vel");
    if (!out.wait_for_readers(1, 5)) return;
    msg::Twist spin;
    spin.angular.z = 1.0;
    const auto start = WallClock::now();
    for (int i = 0; i < 10000; ++i) {
      std::this_thread::sleep_until(start + std::chrono::microseconds(100 * i));
      if (out.write(spin)) ++sent;
    }
    done = true;
  });
  double flood_longest = 0;
  const auto flood_start = WallClock::now();
  int flood_steps = 0;
  step_until(agent, [&] { ++flood_steps; return done.load(); }, 10, &flood_longest);
  const double flood_rate = flood_steps / std::chrono::duration<double>(WallClock::now() - flood_start).count();
  rogue.join();
  step_until(agent, [] { return false; }, 1.2);  // the server's next flood report
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  INFO("rogue sent " << sent << "; agent steps/s calm " << calm << " (longest " << calm_longest << " s), flooded "
                     << flood_rate << " (longest " << flood_longest << " s); server log:\n" << text);
  CHECK(sent > 5000);
  CHECK_THAT(text, Catch::Contains("dropping cmd_vel from a second publisher"));
  CHECK_THAT(text, Catch::Contains("cmd_vel flood"));
  // The rogue's spin never reached the base: it drove straight on the agent's commands.
  CHECK(std::abs(mover->base_state().yaw) < 0.05);
  CHECK(flood_longest < 0.1);
  CHECK(flood_rate > 0.5 * calm);
  std::filesystem::remove(log);
}

TEST_CASE("a malformed image is refused with the reason and the mover keeps running") {
  test::enter_private_network();
  Ros2Mover::Config c = config(34, false);
  c.sensor_best_effort = false;
  auto mover = std::make_shared<Ros2Mover>(c);
  Participant p(test::loopback(34));
  Publisher<msg::Image> bad(p, c.rgb);
  REQUIRE(bad.wait_for_readers(1, 5));
  msg::Image im;
  im.width = 4;
  im.height = 4;
  im.encoding = "rgb8";
  im.step = 6;  // less than 4 * 3
  im.data.resize(24);
  REQUIRE(bad.write(im));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK_FALSE(mover->get_rgb_depth());
  CHECK_THAT(mover->image_error(), Catch::Contains("step 6"));
  im.step = 12;
  im.data.resize(10);  // shorter than step * height
  REQUIRE(bad.write(im));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK_FALSE(mover->get_rgb_depth());
  CHECK_THAT(mover->image_error(), Catch::Contains("data has 10 bytes"));
  im.encoding = "yuv422";
  im.data.resize(48);
  REQUIRE(bad.write(im));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK_FALSE(mover->get_rgb_depth());
  CHECK_THAT(mover->image_error(), Catch::Contains("'yuv422'"));
  im.encoding = "bgr8";
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(i);
  REQUIRE(bad.write(im));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto f = mover->get_rgb_depth();
  REQUIRE(f);
  CHECK(f->rgb.at<std::uint8_t>(0, 0, 0) == 2);  // bgr8 → rgb
  CHECK(f->rgb.at<std::uint8_t>(0, 0, 2) == 0);
}

TEST_CASE("ros2/mover is registered and its config is strict, with JSON paths") {
  test::enter_private_network();
  ComponentRegistry reg;
  register_components(reg);
  ComponentArgs args;
  args.json_path = "mover.config";
  auto& movers = reg.of<lowlevel::LowLevelMover>("mover");
  CHECK_THROWS_WITH(movers.create("ros2/mover", args, nlohmann::json{{"max_linar", 1}}, "mover.type"), Catch::Contains("mover.config.max_linar"));
  CHECK_THROWS_WITH(movers.create("ros2/mover", args, nlohmann::json{{"odom", "odo m"}}, "mover.type"), Catch::Contains("mover.config.odom"));
  CHECK_THROWS_WITH(movers.create("ros2/mover", args, nlohmann::json{{"max_linear", -1}}, "mover.type"), Catch::Contains("must be > 0"));
  CHECK_THROWS_WITH(movers.create("ros2/mover", args, nlohmann::json{{"participant", {{"domain", 999}}}}, "mover.type"),
                    Catch::Contains("mover.config.participant.domain"));
  auto m = movers.create("ros2/mover", args, nlohmann::json{{"participant", {{"domain", 35}}}, {"rgb", ""}}, "mover.type");
  REQUIRE(m);
  CHECK(m->base() != nullptr);
  CHECK(m->camera() == nullptr);
}

TEST_CASE("the ros2_robot example drives the example world's robot (docs/distributed.md)") {
  test::enter_private_network();
  const std::filesystem::path dir = std::filesystem::path(DROIDLET_SOURCE_DIR) / "examples" / "ros2_robot";
  std::ifstream in(dir / "agent.json");
  REQUIRE(in);  // the example's config is part of the checkout
  nlohmann::json config = nlohmann::json::parse(in);
  config["mover"]["config"]["participant"]["domain"] = 36;  // this test's own domain
  ComponentRegistry reg = ComponentRegistry::with_builtins();
  register_components(reg);
  auto agent = runtime::Agent::from_json(reg, config, dir.string());
  auto* mover = dynamic_cast<Ros2Mover*>(&agent->context().mover());
  REQUIRE(mover);

  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const std::string world = (dir / "world.json").string();
    ::execl(DROIDLET_CLI_PATH, DROIDLET_CLI_PATH, "robot-server", "--world", world.c_str(), "--domain", "36", "--camera",
            "--size", "160x120", "--max-seconds", "60", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  REQUIRE(wait_alive(*mover, 10));
  for (int i = 0; i < 10; ++i) agent->step();
  auto h = mover->move_relative(0.5, 0, 0);
  const auto start = WallClock::now();
  while (!mover->poll(h).done() && std::chrono::duration<double>(WallClock::now() - start).count() < 20) {
    agent->step();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  INFO(mover->poll(h).message);
  CHECK(mover->poll(h).status == CommandStatus::kSucceeded);
  CHECK(mover->base_state().z == Approx(0.5).margin(0.08));
  auto f = mover->get_rgb_depth();
  INFO(mover->image_error());
  REQUIRE(f);
  CHECK(f->rgb.width == 160);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}
