// `droidlet robot-server --world FILE`: the simulated robot world served as a ROS 2 robot:
// subscribes cmd_vel and a pan/tilt command, publishes odom, tf, joint_states and (with
// --camera) colour + depth images and camera_info. With --lockstep it advances only when an
// agent sends a droidlet step message, and answers after that step's messages went out, so a
// run stepped from the agent is deterministic.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/sim/renderer.hpp"
#include "droidlet/core/clock.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/transport/remote_body.hpp"
#include "droidlet/transport/ros2_mover.hpp"
#include "droidlet/transport/transport.hpp"

namespace droidlet::cli {

int cmd_robot_server(const std::vector<std::string>& args);
extern const char* const kRobotServerUsage;

namespace {

volatile std::sig_atomic_t g_stop = 0;  // set by SIGTERM/SIGINT: leave the loop and exit
void on_signal(int) { g_stop = 1; }

constexpr const char* kUsage =
    "usage: droidlet robot-server --world FILE [--habitat] [--domain N] [--lockstep] [--rate HZ]\n"
    "                             [--camera] [--size WxH] [--max-seconds S] [--lease S] [--peer HOST]...\n"
    "                             [--secure DIR] [--body sim]\n"
    "  FILE is a robot world (JSON) or a scenario whose \"world\" is one. Topics: cmd_vel and\n"
    "  pan_tilt_command in; odom, tf, joint_states, camera/color/image_raw, camera/depth/image_raw,\n"
    "  camera/color/camera_info and droidlet/ground_truth (the world's objects and people) out.\n"
    "  cmd_vel is followed from one publisher at a time; floods are logged. --lockstep: one step of\n"
    "  dt per droidlet/step message; without it the world runs in real time at --rate.\n"
    "  --body sim (with --lockstep): serve the scenario agents' simulated body (planned moves, grasp,\n"
    "  point, look) on droidlet/body/request and droidlet/body/reply (what `droidlet run --body remote` uses).\n"
    "  --secure DIR: DDS Security with the `robot` identity of a `droidlet dds-keys DIR` setup.\n";

}  // namespace

const char* const kRobotServerUsage = kUsage;

namespace {

namespace msg = transport::msg;

struct Server {
  std::shared_ptr<sim::RobotWorld> world_ptr;  // shared with the simulated body of --body sim
  sim::RobotWorld& world;
  std::optional<sim::Renderer> renderer;
  transport::Participant participant;
  transport::Publisher<msg::Odometry> odom;
  transport::Publisher<msg::TFMessage> tf;
  transport::Publisher<msg::JointState> joints;
  transport::Publisher<msg::Image> rgb, depth;
  transport::Publisher<msg::CameraInfo> info;
  transport::Subscriber<msg::Twist> cmd_vel;
  transport::Subscriber<msg::JointState> pan_tilt;
  transport::Subscriber<msg::Step> step_in;
  transport::Publisher<msg::StepDone> step_out;
  // The world's objects and people as ground truth (a simulator's oracle, as Habitat's semantic
  // sensor is): sent when they change, kept for late joiners; a real robot has no such topic.
  transport::Publisher<msg::String> ground_truth;
  std::string last_ground_truth;
  double time = 0;
  msg::Twist velocity;
  double last_cmd_time = -1e9;
  msg::Image rgb_msg, depth_msg;  // reused: no fresh frame buffers per step

  Server(sim::RobotWorld w, transport::ParticipantConfig pc, double lease, bool camera, int width, int height)
      : world_ptr(std::make_shared<sim::RobotWorld>(std::move(w))),
        world(*world_ptr),
        participant(std::move(pc)),
        odom(participant, "/odom", transport::Qos::ros_default().with_lease(lease)),
        tf(participant, "/tf"),
        joints(participant, "/joint_states"),
        rgb(participant, "/camera/color/image_raw", transport::Qos::ros_default()),
        depth(participant, "/camera/depth/image_raw", transport::Qos::ros_default()),
        info(participant, "/camera/color/camera_info"),
        // Deep enough to count a flood (10,000/s is ~330 per tick) instead of DDS overwriting it unseen.
        cmd_vel(participant, "/cmd_vel", transport::Qos{transport::Reliability::kReliable, transport::Durability::kVolatile, 1000, 0}),
        pan_tilt(participant, "/pan_tilt_command"),
        step_in(participant, "/droidlet/step"),
        step_out(participant, "/droidlet/step_done"),
        ground_truth(participant, transport::kGroundTruthTopic,
                     transport::Qos{transport::Reliability::kReliable, transport::Durability::kTransientLocal, 1, 0}) {
    if (camera) {
      sim::RenderOptions ro;
      ro.width = width;
      ro.height = height;
      renderer.emplace(ro);
    }
  }

