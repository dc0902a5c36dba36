// Ros2Mover: cmd_vel out, odometry/images/joint states in, a go-to-pose controller per agent
// step, zero velocity whenever the body must not move (stop, pause, destruction, lost odometry).
#include "droidlet/transport/ros2_mover.hpp"
#include "droidlet/transport/remote_perception.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/component.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/geometry/camera.hpp"

namespace droidlet::transport {

using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::MoveHandle;

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrap(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}
double clamp_abs(double v, double m) { return std::clamp(v, -m, m); }
}  // namespace

Pose2 pose_from_ros(double x, double y, double yaw) noexcept { return Pose2{y, x, yaw}; }

double yaw_of(const msg::Quaternion& q) noexcept {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

msg::Quaternion quaternion_of_yaw(double yaw) noexcept { return {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)}; }

void Ros2Mover::Config::load(ConfigReader& r) {
  if (const auto* p = r.raw("participant")) participant = load_config<ParticipantConfig>(*p, json_path(r.path(), "participant"));
  r.get("cmd_vel", cmd_vel).get("odom", odom).get("rgb", rgb).get("depth", depth).get("camera_info", camera_info);
  r.get("joint_states", joint_states).get("pan_tilt_command", pan_tilt_command);
  r.get("pan_joint", pan_joint).get("tilt_joint", tilt_joint).get("base_frame", base_frame);
  r.get("sensor_best_effort", sensor_best_effort).get("ground_truth", ground_truth);
  r.get("max_linear", max_linear).get("max_angular", max_angular);
  r.get("max_linear_accel", max_linear_accel).get("max_angular_accel", max_angular_accel);
  r.get("position_tolerance", position_tolerance).get("yaw_tolerance", yaw_tolerance);
  r.get("heading_gain", heading_gain).get("distance_gain", distance_gain);
  r.get("move_timeout", move_timeout).get("odom_timeout", odom_timeout).get("cmd_vel_period", cmd_vel_period).get("depth_scale", depth_scale);
  r.get("lockstep", lockstep).get("step_timeout", step_timeout);
  if (!r.described().empty()) return;  // describe mode
  auto positive = [&](const char* key, double v) {
    if (!(v > 0)) throw ConfigError(json_path(r.path(), key), "must be > 0");
  };
  positive("max_linear", max_linear);
  positive("max_angular", max_angular);
  positive("max_linear_accel", max_linear_accel);
  positive("max_angular_accel", max_angular_accel);
  positive("position_tolerance", position_tolerance);
  positive("yaw_tolerance", yaw_tolerance);
  positive("heading_gain", heading_gain);
  positive("distance_gain", distance_gain);
  positive("move_timeout", move_timeout);
  positive("odom_timeout", odom_timeout);
  positive("cmd_vel_period", cmd_vel_period);
  positive("depth_scale", depth_scale);
  positive("step_timeout", step_timeout);
  if (cmd_vel.empty()) throw ConfigError(json_path(r.path(), "cmd_vel"), "must name the velocity topic");
  if (odom.empty()) throw ConfigError(json_path(r.path(), "odom"), "must name the odometry topic");
  // Topic names are checked here so the error carries the JSON path.
  for (auto [key, value] : {std::pair<const char*, const std::string*>{"cmd_vel", &cmd_vel}, {"odom", &odom}, {"rgb", &rgb},
                            {"depth", &depth}, {"camera_info", &camera_info}, {"joint_states", &joint_states},
                            {"pan_tilt_command", &pan_tilt_command}, {"ground_truth", &ground_truth}}) {
    if (value->empty()) continue;
    try {
      ros_topic(*value);
    } catch (const ParseError& e) {
      throw ConfigError(json_path(r.path(), key), e.what());
    }
  }
}

struct Ros2Mover::Impl {
  enum class Kind { kGoTo, kTurn, kPanTilt };
  struct Command {
    std::uint64_t id = 0;
    Kind kind = Kind::kGoTo;
    Pose2 target;
    bool keep_yaw = false;
    bool arrived = false;  // position reached (go-to), now turning
    double pan = 0, tilt = 0;
    double started = -1;  // agent time of the first control step
  };

