// RobotSimMover: per-step command execution over a RobotWorld, planning on an occupancy map.
#include "droidlet/sim/robot_sim_mover.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/geometry/camera.hpp"

namespace droidlet::sim {

using namespace droidlet::lowlevel;

namespace {
constexpr int kBase = 0, kCamera = 1, kArm = 2;
constexpr double kPosTolerance = 0.004;  // well inside the spec's 0.01 m
constexpr double kYawTolerance = 0.003;  // well inside the spec's 0.01 rad
constexpr double kWaypointTolerance = 0.05;

enum class Kind { kRelative, kAbsolute, kTurn, kExplore, kLookAt, kPanTilt, kPointAt, kGrasp, kDrop };

geometry::OccupancyGridConfig grid_config(const sim::RobotWorld& w, double resolution, int image_width = 640) {
  geometry::OccupancyGridConfig c;
  c.pixel_stride = std::max(1, image_width / 160);  // ~19k depth points per frame at any size
  c.min = w.bounds_min();
  c.max = w.bounds_max();
  c.resolution = resolution;
  c.robot_radius = sim::kBaseRadius;
  return c;
}

// The known world rasterised: every body in the obstacle band; the rest of the floor free.
geometry::OccupancyGrid rasterise(const sim::RobotWorld& w, double resolution, std::optional<std::int32_t> skip) {
  geometry::OccupancyGrid g(grid_config(w, resolution));
  g.mark_rect(w.bounds_min(), w.bounds_max(), geometry::CellState::kFree);
  const double lo = g.config().obstacle_min_height, hi = g.config().obstacle_max_height;
  auto add_box = [&](const geometry::Aabb& b) {
    if (b.max.y() < lo || b.min.y() > hi) return;
    g.mark_rect({b.min.x(), b.min.z()}, {b.max.x(), b.max.z()}, geometry::CellState::kObstacle);
    // Thin boxes may fall between cell centres: mark their corners' cells too.
    for (double x : {b.min.x(), b.max.x()})
      for (double z : {b.min.z(), b.max.z()}) g.add_point({x, 0.5 * (lo + hi), z});
    for (double x = b.min.x(); x <= b.max.x(); x += 0.5 * resolution) {
      g.add_point({x, 0.5 * (lo + hi), b.min.z()});
      g.add_point({x, 0.5 * (lo + hi), b.max.z()});
    }
    for (double z = b.min.z(); z <= b.max.z(); z += 0.5 * resolution) {
      g.add_point({b.min.x(), 0.5 * (lo + hi), z});
      g.add_point({b.max.x(), 0.5 * (lo + hi), z});
    }
  };
  for (const auto& o : w.obstacles()) add_box(o.box());
  for (const auto& o : w.objects())
    if (!skip || o.id != *skip) add_box(o.box());
  if (const auto* m = w.scene()) {
    // Sample every triangle at half the cell size; points in the band become obstacles.
    for (const auto& t : m->triangles) {
      const Eigen::Vector3d a = m->vertices[static_cast<std::size_t>(t[0])].cast<double>();
      const Eigen::Vector3d b = m->vertices[static_cast<std::size_t>(t[1])].cast<double>();
      const Eigen::Vector3d c = m->vertices[static_cast<std::size_t>(t[2])].cast<double>();
      const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
      if (ymax < lo || ymin > hi) continue;
      const double len = std::max((b - a).norm(), (c - a).norm());
      const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * resolution))));
      for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
          const Eigen::Vector3d p = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
          if (p.y() >= lo && p.y() <= hi) g.add_point(p);
        }
    }
  }
  return g;
}
}  // namespace

struct RobotSimMover::Command {
  std::uint64_t id = 0;
  Kind kind = Kind::kTurn;
  Pose2 target;             // base targets (yaw NaN = keep)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // camera / arm targets
  double pan = 0, tilt = 0;
  std::vector<Eigen::Vector2d> path;  // remaining waypoints (absolute, explore)
  int replans = 0;
  int steps = 0;
  double spin_left = 0;  // explore: radians still to turn while looking around
  bool have_goal = false;
  double tolerance = 0;   // absolute: how far from a blocked target the path may end
  bool strict = false;    // absolute: ending short of the target is a failure (not move_near)
  std::string short_of;   // the failure message when the planned path ends short of the target
  double speed = 1.0;     // fraction of the top speed (CommandOptions)
  double timeout = 0;     // seconds of agent time it may run (0 = no limit)
  double issued = 0;      // agent time when issued
};

