// The agent's side of a perception module in another process: frames out on sensor_msgs/Image
// plus a meta String, results back as a String, one frame in flight at a time.
#include "droidlet/transport/remote_perception.hpp"

#include <chrono>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/transport/remote_body.hpp"

namespace droidlet::transport {

using nlohmann::json;
using perception::ObjectPercept;
using perception::PerceptionOutput;

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

json vec(const Eigen::Vector3d& v) {
  return json::array({wire_double(v.x()), wire_double(v.y()), wire_double(v.z())});
}

Eigen::Vector3d vec_from(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    throw ParseError(path + ": expected [x, y, z], got " + j.dump());
  return {wire_double(j[0], path + "[0]"), wire_double(j[1], path + "[1]"),
          wire_double(j[2], path + "[2]")};
}

const json& field(const json& j, const char* key, const std::string& path) {
  if (!j.is_object()) throw ParseError(path + ": expected an object");
  auto it = j.find(key);
  if (it == j.end()) throw ParseError(path + "." + key + ": missing");
  return *it;
}

template <class T>
T typed(const json& j, const std::string& path, const char* what) {
  try {
    return j.get<T>();
  } catch (const json::exception&) {
    throw ParseError(path + ": expected " + what + ", got " + j.dump());
  }
}

}  // namespace

std::string perception_topic(const std::string& id, const std::string& part) {
  if (id.empty() ||
      id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
          std::string::npos)
    throw ConfigError("module", "'" + id + "' is not a ROS name segment (letters, digits, _)");
  return "/droidlet/perception/" + id + "/" + part;
}

json perception_output_to_json(const PerceptionOutput& o) {
  json objects = json::array();
  for (const auto& p : o.objects) {
    json j = {{"label", p.label},
              {"confidence", wire_double(p.confidence)},
              {"position", vec(p.position)},
              {"colour", p.colour},
              {"properties", p.properties},
              {"tags", p.tags},
              {"feature", p.feature},
              {"track_id", p.track_id},
              {"source_id", p.source_id}};
    if (p.box)
      j["box"] = {wire_double(p.box->x0), wire_double(p.box->y0), wire_double(p.box->x1),
                  wire_double(p.box->y1)};
    if (p.bounds) j["bounds"] = {vec(p.bounds->min()), vec(p.bounds->max())};
    objects.push_back(std::move(j));
  }
  Observation carrier;  // entities and self share the observation's wire form
  carrier.entities = o.entities;
  carrier.self = o.self;
  json c = observation_to_json(carrier);
  json j = {{"frame_id", o.frame_id},
            {"source", o.source},
            {"objects", objects},
            {"entities", c["entities"]},
            {"extra", o.extra}};
  if (c.contains("self")) j["self"] = c["self"];
  return j;
}

