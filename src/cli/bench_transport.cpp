// `droidlet bench transport`: the DDS transport between two processes on loopback, beside the
// same traffic over plain sockets measured in the same run.
//   small: round trip of a Twist (52 bytes on the wire) vs a 52-byte UDP datagram ping-pong.
//   frames: a 640x480 rgb8 Image + 32FC1 depth Image at 30 Hz, one way; latency from the
//           sender's stamp to the receiver's copy, vs the same bytes over a UNIX stream socket.
//   agent: locobot agent steps per second with its body in another process, beside the same
//          agent with the body in-process. Free-running (the target's mode, a ROS 2 robot's):
//          a child `robot-server` simulates in real time and publishes odom / tf / joint_states,
//          the agent's ros2/mover reads the latest state and publishes cmd_vel without waiting.
//          Lock-step (what `run --body remote` needs for byte-identical reports): one request and
//          reply per agent step and per command, through `robot-server --lockstep --body sim`.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "cli/run_remote.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/core/clock.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/transport/ros2_mover.hpp"
#include "droidlet/transport/transport.hpp"

namespace droidlet::cli {

namespace {

namespace msg = transport::msg;
using Clock = std::chrono::steady_clock;

double now_us() { return std::chrono::duration<double, std::micro>(Clock::now().time_since_epoch()).count(); }

struct Stats {
  double median = 0, p90 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, v.size() * 9 / 10)];
  s.max = v.back();
  return s;
}