void RobotSimMover::Config::load(ConfigReader& r) {
  r.get("always_render", always_render)
      .get("map_resolution", map_resolution)
      .get("render_threads", render_threads)
      .get("image_width", image_width)
      .get("image_height", image_height)
      .get("explore_max_steps", explore_max_steps)
      .get("max_replans", max_replans)
      .get("goal_tolerance", goal_tolerance);
  if (!(map_resolution >= 0.01 && map_resolution <= 1))
    throw ConfigError(json_path(r.path(), "map_resolution"), "must be in [0.01, 1] metres");
  if (image_width < 8 || image_height < 8 || image_width > 4096 || image_height > 4096)
    throw ConfigError(json_path(r.path(), image_width < 8 || image_width > 4096 ? "image_width" : "image_height"),
                      "must be in [8, 4096] pixels");
  if (render_threads < 1) throw ConfigError(json_path(r.path(), "render_threads"), "must be >= 1");
  if (explore_max_steps < 1) throw ConfigError(json_path(r.path(), "explore_max_steps"), "must be >= 1");
}

RobotSimulation::RobotSimulation(std::shared_ptr<RobotWorld> world) : world_(std::move(world)) {
  if (!world_) throw LogicError("RobotSimulation: no world given");
}

void RobotSimulation::step() {
  for (RobotSimMover* body : bodies_) body->advance();
  world_->step();
}

RobotSimMover::RobotSimMover(std::shared_ptr<sim::RobotWorld> world) : RobotSimMover(std::move(world), Config{}) {}

RobotSimMover::RobotSimMover(std::shared_ptr<sim::RobotWorld> world, Config config)
    : RobotSimMover(std::make_shared<RobotSimulation>(world ? std::move(world) : throw LogicError("RobotSimMover: no world")),
                    config) {}

RobotSimMover::RobotSimMover(std::shared_ptr<RobotSimulation> simulation, Config config)
    : simulation_(simulation ? std::move(simulation) : throw LogicError("RobotSimMover: no simulation")),
      world_(simulation_->world()),
      config_(config),
      renderer_(sim::RenderOptions{config.image_width, config.image_height, 1.2, config.render_threads, 20}),
      map_(grid_config(*world_, config.map_resolution, config.image_width)) {
  if (world_->perception() == sim::PerceptionMode::kGroundTruth)
    known_ = rasterise(*world_, config_.map_resolution, world_->agent().holding);
  // Where the robot stands is floor.
  map_.mark_disc({world_->agent().base.x, world_->agent().base.z}, sim::kBaseRadius, geometry::CellState::kFree);
  simulation_->bodies_.push_back(this);
}

RobotSimMover::~RobotSimMover() { std::erase(simulation_->bodies_, this); }

const geometry::OccupancyGrid& RobotSimMover::planning_map() const noexcept { return known_ ? *known_ : map_; }

MoveHandle RobotSimMover::issue(std::unique_ptr<Command> c, int slot) {
  c->id = next_id_++;
  c->issued = now_;
  states_[c->id] = {CommandStatus::kRunning, ""};
  if (slots_[slot]) finish(*slots_[slot], CommandStatus::kCancelled, "superseded by a new command");
  const MoveHandle h{c->id};
  slots_[slot] = std::move(c);
  return h;
}

void RobotSimMover::finish(Command& c, CommandStatus status, std::string message) {
  states_[c.id] = {status, std::move(message)};
}

MoveHandle RobotSimMover::move_relative(double forward, double left, double dyaw) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kRelative;
  const Pose2 b = world_->agent().base;
  const Eigen::Vector3d d = forward_of(b.yaw) * forward + left_of(b.yaw) * left;
  c->target = {b.x + d.x(), b.z + d.z(), wrap_angle(b.yaw + dyaw)};
  c->path = {{c->target.x, c->target.z}};
  return issue(std::move(c), kBase);
}