  Config cfg;
  Participant participant;
  Publisher<msg::Twist> cmd_vel;
  Subscriber<msg::Odometry> odom;
  std::unique_ptr<Subscriber<msg::Image>> rgb, depth;
  std::unique_ptr<Subscriber<msg::CameraInfo>> info;
  std::unique_ptr<Subscriber<msg::JointState>> joints;
  std::unique_ptr<Publisher<msg::JointState>> pan_tilt_out;
  std::unique_ptr<Publisher<msg::Step>> step_out;
  std::unique_ptr<Subscriber<msg::StepDone>> step_in;
  std::unique_ptr<Subscriber<msg::String>> truth_in;
  msg::String truth_msg;
  nlohmann::json truth_objects = nlohmann::json::array();
  std::vector<EntityState> truth_humans;
  std::string truth_error;

  std::mutex write_mutex;  // cmd_vel is written by the agent thread and by the loss callback
  msg::Twist sent;         // last velocity written
  msg::Twist commanded;    // the controller's last output (agent thread; written at most every cmd_vel_period)
  std::chrono::steady_clock::time_point sent_wall;  // when
  std::atomic<bool> lost{false};
  std::atomic<std::uint64_t> lost_count{0};
  bool had_odom = false;
  std::chrono::steady_clock::time_point last_odom_wall;

  msg::Odometry last_odom;
  Pose2 pose;
  msg::Image rgb_msg, depth_msg;
  bool have_rgb = false, have_depth = false;
  msg::CameraInfo info_msg;
  bool have_info = false;
  msg::JointState joint_msg;
  bool have_joints = false;
  double commanded_pan = 0, commanded_tilt = 0;
  std::string image_error;

  std::map<std::uint64_t, CommandState> states;
  std::optional<Command> base_cmd, camera_cmd;
  std::uint64_t next_id = 1;
  double last_time = -1;
  std::uint64_t step_seq = 0;

  explicit Impl(Config c)
      : cfg(std::move(c)),
        participant(cfg.participant),
        cmd_vel(participant, cfg.cmd_vel),
        odom(participant, cfg.odom) {
    const Qos sensor = cfg.sensor_best_effort ? Qos::sensor_data() : Qos::ros_default();
    if (!cfg.rgb.empty()) {
      rgb = std::make_unique<Subscriber<msg::Image>>(participant, cfg.rgb, sensor);
      if (!cfg.depth.empty()) depth = std::make_unique<Subscriber<msg::Image>>(participant, cfg.depth, sensor);
      if (!cfg.camera_info.empty()) info = std::make_unique<Subscriber<msg::CameraInfo>>(participant, cfg.camera_info);
    }
    if (!cfg.joint_states.empty()) joints = std::make_unique<Subscriber<msg::JointState>>(participant, cfg.joint_states);
    if (!cfg.pan_tilt_command.empty())
      pan_tilt_out = std::make_unique<Publisher<msg::JointState>>(participant, cfg.pan_tilt_command);
    if (!cfg.ground_truth.empty())
      truth_in = std::make_unique<Subscriber<msg::String>>(participant, cfg.ground_truth,
                                                           Qos{Reliability::kReliable, Durability::kTransientLocal, 1, 0});
    if (cfg.lockstep) {
      step_out = std::make_unique<Publisher<msg::Step>>(participant, "/droidlet/step");
      step_in = std::make_unique<Subscriber<msg::StepDone>>(participant, "/droidlet/step_done");
    }
    // The body is gone (process killed, cable pulled, graceful exit): stop at once, from the
    // DDS thread, without waiting for the next agent step.
    odom.on_writer_lost([this](int alive) {
      if (alive > 0) return;
      lost = true;
      ++lost_count;
      write(msg::Twist{});
    });
  }

  void write(const msg::Twist& t) {
    std::lock_guard<std::mutex> lock(write_mutex);
    sent = t;
    sent_wall = std::chrono::steady_clock::now();
    cmd_vel.write(t);
  }

  MoveHandle issue(Command c) {
    c.id = next_id++;
    auto& slot = c.kind == Kind::kPanTilt ? camera_cmd : base_cmd;
    if (slot) finish(*slot, CommandStatus::kCancelled, "replaced by a newer command");
    states[c.id] = {};
    slot = c;
    return MoveHandle{c.id};
  }