bool read_all(int fd, void* buf, std::size_t n) {
  auto* p = static_cast<char*>(buf);
  while (n) {
    ssize_t r = ::read(fd, p, n);
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}
bool write_all(int fd, const void* buf, std::size_t n) {
  auto* p = static_cast<const char*>(buf);
  while (n) {
    ssize_t r = ::write(fd, p, n);
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// The loopback config every process of the bench uses (--socket-buffer, --fragment change it).
transport::ParticipantConfig g_config;
transport::Qos g_frame_qos = transport::Qos::ros_default();  // --sensor-qos: best effort, as camera drivers publish

transport::ParticipantConfig participant(int domain) {
  transport::ParticipantConfig c = g_config;
  c.domain = domain;
  return c;
}

// --- small messages --------------------------------------------------------------------------

std::vector<double> dds_small_rtt(int domain, int n) {
  pid_t child = ::fork();
  if (child == 0) {  // echo
    transport::Participant p(participant(domain));
    transport::Subscriber<msg::Twist> in(p, "/bench/ping");
    transport::Publisher<msg::Twist> out(p, "/bench/pong");
    msg::Twist t;
    const auto end = Clock::now() + std::chrono::seconds(60);
    int echoed = 0;
    while (echoed < n && Clock::now() < end)
      if (in.wait(0.5))
        while (in.take(t)) {
          out.write(t);
          ++echoed;
        }
    ::_exit(0);
  }
  std::vector<double> rtt;
  {
    transport::Participant p(participant(domain));
    transport::Publisher<msg::Twist> out(p, "/bench/ping");
    transport::Subscriber<msg::Twist> in(p, "/bench/pong");
    if (out.wait_for_readers(1, 10) && in.wait_for_writers(1, 10)) {
      msg::Twist t, back;
      for (int i = 0; i < n; ++i) {
        t.linear.x = i;
        const double t0 = now_us();
        out.write(t);
        bool got = false;
        while (!got && in.wait(2.0)) got = in.take(back);
        if (!got) break;
        if (i >= n / 10) rtt.push_back(now_us() - t0);  // 10 % warm-up
      }
    }
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return rtt;
}

std::vector<double> udp_small_rtt(int n) {
  int a = ::socket(AF_INET, SOCK_DGRAM, 0), b = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  ::bind(b, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  ::getsockname(b, reinterpret_cast<sockaddr*>(&addr), &len);
  ::connect(a, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  std::vector<double> rtt;
  pid_t child = ::fork();
  if (child == 0) {
    char buf[64];
    sockaddr_in from{};
    for (int i = 0; i < n; ++i) {
      socklen_t fl = sizeof from;
      ssize_t r = ::recvfrom(b, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (r <= 0) break;
      ::sendto(b, buf, static_cast<std::size_t>(r), 0, reinterpret_cast<sockaddr*>(&from), fl);
    }
    ::_exit(0);
  }
  char buf[52] = {};
  for (int i = 0; i < n; ++i) {
    const double t0 = now_us();
    if (::send(a, buf, sizeof buf, 0) != sizeof buf) break;
    if (::recv(a, buf, sizeof buf, 0) <= 0) break;
    if (i >= n / 10) rtt.push_back(now_us() - t0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(a);
  ::close(b);
  return rtt;
}

// --- frames ----------------------------------------------------------------------------------

constexpr int kW = 640, kH = 480;

void fill_frames(msg::Image& rgb, msg::Image& depth) {
  rgb.width = depth.width = kW;
  rgb.height = depth.height = kH;
  rgb.encoding = "rgb8";
  rgb.step = kW * 3;
  rgb.data.assign(static_cast<std::size_t>(kW) * kH * 3, 0);
  depth.encoding = "32FC1";
  depth.step = kW * 4;
  depth.data.assign(static_cast<std::size_t>(kW) * kH * 4, 0);
  for (std::size_t i = 0; i < rgb.data.size(); ++i) rgb.data[i] = static_cast<std::uint8_t>(i * 31);
}

// Latency (µs) of each rgb+depth pair: sender stamp to the receiver having both copied out.
std::vector<double> dds_frames(int domain, int frames, double hz, int* received) {
  pid_t child = ::fork();
  if (child == 0) {  // the camera
    transport::Participant p(participant(domain));
    transport::Publisher<msg::Image> rgb(p, "/bench/color", g_frame_qos);
    transport::Publisher<msg::Image> depth(p, "/bench/depth", g_frame_qos);
    if (!rgb.wait_for_readers(1, 10) || !depth.wait_for_readers(1, 10)) ::_exit(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    msg::Image r, d;
    fill_frames(r, d);
    auto next = Clock::now();
    for (int i = 0; i < frames; ++i) {
      const double t = now_us();
      r.header.stamp.sec = static_cast<std::int32_t>(t / 1e6);
      r.header.stamp.nanosec = static_cast<std::uint32_t>((t - r.header.stamp.sec * 1e6) * 1e3);
      r.header.frame_id = std::to_string(i);
      d.header = r.header;
      rgb.write(r);
      depth.write(d);
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
      std::this_thread::sleep_until(next);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::_exit(0);
  }
  std::vector<double> lat;
  {
    transport::Participant p(participant(domain));
    transport::Subscriber<msg::Image> rgb(p, "/bench/color", g_frame_qos);
    transport::Subscriber<msg::Image> depth(p, "/bench/depth", g_frame_qos);
    msg::Image r, d;
    bool have_depth = false;  // d holds a depth image not paired yet
    int got = 0;
    const auto end = Clock::now() + std::chrono::duration<double>(frames / hz + 15);
    auto last = Clock::now();
    while (got < frames && Clock::now() < end) {
      if (!rgb.wait(0.5) || !rgb.take(r)) {
        if (g_frame_qos.reliability == transport::Reliability::kBestEffort && got > 0 && Clock::now() - last > std::chrono::seconds(2)) break;  // the camera is done (best effort lost the rest)
        continue;
      }
      last = Clock::now();
      // Its depth image: same frame id (best effort may have lost it, or the colour one before).
      // A newer depth image is kept for the colour image it belongs to.
      bool paired = false;
      // Reliable: it comes (maybe after resends); best effort: it is lost after a while.
      const auto deadline = g_frame_qos.reliability == transport::Reliability::kReliable ? end : Clock::now() + std::chrono::milliseconds(500);
      const int want = std::stoi(r.header.frame_id);
      while (!paired && Clock::now() < deadline) {
        if (!have_depth) {
          if (!depth.take(d)) {
            depth.wait(0.05);
            continue;
          }
          have_depth = true;
        }
        const int id = std::stoi(d.header.frame_id);
        if (id > want) break;  // this colour image's depth was lost
        have_depth = false;    // used now, or older than this colour image
        if (id == want) paired = true;
      }
      if (!paired) continue;
      const double t = now_us();
      const double sent = r.header.stamp.sec * 1e6 + r.header.stamp.nanosec / 1e3;
      if (got >= frames / 10 || g_frame_qos.reliability == transport::Reliability::kBestEffort) lat.push_back(t - sent);  // warm-up skipped when reliable
      ++got;
    }
    *received = got;
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return lat;
}

std::vector<double> socket_frames(int frames, double hz) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0) return {};
  const std::size_t bytes = static_cast<std::size_t>(kW) * kH * 7;  // rgb8 + 32FC1
  pid_t child = ::fork();
  if (child == 0) {
    ::close(sv[0]);
    std::vector<std::uint8_t> buf(bytes + sizeof(double), 1);
    auto next = Clock::now();
    for (int i = 0; i < frames; ++i) {
      const double t = now_us();
      std::memcpy(buf.data(), &t, sizeof t);
      if (!write_all(sv[1], buf.data(), buf.size())) break;
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
      std::this_thread::sleep_until(next);
    }
    ::_exit(0);
  }
  ::close(sv[1]);
  std::vector<std::uint8_t> buf(bytes + sizeof(double));
  std::vector<double> lat;
  for (int i = 0; i < frames; ++i) {
    if (!read_all(sv[0], buf.data(), buf.size())) break;
    double sent = 0;
    std::memcpy(&sent, buf.data(), sizeof sent);
    if (i >= frames / 10) lat.push_back(now_us() - sent);
  }
  ::close(sv[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  return lat;
}

// The world of `droidlet bench agent --agent locobot`: 20 boxes and a person, ground truth.
nlohmann::json bench_world() {
  nlohmann::json objects = nlohmann::json::array();
  for (int k = 0; k < 20; ++k)
    objects.push_back({{"name", "box" + std::to_string(k)}, {"at", {-8.0 + 0.8 * k, 0, 6}}, {"colour", "red"}, {"tags", {"box"}}});
  return {{"objects", objects}, {"humans", {{{"name", "speaker"}, {"at", {-3, 0, 2}}, {"yaw", 0}}}},
          {"agent", {{"at", {0, 0, 0}}, {"yaw", 0}}}, {"perception", "ground_truth"}};
}

void add_turning(agents::RobotAgent& a) {
  a.agent().tasks().add(a.agent().context(), std::make_shared<task::Repeat>(
      "turn", [](AgentContext&, int) -> std::shared_ptr<task::Task> {
        return std::make_shared<agents::BodyCommandTask>("turn", [](lowlevel::LowLevelMover& m) { return m.base()->turn(0.5); });
      }, -1));
}

double steps_per_second(agents::RobotAgent& a, int steps) {
  a.agent().run(20);  // warm up
  const auto t0 = Clock::now();
  a.agent().run(static_cast<std::uint64_t>(steps));
  return steps / std::chrono::duration<double>(Clock::now() - t0).count();
}

struct AgentRates {
  double free_remote = 0, free_local = 0;  // free-running pair: wall clock
  double lock_remote = 0, lock_local = 0;  // lock-step pair: simulated clock (dt 0.1)
  std::uint64_t cmd_vel_writes = 0;        // cmd_vel messages the free-running agent sent
  std::size_t free_objects = 0, local_objects = 0;  // objects in memory after the run (same work done)
  double free_yaw = 0;                     // the remote base's yaw at the end (it did turn)
};

std::string write_world(const nlohmann::json& world, const char* tag) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("droidlet_bench_" + std::string(tag) + "_" + std::to_string(::getpid()) + ".json")).string();
  std::ofstream out(file);
  out << nlohmann::json{{"world", world}, {"agent", "locobot"}}.dump();
  return file;
}

// `droidlet robot-server --world FILE --domain D --rate 30` as a child of this process.
pid_t start_free_server(const std::string& file, int domain) {
  std::vector<std::string> args = {"droidlet", "robot-server", "--world", file, "--domain", std::to_string(domain), "--rate", "30"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  return pid;
}

void stop_child(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

// Counts what the mover writes on cmd_vel, as the robot would see it.
std::uint64_t drain(transport::Subscriber<msg::Twist>& s) {
  std::uint64_t n = 0;
  msg::Twist t;
  while (s.take(t)) ++n;
  return n;
}

AgentRates agent_rates(int domain, int steps) {
  AgentRates r;
  {  // free-running: the agent never waits for the body; it runs on wall time, like on a robot
    const std::string file = write_world(bench_world(), "free");
    const pid_t server = start_free_server(file, domain + 1);
    {
      transport::Ros2Mover::Config c;
      c.participant = participant(domain + 1);
      c.rgb = "";  // the server runs without --camera
      c.ground_truth = transport::kGroundTruthTopic;  // the 21 objects and people, as in-process
      auto mover = std::make_shared<transport::Ros2Mover>(c);
      transport::Participant spy_p(participant(domain + 1));
      transport::Subscriber<msg::Twist> spy(spy_p, "/cmd_vel", transport::Qos{transport::Reliability::kReliable, transport::Durability::kVolatile, 1000, 0});
      for (int i = 0; i < 500 && !mover->body_alive(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!mover->body_alive()) std::fprintf(stderr, "bench transport: the free-running robot-server did not come up\n");
      agents::RobotAgent a(mover, agents::RobotAgentConfig{});
      a.agent().set_clock(std::make_shared<SteadyClock>());
      add_turning(a);
      a.agent().run(20);
      drain(spy);
      const auto t0 = Clock::now();
      for (int i = 0; i < steps; ++i) {
        a.agent().step();
        if (i % 256 == 0) r.cmd_vel_writes += drain(spy);
      }
      r.free_remote = steps / std::chrono::duration<double>(Clock::now() - t0).count();
      r.free_objects = a.memory_report().at("reference_objects").size();
      r.free_yaw = mover->base_state().yaw;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      r.cmd_vel_writes += drain(spy);
    }
    stop_child(server);
    std::filesystem::remove(file);
    auto world = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(bench_world(), "world"));
    agents::RobotAgent b(world);
    b.agent().set_clock(std::make_shared<SteadyClock>());
    add_turning(b);
    r.free_local = steps_per_second(b, steps);
    r.local_objects = b.memory_report().at("reference_objects").size();
  }
  {  // lock-step: every step is a request answered by the body's process
    const std::string file = write_world(bench_world(), "lock");
    {
      auto link = start_remote_robot(RemoteRunOptions{file, domain}, false);
      agents::RobotAgent a(link->body(), agents::RobotAgentConfig{});
      a.agent().add_world_step("world", [l = link.get(), &a] { l->step(a.agent().now()); });
      add_turning(a);
      r.lock_remote = steps_per_second(a, steps);
    }
    std::filesystem::remove(file);
    auto world = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(bench_world(), "world"));
    agents::RobotAgent b(world);
    add_turning(b);
    r.lock_local = steps_per_second(b, steps);
  }
  return r;
}

}  // namespace

int bench_transport(const std::vector<std::string>& args) {
  int n = 2000, frames = 150, domain = 77, agent_steps = 2000;
  bool json = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto number = [&](int lo, int hi) {
      if (i + 1 >= args.size()) throw std::invalid_argument(a);
      int v = std::stoi(args[++i]);
      if (v < lo || v > hi) throw std::invalid_argument(a);
      return v;
    };
    try {
      if (a == "--help" || a == "-h") {
        std::printf(
            "usage: droidlet bench transport [--n ROUND_TRIPS] [--frames N] [--domain D] [--fragment BYTES]\n"
            "                                [--socket-buffer SIZE] [--agent-steps N] [--sensor-qos] [--release-freed-memory] [--json]\n"
            "  DDS between two processes on 127.0.0.1 (multicast off) beside plain sockets: a Twist\n"
            "  round trip vs UDP ping-pong, and 640x480 rgb8 + 32FC1 at 30 Hz vs a UNIX stream socket;\n"
            "  --sensor-qos sends the frames best effort (keep last 5), as ROS camera drivers do.\n"
            "  --release-freed-memory: participants without retain_freed_memory (the frames' page faults back).\n"
            "  locobot agent steps/s with its body in a child robot-server vs in-process, twice: free-running\n"
            "  (ros2/mover reads the latest odometry and publishes cmd_vel without waiting; the target's\n"
            "  mode) and lock-step (one request/reply per step, as run --body remote).\n");
        return 0;
      } else if (a == "--json") json = true;
      else if (a == "--n") n = number(20, 1000000);
      else if (a == "--frames") frames = number(10, 100000);
      else if (a == "--domain") domain = number(0, 231);
      else if (a == "--sensor-qos") g_frame_qos = transport::Qos::sensor_data();
      else if (a == "--release-freed-memory") g_config.retain_freed_memory = false;
      else if (a == "--agent-steps") agent_steps = number(10, 1000000);
      else if (a == "--fragment") g_config.fragment_size = static_cast<std::uint32_t>(number(1024, 65000));
      else if (a == "--socket-buffer") {
        if (i + 1 >= args.size()) throw std::invalid_argument(a);
        g_config.socket_buffer = args[++i];
      }
      else return usage_error("bench transport: unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      return usage_error("bench transport: " + a + " needs a number in range");
    }
  }
  const Stats dds = stats(dds_small_rtt(domain, n));
  const Stats udp = stats(udp_small_rtt(n));
  int received = 0;
  const Stats df = stats(dds_frames(domain, frames, 30, &received));
  const Stats sf = stats(socket_frames(frames, 30));
  const AgentRates ar = agent_rates(domain + 1, agent_steps);
  if (json) {
    nlohmann::json j = {{"small_rtt_us", {{"dds_median", dds.median}, {"dds_p90", dds.p90}, {"udp_median", udp.median}, {"udp_p90", udp.p90}}},
                        {"frame_latency_us",
                         {{"dds_median", df.median}, {"dds_p90", df.p90}, {"dds_max", df.max}, {"socket_median", sf.median},
                          {"socket_p90", sf.p90}, {"added_median", df.median - sf.median}}},
                        {"agent_steps_per_s",
                         {{"free_running", {{"remote_body", ar.free_remote}, {"in_process", ar.free_local}, {"ratio", ar.free_remote / ar.free_local},
                                            {"cmd_vel_messages", ar.cmd_vel_writes}, {"objects_in_memory", ar.free_objects},
                                            {"objects_in_memory_in_process", ar.local_objects}, {"remote_final_yaw", ar.free_yaw}}},
                          {"lock_step", {{"remote_body", ar.lock_remote}, {"in_process", ar.lock_local}, {"ratio", ar.lock_remote / ar.lock_local}}}}},
                        {"frames_sent", frames},
                        {"frames_received", received}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("transport bench (two processes, loopback)\n");
    std::printf("  Twist round trip      DDS median %7.1f us  p90 %7.1f   | UDP ping-pong median %7.1f us  p90 %7.1f\n",
                dds.median, dds.p90, udp.median, udp.p90);
    std::printf("  640x480 rgb+depth 30Hz DDS median %7.2f ms  p90 %7.2f  max %6.2f | UNIX socket median %6.2f ms  p90 %6.2f\n",
                df.median / 1e3, df.p90 / 1e3, df.max / 1e3, sf.median / 1e3, sf.p90 / 1e3);
    std::printf("  added by DDS over the socket (median): %.2f ms; frames received %d of %d\n", (df.median - sf.median) / 1e3,
                received, frames);
    std::printf("  locobot agent steps/s (20 boxes + a person, ground truth, turning) -- the target's mode:\n"
                "  free-running (ros2/mover reads the latest odom, publishes cmd_vel; robot-server at 30 Hz; wall clock):\n"
                "                        remote body %8.0f          | in-process body %8.0f  (%.0f %%)\n"
                "                        %llu cmd_vel messages, objects in memory %zu (in-process %zu), remote base yaw at the end %.2f\n",
                ar.free_remote, ar.free_local, 100.0 * ar.free_remote / ar.free_local, static_cast<unsigned long long>(ar.cmd_vel_writes),
                ar.free_objects, ar.local_objects, ar.free_yaw);
    std::printf("  lock-step (RemoteRobotBody, one request/reply per step, as run --body remote; simulated clock):\n"
                "                        remote body %8.0f          | in-process body %8.0f  (%.0f %%)\n",
                ar.lock_remote, ar.lock_local, 100.0 * ar.lock_remote / ar.lock_local);
  }
  return 0;
}

}  // namespace droidlet::cli