MoveHandle RobotSimMover::turn(double dyaw) { return move_relative(0, 0, dyaw); }

MoveHandle RobotSimMover::move_absolute(const Pose2& target) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kAbsolute;
  c->target = target;
  c->have_goal = true;
  c->strict = true;
  // The footprint's own size plus one cell of rasterisation: a target closer than that to free
  // space was meant as "up to the wall"; a deeper one is a mistake to report, not to drive to.
  c->tolerance = sim::kBaseRadius + config_.map_resolution;
  const MoveHandle h = issue(std::move(c), kBase);
  replan(*slots_[kBase]);
  return h;
}

MoveHandle RobotSimMover::move_absolute(const Pose2& target, const CommandOptions& options) {
  if (!(options.speed > 0 && options.speed <= 1))
    return issue_failed("move_absolute: speed must be in (0, 1], got " + std::to_string(options.speed));
  if (!(options.timeout >= 0)) return issue_failed("move_absolute: timeout must be >= 0");
  const MoveHandle h = move_absolute(target);
  if (slots_[kBase] && slots_[kBase]->id == h.id) {
    slots_[kBase]->speed = options.speed;
    slots_[kBase]->timeout = options.timeout;
  }
  return h;
}

MoveHandle RobotSimMover::issue_failed(const std::string& message) {
  const MoveHandle h{next_id_++};
  states_[h.id] = {CommandStatus::kFailed, message};
  return h;
}

MoveHandle RobotSimMover::move_near(const Pose2& target, double within) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kAbsolute;
  c->target = target;
  c->have_goal = true;
  c->tolerance = within < 0 ? config_.goal_tolerance : within;
  const MoveHandle h = issue(std::move(c), kBase);
  replan(*slots_[kBase]);
  return h;
}

MoveHandle RobotSimMover::explore() {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kExplore;
  c->spin_left = 2 * M_PI;
  return issue(std::move(c), kBase);
}

bool RobotSimMover::replan(Command& c) {
  const Pose2 b = world_->agent().base;
  const Eigen::Vector2d goal(c.target.x, c.target.z);
  auto path = planning_map().plan({b.x, b.z}, goal, c.tolerance);
  if (!path) {
    finish(c, CommandStatus::kFailed, "cannot get there: " + path.error().message);
    return false;
  }
  c.path = std::move(*path);
  c.short_of.clear();
  const Eigen::Vector2d end = c.path.empty() ? Eigen::Vector2d(b.x, b.z) : c.path.back();
  // Within a cell the shortfall is the map's rounding, not the target's fault.
  if (c.strict && (end - goal).norm() > config_.map_resolution + 1e-9) {
    std::string what = world_->blocker_at(goal.x(), goal.y());
    if (what.empty()) what = "something on my map";
    c.short_of = fmt::format("stopped {:.2f} m short of ({:.2f}, {:.2f}): {} is in the way",
                             (end - goal).norm(), goal.x(), goal.y(), what);
  }
  return true;
}

Pose2 RobotSimMover::base_state() const { return world_->agent().base; }

MoveHandle RobotSimMover::look_at(const Eigen::Vector3d& target) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kLookAt;
  c->point = target;
  return issue(std::move(c), kCamera);
}

MoveHandle RobotSimMover::set_pan_tilt(double pan, double tilt) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kPanTilt;
  c->pan = pan;
  c->tilt = tilt;
  return issue(std::move(c), kCamera);
}

double RobotSimMover::pan() const { return world_->agent().pan; }
double RobotSimMover::tilt() const { return world_->agent().tilt; }

std::optional<RgbdFrame> RobotSimMover::get_rgb_depth() {
  RgbdFrame f = renderer_.render(*world_);
  integrate_frame(f);
  return f;
}

MoveHandle RobotSimMover::point_at(const Eigen::Vector3d& target) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kPointAt;
  c->point = target;
  return issue(std::move(c), kArm);
}

MoveHandle RobotSimMover::grasp(const Eigen::Vector3d& target) {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kGrasp;
  c->point = target;
  return issue(std::move(c), kArm);
}