  MoveHandle fail_now(std::string why) {
    MoveHandle h{next_id++};
    states[h.id] = {CommandStatus::kFailed, std::move(why)};
    return h;
  }

  void finish(Command& c, CommandStatus s, std::string why = "") { states[c.id] = {s, std::move(why)}; }

  void read_sensors() {
    if (odom.take_latest(last_odom)) {
      had_odom = true;
      last_odom_wall = std::chrono::steady_clock::now();
      const auto& p = last_odom.pose.pose;
      pose = pose_from_ros(p.position.x, p.position.y, yaw_of(p.orientation));
    }
    if (joints && joints->take_latest(joint_msg)) have_joints = true;
    if (info && info->take_latest(info_msg)) have_info = true;
    if (truth_in && truth_in->take_latest(truth_msg)) read_truth();
  }

  // A bad message is reported (ground_truth_error) and the last good one kept.
  void read_truth() {
    const auto fail = [&](const std::string& why) { truth_error = cfg.ground_truth + ": " + why; };
    auto j = nlohmann::json::parse(truth_msg.data, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return fail("not a JSON object");
    auto o = j.find("objects"), h = j.find("humans");
    if (o == j.end() || !o->is_array()) return fail("objects: expected an array");
    if (h == j.end() || !h->is_array()) return fail("humans: expected an array");
    std::vector<EntityState> humans;
    try {
      for (std::size_t i = 0; i < h->size(); ++i) {
        const auto& x = (*h)[i];
        EntityState e;
        e.kind = "human";
        e.name = x.at("name").get<std::string>();
        e.eid = x.at("eid").get<std::int64_t>();
        const auto p = x.at("position").get<std::array<double, 3>>();
        e.position = {p[0], p[1], p[2]};
        e.yaw = x.at("yaw").get<double>();
        if (auto lt = x.find("look_target"); lt != x.end()) {
          const auto t = lt->get<std::array<double, 3>>();
          e.look_target = Eigen::Vector3d(t[0], t[1], t[2]);
        }
        humans.push_back(std::move(e));
      }
    } catch (const nlohmann::json::exception& e) {
      return fail(std::string("humans: ") + e.what());
    }
    truth_objects = std::move(*o);
    truth_humans = std::move(humans);
    truth_error.clear();
  }

  std::optional<double> joint(const std::string& name) const {
    if (!have_joints) return std::nullopt;
    for (std::size_t i = 0; i < joint_msg.name.size() && i < joint_msg.position.size(); ++i)
      if (joint_msg.name[i] == name) return joint_msg.position[i];
    return std::nullopt;
  }

  // One control step of the base: the velocity towards the command's goal.
  msg::Twist control(double now, double dt) {
    msg::Twist out;
    if (!base_cmd) return out;
    Command& c = *base_cmd;
    if (c.started < 0) c.started = now;
    if (now - c.started > cfg.move_timeout) {
      finish(c, CommandStatus::kFailed, "did not arrive within " + std::to_string(cfg.move_timeout) + " s");
      base_cmd.reset();
      return out;
    }
    double v = 0, w = 0;
    if (c.kind == Kind::kGoTo && !c.arrived) {
      // In ROS axes: X = droidlet z, Y = droidlet x.
      const double dx = c.target.z - pose.z, dy = c.target.x - pose.x;
      const double dist = std::hypot(dx, dy);
      if (dist <= cfg.position_tolerance) {
        c.arrived = true;
      } else {
        const double err = wrap(std::atan2(dy, dx) - pose.yaw);
        w = clamp_abs(cfg.heading_gain * err, cfg.max_angular);
        if (std::abs(err) < 0.6) {
          // Brake so that the acceleration limit can stop the base at the goal.
          v = std::min({cfg.distance_gain * dist, cfg.max_linear, std::sqrt(2 * cfg.max_linear_accel * dist)}) * std::cos(err);
        }
      }
    }
    if (c.kind == Kind::kTurn || c.arrived) {
      if (c.keep_yaw) {
        finish(c, CommandStatus::kSucceeded);
        base_cmd.reset();
        return out;
      }
      const double err = wrap(c.target.yaw - pose.yaw);
      if (std::abs(err) <= cfg.yaw_tolerance) {
        finish(c, CommandStatus::kSucceeded);
        base_cmd.reset();
        return out;
      }
      w = clamp_abs(cfg.heading_gain * err, cfg.max_angular);
      w = std::copysign(std::min(std::abs(w), std::sqrt(2 * cfg.max_angular_accel * std::abs(err))), err);
    }
    // Acceleration limits against what was sent last.
    const double dv = cfg.max_linear_accel * dt, dw = cfg.max_angular_accel * dt;
    out.linear.x = std::clamp(v, commanded.linear.x - dv, commanded.linear.x + dv);
    out.angular.z = std::clamp(w, commanded.angular.z - dw, commanded.angular.z + dw);
    return out;
  }

  void control_camera() {
    if (!camera_cmd) return;
    Command& c = *camera_cmd;
    auto p = joint(cfg.pan_joint), t = joint(cfg.tilt_joint);
    if (!p || !t) {  // no feedback: the command is all we can do
      finish(c, CommandStatus::kSucceeded);
      camera_cmd.reset();
      return;
    }
    if (std::abs(*p - c.pan) < 0.02 && std::abs(*t - c.tilt) < 0.02) {
      finish(c, CommandStatus::kSucceeded);
      camera_cmd.reset();
    }
  }

  void body_lost() {
    if (base_cmd) {
      finish(*base_cmd, CommandStatus::kFailed, "lost the body: the odometry publisher on " + cfg.odom + " went away");
      base_cmd.reset();
    }
    if (camera_cmd) {
      finish(*camera_cmd, CommandStatus::kFailed, "lost the body");
      camera_cmd.reset();
    }
    commanded = {};
    if (sent.linear.x != 0 || sent.angular.z != 0) write(msg::Twist{});
  }

  // Lock-step with `droidlet robot-server --lockstep`: the step carries this step's velocity,
  // and the answer comes after the server published the step's odometry.
  void lockstep(double dt, const msg::Twist& t) {
    msg::Step s;
    s.seq = ++step_seq;
    s.dt = dt;
    nlohmann::json c = {{"linear", t.linear.x}, {"angular", t.angular.z}};
    if (camera_cmd) c["pan_tilt"] = {camera_cmd->pan, camera_cmd->tilt};
    s.command = c.dump();
    if (step_seq == 1) {  // both directions matched, or the first answer could be missed
      step_out->wait_for_readers(1, cfg.step_timeout);
      step_in->wait_for_writers(1, cfg.step_timeout);
    }
    step_out->write(s);
    msg::StepDone done;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(cfg.step_timeout);
    bool answered = false;
    while (!answered && std::chrono::steady_clock::now() < deadline) {
      if (!step_in->wait(0.05)) continue;
      while (step_in->take(done))
        if (done.seq == s.seq) answered = true;
    }
    if (!answered) {
      lost = true;
      ++lost_count;
      return;
    }
    // Odometry of that step: same stamp as the answer.
    while (std::chrono::steady_clock::now() < deadline) {
      read_sensors();
      if (had_odom && std::abs(last_odom.header.stamp.seconds() - done.time) < 1e-6) break;
      odom.wait(0.05);
    }
  }
};

Ros2Mover::Ros2Mover(Config config) : impl_(std::make_unique<Impl>(std::move(config))) {}

Ros2Mover::~Ros2Mover() {
  try {
    impl_->odom.on_writer_lost(nullptr);
    impl_->write(msg::Twist{});  // reliable: deleting the writer lingers until it is acknowledged
  } catch (...) {
  }
}

lowlevel::CameraFacet* Ros2Mover::camera() { return impl_->rgb ? this : nullptr; }
lowlevel::ArmFacet* Ros2Mover::arm() { return impl_->joints ? this : nullptr; }

MoveHandle Ros2Mover::move_absolute(const Pose2& target) {
  Impl::Command c;
  c.kind = Impl::Kind::kGoTo;
  c.target = target;
  c.keep_yaw = std::isnan(target.yaw);
  return impl_->issue(c);
}

MoveHandle Ros2Mover::move_relative(double forward, double left, double dyaw) {
  const Pose2& p = impl_->pose;
  Eigen::Vector3d d = forward_of(p.yaw) * forward + left_of(p.yaw) * left;
  Impl::Command c;
  c.kind = Impl::Kind::kGoTo;
  c.target = Pose2{p.x + d.x(), p.z + d.z(), wrap(p.yaw + dyaw)};
  if (std::abs(forward) < 1e-9 && std::abs(left) < 1e-9) c.kind = Impl::Kind::kTurn;
  return impl_->issue(c);
}

MoveHandle Ros2Mover::turn(double dyaw) { return move_relative(0, 0, dyaw); }

Pose2 Ros2Mover::base_state() const { return impl_->pose; }

MoveHandle Ros2Mover::look_at(const Eigen::Vector3d& target) {
  const Pose2& p = impl_->pose;
  const double yaw = std::atan2(target.x() - p.x, target.z() - p.z);  // droidlet yaw: 0 faces +z
  const double horizontal = std::hypot(target.x() - p.x, target.z() - p.z);
  return set_pan_tilt(wrap(yaw - p.yaw), std::atan2(target.y() - 0.6, std::max(horizontal, 1e-6)));
}

MoveHandle Ros2Mover::set_pan_tilt(double pan, double tilt) {
  if (!impl_->pan_tilt_out) return impl_->fail_now("no pan_tilt_command topic is configured");
  Impl::Command c;
  c.kind = Impl::Kind::kPanTilt;
  c.pan = pan;
  c.tilt = tilt;
  impl_->commanded_pan = pan;
  impl_->commanded_tilt = tilt;
  msg::JointState js;
  js.name = {impl_->cfg.pan_joint, impl_->cfg.tilt_joint};
  js.position = {pan, tilt};
  impl_->pan_tilt_out->write(js);
  return impl_->issue(c);
}

double Ros2Mover::pan() const { return impl_->joint(impl_->cfg.pan_joint).value_or(impl_->commanded_pan); }
double Ros2Mover::tilt() const { return impl_->joint(impl_->cfg.tilt_joint).value_or(impl_->commanded_tilt); }

namespace {
// Copies a ROS image into a libdroidlet one; "" or why it cannot.
std::string convert_image(const msg::Image& in, bool depth, double depth_scale, Image& out) {
  const std::string& e = in.encoding;
  int bpp = 0;
  if (!depth && (e == "rgb8" || e == "bgr8")) bpp = 3;
  else if (depth && e == "32FC1") bpp = 4;
  else if (depth && e == "16UC1") bpp = 2;
  else return "unsupported " + std::string(depth ? "depth" : "colour") + " encoding '" + e + "'";
  if (in.width == 0 || in.height == 0) return "empty image";
  if (in.width > 16384 || in.height > 16384) return "image of " + std::to_string(in.width) + "x" + std::to_string(in.height) + " is too large";
  if (in.is_bigendian && bpp > 1 && bpp != 3) return "big-endian " + e + " is not supported";
  if (in.step < in.width * static_cast<std::uint32_t>(bpp)) return "step " + std::to_string(in.step) + " is less than width * " + std::to_string(bpp);
  if (in.data.size() < static_cast<std::size_t>(in.step) * in.height)
    return "data has " + std::to_string(in.data.size()) + " bytes, step * height needs " + std::to_string(static_cast<std::size_t>(in.step) * in.height);
  const int w = static_cast<int>(in.width), h = static_cast<int>(in.height);
  if (!depth) {
    out = Image::make(w, h, 3, PixelType::kU8);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* src = in.data.data() + static_cast<std::size_t>(y) * in.step;
      std::uint8_t* dst = out.row<std::uint8_t>(y);
      if (e == "rgb8") std::memcpy(dst, src, static_cast<std::size_t>(w) * 3);
      else
        for (int x = 0; x < w; ++x) {
          dst[3 * x] = src[3 * x + 2];
          dst[3 * x + 1] = src[3 * x + 1];
          dst[3 * x + 2] = src[3 * x];
        }
    }
    return "";
  }
  out = Image::make(w, h, 1, PixelType::kF32);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = in.data.data() + static_cast<std::size_t>(y) * in.step;
    float* dst = out.row<float>(y);
    if (e == "32FC1") {
      std::memcpy(dst, src, static_cast<std::size_t>(w) * 4);
      for (int x = 0; x < w; ++x)
        if (!std::isfinite(dst[x]) || dst[x] < 0) dst[x] = 0;  // ROS: NaN/inf = no reading
    } else {
      for (int x = 0; x < w; ++x) {
        std::uint16_t v;
        std::memcpy(&v, src + 2 * x, 2);
        dst[x] = static_cast<float>(v * depth_scale);
      }
    }
  }
  return "";
}
}  // namespace