  void apply_pan_tilt(const msg::JointState& js) {
    double pan = world.agent().pan, tilt = world.agent().tilt;
    for (std::size_t i = 0; i < js.name.size() && i < js.position.size(); ++i) {
      if (js.name[i] == "pan") pan = js.position[i];
      if (js.name[i] == "tilt") tilt = js.position[i];
    }
    world.set_pan_tilt(pan, tilt);
  }

  // Advances the world by dt at `velocity` (blocked motion stops, as a bumper would).
  void advance(double dt) {
    const auto r = world.step_base(velocity.linear.x * dt, 0, velocity.angular.z * dt);
    if (r.blocked) velocity.linear.x = 0;
    world.step();
    time += dt;
  }

  void publish() {
    const auto& a = world.agent();
    msg::Header h;
    h.stamp = msg::Time::from_seconds(time);
    h.frame_id = "odom";
    msg::Odometry o;
    o.header = h;
    o.child_frame_id = "base_link";
    o.pose.pose.position = {a.base.z, a.base.x, 0};  // ROS X forward = world z, Y left = world x
    o.pose.pose.orientation = transport::quaternion_of_yaw(a.base.yaw);
    o.twist.twist = velocity;
    msg::TFMessage t;
    msg::TransformStamped base;
    base.header = h;
    base.child_frame_id = "base_link";
    base.transform.translation = {a.base.z, a.base.x, 0};
    base.transform.rotation = o.pose.pose.orientation;
    t.transforms.push_back(base);
    msg::JointState js;
    js.header = h;
    js.name = {"pan", "tilt"};
    js.position = {a.pan, a.tilt};
    if (renderer) publish_camera(h);
    publish_ground_truth();
    tf.write(t);
    joints.write(js);
    odom.write(o);  // last: an agent that has the odometry of a step has the rest of it
  }

  void publish_ground_truth() {
    if (world.perception() != sim::PerceptionMode::kGroundTruth) return;
    nlohmann::json objects = nlohmann::json::array(), humans = nlohmann::json::array();
    for (const auto& o : world.objects())
      objects.push_back({{"id", o.id}, {"name", o.name}, {"at", {o.at.x(), o.at.y(), o.at.z()}},
                         {"size", {o.size.x(), o.size.y(), o.size.z()}}, {"colour", o.colour},
                         {"tags", o.tags}, {"graspable", o.graspable}});
    for (const auto& x : world.humans()) {
      nlohmann::json hj = {{"name", x.name}, {"eid", x.id}, {"position", {x.at.x(), x.at.y(), x.at.z()}}, {"yaw", x.yaw}};
      if (x.look_at) hj["look_target"] = {x.look_at->x(), x.look_at->y(), x.look_at->z()};
      humans.push_back(std::move(hj));
    }
    msg::String m;
    m.data = nlohmann::json{{"objects", std::move(objects)}, {"humans", std::move(humans)}}.dump();
    if (m.data == last_ground_truth) return;
    ground_truth.write(m);
    last_ground_truth = std::move(m.data);
  }