MoveHandle RobotSimMover::drop() {
  auto c = std::make_unique<Command>();
  c->kind = Kind::kDrop;
  return issue(std::move(c), kArm);
}

std::string RobotSimMover::holding() const {
  const auto& h = world_->agent().holding;
  return h ? world_->name_of(*h) : "";
}

CommandState RobotSimMover::on_poll(MoveHandle h) const {
  auto it = states_.find(h.id);
  if (it == states_.end()) return {CommandStatus::kFailed, "unknown command handle"};
  return it->second;
}

void RobotSimMover::on_stop() {
  for (auto& s : slots_)
    if (s) {
      if (states_[s->id].status == CommandStatus::kRunning) finish(*s, CommandStatus::kCancelled, "stopped");
      s.reset();
    }
}

void RobotSimMover::integrate_frame(const RgbdFrame& frame) {
  map_.integrate(frame);
  const Pose2 b = world_->agent().base;
  map_.mark_disc({b.x, b.z}, sim::kBaseRadius, geometry::CellState::kFree);
}

// One step towards `target`: turn towards it (up to the turn limit) and drive along the line
// once roughly facing it; the last few centimetres are a straight nudge without turning.
// Returns true once within `tolerance`. A blocked translation fails relative moves and marks
// the blocker on the map for planned ones.
bool RobotSimMover::drive_towards(Command& c, const Eigen::Vector2d& target, double tolerance) {
  const Pose2 b = world_->agent().base;
  const Eigen::Vector2d d = target - Eigen::Vector2d(b.x, b.z);
  const double dist = d.norm();
  if (dist <= tolerance) return true;
  double turn = 0;
  if (dist > 0.05) turn = wrap_angle(yaw_towards(d.x(), d.y()) - b.yaw);
  const double max_turn = sim::kMaxStepTurn * c.speed;
  const double turn_now = std::clamp(turn, -max_turn, max_turn);
  double fwd = 0, left = 0;
  if (std::abs(turn - turn_now) < 1e-12 && std::abs(turn) < 0.5) {
    const double len = std::min(dist, sim::kMaxStepDistance * c.speed);
    const Eigen::Vector3d disp = Eigen::Vector3d(d.x(), 0, d.y()) * (len / dist);
    const double yaw = b.yaw + turn_now;
    fwd = disp.dot(forward_of(yaw));
    left = disp.dot(left_of(yaw));
  }
  const sim::BaseStepResult r = world_->step_base(fwd, left, turn_now);
  if (r.blocked) {
    if (c.kind == Kind::kRelative) {
      finish(c, CommandStatus::kFailed, "blocked by " + r.blocker);
      return false;
    }
    // Put what we bumped into on the map just ahead, then plan around it.
    const Pose2 nb = world_->agent().base;
    const Eigen::Vector3d dir = Eigen::Vector3d(fwd * forward_of(nb.yaw) + left * left_of(nb.yaw)).normalized();
    const Eigen::Vector3d p = Eigen::Vector3d(nb.x, 0, nb.z) + dir * (sim::kBaseRadius + 0.03);
    for (auto* g : {&map_, known_ ? &*known_ : nullptr})
      if (g) g->mark_disc({p.x(), p.z()}, 0.06, geometry::CellState::kObstacle);
    if (++c.replans > config_.max_replans) {
      finish(c, CommandStatus::kFailed, "blocked by " + r.blocker + " and no way around was found");
      return false;
    }
    if (c.kind == Kind::kAbsolute) replan(c);
    else c.path.clear();  // explore picks a new frontier
  }
  return false;
}