std::optional<RgbdFrame> Ros2Mover::get_rgb_depth() {
  auto& I = *impl_;
  if (!I.rgb) return std::nullopt;
  if (I.rgb->take_latest(I.rgb_msg)) I.have_rgb = true;
  if (I.depth && I.depth->take_latest(I.depth_msg)) I.have_depth = true;
  if (I.info && I.info->take_latest(I.info_msg)) I.have_info = true;
  if (!I.have_rgb) {
    I.image_error = "no image received on " + I.cfg.rgb;
    return std::nullopt;
  }
  RgbdFrame f;
  if (auto e = convert_image(I.rgb_msg, false, I.cfg.depth_scale, f.rgb); !e.empty()) {
    I.image_error = I.cfg.rgb + ": " + e;
    return std::nullopt;
  }
  if (I.have_depth) {
    Image d;
    auto e = convert_image(I.depth_msg, true, I.cfg.depth_scale, d);
    if (!e.empty()) I.image_error = I.cfg.depth + ": " + e;
    else if (d.width != f.rgb.width || d.height != f.rgb.height)
      I.image_error = I.cfg.depth + ": depth is " + std::to_string(d.width) + "x" + std::to_string(d.height) + ", colour is " +
                      std::to_string(f.rgb.width) + "x" + std::to_string(f.rgb.height) + " (not registered; depth left out)";
    else {
      f.depth = d;
      I.image_error.clear();
    }
  } else {
    I.image_error.clear();
  }
  CameraIntrinsics k = geometry::CameraModel::make_intrinsics(f.rgb.width, f.rgb.height);
  if (I.have_info && I.info_msg.k[0] > 0) {
    k.fx = I.info_msg.k[0];
    k.cx = I.info_msg.k[2];
    k.fy = I.info_msg.k[4];
    k.cy = I.info_msg.k[5];
    // CameraInfo is for the calibrated size; scale to the image actually received.
    if (I.info_msg.width > 0 && I.info_msg.width != static_cast<std::uint32_t>(f.rgb.width)) {
      const double s = static_cast<double>(f.rgb.width) / I.info_msg.width;
      k.fx *= s;
      k.fy *= s;
      k.cx *= s;
      k.cy *= s;
    }
  }
  k.width = f.rgb.width;
  k.height = f.rgb.height;
  f.intrinsics = k;
  f.world_from_camera = geometry::CameraModel::for_robot(I.pose, pan(), tilt(), k).world_from_camera();
  return f;
}