PerceptionOutput perception_output_from_json(const json& j) {
  const std::string p = "result";
  PerceptionOutput o;
  o.frame_id =
      typed<std::uint64_t>(field(j, "frame_id", p), p + ".frame_id", "an unsigned integer");
  o.source = typed<std::string>(field(j, "source", p), p + ".source", "a string");
  o.extra = field(j, "extra", p);
  const auto& objs = field(j, "objects", p);
  if (!objs.is_array()) throw ParseError(p + ".objects: expected an array");
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const std::string op = p + ".objects[" + std::to_string(i) + "]";
    const auto& x = objs[i];
    ObjectPercept q;
    q.label = typed<std::string>(field(x, "label", op), op + ".label", "a string");
    q.confidence = wire_double(field(x, "confidence", op), op + ".confidence");
    q.position = vec_from(field(x, "position", op), op + ".position");
    q.colour = typed<std::string>(field(x, "colour", op), op + ".colour", "a string");
    q.properties = typed<std::vector<std::string>>(field(x, "properties", op), op + ".properties",
                                                   "an array of strings");
    q.tags =
        typed<std::vector<std::string>>(field(x, "tags", op), op + ".tags", "an array of strings");
    q.feature =
        typed<std::vector<float>>(field(x, "feature", op), op + ".feature", "an array of numbers");
    q.track_id = typed<std::int64_t>(field(x, "track_id", op), op + ".track_id", "an integer");
    q.source_id = typed<std::int64_t>(field(x, "source_id", op), op + ".source_id", "an integer");
    if (auto b = x.find("box"); b != x.end()) {
      if (!b->is_array() || b->size() != 4)
        throw ParseError(op + ".box: expected [x0, y0, x1, y1]");
      q.box = perception::Box2{
          wire_double((*b)[0], op + ".box[0]"), wire_double((*b)[1], op + ".box[1]"),
          wire_double((*b)[2], op + ".box[2]"), wire_double((*b)[3], op + ".box[3]")};
    }
    if (auto b = x.find("bounds"); b != x.end()) {
      if (!b->is_array() || b->size() != 2) throw ParseError(op + ".bounds: expected [min, max]");
      q.bounds = Eigen::AlignedBox3d(vec_from((*b)[0], op + ".bounds[0]"),
                                     vec_from((*b)[1], op + ".bounds[1]"));
    }
    o.objects.push_back(std::move(q));
  }
  json c = {{"frame_id", std::uint64_t{0}},
            {"time", 0.0},
            {"extra", json::object()},
            {"entities", field(j, "entities", p)}};
  if (j.contains("self")) c["self"] = j["self"];
  try {
    Observation carrier = observation_from_json(c);
    o.entities = std::move(carrier.entities);
    o.self = carrier.self;
  } catch (const ParseError& e) {
    std::string m = e.what();
    if (m.rfind("observation", 0) == 0) m = p + m.substr(std::string("observation").size());
    throw ParseError(m);
  }
  return o;
}

void RemotePerceptionModule::Config::load(ConfigReader& r) {
  if (const auto* p = r.raw("participant"))
    participant = load_config<ParticipantConfig>(*p, json_path(r.path(), "participant"));
  r.get("module", module).get("every", every).get("result_timeout", result_timeout);
  if (!r.described().empty()) return;
  if (every < 1) throw ConfigError(json_path(r.path(), "every"), "must be at least 1");
  if (!(result_timeout > 0))
    throw ConfigError(json_path(r.path(), "result_timeout"), "must be > 0 seconds");
  try {
    perception_topic(module, "result");
  } catch (const ConfigError& e) {
    throw ConfigError(json_path(r.path(), "module"), e.what());
  }
}

struct RemotePerceptionModule::Wire {
  Participant participant;
  Publisher<msg::Image> color, depth, segmentation;
  Publisher<msg::String> meta;
  Subscriber<msg::String> result;
  msg::Image image;  // reused: frame buffers keep their capacity
  msg::String text;
  Wire(const ParticipantConfig& pc, const std::string& id)
      : participant(pc),
        color(participant, perception_topic(id, "color")),
        depth(participant, perception_topic(id, "depth")),
        segmentation(participant, perception_topic(id, "segmentation")),
        meta(participant, perception_topic(id, "meta")),
        result(participant, perception_topic(id, "result")) {}

  void send(Publisher<msg::Image>& pub, const Image& im, const char* encoding,
            const msg::Header& h) {
    image.header = h;
    image.width = static_cast<std::uint32_t>(im.width);
    image.height = static_cast<std::uint32_t>(im.height);
    image.encoding = encoding;
    image.is_bigendian = 0;
    image.step = static_cast<std::uint32_t>(im.stride());
    image.data.assign(im.data->begin(), im.data->end());
    pub.write(image);
  }
};

RemotePerceptionModule::RemotePerceptionModule(std::string name, Config config)
    : PerceptionModule(std::move(name), PerceptionModule::Config{config.every}),
      config_(std::move(config)) {
  wire_ = std::make_unique<Wire>(config_.participant, config_.module);
}