  void publish_camera(msg::Header h) {
    RgbdFrame f = renderer->render(world);
    h.frame_id = "camera_color_optical_frame";
    const auto fill = [&](msg::Image& m, const Image& im, const char* encoding, int bpp) {
      m.header = h;
      m.width = static_cast<std::uint32_t>(im.width);
      m.height = static_cast<std::uint32_t>(im.height);
      m.encoding = encoding;
      m.is_bigendian = 0;
      m.step = m.width * static_cast<std::uint32_t>(bpp);
      m.data.assign(im.data->begin(), im.data->end());
    };
    fill(rgb_msg, f.rgb, "rgb8", 3);
    fill(depth_msg, f.depth, "32FC1", 4);
    msg::CameraInfo ci;
    ci.header = h;
    ci.width = rgb_msg.width;
    ci.height = rgb_msg.height;
    ci.distortion_model = "plumb_bob";
    ci.d = {0, 0, 0, 0, 0};
    const auto& k = f.intrinsics;
    ci.k = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
    ci.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    ci.p = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
    rgb.write(rgb_msg);
    depth.write(depth_msg);
    info.write(ci);
  }
};

// The agent's clock as the last step request gave it: the body's command timeouts and its
// observations' times are agent time, exactly as in the agent's own process.
class HeldClock : public Clock {
 public:
  double now() const override { return t_; }
  void on_step() override {}
  void set(double t) { t_ = t; }

 private:
  double t_ = 0;
};

// --body sim: the scenario agents' simulated body (sim::RobotSimMover, planner and all) served
// over droidlet/body/{request,reply}. Each request is answered with the commands whose state
// changed, the body's pose and the world's report; a "step" also advances the world one step
// and carries that step's observation. ROS topics (odom, tf, joint_states) go out per step too.
struct SimBody {
  Server& server;
  std::shared_ptr<sim::RobotSimulation> simulation;
  sim::RobotSimMover mover;
  std::shared_ptr<HeldClock> clock = std::make_shared<HeldClock>();
  runtime::Agent context_owner;  // gives observe() an AgentContext on the held clock
  transport::Subscriber<msg::Step> request;
  transport::Publisher<msg::StepDone> reply;
  std::set<std::uint64_t> open;  // handles last reported running
  nlohmann::json last_observation = nlohmann::json::object();  // parts the agent has

  explicit SimBody(Server& s)
      : server(s),
        simulation(std::make_shared<sim::RobotSimulation>(s.world_ptr)),
        mover(simulation, sim::RobotSimMover::Config{}),
        request(s.participant, transport::kBodyRequestTopic),
        reply(s.participant, transport::kBodyReplyTopic) {
    context_owner.set_clock(clock);
  }

  static Pose2 pose_of(const nlohmann::json& j) {
    if (!j.is_array() || j.size() != 3) throw ParseError("target: expected [x, z, yaw], got " + j.dump());
    return {transport::wire_double(j[0], "target[0]"), transport::wire_double(j[1], "target[1]"), transport::wire_double(j[2], "target[2]")};
  }
  static Eigen::Vector3d point_of(const nlohmann::json& j, const std::string& path) {
    if (!j.is_array() || j.size() != 3) throw ParseError(path + ": expected [x, y, z], got " + j.dump());
    return {transport::wire_double(j[0], path + "[0]"), transport::wire_double(j[1], path + "[1]"), transport::wire_double(j[2], path + "[2]")};
  }
  static double number(const nlohmann::json& r, const char* key) {
    auto it = r.find(key);
    if (it == r.end()) throw ParseError(std::string(key) + ": missing");
    return transport::wire_double(*it, key);
  }
  static const nlohmann::json& part(const nlohmann::json& r, const char* key) {
    auto it = r.find(key);
    if (it == r.end()) throw ParseError(std::string(key) + ": missing");
    return *it;
  }

