// RobotWorld: strict loading, kinematics with the spec's limits, collisions, grasping.
#include "droidlet/sim/robot_world.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"

namespace droidlet::sim {

using namespace droidlet::geometry;  // block names

namespace {

constexpr std::int64_t kSceneBody = -1;  // collision id of the scene mesh
// A floor world is a room or a building, not a city: the occupancy map covers the bounds at
// centimetre resolution, so 1 km of bounds would ask for gigabytes before anything moves.
constexpr double kMaxExtent = 200.0;        // metres per side of the bounds
constexpr double kMaxCoordinate = 10000.0;  // metres from the origin, any point
constexpr double kMinSize = 1e-3;           // metres: a millimetre, no less (refuses subnormals)
constexpr double kMaxSize = 50.0;           // metres per extent of an object or obstacle height

Eigen::VectorXd read_numbers(const nlohmann::json& j, std::size_t n, const std::string& path) {
  if (!j.is_array() || j.size() != n)
    throw ConfigError(path, fmt::format("expected {} numbers, got {}", n, json_type_name(j)));
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!j[i].is_number()) throw ConfigError(json_path(path, i), "expected a number, got " + json_type_name(j[i]));
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
    if (!std::isfinite(v[static_cast<Eigen::Index>(i)])) throw ConfigError(json_path(path, i), "not a finite number");
    if (std::abs(v[static_cast<Eigen::Index>(i)]) > kMaxCoordinate)
      throw ConfigError(json_path(path, i), fmt::format("{} m is beyond +-{} m (no floor world is that large)", j[i].dump(), kMaxCoordinate));
  }
  return v;
}

Eigen::Vector3d read_point3(const nlohmann::json& j, const std::string& path) {
  Eigen::VectorXd v = read_numbers(j, 3, path);
  return {v[0], v[1], v[2]};
}

Eigen::Vector2d read_point2(const nlohmann::json& j, const std::string& path) {
  Eigen::VectorXd v = read_numbers(j, 2, path);
  return {v[0], v[1]};
}

const nlohmann::json& need_array(const nlohmann::json* j, const std::string& path) {
  if (!j->is_array()) throw ConfigError(path, "expected array, got " + json_type_name(*j));
  return *j;
}

}  // namespace

geometry::Aabb RobotObstacle::box() const {
  const Eigen::Vector2d lo = from.cwiseMin(to), hi = from.cwiseMax(to);
  return {{lo.x(), 0.0, lo.y()}, {hi.x(), height, hi.y()}};
}

geometry::Aabb RobotObject::box() const {
  return {{at.x() - 0.5 * size.x(), at.y(), at.z() - 0.5 * size.z()},
          {at.x() + 0.5 * size.x(), at.y() + size.y(), at.z() + 0.5 * size.z()}};
}

geometry::Aabb RobotHuman::box() const {
  return {{at.x() - 0.25, at.y(), at.z() - 0.15}, {at.x() + 0.25, at.y() + 1.7, at.z() + 0.15}};
}

geometry::Aabb RobotBillboard::box() const {
  const Eigen::Vector3d half = 0.5 * size.x() * left_of(yaw);
  const Eigen::Vector3d depth = 0.02 * forward_of(yaw);
  Eigen::Vector3d lo = at, hi = at;
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0}) {
      const Eigen::Vector3d c = at + a * half + b * depth;
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  hi.y() = at.y() + size.y();
  return {lo, hi};
}

std::filesystem::path photo_dir() {
  const char* d = std::getenv("DROIDLET_PHOTO_DIR");
  if (!d || !*d)
    throw ConfigError("DROIDLET_PHOTO_DIR",
                      "not set: billboards name photos in that folder (./droidlet sets it to the folder of the darknet "
                      "and facedetect photos; or point it at any folder of images)");
  return d;
}

Image read_photo(const std::filesystem::path& file) {
  // OpenCV stays in this file: the world's users see an RGB Image, never a cv::Mat.
  const cv::Mat m = std::filesystem::is_regular_file(file) ? cv::imread(file.string(), cv::IMREAD_COLOR) : cv::Mat();
  if (m.empty() || m.type() != CV_8UC3) throw NotFoundError("cannot read the photo '" + file.string() + "'");
  Image img = Image::make(m.cols, m.rows, 3, PixelType::kU8);
  for (int y = 0; y < m.rows; ++y) {
    const std::uint8_t* src = m.ptr<std::uint8_t>(y);
    std::uint8_t* dst = img.row<std::uint8_t>(y);
    for (int x = 0; x < m.cols; ++x) {  // BGR -> RGB
      dst[3 * x] = src[3 * x + 2];
      dst[3 * x + 1] = src[3 * x + 1];
      dst[3 * x + 2] = src[3 * x];
    }
  }
  return img;
}

