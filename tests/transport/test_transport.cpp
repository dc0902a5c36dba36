// The transport between processes on loopback: round trips, QoS matching, liveliness loss of
// a killed writer process, reused receive buffers, malformed samples and bad configuration.
#include <catch2/catch.hpp>

#include <dds/dds.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include <nlohmann/json.hpp>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/transport/transport.hpp"
#include "netns.hpp"
#include "ros2.h"

using namespace droidlet::transport;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Runs `body` in a forked child (before the parent touches DDS) and returns its pid.
template <class F>
pid_t spawn(F body) {
  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    int rc = 1;
    try {
      rc = body();
    } catch (...) {
      rc = 3;
    }
    ::_exit(rc);
  }
  return pid;
}

int wait_child(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace

TEST_CASE("a Twist goes from one process to another and an answer comes back") {
  test::enter_private_network();
  const int domain = 21;
  pid_t child = spawn([&] {
    Participant p(test::loopback(domain));
    Subscriber<msg::Twist> in(p, "/cmd_vel");
    Publisher<msg::Odometry> out(p, "/odom");
    auto start = Clock::now();
    msg::Twist t;
    while (seconds_since(start) < 10) {
      if (in.wait(0.1) && in.take(t)) {
        msg::Odometry o;
        o.twist.twist = t;
        o.child_frame_id = "echo";
        out.wait_for_readers(1, 5);
        out.write(o);
        return 0;
      }
    }
    return 1;
  });
  Participant p(test::loopback(domain));
  Publisher<msg::Twist> cmd(p, "cmd_vel");
  Subscriber<msg::Odometry> odom(p, "odom");
  REQUIRE(cmd.wait_for_readers(1, 5));
  msg::Twist t;
  t.linear.x = 0.3;
  t.angular.z = -0.7;
  REQUIRE(cmd.write(t));
  REQUIRE(odom.wait(5));
  msg::Odometry o;
  REQUIRE(odom.take(o));
  CHECK(o.child_frame_id == "echo");
  CHECK(o.twist.twist.linear.x == 0.3);
  CHECK(o.twist.twist.angular.z == -0.7);
  CHECK(wait_child(child) == 0);
}

TEST_CASE("QoS: a reliable reader does not match a best-effort writer, best effort matches both") {
  test::enter_private_network();
  Participant p(test::loopback(22));
  Publisher<msg::String> best_effort(p, "/scan_like", Qos::sensor_data());
  Subscriber<msg::String> reliable(p, "/scan_like", Qos::ros_default());
  Subscriber<msg::String> sensor(p, "/scan_like", Qos::sensor_data());
  REQUIRE(best_effort.wait_for_readers(1, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(best_effort.matched_readers() == 1);  // only the best-effort reader
  REQUIRE(best_effort.write(msg::String{"frame"}));
  msg::String s;
  REQUIRE(sensor.wait(5));
  CHECK(sensor.take(s));
  CHECK(s.data == "frame");
  CHECK_FALSE(reliable.wait(0.3));

  Publisher<msg::String> reliable_writer(p, "/scan_like", Qos::ros_default());
  REQUIRE(reliable_writer.wait_for_readers(2, 5));  // a reliable writer serves both kinds
}

TEST_CASE("QoS: keep-last depth bounds what a slow reader finds and take_latest keeps the newest") {
  test::enter_private_network();
  Participant p(test::loopback(23));
  Qos q = Qos::ros_default();
  q.depth = 3;
  Publisher<msg::String> pub(p, "/counter", q);
  Subscriber<msg::String> sub(p, "/counter", q);
  REQUIRE(pub.wait_for_readers(1, 5));
  for (int i = 0; i < 10; ++i) REQUIRE(pub.write(msg::String{std::to_string(i)}));
  REQUIRE(sub.wait(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::vector<std::string> got;
  msg::String s;
  while (sub.take(s)) got.push_back(s.data);
  CHECK(got == std::vector<std::string>{"7", "8", "9"});
  for (int i = 10; i < 13; ++i) REQUIRE(pub.write(msg::String{std::to_string(i)}));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(sub.take_latest(s));
  CHECK(s.data == "12");
  CHECK_FALSE(sub.take(s));
}

TEST_CASE("liveliness: a writer process killed with SIGKILL is noticed within a second") {
  test::enter_private_network();
  const int domain = 24;
  pid_t child = spawn([&] {
    Participant p(test::loopback(domain));
    Publisher<msg::Odometry> odom(p, "/odom", Qos::ros_default().with_lease(0.3));
    auto start = Clock::now();
    msg::Odometry o;
    while (seconds_since(start) < 20) {
      odom.write(o);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return 0;
  });
  Participant p(test::loopback(domain));
  Subscriber<msg::Odometry> odom(p, "/odom");
  std::atomic<int> calls{0};
  odom.on_writer_lost([&](int) { ++calls; });
  REQUIRE(odom.wait_for_writers(1, 5));
  REQUIRE(odom.wait(5));
  CHECK(odom.writers_lost() == 0);
  ::kill(child, SIGKILL);
  auto killed = Clock::now();
  while (odom.writers_lost() == 0 && seconds_since(killed) < 5)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  double noticed = seconds_since(killed);
  CHECK(odom.writers_lost() == 1);
  CHECK(calls == 1);
  CHECK(odom.alive_writers() == 0);
  CHECK(noticed < 1.0);
  INFO("noticed after " << noticed << " s");
  CHECK(wait_child(child) == -SIGKILL);
}

TEST_CASE("frames: 640x480 RGB arrives whole, and taking into the same Image reuses its buffer") {
  test::enter_private_network();
  Participant p(test::loopback(25));
  Publisher<msg::Image> pub(p, "/camera/color/image_raw");
  Subscriber<msg::Image> sub(p, "/camera/color/image_raw");
  REQUIRE(pub.wait_for_readers(1, 5));
  msg::Image out;
  out.width = 640;
  out.height = 480;
  out.encoding = "rgb8";
  out.step = 640 * 3;
  out.data.resize(640 * 480 * 3);
  msg::Image in;
  const std::uint8_t* first_buffer = nullptr;
  for (int frame = 0; frame < 5; ++frame) {
    for (std::size_t i = 0; i < out.data.size(); ++i) out.data[i] = static_cast<std::uint8_t>(i * 7 + frame);
    REQUIRE(pub.write(out));
    REQUIRE(sub.wait(5));
    REQUIRE(sub.take(in));
    CHECK(in.data == out.data);
    if (frame == 0) first_buffer = in.data.data();
    CHECK(in.data.data() == first_buffer);  // no fresh megabyte per frame
  }
}

TEST_CASE("malformed samples on a ROS topic are dropped and the reader keeps working") {
  test::enter_private_network();
  Participant p(test::loopback(26));
  Subscriber<msg::Twist> sub(p, "/cmd_vel");
  // A foreign writer whose type is named Twist_ but lays out a string: every sample it sends
  // is too short for a Twist's 48 bytes of doubles.
  dds_topic_descriptor_t forged = std_msgs_msg_dds__String__desc;
  forged.m_typename = "geometry_msgs::msg::dds_::Twist_";
  dds_entity_t part = dds_create_participant(26, nullptr, nullptr);
  REQUIRE(part > 0);
  dds_entity_t topic = dds_create_topic(part, &forged, "rt/cmd_vel", nullptr, nullptr);
  REQUIRE(topic > 0);
  dds_entity_t writer = dds_create_writer(part, topic, nullptr, nullptr);
  REQUIRE(writer > 0);
  REQUIRE(sub.wait_for_writers(1, 5));
  for (const char* text : {"", "x", "short", "0123456789012345678901234567890123456789"}) {
    std_msgs_msg_dds__String_ bad{const_cast<char*>(text)};
    CHECK(dds_write(writer, &bad) == DDS_RETCODE_OK);
  }
  msg::Twist t;
  CHECK_FALSE(sub.wait(0.3));
  CHECK_FALSE(sub.take(t));
  dds_delete(part);

  Publisher<msg::Twist> good(p, "/cmd_vel");
  REQUIRE(good.wait_for_readers(1, 5));
  msg::Twist g;
  g.linear.x = 1;
  REQUIRE(good.write(g));
  REQUIRE(sub.wait(5));
  REQUIRE(sub.take(t));
  CHECK(t.linear.x == 1);
}

TEST_CASE("participant configuration: XML for loopback, strict keys and clear errors") {
  ParticipantConfig c;
  std::string xml = c.to_xml();
  CHECK(xml.find("<AllowMulticast>false</AllowMulticast>") != std::string::npos);
  CHECK(xml.find("<Peer Address=\"127.0.0.1\"/>") != std::string::npos);
  CHECK(xml.find("<FragmentSize>65000B</FragmentSize>") != std::string::npos);
  using droidlet::ConfigError;
  using droidlet::load_config;
  auto load = [](const char* text) { return load_config<ParticipantConfig>(nlohmann::json::parse(text), "transport"); };
  CHECK(load(R"({"domain": 5, "peers": ["10.0.0.2", "10.0.0.3"]})").peers.size() == 2);
  CHECK_THROWS_WITH(load(R"({"domian": 5})"), Catch::Contains("transport.domian"));
  CHECK_THROWS_WITH(load(R"({"domain": 300})"), Catch::Contains("transport.domain"));
  CHECK_THROWS_WITH(load(R"({"peers": []})"), Catch::Contains("multicast is off"));
  CHECK_THROWS_WITH(load(R"({"peers": ["a<b"]})"), Catch::Contains("transport.peers[0]"));
  CHECK_THROWS_WITH(load(R"({"fragment_size": 70000})"), Catch::Contains("fragment_size"));
  CHECK_THROWS_WITH(load(R"({"lease_duration": 0})"), Catch::Contains("lease_duration"));
}

TEST_CASE("a bad topic name is a ParseError naming the name, before anything is created") {
  test::enter_private_network();
  Participant p(test::loopback(27));
  CHECK_THROWS_AS(Publisher<msg::Twist>(p, "cmd vel"), droidlet::ParseError);
  CHECK_THROWS_WITH(Subscriber<msg::Twist>(p, "/a//b"), Catch::Contains("'/a//b'"));
}

TEST_CASE("the LAN participant config in docs/distributed.md loads") {
  std::ifstream in(std::string(DROIDLET_SOURCE_DIR) + "/docs/distributed.md");
  REQUIRE(in);  // the docs are part of the checkout
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto start = text.find("```json\n");
  REQUIRE(start != std::string::npos);
  const auto end = text.find("```", start + 8);
  REQUIRE(end != std::string::npos);
  auto doc = nlohmann::json::parse(text.substr(start + 8, end - start - 8));
  auto c = droidlet::load_config<ParticipantConfig>(doc.at("participant"), "participant");
  CHECK(c.domain == 7);
  CHECK(c.peers.size() == 2);
  CHECK(c.to_xml().find("<Peer Address=\"192.168.1.22\"/>") != std::string::npos);
}

TEST_CASE("security: dds-keys files let two secure processes talk and keep an unsecured one out") {
  test::enter_private_network();
  const std::string dir = (std::filesystem::temp_directory_path() / ("droidlet_dds_keys_" + std::to_string(::getpid()))).string();
  pid_t keys = spawn([&] {
    ::execl(DROIDLET_CLI_PATH, DROIDLET_CLI_PATH, "dds-keys", dir.c_str(), static_cast<char*>(nullptr));
    return 127;
  });
  REQUIRE(wait_child(keys) == 0);
  ParticipantConfig secure = test::loopback(28);
  secure.security_dir = dir;
  secure.security_identity = "robot";
  pid_t robot = spawn([&] {
    Participant p(secure);
    Publisher<msg::String> out(p, "/secret");
    for (int i = 0; i < 200; ++i) {
      out.write(msg::String{"secret"});
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return 0;
  });
  pid_t plain = spawn([&] {
    Participant p(test::loopback(28));
    Publisher<msg::String> out(p, "/secret");
    for (int i = 0; i < 200; ++i) {
      out.write(msg::String{"plain"});
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return 0;
  });
  ParticipantConfig agent = secure;
  agent.security_identity = "agent";
  {
    Participant p(agent);
    Subscriber<msg::String> in(p, "/secret");
    int secret = 0, other = 0;
    const auto start = Clock::now();
    msg::String s;
    while (seconds_since(start) < 6 && secret < 10) {
      if (!in.wait(0.2)) continue;
      while (in.take(s)) (s.data == "secret" ? secret : other)++;
    }
    CHECK(secret >= 10);
    CHECK(other == 0);
  }
  ::kill(robot, SIGKILL);
  ::kill(plain, SIGKILL);
  wait_child(robot);
  wait_child(plain);
  std::filesystem::remove_all(dir);
  CHECK_THROWS_WITH(droidlet::load_config<ParticipantConfig>(nlohmann::json{{"security_dir", dir}}, "transport"),
                    Catch::Contains("transport.security_dir") && Catch::Contains("dds-keys"));
}