  nlohmann::json handle(const nlohmann::json& r) {
    const std::string op = r.value("op", "");
    nlohmann::json out = nlohmann::json::object();
    std::optional<lowlevel::MoveHandle> h;
    if (op == "hello") {
      last_observation = nlohmann::json::object();  // a new agent has nothing yet
      nlohmann::json humans = nlohmann::json::array();
      for (const auto& x : server.world.humans()) humans.push_back(x.name);
      out["humans"] = humans;
      out["perception"] = server.world.perception() == sim::PerceptionMode::kCamera ? "camera" : "ground_truth";
      if (server.world.perception() == sim::PerceptionMode::kCamera)
        throw Error("camera perception is not served by --body sim yet (its frames would need the image topics); "
                    "run this world with \"perception\": \"ground_truth\" or in-process");
    } else if (op == "step") {
      clock->set(number(r, "now"));
      simulation->step();
      server.time = clock->now();
      server.publish();
      nlohmann::json o = transport::observation_to_json(mover.observe(context_owner.context()));
      for (const char* part : {"extra", "entities"}) {  // unchanged parts stay out of the answer
        if (last_observation.contains(part) && last_observation[part] == o[part]) o.erase(part);
        else last_observation[part] = o[part];
      }
      out["observation"] = std::move(o);
    } else if (op == "event") {
      const auto& e = part(r, "event");
      const std::string who = e.value("speaker", "");
      if (e.contains("move_to")) server.world.move_human(who, point_of(e["move_to"], "event.move_to"));
      if (e.contains("look_at")) server.world.set_human_look(who, point_of(e["look_at"], "event.look_at"));
    } else if (op == "report") {
      out["world"] = server.world.report_json();
    } else if (op == "stop") {
      mover.stop();
    } else if (op == "move_absolute") {
      if (r.contains("speed") || r.contains("timeout"))
        h = mover.move_absolute(pose_of(part(r, "target")), lowlevel::CommandOptions{number(r, "timeout"), number(r, "speed")});
      else
        h = mover.move_absolute(pose_of(part(r, "target")));
    } else if (op == "move_near") {
      h = mover.move_near(pose_of(part(r, "target")), number(r, "within"));
    } else if (op == "move_relative") {
      h = mover.move_relative(number(r, "forward"), number(r, "left"), number(r, "dyaw"));
    } else if (op == "turn") {
      h = mover.turn(number(r, "dyaw"));
    } else if (op == "look_at") {
      h = mover.look_at(point_of(part(r, "target"), "target"));
    } else if (op == "set_pan_tilt") {
      h = mover.set_pan_tilt(number(r, "pan"), number(r, "tilt"));
    } else if (op == "point_at") {
      h = mover.point_at(point_of(part(r, "target"), "target"));
    } else if (op == "grasp") {
      h = mover.grasp(point_of(part(r, "target"), "target"));
    } else if (op == "drop") {
      h = mover.drop();
    } else if (op == "explore") {
      h = mover.explore();
    } else {
      throw ParseError("op: unknown body request '" + op + "' (hello, step, event, report, stop, move_absolute, move_near, "
                       "move_relative, turn, look_at, set_pan_tilt, point_at, grasp, drop, explore)");
    }
    if (h) {
      out["handle"] = h->id;
      open.insert(h->id);
    }
    nlohmann::json states = nlohmann::json::object();
    for (auto it = open.begin(); it != open.end();) {
      const auto st = mover.poll({*it});
      states[std::to_string(*it)] = {lowlevel::to_string(st.status), st.message};
      it = st.done() ? open.erase(it) : std::next(it);
    }
    out["states"] = std::move(states);
    const auto& a = server.world.agent();
    out["body"] = {{"x", transport::wire_double(a.base.x)}, {"z", transport::wire_double(a.base.z)},
                   {"yaw", transport::wire_double(a.base.yaw)}, {"pan", transport::wire_double(a.pan)},
                   {"tilt", transport::wire_double(a.tilt)}, {"holding", mover.holding()}};
    return out;
  }