void RobotSimMover::step_base_command(Command& c) {
  ++c.steps;
  const Pose2 b = world_->agent().base;
  if (c.kind == Kind::kExplore) {
    if (c.steps > config_.explore_max_steps) {
      finish(c, CommandStatus::kFailed, "exploration ran out of time");
      return;
    }
    if (c.spin_left > 0) {  // look around: the camera renders every step while exploring
      const double t = std::min(c.spin_left, sim::kMaxStepTurn);
      world_->step_base(0, 0, t);
      c.spin_left -= t;
      return;
    }
    if (c.path.empty()) {
      auto f = map_.nearest_frontier({b.x, b.z});
      if (!f) {
        finish(c, CommandStatus::kSucceeded, "");
        return;
      }
      auto path = planning_map().plan({b.x, b.z}, *f, 0.5);
      if (!path) {
        map_.mark_disc(*f, 0.1, geometry::CellState::kObstacle);  // unreachable: stop aiming at it
        return;
      }
      c.path = std::move(*path);
    }
    if (drive_towards(c, c.path.front(), kWaypointTolerance)) {
      c.path.erase(c.path.begin());
      if (c.path.empty()) c.spin_left = 2 * M_PI;  // at the frontier: look around again
    }
    return;
  }
  // In camera mode the map grows as the robot drives: replan now and then so that newly seen
  // obstacles are avoided before the base bumps into them.
  if (c.kind == Kind::kAbsolute && !known_ && c.steps % 10 == 0 && !c.path.empty() && !replan(c)) return;
  // Relative, absolute and turns: waypoints, then the final yaw.
  if (!c.path.empty()) {
    const bool last = c.path.size() == 1;
    if (drive_towards(c, c.path.front(), last ? kPosTolerance : kWaypointTolerance)) c.path.erase(c.path.begin());
    return;
  }
  if (states_[c.id].status != CommandStatus::kRunning) return;
  if (c.kind == Kind::kAbsolute && !c.short_of.empty()) {
    finish(c, CommandStatus::kFailed, c.short_of);  // as close as it gets: say why not closer
    return;
  }
  if (std::isnan(c.target.yaw)) {
    finish(c, CommandStatus::kSucceeded);
    return;
  }
  const double err = wrap_angle(c.target.yaw - b.yaw);
  if (std::abs(err) <= kYawTolerance) {
    finish(c, CommandStatus::kSucceeded);
    return;
  }
  world_->step_base(0, 0, err);
}

void RobotSimMover::step_camera_command(Command& c) {
  if (c.kind == Kind::kPanTilt) {
    world_->set_pan_tilt(c.pan, c.tilt);
    finish(c, CommandStatus::kSucceeded);
    return;
  }
  const Pose2 b = world_->agent().base;
  const Eigen::Vector3d d = c.point - Eigen::Vector3d(b.x, geometry::kCameraHeight, b.z);
  const double horiz = std::hypot(d.x(), d.z());
  const double tilt = std::atan2(d.y(), horiz);
  const double pan = horiz > 1e-9 ? wrap_angle(yaw_towards(d.x(), d.z()) - b.yaw) : world_->agent().pan;
  if (std::abs(pan) <= sim::kMaxPan) {
    world_->set_pan_tilt(pan, tilt);
    finish(c, CommandStatus::kSucceeded);
    return;
  }
  // Beyond the pan range: turn the base towards the target (when it is not busy driving).
  if (slots_[kBase] && states_[slots_[kBase]->id].status == CommandStatus::kRunning) {
    finish(c, CommandStatus::kFailed, "the target is behind me and the base is busy");
    return;
  }
  world_->step_base(0, 0, pan);
}

void RobotSimMover::step_arm_command(Command& c) {
  switch (c.kind) {
    case Kind::kPointAt:
      world_->set_pointing(c.point);
      finish(c, CommandStatus::kSucceeded);
      return;
    case Kind::kGrasp: {
      auto r = world_->grasp(c.point);
      if (r) {
        finish(c, CommandStatus::kSucceeded);
        if (known_) known_ = rasterise(*world_, config_.map_resolution, world_->agent().holding);
      } else {
        finish(c, CommandStatus::kFailed, r.error().message);
      }
      return;
    }
    case Kind::kDrop: {
      auto r = world_->drop();
      if (r) {
        finish(c, CommandStatus::kSucceeded);
        if (known_) known_ = rasterise(*world_, config_.map_resolution, world_->agent().holding);
      } else {
        finish(c, CommandStatus::kFailed, r.error().message);
      }
      return;
    }
    default:
      finish(c, CommandStatus::kFailed, "not an arm command");
  }
}