RemotePerceptionModule::RemotePerceptionModule(const ComponentArgs& args, Config config)
    : RemotePerceptionModule(args.name.empty() ? "remote_perception" : args.name,
                             std::move(config)) {}

RemotePerceptionModule::~RemotePerceptionModule() = default;

PerceptionOutput RemotePerceptionModule::on_perceive(const perception::PerceptionContext& ctx) {
  PerceptionOutput out;
  bool have = false;
  // Results: the one of the frame in flight ends it; stale ones (of a frame given up) are dropped.
  while (wire_->result.take(wire_->text)) {
    json r = json::parse(wire_->text.data, nullptr, false);
    if (r.is_discarded() || !r.is_object()) {
      last_error_ = "a result that is not a JSON object";
      ++stats_.failed;
      continue;
    }
    const std::uint64_t fid = r.value("frame_id", std::uint64_t{0});
    if (fid != in_flight_) continue;
    in_flight_ = 0;
    stats_.last_latency = steady_seconds() - sent_at_;
    if (auto e = r.find("error"); e != r.end()) {
      last_error_ = e->is_string() ? e->get<std::string>() : e->dump();
      ++stats_.failed;
      continue;
    }
    try {
      out = perception_output_from_json(r);
      have = true;
      ++stats_.completed;
    } catch (const ParseError& e) {
      last_error_ = e.what();
      ++stats_.failed;
    }
  }
  if (in_flight_ && steady_seconds() - sent_at_ > config_.result_timeout) {
    ++stats_.lost;
    in_flight_ = 0;
  }
  const Observation& obs = ctx.observation;
  if (obs.rgbd && !obs.rgbd->rgb.empty()) {
    if (in_flight_) {
      ++stats_.dropped;
    } else {
      const RgbdFrame& f = *obs.rgbd;
      const std::uint64_t fid =
          obs.frame_id ? obs.frame_id : ctx.step + 1;  // never 0: 0 means none in flight
      msg::Header h;
      h.stamp = msg::Time::from_seconds(ctx.time);
      h.frame_id = std::to_string(fid);
      const Eigen::Matrix4d m = f.world_from_camera.matrix();
      json meta = {
          {"frame_id", fid},
          {"time", wire_double(ctx.time)},
          {"step", ctx.step},
          {"intrinsics",
           {wire_double(f.intrinsics.fx), wire_double(f.intrinsics.fy),
            wire_double(f.intrinsics.cx), wire_double(f.intrinsics.cy), f.intrinsics.width,
            f.intrinsics.height}},
          {"world_from_camera", json::array()},
          {"depth", !f.depth.empty()},
          {"segmentation", !f.segmentation.empty()},
          {"observation", observation_to_json([&] {
             Observation
                 o;  // the frame's other parts (own pose, people, extra), without the images
             o.frame_id = fid;
             o.time = obs.time;
             o.entities = obs.entities;
             o.self = obs.self;
             o.extra = obs.extra;
             return o;
           }())}};
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) meta["world_from_camera"].push_back(wire_double(m(r, c)));
      // Images first, meta last: the worker has a frame's parts once its meta is there.
      wire_->send(wire_->color, f.rgb, "rgb8", h);
      if (!f.depth.empty()) wire_->send(wire_->depth, f.depth, "32FC1", h);
      if (!f.segmentation.empty()) wire_->send(wire_->segmentation, f.segmentation, "32SC1", h);
      wire_->text.data = meta.dump();
      wire_->meta.write(wire_->text);
      in_flight_ = fid;
      sent_at_ = steady_seconds();
      ++stats_.submitted;
    }
  }
  if (!have) return {};
  return out;
}

void register_remote_perception(ComponentRegistry& registry) {
  registry.of<perception::PerceptionModule>("perception module")
      .add<RemotePerceptionModule>(
          "transport/remote_perception",
          "A perception module in a `droidlet perception-worker` process, over DDS",
          {"transport", "async"});
}

}  // namespace droidlet::transport