RobotWorld::RobotWorld() : collision_(std::make_unique<geometry::CollisionWorld>()) {}
RobotWorld::~RobotWorld() = default;
RobotWorld::RobotWorld(RobotWorld&&) noexcept = default;
RobotWorld& RobotWorld::operator=(RobotWorld&&) noexcept = default;

const geometry::CollisionWorld& RobotWorld::collision() const { return *collision_; }

void RobotWorld::check_inside(const Eigen::Vector2d& p, const std::string& path) const {
  if (p.x() < min_.x() || p.x() > max_.x() || p.y() < min_.y() || p.y() > max_.y())
    throw ConfigError(path, fmt::format("({}, {}) is outside the bounds [[{}, {}], [{}, {}]]", p.x(), p.y(),
                                        min_.x(), min_.y(), max_.x(), max_.y()));
}

void RobotWorld::set_bounds(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) throw ConfigError("bounds", "the upper corner must exceed the lower one");
  if (hi.x() - lo.x() > kMaxExtent || hi.y() - lo.y() > kMaxExtent)
    throw ConfigError("bounds", fmt::format("{} x {} m; at most {} m per side", hi.x() - lo.x(), hi.y() - lo.y(), kMaxExtent));
  min_ = lo;
  max_ = hi;
}

std::int32_t RobotWorld::add_obstacle(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double height) {
  check_inside(from, "from");
  check_inside(to, "to");
  if (!(height >= kMinSize && height <= kMaxSize))
    throw ConfigError("height", fmt::format("must be {} ... {} m, got {}", kMinSize, kMaxSize, height));
  if (std::abs(from.x() - to.x()) < 1e-6 || std::abs(from.y() - to.y()) < 1e-6)
    throw ConfigError("to", "the obstacle has no area (from and to share an x or z)");
  RobotObstacle o{next_id_++, from, to, height};
  collision_->set_box(o.id, o.box());
  obstacles_.push_back(o);
  return o.id;
}

std::int32_t RobotWorld::add_object(RobotObject object) {
  if (object.name.empty()) throw ConfigError("name", "must not be empty");
  // Names are labels, not keys: two objects may both be "cube" (each has its own id).
  check_inside({object.at.x(), object.at.z()}, "at");
  if (object.at.y() < 0) throw ConfigError("at", "below the floor (y < 0)");
  if (object.size.minCoeff() <= 0) throw ConfigError("size", "every extent must be > 0");
  if (object.size.minCoeff() < kMinSize || object.size.maxCoeff() > kMaxSize)
    throw ConfigError("size", fmt::format("every extent must be {} ... {} m, got [{}, {}, {}]", kMinSize, kMaxSize,
                                          object.size.x(), object.size.y(), object.size.z()));
  object.id = next_id_++;
  collision_->set_box(object.id, object.box());
  objects_.push_back(std::move(object));
  return objects_.back().id;
}

std::int32_t RobotWorld::add_human(RobotHuman human) {
  if (human.name.empty()) throw ConfigError("name", "must not be empty");
  if (this->human(human.name)) throw ConfigError("name", "duplicate human name '" + human.name + "'");
  check_inside({human.at.x(), human.at.z()}, "at");
  human.id = next_id_++;
  humans_.push_back(std::move(human));
  return humans_.back().id;
}

std::int32_t RobotWorld::add_billboard(RobotBillboard billboard) {
  if (billboard.image.empty() || billboard.image.channels != 3 || billboard.image.type != PixelType::kU8)
    throw ConfigError("photo", "the billboard needs an RGB U8 image");
  if (!(billboard.size.minCoeff() >= kMinSize && billboard.size.maxCoeff() <= kMaxSize))
    throw ConfigError("size", fmt::format("width and height must be {} ... {} m, got [{}, {}]", kMinSize, kMaxSize,
                                          billboard.size.x(), billboard.size.y()));
  check_inside({billboard.at.x(), billboard.at.z()}, "at");
  if (billboard.at.y() < 0) throw ConfigError("at", "below the floor (y < 0)");
  if (!std::isfinite(billboard.yaw)) throw ConfigError("yaw", "not a finite number");
  billboard.yaw = wrap_angle(billboard.yaw);
  billboard.id = next_id_++;
  collision_->set_box(billboard.id, billboard.box());
  billboards_.push_back(std::move(billboard));
  return billboards_.back().id;
}