MoveHandle Ros2Mover::point_at(const Eigen::Vector3d&) {
  return impl_->fail_now("ros2/mover has no arm command interface (joint states are read only)");
}
MoveHandle Ros2Mover::grasp(const Eigen::Vector3d&) {
  return impl_->fail_now("ros2/mover has no arm command interface (joint states are read only)");
}
MoveHandle Ros2Mover::drop() {
  return impl_->fail_now("ros2/mover has no arm command interface (joint states are read only)");
}

std::optional<msg::JointState> Ros2Mover::joint_state() const {
  if (!impl_->have_joints) return std::nullopt;
  return impl_->joint_msg;
}

bool Ros2Mover::body_alive() const noexcept { return !impl_->lost && impl_->odom.alive_writers() > 0; }
std::string Ros2Mover::link_down_reason() const {
  if (body_alive()) return "";
  if (!impl_->had_odom && impl_->lost_count == 0) return "no odometry on " + impl_->cfg.odom + " yet";
  return "the robot's odometry on " + impl_->cfg.odom + " stopped (its publisher went away or went quiet)";
}
std::uint64_t Ros2Mover::body_lost_count() const noexcept { return impl_->lost_count; }
msg::Twist Ros2Mover::last_command() const {
  std::lock_guard<std::mutex> lock(impl_->write_mutex);
  return impl_->sent;
}
std::string Ros2Mover::image_error() const { return impl_->image_error; }
std::string Ros2Mover::ground_truth_error() const { return impl_->truth_error; }