  // Answers every waiting request; false when none came within `wait` seconds.
  bool serve(double wait) {
    if (!request.wait(wait)) return false;
    msg::Step in;
    while (request.take(in)) {
      msg::StepDone done;
      done.seq = in.seq;
      try {
        auto r = nlohmann::json::parse(in.command);
        if (!r.is_object()) throw ParseError("request: expected a JSON object");
        done.status = handle(r).dump();
      } catch (const std::exception& e) {  // bad request: answered with the reason, the server goes on
        done.status = nlohmann::json{{"error", std::string("request ") + std::to_string(in.seq) + ": " + e.what()}}.dump();
      }
      done.time = server.time;
      reply.write(done);
    }
    return true;
  }
};

// cmd_vel as a base controller takes it: from one publisher at a time (the first one heard,
// until it has been quiet for a second; the others are dropped, each reported once) and at most
// one velocity per tick, the newest; more than kFloodRate messages a second is reported, once per
// second of flood, and does not slow the loop (the reader's history is bounded).
struct CmdVelGate {
  static constexpr double kFloodRate = 500;  // messages/s; base controllers send 10-50
  static constexpr double kOwnerQuiet = 1.0;  // s
  std::uint64_t owner = 0;
  double owner_seen = -1e9;
  std::set<std::uint64_t> reported;
  std::uint64_t in_window = 0, dropped = 0, floods = 0;
  double window_start = 0;

  bool accept(std::uint64_t writer, double now) {
    ++in_window;
    if (owner == 0 || (writer != owner && now - owner_seen > kOwnerQuiet)) {
      if (owner != 0)
        std::fprintf(stderr, "droidlet robot-server: cmd_vel now follows another publisher (the previous one was quiet for %.0f s)\n",
                     kOwnerQuiet);
      owner = writer;
      reported.erase(writer);
    }
    if (writer != owner) {
      ++dropped;
      if (reported.insert(writer).second)
        std::fprintf(stderr, "droidlet robot-server: dropping cmd_vel from a second publisher; following the first one until it is "
                             "quiet for %.0f s\n", kOwnerQuiet);
      return false;
    }
    owner_seen = now;
    return true;
  }
  void tick(double now) {
    const double span = now - window_start;
    if (span < 1.0) return;
    if (in_window > kFloodRate * span) {
      ++floods;
      std::fprintf(stderr, "droidlet robot-server: cmd_vel flood: %llu messages in %.1f s (more than %.0f/s); one velocity per tick "
                           "is used, the rest dropped\n", static_cast<unsigned long long>(in_window), span, kFloodRate);
    }
    in_window = 0;
    window_start = now;
  }
};

std::optional<std::pair<int, int>> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 16 || h < 16 || w > 4096 || h > 4096) return std::nullopt;
  return std::make_pair(w, h);
}

}  // namespace

