// The agent's side of a simulated body in another process: every body call is one request on
// droidlet/body/request answered on droidlet/body/reply; nothing of the server's world is read
// in this process except what those answers carry.
#include "droidlet/transport/remote_body.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/error.hpp"

namespace droidlet::transport {

using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::MoveHandle;
using nlohmann::json;

json wire_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

double wire_double(const json& j, const std::string& path) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  throw ParseError(path + ": expected a number (or \"nan\", \"inf\", \"-inf\"), got " + j.dump());
}

namespace {

json vec(const Eigen::Vector3d& v) {
  return json::array({wire_double(v.x()), wire_double(v.y()), wire_double(v.z())});
}

const json& field(const json& j, const char* key, const std::string& path) {
  if (!j.is_object()) throw ParseError(path + ": expected an object, got " + j.dump());
  auto it = j.find(key);
  if (it == j.end()) throw ParseError(path + "." + key + ": missing");
  return *it;
}

Eigen::Vector3d vec_from(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    throw ParseError(path + ": expected [x, y, z], got " + j.dump());
  return {wire_double(j[0], path + "[0]"), wire_double(j[1], path + "[1]"),
          wire_double(j[2], path + "[2]")};
}

std::string text_from(const json& j, const std::string& path) {
  if (!j.is_string()) throw ParseError(path + ": expected a string, got " + j.dump());
  return j.get<std::string>();
}

CommandStatus status_from(const std::string& s, const std::string& path) {
  for (auto st : {CommandStatus::kRunning, CommandStatus::kSucceeded, CommandStatus::kFailed,
                  CommandStatus::kCancelled})
    if (s == lowlevel::to_string(st)) return st;
  throw ParseError(path + ": unknown command status '" + s + "'");
}

}  // namespace

json observation_to_json(const Observation& o) {
  json j = {{"frame_id", o.frame_id}, {"time", wire_double(o.time)}, {"extra", o.extra}};
  if (o.self) {
    const auto& s = *o.self;
    j["self"] = {{"position", vec(s.position)},   {"yaw", wire_double(s.yaw)},
                 {"pitch", wire_double(s.pitch)}, {"pan", wire_double(s.pan)},
                 {"tilt", wire_double(s.tilt)},   {"holding", s.holding}};
  }
  json es = json::array();
  for (const auto& e : o.entities) {
    json je = {{"kind", e.kind},
               {"name", e.name},
               {"eid", e.eid},
               {"position", vec(e.position)},
               {"yaw", wire_double(e.yaw)},
               {"pitch", wire_double(e.pitch)}};
    if (e.look_target) je["look_target"] = vec(*e.look_target);
    es.push_back(std::move(je));
  }
  j["entities"] = std::move(es);
  if (o.rgbd)
    throw LogicError("observation_to_json: camera frames travel on the image topics, not in JSON");
  return j;
}

Observation observation_from_json(const json& j) {
  const std::string p = "observation";
  Observation o;
  const auto& fid = field(j, "frame_id", p);
  if (!fid.is_number_unsigned())
    throw ParseError(p + ".frame_id: expected an unsigned integer, got " + fid.dump());
  o.frame_id = fid.get<std::uint64_t>();
  o.time = wire_double(field(j, "time", p), p + ".time");
  o.extra = field(j, "extra", p);
  if (auto it = j.find("self"); it != j.end()) {
    const std::string sp = p + ".self";
    SelfState s;
    s.position = vec_from(field(*it, "position", sp), sp + ".position");
    s.yaw = wire_double(field(*it, "yaw", sp), sp + ".yaw");
    s.pitch = wire_double(field(*it, "pitch", sp), sp + ".pitch");
    s.pan = wire_double(field(*it, "pan", sp), sp + ".pan");
    s.tilt = wire_double(field(*it, "tilt", sp), sp + ".tilt");
    s.holding = text_from(field(*it, "holding", sp), sp + ".holding");
    o.self = s;
  }
  const auto& es = field(j, "entities", p);
  if (!es.is_array()) throw ParseError(p + ".entities: expected an array");
  for (std::size_t i = 0; i < es.size(); ++i) {
    const std::string ep = p + ".entities[" + std::to_string(i) + "]";
    const auto& je = es[i];
    EntityState e;
    e.kind = text_from(field(je, "kind", ep), ep + ".kind");
    e.name = text_from(field(je, "name", ep), ep + ".name");
    const auto& eid = field(je, "eid", ep);
    if (!eid.is_number_integer()) throw ParseError(ep + ".eid: expected an integer");
    e.eid = eid.get<std::int64_t>();
    e.position = vec_from(field(je, "position", ep), ep + ".position");
    e.yaw = wire_double(field(je, "yaw", ep), ep + ".yaw");
    e.pitch = wire_double(field(je, "pitch", ep), ep + ".pitch");
    if (auto lt = je.find("look_target"); lt != je.end())
      e.look_target = vec_from(*lt, ep + ".look_target");
    o.entities.push_back(std::move(e));
  }
  return o;
}