void RobotWorld::set_scene(geometry::TriangleMesh mesh, std::string source) {
  mesh.validate();
  scene_first_id_ = next_id_;
  next_id_ += static_cast<std::int32_t>(mesh.part_names.size());
  collision_->set_mesh(kSceneBody, mesh);
  scene_ = std::move(mesh);
  scene_source_ = std::move(source);
}

void RobotWorld::set_agent(const RobotAgent& agent) {
  check_inside({agent.base.x, agent.base.z}, "at");
  agent_ = agent;
  agent_.base.yaw = wrap_angle(agent_.base.yaw);
  attach_held();
}

const RobotObject* RobotWorld::object(const std::string& name) const {
  for (const auto& o : objects_)
    if (o.name == name) return &o;
  return nullptr;
}

const RobotHuman* RobotWorld::human(const std::string& name) const {
  for (const auto& h : humans_)
    if (h.name == name) return &h;
  return nullptr;
}

std::string RobotWorld::kind_of(std::int32_t id) const {
  for (const auto& o : obstacles_)
    if (o.id == id) return "obstacle";
  for (const auto& o : objects_)
    if (o.id == id) return "object";
  for (const auto& h : humans_)
    if (h.id == id) return "human";
  for (const auto& b : billboards_)
    if (b.id == id) return "billboard";
  if (scene_ && id >= scene_first_id_ && id < scene_first_id_ + static_cast<std::int32_t>(scene_->part_names.size()))
    return "scene";
  return "";
}

std::string RobotWorld::name_of(std::int32_t id) const {
  for (std::size_t i = 0; i < obstacles_.size(); ++i)
    if (obstacles_[i].id == id) return fmt::format("obstacle {}", i);
  for (const auto& o : objects_)
    if (o.id == id) return o.name;
  for (const auto& h : humans_)
    if (h.id == id) return h.name;
  for (const auto& b : billboards_)
    if (b.id == id) return "billboard " + b.photo;
  if (kind_of(id) == "scene") return scene_->part_names[static_cast<std::size_t>(id - scene_first_id_)];
  return "";
}

std::string RobotWorld::blocker_at(double x, double z) const {
  if (x - kBaseRadius < min_.x() || x + kBaseRadius > max_.x() || z - kBaseRadius < min_.y() ||
      z + kBaseRadius > max_.y())
    return "the world's edge";
  auto hit = collision_->disc_collision(x, z, kBaseRadius);
  if (!hit) return "";
  if (*hit == kSceneBody) return "a wall of the scene";
  for (std::size_t i = 0; i < obstacles_.size(); ++i)
    if (obstacles_[i].id == *hit) return "an obstacle";
  const std::string n = name_of(static_cast<std::int32_t>(*hit));
  return n.empty() ? "something" : "the " + n;
}

bool RobotWorld::base_free(double x, double z) const { return blocker_at(x, z).empty(); }

BaseStepResult RobotWorld::step_base(double forward, double left, double dyaw) {
  BaseStepResult r;
  r.turned = std::clamp(dyaw, -kMaxStepTurn, kMaxStepTurn);
  agent_.base.yaw = wrap_angle(agent_.base.yaw + r.turned);
  Eigen::Vector3d d = forward_of(agent_.base.yaw) * forward + left_of(agent_.base.yaw) * left;
  double len = d.norm();
  if (len > kMaxStepDistance) {
    d *= kMaxStepDistance / len;
    len = kMaxStepDistance;
  }
  if (len > 0) {
    // Sweep in 1 cm steps so a thin wall is never jumped over.
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.01)));
    const double x0 = agent_.base.x, z0 = agent_.base.z;
    // A base that starts overlapping something (placed there by the scenario) may move out of
    // it, but not into anything else.
    const std::string start_blocker = blocker_at(x0, z0);
    double done = 0;
    for (int k = 1; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      const double x = x0 + d.x() * f, z = z0 + d.z() * f;
      std::string b = blocker_at(x, z);
      if (!b.empty() && b != start_blocker) {
        r.blocked = true;
        r.blocker = std::move(b);
        break;
      }
      done = f;
    }
    agent_.base.x = x0 + d.x() * done;
    agent_.base.z = z0 + d.z() * done;
    r.moved = len * done;
  }
  attach_held();
  return r;
}