int cmd_robot_server(const std::vector<std::string>& args) {
  std::string world_file;
  bool habitat = false, lockstep = false, camera = false, sim_body = false;
  double rate = 30, max_seconds = 0, lease = 0.5;
  int width = 640, height = 480;
  transport::ParticipantConfig pc;
  std::vector<std::string> peers;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&] { return flag_value(args, i, ""); };
    try {
      if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (a == "--world") world_file = value();
      else if (a == "--habitat") habitat = true;
      else if (a == "--lockstep") lockstep = true;
      else if (a == "--camera") camera = true;
      else if (a == "--body") {
        const std::string b = value();
        if (b != "sim") return usage_error("robot-server: --body is 'sim' (the scenario agents' planned body), not '" + b + "'");
        sim_body = true;
      }
      else if (a == "--domain") pc.domain = std::stoi(value());
      else if (a == "--rate") rate = std::stod(value());
      else if (a == "--max-seconds") max_seconds = std::stod(value());
      else if (a == "--lease") lease = std::stod(value());
      else if (a == "--peer") peers.push_back(value());
      else if (a == "--secure") pc.security_dir = value();
      else if (a == "--size") {
        auto s = parse_size(value());
        if (!s) return usage_error("robot-server: --size wants WxH, e.g. 640x480");
        std::tie(width, height) = *s;
      } else
        return usage_error("robot-server: unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      return usage_error("robot-server: " + a + " needs a number");
    }
  }
  if (world_file.empty()) return usage_error("robot-server: --world FILE is required");
  if (sim_body && !lockstep) return usage_error("robot-server: --body sim runs in lock-step only (add --lockstep)");
  if (sim_body && camera) return usage_error("robot-server: --body sim does not take --camera (the body renders for itself)");
  if (!(rate > 0) || rate > 1000) return usage_error("robot-server: --rate must be in (0, 1000]");
  if (!(lease > 0)) return usage_error("robot-server: --lease must be > 0");
  if (pc.domain < 0 || pc.domain > 232) return usage_error("robot-server: --domain must be 0..232");
  if (!peers.empty()) pc.peers = peers;
  if (!pc.security_dir.empty()) {
    pc.security_identity = "robot";
    for (const auto& f : pc.security_files())
      if (!std::filesystem::exists(f)) return usage_error("robot-server: --secure " + pc.security_dir + " has no " + f + " (droidlet dds-keys DIR)");
  }

  std::ifstream in(world_file);
  if (!in) {
    std::fprintf(stderr, "droidlet robot-server: cannot read %s\n", world_file.c_str());
    return 2;
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "droidlet robot-server: %s is not JSON: %s\n", world_file.c_str(), e.what());
    return 2;
  }
  std::string path = "world";
  if (doc.is_object() && doc.contains("world")) {
    if (doc.contains("agent") && doc["agent"] == "habitat") habitat = true;
    doc = doc["world"];
  } else {
    path = "";
  }
  const auto dir = std::filesystem::path(world_file).parent_path();
  Server server(sim::RobotWorld::from_json(doc, path, dir, habitat), pc, lease, camera, width, height);

  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::fprintf(stderr, "droidlet robot-server: serving on DDS domain %d (%s)\n", pc.domain, lockstep ? "lock-step" : "free-running");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  server.publish();
  if (sim_body) {
    SimBody body(server);
    while (!g_stop && (max_seconds <= 0 || elapsed() < max_seconds)) body.serve(0.05);
    std::fprintf(stderr, "droidlet robot-server: stopped after %.1f s of world time\n", server.time);
    return 0;
  }
  msg::Twist twist;
  CmdVelGate gate;
  msg::JointState js;
  msg::Step step;
  auto next = std::chrono::steady_clock::now();
  while (!g_stop && (max_seconds <= 0 || elapsed() < max_seconds)) {
    if (lockstep) {
      if (!server.step_in.wait(0.05) || !server.step_in.take(step)) continue;
      if (!(step.dt > 0) || step.dt > 10) {
        std::fprintf(stderr, "droidlet robot-server: ignoring step %llu with dt %g (must be in (0, 10] s)\n",
                     static_cast<unsigned long long>(step.seq), step.dt);
        continue;
      }
      msg::StepDone done;
      done.seq = step.seq;
      try {
        auto c = step.command.empty() ? nlohmann::json::object() : nlohmann::json::parse(step.command);
        server.velocity = {};
        if (c.contains("linear")) server.velocity.linear.x = c.at("linear").get<double>();
        if (c.contains("angular")) server.velocity.angular.z = c.at("angular").get<double>();
        if (c.contains("pan_tilt")) server.world.set_pan_tilt(c["pan_tilt"].at(0).get<double>(), c["pan_tilt"].at(1).get<double>());
      } catch (const nlohmann::json::exception& e) {
        done.status = nlohmann::json{{"error", std::string("step.command: ") + e.what()}}.dump();
      }
      while (server.pan_tilt.take(js)) server.apply_pan_tilt(js);
      server.advance(step.dt);
      server.publish();
      done.time = msg::Time::from_seconds(server.time).seconds();
      server.step_out.write(done);
    } else {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / rate));
      std::this_thread::sleep_until(next);
      std::uint64_t writer = 0;
      const double wall = elapsed();
      while (server.cmd_vel.take(twist, writer)) {
        if (!gate.accept(writer, wall)) continue;
        server.velocity = twist;
        server.last_cmd_time = server.time;
      }
      gate.tick(wall);
      // A base that hears nothing for half a second stops, as real bases do.
      if (server.time - server.last_cmd_time > 0.5) server.velocity = {};
      while (server.pan_tilt.take(js)) server.apply_pan_tilt(js);
      server.advance(1.0 / rate);
      server.publish();
    }
  }
  std::fprintf(stderr, "droidlet robot-server: stopped after %.1f s of world time\n", server.time);
  return 0;
}

}  // namespace droidlet::cli