struct RemoteRobotBody::Wire {
  Participant participant;
  Publisher<msg::Step> request;
  Subscriber<msg::StepDone> reply;
  msg::StepDone answer;  // reused
  explicit Wire(const ParticipantConfig& pc)
      : participant(pc),
        request(participant, kBodyRequestTopic),
        reply(participant, kBodyReplyTopic) {}
};

RemoteRobotBody::RemoteRobotBody(Config config)
    : config_(std::move(config)), wire_(std::make_unique<Wire>(config_.participant)) {
  if (!(config_.timeout > 0)) throw ConfigError("timeout", "must be > 0 seconds");
  if (!(config_.connect_timeout > 0)) throw ConfigError("connect_timeout", "must be > 0 seconds");
}

RemoteRobotBody::~RemoteRobotBody() = default;

// One request, answered by the reply with its sequence number; older answers (of a request
// that timed out) are dropped. A hello is resent, as the first samples can precede matching.
json RemoteRobotBody::call(json request, double timeout) {
  if (lost_)
    throw Error("remote body: lost (" + lost_reason_ + "); not sending '" +
                request.value("op", "?") + "'");
  msg::Step s;
  s.seq = ++seq_;
  s.dt = 0;
  const bool resend = request.value("op", "") == "hello";
  s.command = request.dump();
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (!wire_->request.write(s))
    throw Error("remote body: cannot send " + request.value("op", "?") + ": " +
                wire_->request.last_error());
  double last_send = 0;
  while (elapsed() < timeout) {
    if (resend && elapsed() - last_send > 0.25) {
      wire_->request.write(s);
      last_send = elapsed();
    }
    if (!wire_->reply.wait(resend ? 0.05 : 0.5)) continue;
    while (wire_->reply.take(wire_->answer)) {
      if (wire_->answer.seq != s.seq) continue;
      json r = json::parse(wire_->answer.status, nullptr, false);
      if (r.is_discarded() || !r.is_object())
        throw ParseError("remote body: the answer to " + request.value("op", "?") +
                         " is not a JSON object");
      if (auto e = r.find("error"); e != r.end()) throw Error("remote body: " + e->dump());
      absorb(r);
      return r;  // its observation, if any, moved out
    }
  }
  const std::string reason = "robot-server did not answer '" + request.value("op", "?") +
                             "' (request " + std::to_string(s.seq) + ") within " +
                             std::to_string(timeout) + " s on DDS domain " +
                             std::to_string(config_.participant.domain);
  if (!resend) {  // a step or command unanswered: the body is gone; later calls fail at once
    lost_ = true;
    lost_reason_ = reason;
  }
  throw Error("remote body: " + reason);
}

void RemoteRobotBody::absorb(json& r) {
  try {
    if (auto st = r.find("states"); st != r.end()) {
      for (auto it = st->begin(); it != st->end(); ++it) {
        const std::string sp = "reply.states." + it.key();
        const auto& v = it.value();
        if (!v.is_array() || v.size() != 2) throw ParseError(sp + ": expected [status, message]");
        states_[std::stoull(it.key())] = {status_from(text_from(v[0], sp + "[0]"), sp + "[0]"),
                                          text_from(v[1], sp + "[1]")};
      }
    }
    if (auto b = r.find("body"); b != r.end()) {
      const std::string bp = "reply.body";
      base_.x = wire_double(field(*b, "x", bp), bp + ".x");
      base_.z = wire_double(field(*b, "z", bp), bp + ".z");
      base_.yaw = wire_double(field(*b, "yaw", bp), bp + ".yaw");
      pan_ = wire_double(field(*b, "pan", bp), bp + ".pan");
      tilt_ = wire_double(field(*b, "tilt", bp), bp + ".tilt");
      holding_ = text_from(field(*b, "holding", bp), bp + ".holding");
    }
    if (auto o = r.find("observation"); o != r.end()) {
      if (!o->is_object()) throw ParseError("reply.observation: expected an object");
      for (const char* part : {"extra", "entities"})  // sent only when they changed
        if (!o->contains(part) && last_observation_.contains(part))
          (*o)[part] = last_observation_[part];
      observation_ = observation_from_json(*o);
      last_observation_ = std::move(*o);
    }
  } catch (const std::logic_error& e) {  // json type errors, stoull
    throw ParseError(std::string("remote body: bad reply: ") + e.what());
  }
}