void RobotWorld::set_pan_tilt(double pan, double tilt) {
  agent_.pan = std::clamp(wrap_angle(pan), -kMaxPan, kMaxPan);
  agent_.tilt = std::clamp(tilt, -kMaxTilt, kMaxTilt);
}

double RobotWorld::reach_distance(const RobotObject& o) const {
  const geometry::Aabb b = o.box();
  const double dx = std::max({b.min.x() - agent_.base.x, 0.0, agent_.base.x - b.max.x()});
  const double dz = std::max({b.min.z() - agent_.base.z, 0.0, agent_.base.z - b.max.z()});
  return std::hypot(dx, dz);
}

Result<std::string> RobotWorld::grasp(const Eigen::Vector3d& target) {
  if (agent_.holding) return fail(ErrorCode::kBusy, "I am already holding the " + name_of(*agent_.holding));
  const RobotObject* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& o : objects_) {
    const geometry::Aabb b = o.box();
    const Eigen::Vector3d nearest = target.cwiseMax(b.min).cwiseMin(b.max);
    const double d = (nearest - target).norm();
    if (d < best_d) {
      best_d = d;
      best = &o;
    }
  }
  if (!best || best_d > 0.5)
    return fail(ErrorCode::kNotFound, fmt::format("there is nothing to grasp at ({:.2f}, {:.2f}, {:.2f})",
                                                  target.x(), target.y(), target.z()));
  if (!best->graspable) return fail(ErrorCode::kInvalidArgument, "the " + best->name + " cannot be picked up");
  const double reach = reach_distance(*best);
  if (reach > kArmReach)
    return fail(ErrorCode::kOutOfReach,
                fmt::format("the {} is out of reach ({:.2f} m away, the arm reaches {:.1f} m)", best->name, reach, kArmReach));
  agent_.holding = best->id;
  collision_->set_enabled(best->id, false);
  attach_held();
  return best->name;
}

Result<std::string> RobotWorld::drop() {
  if (!agent_.holding) return fail(ErrorCode::kNotFound, "I am not holding anything");
  auto it = std::find_if(objects_.begin(), objects_.end(), [&](const RobotObject& o) { return o.id == *agent_.holding; });
  RobotObject& o = *it;
  const double ahead = kBaseRadius + 0.5 * std::max(o.size.x(), o.size.z()) + 0.05;
  const Eigen::Vector3d p = Eigen::Vector3d(agent_.base.x, 0, agent_.base.z) + forward_of(agent_.base.yaw) * ahead;
  RobotObject placed = o;
  placed.at = p;
  const geometry::Aabb b = placed.box();
  if (b.min.x() < min_.x() || b.max.x() > max_.x() || b.min.z() < min_.y() || b.max.z() > max_.y())
    return fail(ErrorCode::kOutOfReach, "there is no room to put the " + o.name + " down here");
  // The floor in front must be clear of other bodies: probe with a disc the object's size.
  collision_->set_enabled(o.id, false);
  if (auto hit = collision_->disc_collision(p.x(), p.z(), 0.5 * std::max(o.size.x(), o.size.z())))
    return fail(ErrorCode::kOutOfReach, "there is no room to put the " + o.name + " down here");
  o.at = p;
  collision_->set_box(o.id, o.box());
  collision_->set_enabled(o.id, true);
  agent_.holding.reset();
  return o.name;
}

void RobotWorld::move_human(const std::string& name, const std::optional<Eigen::Vector3d>& at,
                            const std::optional<Eigen::Vector3d>& look_at) {
  auto it = std::find_if(humans_.begin(), humans_.end(), [&](const RobotHuman& h) { return h.name == name; });
  if (it == humans_.end()) throw NotFoundError("no human called '" + name + "'");
  if (at) it->at = *at;
  if (look_at) {
    it->look_at = *look_at;
    const Eigen::Vector3d d = *look_at - it->at;
    if (std::hypot(d.x(), d.z()) > 1e-9) it->yaw = yaw_towards(d.x(), d.z());
  }
}

