// Small out-of-line pieces of the core value types.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <cstdio>
#include <mutex>

#include "droidlet/core/config.hpp"
#include "droidlet/core/logging.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/core/observer.hpp"
#include "droidlet/core/result.hpp"

namespace droidlet {

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::kNotFound: return "not_found";
    case ErrorCode::kAmbiguous: return "ambiguous";
    case ErrorCode::kOutOfReach: return "out_of_reach";
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kBusy: return "busy";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kCancelled: return "cancelled";
    case ErrorCode::kFailed: return "failed";
  }
  return "failed";
}

const char* to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::kStep: return "step";
    case EventKind::kChatIn: return "chat_in";
    case EventKind::kChatOut: return "chat_out";
    case EventKind::kLogicalForm: return "logical_form";
    case EventKind::kTaskAdded: return "task_added";
    case EventKind::kTaskStatus: return "task_status";
    case EventKind::kDialogue: return "dialogue";
    case EventKind::kPerception: return "perception";
    case EventKind::kMemory: return "memory";
    case EventKind::kComponentError: return "component_error";
    case EventKind::kCustom: return "custom";
  }
  return "custom";
}

std::size_t pixel_type_size(PixelType type) noexcept {
  switch (type) {
    case PixelType::kU8: return 1;
    case PixelType::kU16: return 2;
    case PixelType::kI32: return 4;
    case PixelType::kF32: return 4;
  }
  return 1;
}

Image Image::make(int width, int height, int channels, PixelType type) {
  if (width < 0 || height < 0 || channels <= 0) throw LogicError("Image::make: bad size");
  Image img;
  img.width = width;
  img.height = height;
  img.channels = channels;
  img.type = type;
  img.data = std::make_shared<std::vector<std::uint8_t>>(
      static_cast<std::size_t>(width) * height * channels * pixel_type_size(type), 0);
  return img;
}

// A voxel DDA walk (Amanatides & Woo): every cell the ray crosses, in order.
std::optional<Eigen::Vector3i> VoxelView::first_solid_on_ray(const Eigen::Vector3d& from,
                                                               const Eigen::Vector3d& direction,
                                                               double max_distance) const {
  const double len = direction.norm();
  if (len == 0) return std::nullopt;
  const Eigen::Vector3d d = direction / len;
  // Cell c covers [c, c+1) on each axis; walk the cells the ray crosses in order.
  Eigen::Vector3i cell(static_cast<int>(std::floor(from.x())), static_cast<int>(std::floor(from.y())),
                       static_cast<int>(std::floor(from.z())));
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      step[a] = 1;
      t_max[a] = (cell[a] + 1 - from[a]) / d[a];
      t_delta[a] = 1 / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_max[a] = (from[a] - cell[a]) / -d[a];
      t_delta[a] = -1 / d[a];
    } else {
      step[a] = 0;
      t_max[a] = kInf;
      t_delta[a] = kInf;
    }
  }
  const Eigen::Vector3i lo = bounds_min(), hi = bounds_max();
  double t = 0;
  while (t <= max_distance) {
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    t = t_max[a];
    if (t > max_distance) break;
    cell[a] += step[a];
    t_max[a] += t_delta[a];
    if (solid(cell)) return cell;
    // Once outside and moving away on that axis, nothing more can be hit.
    if ((step[a] > 0 && cell[a] > hi[a]) || (step[a] < 0 && cell[a] < lo[a])) break;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// EventBus

void EventBus::add(std::shared_ptr<AgentObserver> observer) {
  if (!observer) throw LogicError("EventBus::add: null observer");
  std::lock_guard lock(mutex_);
  observers_.push_back(std::move(observer));
}

void EventBus::remove(const std::shared_ptr<AgentObserver>& observer) {
  std::lock_guard lock(mutex_);
  std::erase(observers_, observer);
}

void EventBus::publish(const AgentEvent& event) const {
  std::vector<std::shared_ptr<AgentObserver>> copy;
  {
    std::lock_guard lock(mutex_);
    copy = observers_;
  }
  for (const auto& o : copy) {
    try {
      o->on_event(event);
    } catch (const std::exception& e) {
      Logger("events").error("observer threw on {} event: {}", to_string(event.kind), e.what());
    }
  }
}

std::size_t EventBus::size() const {
  std::lock_guard lock(mutex_);
  return observers_.size();
}

// ---------------------------------------------------------------------------------------------
// JSON paths and strict config reading

std::string json_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

std::string json_path(const std::string& base, std::size_t index) {
  return base + "[" + std::to_string(index) + "]";
}

std::string json_type_name(const nlohmann::json& v) {
  if (v.is_number_integer()) return "integer";
  if (v.is_number()) return "number";
  return v.type_name();
}

namespace detail {
void check_json_integer(const nlohmann::json& v, const std::string& path, long long min, unsigned long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > max) throw ConfigError(path, "integer " + std::to_string(u) + " is outside " + range);
    return;
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < min || (i > 0 && static_cast<std::uint64_t>(i) > max))
      throw ConfigError(path, "integer " + std::to_string(i) + " is outside " + range);
    return;
  }
  if (v.is_number_float()) {
    // Compared as doubles before any cast: casting 1e300 to an integer type is undefined.
    const double d = v.get<double>();
    if (!std::isfinite(d) || d != std::floor(d))
      throw ConfigError(path, "expected integer, got number " + v.dump());
    if (d < static_cast<double>(min) || d >= static_cast<double>(max) + 1.0)
      throw ConfigError(path, "integer " + v.dump() + " is outside " + range);
    return;
  }
  throw ConfigError(path, "expected integer, got " + json_type_name(v));
}
}  // namespace detail

ConfigReader::ConfigReader(const nlohmann::json& object, std::string path)
    : object_(&object), path_(std::move(path)) {
  if (!object.is_null() && !object.is_object())
    throw ConfigError(path_, "expected object, got " + json_type_name(object));
}

ConfigReader ConfigReader::describing() {
  ConfigReader r;
  r.describe_ = true;
  return r;
}

const nlohmann::json* ConfigReader::take(const std::string& key) {
  read_.insert(key);
  if (!object_ || object_->is_null()) return nullptr;
  auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

const nlohmann::json* ConfigReader::raw(const std::string& key) {
  if (describe_) return nullptr;
  return take(key);
}

bool ConfigReader::has(const std::string& key) const {
  return object_ && object_->is_object() && object_->contains(key);
}

void ConfigReader::finish() const {
  if (describe_ || !object_ || object_->is_null()) return;
  for (const auto& [k, _] : object_->items()) {
    if (read_.count(k)) continue;
    std::string known;
    for (const auto& r : read_) known += (known.empty() ? "" : ", ") + r;
    throw ConfigError(json_path(path_, k),
                      "unknown key; known keys: " + (known.empty() ? std::string("(none)") : known));
  }
}

}  // namespace droidlet