json RemoteRobotBody::connect() { return call({{"op", "hello"}}, config_.connect_timeout); }

void RemoteRobotBody::step(double now) {
  call({{"op", "step"}, {"now", wire_double(now)}}, config_.timeout);
}

json RemoteRobotBody::world_report() {
  json r = call({{"op", "report"}}, config_.timeout);
  auto w = r.find("world");
  if (w == r.end() || !w->is_object())
    throw ParseError("remote body: the answer to 'report' has no world object");
  return *w;
}

void RemoteRobotBody::world_event(const json& event) {
  call({{"op", "event"}, {"event", event}}, config_.timeout);
}

MoveHandle RemoteRobotBody::command(json request) {
  json r = call(std::move(request), config_.timeout);
  auto h = r.find("handle");
  if (h == r.end() || !h->is_number_unsigned())
    throw ParseError("remote body: the answer to a command has no handle");
  return MoveHandle{h->get<std::uint64_t>()};
}

MoveHandle RemoteRobotBody::move_absolute(const Pose2& t) {
  return command({{"op", "move_absolute"},
                  {"target", {wire_double(t.x), wire_double(t.z), wire_double(t.yaw)}}});
}

MoveHandle RemoteRobotBody::move_absolute(const Pose2& t, const lowlevel::CommandOptions& o) {
  return command({{"op", "move_absolute"},
                  {"target", {wire_double(t.x), wire_double(t.z), wire_double(t.yaw)}},
                  {"speed", wire_double(o.speed)},
                  {"timeout", wire_double(o.timeout)}});
}

MoveHandle RemoteRobotBody::move_near(const Pose2& t, double within) {
  return command({{"op", "move_near"},
                  {"target", {wire_double(t.x), wire_double(t.z), wire_double(t.yaw)}},
                  {"within", wire_double(within)}});
}

MoveHandle RemoteRobotBody::move_relative(double forward, double left, double dyaw) {
  return command({{"op", "move_relative"},
                  {"forward", wire_double(forward)},
                  {"left", wire_double(left)},
                  {"dyaw", wire_double(dyaw)}});
}

MoveHandle RemoteRobotBody::turn(double dyaw) {
  return command({{"op", "turn"}, {"dyaw", wire_double(dyaw)}});
}

MoveHandle RemoteRobotBody::explore() { return command({{"op", "explore"}}); }

MoveHandle RemoteRobotBody::look_at(const Eigen::Vector3d& p) {
  return command({{"op", "look_at"}, {"target", vec(p)}});
}

MoveHandle RemoteRobotBody::set_pan_tilt(double pan, double tilt) {
  return command({{"op", "set_pan_tilt"}, {"pan", wire_double(pan)}, {"tilt", wire_double(tilt)}});
}

std::optional<RgbdFrame> RemoteRobotBody::get_rgb_depth() { return observation_.rgbd; }

MoveHandle RemoteRobotBody::point_at(const Eigen::Vector3d& p) {
  return command({{"op", "point_at"}, {"target", vec(p)}});
}

MoveHandle RemoteRobotBody::grasp(const Eigen::Vector3d& p) {
  return command({{"op", "grasp"}, {"target", vec(p)}});
}

MoveHandle RemoteRobotBody::drop() { return command({{"op", "drop"}}); }

CommandState RemoteRobotBody::on_poll(MoveHandle h) const {
  auto it = states_.find(h.id);
  if (it == states_.end()) return {CommandStatus::kFailed, "unknown command handle"};
  return it->second;
}

// A lost body has nothing to stop (and the agent stops everything when it notices the loss).
void RemoteRobotBody::on_stop() {
  if (lost_) return;
  call({{"op", "stop"}}, config_.timeout);
}

Observation RemoteRobotBody::on_observe(AgentContext& ctx) {
  Observation o = observation_;
  o.time = ctx.now();
  return o;
}

}  // namespace droidlet::transport