void RobotWorld::attach_held() {
  if (!agent_.holding) return;
  for (auto& o : objects_)
    if (o.id == *agent_.holding) {
      // Carried in front of the base, above the floor, inside the arm's reach.
      o.at = Eigen::Vector3d(agent_.base.x, 0.4, agent_.base.z) + forward_of(agent_.base.yaw) * 0.3;
      collision_->set_box(o.id, o.box());
    }
}

void RobotWorld::step() {
  attach_held();
  ++steps_;
}

nlohmann::json RobotWorld::report_json() const {
  nlohmann::json agent = {{"at", {agent_.base.x, 0.0, agent_.base.z}},
                          {"yaw", agent_.base.yaw},
                          {"pan", agent_.pan},
                          {"tilt", agent_.tilt},
                          {"holding", agent_.holding ? nlohmann::json(name_of(*agent_.holding)) : nlohmann::json(nullptr)}};
  nlohmann::json humans = nlohmann::json::array();
  for (const auto& h : humans_) humans.push_back({{"name", h.name}, {"at", {h.at.x(), h.at.y(), h.at.z()}}, {"yaw", h.yaw}});
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : objects_) objects.push_back({{"name", o.name}, {"at", {o.at.x(), o.at.y(), o.at.z()}}});
  return {{"agent", agent}, {"humans", humans}, {"objects", objects}};
}

// --- strict JSON ------------------------------------------------------------------------------