CommandState Ros2Mover::on_poll(MoveHandle handle) const {
  auto it = impl_->states.find(handle.id);
  if (it == impl_->states.end()) return {CommandStatus::kFailed, "unknown command handle"};
  return it->second;
}

void Ros2Mover::on_stop() {
  auto& I = *impl_;
  if (I.base_cmd) I.finish(*I.base_cmd, CommandStatus::kCancelled);
  if (I.camera_cmd) I.finish(*I.camera_cmd, CommandStatus::kCancelled);
  I.base_cmd.reset();
  I.camera_cmd.reset();
  I.commanded = {};
  I.write(msg::Twist{});
}

Observation Ros2Mover::on_observe(AgentContext& ctx) {
  auto& I = *impl_;
  const double now = ctx.now();
  const double dt = I.last_time >= 0 && now > I.last_time ? now - I.last_time : 0.1;
  I.last_time = now;
  if (I.cfg.lockstep) I.lockstep(dt, I.commanded);
  I.read_sensors();
  // A body that was alive and has no odometry writer any more is lost (the callback may not
  // have fired yet when the writer left gracefully).
  if (I.had_odom && I.odom.alive_writers() == 0 && !I.lost) {
    I.lost = true;
    ++I.lost_count;
  }
  // Odometry that stopped coming during a move (a writer without a liveliness lease).
  if (!I.cfg.lockstep && I.had_odom && I.base_cmd && !I.lost &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - I.last_odom_wall).count() > I.cfg.odom_timeout) {
    I.lost = true;
    ++I.lost_count;
  }
  if (I.lost) {
    I.body_lost();
    // It came back (alive and sending): new commands may run.
    if (I.odom.alive_writers() > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - I.last_odom_wall).count() <= I.cfg.odom_timeout)
      I.lost = false;
  } else {
    // A paused task issues nothing: with no command the controller sends zero once.
    msg::Twist t = I.control(now, dt);
    I.commanded = t;
    const auto moving = [](const msg::Twist& x) { return x.linear.x != 0 || x.angular.z != 0; };
    const bool start_or_stop = moving(t) != moving(I.sent);
    const bool due = moving(t) && std::chrono::duration<double>(std::chrono::steady_clock::now() - I.sent_wall).count() >= I.cfg.cmd_vel_period;
    if (start_or_stop || due || I.cfg.lockstep) I.write(t);
    I.control_camera();
  }
  Observation obs;
  obs.frame_id = ctx.step();
  obs.time = now;
  SelfState self;
  self.position = Eigen::Vector3d(I.pose.x, 0, I.pose.z);
  self.yaw = I.pose.yaw;
  self.pan = pan();
  self.tilt = tilt();
  obs.self = self;
  if (I.truth_in) {
    obs.extra["perception"] = "ground_truth";
    obs.extra["objects"] = I.truth_objects;
    obs.entities = I.truth_humans;
  }
  return obs;
}

void register_components(ComponentRegistry& registry) {
  ComponentInfo info;
  info.summary = "A robot on ROS 2 topics: cmd_vel out; odom, camera images, camera_info and joint_states in";
  info.tags = {"ros2", "transport"};
  info.default_config = describe_config<Ros2Mover::Config>();
  info.default_config["participant"] = describe_config<ParticipantConfig>();
  registry.of<lowlevel::LowLevelMover>("mover").add(
      "ros2/mover",
      [](const ComponentArgs& args, const nlohmann::json& config) -> std::unique_ptr<lowlevel::LowLevelMover> {
        return std::make_unique<Ros2Mover>(load_config<Ros2Mover::Config>(config, args.json_path));
      },
      std::move(info));
  register_remote_perception(registry);
}

}  // namespace droidlet::transport