void RobotSimMover::advance() {
  ++steps_;
  const int order[3] = {kBase, kCamera, kArm};
  for (int slot : order) {
    auto& c = slots_[slot];
    if (!c) continue;
    if (states_[c->id].status == CommandStatus::kRunning && c->timeout > 0 && now_ - c->issued > c->timeout + 1e-9)
      finish(*c, CommandStatus::kFailed, fmt::format("timed out after {:g} s", c->timeout));
    if (states_[c->id].status == CommandStatus::kRunning) {
      if (slot == kBase) step_base_command(*c);
      else if (slot == kCamera) step_camera_command(*c);
      else step_arm_command(*c);
    }
    if (states_[c->id].status != CommandStatus::kRunning) c.reset();
  }
}

Observation RobotSimMover::on_observe(AgentContext& ctx) {
  now_ = ctx.now();
  Observation obs;
  obs.frame_id = ++frame_id_;
  obs.time = ctx.now();
  const auto& a = world_->agent();
  SelfState s;
  s.position = {a.base.x, 0.0, a.base.z};
  s.yaw = a.base.yaw;
  s.pan = a.pan;
  s.tilt = a.tilt;
  s.pitch = a.tilt;
  s.holding = holding();
  obs.self = s;
  const auto mode = world_->perception();
  // In "models" mode nothing of the world's bookkeeping reaches the agent: people are what the
  // detectors find in the frame, as on a robot without a motion-capture room.
  for (const auto& h : world_->humans()) {
    if (mode == sim::PerceptionMode::kModels) break;
    EntityState e;
    e.kind = "human";
    e.name = h.name;
    e.eid = h.id;
    e.position = h.at;
    e.yaw = h.yaw;
    e.look_target = h.look_at;
    obs.entities.push_back(e);
  }
  const bool camera_mode = mode != sim::PerceptionMode::kGroundTruth;
  const bool exploring = slots_[kBase] && slots_[kBase]->kind == Kind::kExplore;
  if (camera_mode || config_.always_render || exploring) {
    RgbdFrame f = renderer_.render(*world_);
    integrate_frame(f);
    if (camera_mode || config_.always_render) obs.rgbd = std::move(f);
  }
  obs.extra["perception"] = mode == sim::PerceptionMode::kModels ? "models" : camera_mode ? "camera" : "ground_truth";
  if (!camera_mode) {
    // Ground truth: the world's objects, as the spec's "in memory from the start".
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& o : world_->objects())
      objects.push_back({{"id", o.id}, {"name", o.name}, {"at", {o.at.x(), o.at.y(), o.at.z()}},
                         {"size", {o.size.x(), o.size.y(), o.size.z()}}, {"colour", o.colour},
                         {"tags", o.tags}, {"graspable", o.graspable}});
    obs.extra["objects"] = std::move(objects);
  }
  return obs;
}

void register_robot_sim_mover(ComponentRegistry& registry) {
  ComponentInfo info;
  info.summary = "Simulated robot body (locobot/habitat) over a robot world given as `world`";
  info.tags = {"sim"};
  info.default_config = describe_config<RobotSimMover::Config>();
  info.default_config["world"] = nlohmann::json::object();
  registry.of<LowLevelMover>("mover").add(
      "robot/sim_mover",
      [](const ComponentArgs& args, const nlohmann::json& config) -> std::unique_ptr<LowLevelMover> {
        ConfigReader r(config, args.json_path);
        nlohmann::json world = nlohmann::json::object();
        if (const auto* w = r.raw("world")) world = *w;
        RobotSimMover::Config c;
        c.load(r);
        r.finish();
        auto w = std::make_shared<sim::RobotWorld>(
            sim::RobotWorld::from_json(world, json_path(args.json_path, "world"), args.base_dir, true));
        auto body = std::make_unique<RobotSimMover>(std::move(w), c);
        if (args.add_world_step) {  // the body owns its world: the agent steps it
          std::weak_ptr<RobotSimulation> weak = body->simulation();
          args.add_world_step(args.name + ".world", [weak] {
            if (auto s = weak.lock()) s->step();
          });
        }
        return body;
      },
      std::move(info));
}

}  // namespace droidlet::sim