RobotWorld RobotWorld::from_json(const nlohmann::json& world, const std::string& path,
                                 const std::filesystem::path& base_dir, bool allow_scene) {
  RobotWorld w;
  ConfigReader r(world, path);
  // Re-throw building errors with the full JSON path of the offending entry.
  auto at_path = [](const std::string& base, auto&& fn) {
    try {
      return fn();
    } catch (const ConfigError& e) {
      std::string msg = e.what();
      const std::string prefix = e.path() + ": ";
      if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
      throw ConfigError(json_path(base, e.path()), msg);
    }
  };
  if (const auto* b = r.raw("bounds")) {
    const std::string p = json_path(path, "bounds");
    if (!b->is_array() || b->size() != 2) throw ConfigError(p, "expected [[x, z], [x, z]]");
    const Eigen::Vector2d lo = read_point2((*b)[0], json_path(p, 0)), hi = read_point2((*b)[1], json_path(p, 1));
    at_path(path, [&] { w.set_bounds(lo, hi); return 0; });
  }
  if (const auto* obs = r.raw("obstacles")) {
    const std::string p = json_path(path, "obstacles");
    const auto& arr = need_array(obs, p);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string ip = json_path(p, i);
      ConfigReader o(arr[i], ip);
      const nlohmann::json* from = o.raw("from");
      const nlohmann::json* to = o.raw("to");
      if (!from) throw ConfigError(json_path(ip, "from"), "required key is missing");
      if (!to) throw ConfigError(json_path(ip, "to"), "required key is missing");
      const Eigen::Vector2d f = read_point2(*from, json_path(ip, "from")), t = read_point2(*to, json_path(ip, "to"));
      double height = 1.0;
      o.get("height", height);
      o.finish();
      at_path(ip, [&] { return w.add_obstacle(f, t, height); });
    }
  }
  if (const auto* objs = r.raw("objects")) {
    const std::string p = json_path(path, "objects");
    const auto& arr = need_array(objs, p);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string ip = json_path(p, i);
      ConfigReader o(arr[i], ip);
      RobotObject obj;
      o.require("name", obj.name);
      const nlohmann::json* at = o.raw("at");
      if (!at) throw ConfigError(json_path(ip, "at"), "required key is missing");
      obj.at = read_point3(*at, json_path(ip, "at"));
      if (const auto* s = o.raw("size")) obj.size = read_point3(*s, json_path(ip, "size"));
      o.get("colour", obj.colour).get("tags", obj.tags).get("graspable", obj.graspable);
      o.finish();
      at_path(ip, [&] { return w.add_object(obj); });
    }
  }
  if (const auto* hs = r.raw("humans")) {
    const std::string p = json_path(path, "humans");
    const auto& arr = need_array(hs, p);
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string ip = json_path(p, i);
      ConfigReader o(arr[i], ip);
      RobotHuman h;
      o.require("name", h.name);
      if (const auto* at = o.raw("at")) h.at = read_point3(*at, json_path(ip, "at"));
      o.get("yaw", h.yaw);
      if (const auto* la = o.raw("look_at")) h.look_at = read_point3(*la, json_path(ip, "look_at"));
      o.finish();
      at_path(ip, [&] { return w.add_human(h); });
    }
  }
  if (const auto* bs = r.raw("billboards")) {
    const std::string p = json_path(path, "billboards");
    const auto& arr = need_array(bs, p);
    // The folder is asked for only when there are billboards: other worlds run without it.
    const std::filesystem::path dir = arr.empty() ? std::filesystem::path() : photo_dir();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string ip = json_path(p, i);
      ConfigReader o(arr[i], ip);
      RobotBillboard b;
      o.require("photo", b.photo);
      const nlohmann::json* at = o.raw("at");
      if (!at) throw ConfigError(json_path(ip, "at"), "required key is missing");
      b.at = read_point3(*at, json_path(ip, "at"));
      const nlohmann::json* size = o.raw("size");
      if (!size) throw ConfigError(json_path(ip, "size"), "required key is missing");
      b.size = read_point2(*size, json_path(ip, "size"));
      o.get("yaw", b.yaw);
      o.finish();
      const std::filesystem::path rel(b.photo);
      if (b.photo.empty() || rel.is_absolute() || rel.lexically_normal().string().rfind("..", 0) == 0)
        throw ConfigError(json_path(ip, "photo"), "'" + b.photo + "' must name a file inside the photo folder");
      const std::filesystem::path file = dir / rel;
      if (!std::filesystem::exists(file))
        throw ConfigError(json_path(ip, "photo"), "'" + b.photo + "' is not in the photo folder " + dir.string() +
                                                      " ($DROIDLET_PHOTO_DIR)");
      try {
        b.image = read_photo(file);
      } catch (const NotFoundError& e) {
        throw ConfigError(json_path(ip, "photo"), e.what());
      }
      at_path(ip, [&] { return w.add_billboard(std::move(b)); });
    }
  }
  if (allow_scene) {
    std::string scene;
    r.get("scene", scene);
    if (!scene.empty()) {
      std::filesystem::path sp(scene);
      if (sp.is_relative()) sp = base_dir / sp;
      try {
        w.set_scene(geometry::load_mesh(sp), scene);
      } catch (const Error& e) {
        throw ConfigError(json_path(path, "scene"), e.what());
      }
    }
  }
  RobotAgent agent;
  if (const auto* a = r.raw("agent")) {
    const std::string ap = json_path(path, "agent");
    ConfigReader o(*a, ap);
    if (const auto* at = o.raw("at")) {
      const Eigen::Vector3d p3 = read_point3(*at, json_path(ap, "at"));
      agent.base.x = p3.x();
      agent.base.z = p3.z();
    }
    o.get("yaw", agent.base.yaw).get("pan", agent.pan).get("tilt", agent.tilt);
    o.finish();
    at_path(ap, [&] { w.set_agent(agent); return 0; });
    w.set_pan_tilt(agent.pan, agent.tilt);
  }
  std::string perception = "ground_truth";
  r.get("perception", perception);
  if (perception == "ground_truth")
    w.perception_ = PerceptionMode::kGroundTruth;
  else if (perception == "camera")
    w.perception_ = PerceptionMode::kCamera;
  else if (perception == "models")
    w.perception_ = PerceptionMode::kModels;
  else
    throw ConfigError(json_path(path, "perception"),
                      "expected \"ground_truth\", \"camera\" or \"models\", got \"" + perception + "\"");
  r.finish();
  return w;
}

void RobotWorld::move_human(const std::string& name, const Eigen::Vector3d& at) {
  for (auto& h : humans_)
    if (h.name == name) {
      h.at = Eigen::Vector3d(at.x(), 0.0, at.z());
      return;
    }
  throw NotFoundError("no human called '" + name + "'");
}

void RobotWorld::set_human_look(const std::string& name, const Eigen::Vector3d& target) {
  for (auto& h : humans_)
    if (h.name == name) {
      h.look_at = target;
      Eigen::Vector3d d = target - h.at;
      if (d.x() * d.x() + d.z() * d.z() > 1e-12) h.yaw = yaw_towards(d.x(), d.z());
      return;
    }
  throw NotFoundError("no human called '" + name + "'");
}

}  // namespace droidlet::sim
