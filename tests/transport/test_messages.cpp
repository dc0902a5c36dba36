// The CDR bytes of every ROS 2 message as they leave a Publisher, against bytes derived by
// hand from the .msg field lists: XCDR1 little endian (encapsulation header 00 01 00 00), each
// primitive aligned to its size counted from the end of the header, strings as a uint32 length
// that includes the terminating NUL, sequences as a uint32 count then the elements.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include "droidlet/transport/messages.hpp"
#include "droidlet/transport/transport.hpp"
#include "netns.hpp"

using namespace droidlet::transport;
using Bytes = std::vector<std::uint8_t>;

namespace {

// An encoder written from the .msg layouts (not from any DDS library).
struct Cdr {
  Bytes b{0x00, 0x01, 0x00, 0x00};
  void align(std::size_t n) {
    while ((b.size() - 4) % n) b.push_back(0);
  }
  template <class T>
  void raw(T v) {
    align(sizeof(T));
    std::uint8_t tmp[sizeof(T)];
    std::memcpy(tmp, &v, sizeof(T));  // the test machine is little endian (checked below)
    b.insert(b.end(), tmp, tmp + sizeof(T));
  }
  void u8(std::uint8_t v) { b.push_back(v); }
  void u32(std::uint32_t v) { raw(v); }
  void i32(std::int32_t v) { raw(v); }
  void f64(double v) { raw(v); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  void header(const msg::Header& h) {
    i32(h.stamp.sec);
    u32(h.stamp.nanosec);
    str(h.frame_id);
  }
  void xyz(double x, double y, double z) {
    f64(x);
    f64(y);
    f64(z);
  }
  void quat(const msg::Quaternion& q) {
    f64(q.x);
    f64(q.y);
    f64(q.z);
    f64(q.w);
  }
  void doubles(const std::vector<double>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    for (double d : v) f64(d);
  }
};

// Publishes `m` and takes the bytes that a reader of the same topic received.
template <class T>
Bytes wire_bytes(Participant& p, const std::string& topic, const T& m, T* echoed = nullptr) {
  Publisher<T> pub(p, topic);
  RawSubscriber<T> raw(p, topic);
  Subscriber<T> typed(p, topic);
  REQUIRE(pub.wait_for_readers(2, 5.0));
  CHECK(pub.type_name() == T::kTypeName);
  REQUIRE(pub.write(m));
  REQUIRE(raw.wait(5.0));
  Bytes out;
  REQUIRE(raw.take(out));
  if (echoed) {
    REQUIRE(typed.wait(5.0));
    REQUIRE(typed.take(*echoed));
  }
  return out;
}

// Bytes past the encapsulation header may be padded to 4 by the writer; the header's
// options field then says how many (XCDR1, 7.4.3.4 of DDS-XTypes). Compares the payload.
void check_same(const Bytes& wire, const Bytes& hand) {
  REQUIRE(wire.size() >= 4);
  std::size_t padding = wire[3] & 0x3;
  CHECK(wire[0] == 0x00);
  CHECK(wire[1] == 0x01);  // CDR_LE
  CHECK(wire[2] == 0x00);
  REQUIRE(wire.size() >= 4 + padding);
  Bytes payload(wire.begin() + 4, wire.end() - static_cast<long>(padding));
  Bytes expected(hand.begin() + 4, hand.end());
  CHECK(payload.size() == expected.size());
  CHECK(payload == expected);
  CHECK(padding == (4 - expected.size() % 4) % 4);
}

msg::Header header(const char* frame) {
  msg::Header h;
  h.stamp.sec = 1700000000;
  h.stamp.nanosec = 123456789;
  h.frame_id = frame;
  return h;
}

}  // namespace

TEST_CASE("the test machine is little endian (the hand encoder assumes it)") {
  const std::uint32_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  REQUIRE(first == 1);
}

TEST_CASE("ROS topic names get the rt/ prefix and bad names are rejected") {
  CHECK(ros_topic("/cmd_vel") == "rt/cmd_vel");
  CHECK(ros_topic("camera/image_raw") == "rt/camera/image_raw");
  CHECK_THROWS_WITH(ros_topic(""), Catch::Contains("empty"));
  CHECK_THROWS_WITH(ros_topic("/a//b"), Catch::Contains("//"));
  CHECK_THROWS_WITH(ros_topic("cmd vel"), Catch::Contains("' '"));
  CHECK_THROWS_WITH(ros_topic("odom/"), Catch::Contains("ends with"));
}

TEST_CASE("Twist is 52 bytes: the header and six doubles") {
  test::enter_private_network();
  Participant p(test::loopback(11));
  msg::Twist t;
  t.linear = {0.5, -0.25, 0};
  t.angular = {0, 0, 1.5};
  msg::Twist back;
  Bytes wire = wire_bytes(p, "/cmd_vel", t, &back);
  // Spelled out: 0.5 = 0x3FE0000000000000, -0.25 = 0xBFD0000000000000, 1.5 = 0x3FF8000000000000.
  const Bytes literal = {0x00, 0x01, 0x00, 0x00,
                         0, 0, 0, 0, 0, 0, 0xE0, 0x3F, 0, 0, 0, 0, 0, 0, 0xD0, 0xBF, 0, 0, 0, 0, 0, 0, 0, 0,
                         0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  REQUIRE(wire.size() == 52);
  CHECK(wire == literal);
  Cdr hand;
  hand.xyz(0.5, -0.25, 0);
  hand.xyz(0, 0, 1.5);
  CHECK(hand.b == literal);
  CHECK(back.linear.x == 0.5);
  CHECK(back.angular.z == 1.5);
}

TEST_CASE("String is a length with its NUL, then the characters") {
  test::enter_private_network();
  Participant p(test::loopback(12));
  msg::String s{"hi robot"};
  msg::String back;
  Bytes wire = wire_bytes(p, "/chatter", s, &back);
  Cdr hand;
  hand.str("hi robot");
  check_same(wire, hand.b);
  CHECK(back.data == "hi robot");
}

TEST_CASE("Odometry: header, child frame, pose with covariance, twist with covariance") {
  test::enter_private_network();
  Participant p(test::loopback(13));
  msg::Odometry o;
  o.header = header("odom");
  o.child_frame_id = "base_link";
  o.pose.pose.position = {1, 2, 0};
  o.pose.pose.orientation = {0, 0, 0.3826834323650898, 0.9238795325112867};
  for (int i = 0; i < 36; ++i) o.pose.covariance[i] = i * 0.5;
  o.twist.twist.linear = {0.2, 0, 0};
  o.twist.twist.angular = {0, 0, -0.1};
  o.twist.covariance[35] = 7;
  msg::Odometry back;
  Bytes wire = wire_bytes(p, "/odom", o, &back);
  Cdr hand;
  hand.header(o.header);
  hand.str("base_link");
  hand.xyz(1, 2, 0);
  hand.quat(o.pose.pose.orientation);
  for (double c : o.pose.covariance) hand.f64(c);
  hand.xyz(0.2, 0, 0);
  hand.xyz(0, 0, -0.1);
  for (double c : o.twist.covariance) hand.f64(c);
  check_same(wire, hand.b);
  CHECK(back.child_frame_id == "base_link");
  CHECK(back.header.frame_id == "odom");
  CHECK(back.header.stamp.nanosec == 123456789u);
  CHECK(back.pose.covariance[35] == 17.5);
  CHECK(back.twist.covariance[35] == 7);
}

TEST_CASE("Image: padding after frame_id and after is_bigendian, then the pixel sequence") {
  test::enter_private_network();
  Participant p(test::loopback(14));
  msg::Image im;
  im.header = header("camera");  // "camera\0" = 7 bytes: one byte of padding follows
  im.height = 2;
  im.width = 3;
  im.encoding = "rgb8";
  im.step = 9;
  for (int i = 0; i < 18; ++i) im.data.push_back(static_cast<std::uint8_t>(i * 13));
  msg::Image back;
  Bytes wire = wire_bytes(p, "/camera/image_raw", im, &back);
  Cdr hand;
  hand.header(im.header);
  hand.u32(2);
  hand.u32(3);
  hand.str("rgb8");
  hand.u8(0);
  hand.u32(9);
  hand.u32(18);
  hand.b.insert(hand.b.end(), im.data.begin(), im.data.end());
  check_same(wire, hand.b);
  // The padding is where the .msg layout puts it: frame_id ends at offset 4+8+4+7=23.
  CHECK(hand.b[23] == 0);
  CHECK(back.data == im.data);
  CHECK(back.encoding == "rgb8");
  CHECK(back.step == 9u);
}

TEST_CASE("CameraInfo: distortion vector, fixed K R P arrays, binning and the region of interest") {
  test::enter_private_network();
  Participant p(test::loopback(15));
  msg::CameraInfo ci;
  ci.header = header("camera");
  ci.height = 480;
  ci.width = 640;
  ci.distortion_model = "plumb_bob";
  ci.d = {0.1, -0.2, 0, 0, 0.05};
  ci.k = {500, 0, 320, 0, 500, 240, 0, 0, 1};
  ci.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  ci.p = {500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0};
  ci.binning_x = 1;
  ci.roi = {10, 20, 100, 200, true};
  msg::CameraInfo back;
  Bytes wire = wire_bytes(p, "/camera/camera_info", ci, &back);
  Cdr hand;
  hand.header(ci.header);
  hand.u32(480);
  hand.u32(640);
  hand.str("plumb_bob");
  hand.doubles(ci.d);
  for (double v : ci.k) hand.f64(v);
  for (double v : ci.r) hand.f64(v);
  for (double v : ci.p) hand.f64(v);
  hand.u32(1);
  hand.u32(0);
  hand.u32(10);
  hand.u32(20);
  hand.u32(100);
  hand.u32(200);
  hand.u8(1);
  check_same(wire, hand.b);
  CHECK(back.d == ci.d);
  CHECK(back.k == ci.k);
  CHECK(back.roi.do_rectify);
  CHECK(back.roi.width == 200u);
}

TEST_CASE("JointState: a sequence of names, then three double sequences") {
  test::enter_private_network();
  Participant p(test::loopback(16));
  msg::JointState js;
  js.header = header("");
  js.name = {"pan", "tilt", "gripper"};
  js.position = {0.1, -0.3, 0.02};
  js.velocity = {};
  js.effort = {1.5};
  msg::JointState back;
  Bytes wire = wire_bytes(p, "/joint_states", js, &back);
  Cdr hand;
  hand.header(js.header);
  hand.u32(3);
  for (const auto& n : js.name) hand.str(n);
  hand.doubles(js.position);
  hand.doubles(js.velocity);
  hand.doubles(js.effort);
  check_same(wire, hand.b);
  CHECK(back.name == js.name);
  CHECK(back.position == js.position);
  CHECK(back.velocity.empty());
  CHECK(back.effort == js.effort);
}

TEST_CASE("TFMessage: a sequence of stamped transforms") {
  test::enter_private_network();
  Participant p(test::loopback(17));
  msg::TFMessage tf;
  for (int i = 0; i < 2; ++i) {
    msg::TransformStamped t;
    t.header = header(i == 0 ? "odom" : "base_link");
    t.child_frame_id = i == 0 ? "base_link" : "camera";
    t.transform.translation = {1.0 * i, 2, 3};
    t.transform.rotation = {0, 0, 0, 1};
    tf.transforms.push_back(t);
  }
  msg::TFMessage back;
  Bytes wire = wire_bytes(p, "/tf", tf, &back);
  Cdr hand;
  hand.u32(2);
  for (const auto& t : tf.transforms) {
    hand.header(t.header);
    hand.str(t.child_frame_id);
    hand.xyz(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
    hand.quat(t.transform.rotation);
  }
  check_same(wire, hand.b);
  REQUIRE(back.transforms.size() == 2);
  CHECK(back.transforms[1].child_frame_id == "camera");
  CHECK(back.transforms[1].transform.translation.x == 1.0);
}

TEST_CASE("Time::from_seconds splits seconds and nanoseconds") {
  auto t = msg::Time::from_seconds(12.25);
  CHECK(t.sec == 12);
  CHECK(t.nanosec == 250000000u);
  CHECK(msg::Time::from_seconds(-3).sec == 0);
  CHECK(t.seconds() == Approx(12.25));
}

// --- interop with a second DDS implementation ------------------------------------------------

namespace {

const char* fastdds_peer() {
#ifdef DROIDLET_FASTDDS_PEER
  return DROIDLET_FASTDDS_PEER;
#else
  return nullptr;
#endif
}

// The Twist and Image the Fast DDS peer encodes, encoded here from the same values.
Bytes peer_twist() {
  Cdr c;
  c.xyz(0.5, -0.25, 0);
  c.xyz(0, 0, 1.5);
  return c.b;
}
Bytes peer_image() {
  Cdr c;
  c.i32(42);
  c.u32(7);
  c.str("camera");
  c.u32(2);
  c.u32(3);
  c.str("rgb8");
  c.u8(0);
  c.u32(9);
  c.u32(18);
  for (int i = 0; i < 18; ++i) c.u8(static_cast<std::uint8_t>(i * 13));
  return c.b;
}

Bytes from_hex(const std::string& hex) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

}  // namespace

TEST_CASE("interop: Twist and Image from Fast DDS arrive with every field and the same bytes") {
  const char* peer = fastdds_peer();
  if (!peer) FAIL("the Fast DDS peer was not built: install libfastrtps-dev (Debian) and re-run cmake");
  test::enter_private_network();
  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl(peer, peer, "pub", "41", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  {
    Participant p(test::loopback(41));
    Subscriber<msg::Twist> twist(p, "/cmd_vel");
    Subscriber<msg::Image> image(p, "/camera/image_raw");
    RawSubscriber<msg::Twist> twist_raw(p, "/cmd_vel");
    RawSubscriber<msg::Image> image_raw(p, "/camera/image_raw");
    msg::Twist t;
    msg::Image im;
    Bytes tb, ib;
    REQUIRE(twist.wait(15));
    REQUIRE(twist.take(t));
    REQUIRE(image.wait(15));
    REQUIRE(image.take(im));
    REQUIRE(twist_raw.wait(5));
    REQUIRE(twist_raw.take(tb));
    REQUIRE(image_raw.wait(5));
    REQUIRE(image_raw.take(ib));
    CHECK(t.linear.x == 0.5);
    CHECK(t.linear.y == -0.25);
    CHECK(t.angular.z == 1.5);
    CHECK(im.header.stamp.sec == 42);
    CHECK(im.header.stamp.nanosec == 7u);
    CHECK(im.header.frame_id == "camera");
    CHECK(im.encoding == "rgb8");
    CHECK(im.step == 9u);
    REQUIRE(im.data.size() == 18);
    CHECK(im.data[17] == static_cast<std::uint8_t>(17 * 13));
    CHECK(tb == peer_twist());
    // RTPS carries serialized data in 4-byte units: Fast DDS pads the 66-byte image payload
    // with two zero bytes and, unlike Cyclone, leaves the options byte at 0.
    const Bytes expected = peer_image();
    REQUIRE(ib.size() == (expected.size() + 3) / 4 * 4);
    CHECK(Bytes(ib.begin(), ib.begin() + static_cast<long>(expected.size())) == expected);
    for (std::size_t i = expected.size(); i < ib.size(); ++i) CHECK(ib[i] == 0);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

TEST_CASE("interop: Fast DDS receives libdroidlet's Twist and Image, byte for byte as encoded from the .msg") {
  const char* peer = fastdds_peer();
  if (!peer) FAIL("the Fast DDS peer was not built: install libfastrtps-dev (Debian) and re-run cmake");
  test::enter_private_network();
  int out[2];
  REQUIRE(::pipe(out) == 0);
  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    ::execl(peer, peer, "sub", "42", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  std::string text;
  {
    Participant p(test::loopback(42));
    Publisher<msg::Twist> twist(p, "/cmd_vel");
    Publisher<msg::Image> image(p, "/camera/image_raw");
    REQUIRE(twist.wait_for_readers(1, 15));
    REQUIRE(image.wait_for_readers(1, 15));
    msg::Twist t;
    t.linear = {0.5, -0.25, 0};
    t.angular = {0, 0, 1.5};
    msg::Image im;
    im.header.stamp = {42, 7};
    im.header.frame_id = "camera";
    im.height = 2;
    im.width = 3;
    im.encoding = "rgb8";
    im.step = 9;
    for (int i = 0; i < 18; ++i) im.data.push_back(static_cast<std::uint8_t>(i * 13));
    REQUIRE(twist.write(t));
    REQUIRE(image.write(im));
    char buf[4096];
    ssize_t n;
    while ((n = ::read(out[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  INFO(text);
  auto line = [&](const std::string& name) {
    auto at = text.find(name + " ");
    if (at == std::string::npos) return Bytes{};
    auto end = text.find('\n', at);
    return from_hex(text.substr(at + name.size() + 1, end - at - name.size() - 1));
  };
  check_same(line("cmd_vel"), peer_twist());
  check_same(line("image_raw"), peer_image());
}
