// MinetestMover: the voxel body in a Minetest game, one batched request per agent step.
#include "droidlet/minetest/minetest_mover.hpp"

#include <algorithm>
#include <cmath>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/logging.hpp"
#include "droidlet/geometry/block_types.hpp"
#include "droidlet/minetest/frame.hpp"

namespace droidlet::minetest {

using namespace droidlet::lowlevel;
using nlohmann::json;

namespace {
const Logger& log() {
  static Logger l("minetest");
  return l;
}
std::string text(const Eigen::Vector3i& p) {
  return "[" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + "]";
}
Eigen::Vector3i round_cell(const Eigen::Vector3d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.z()))};
}
// The mod writes empty Lua tables as null. By value: callers pass temporaries (json::value()).
json array_or_empty(json j) { return j.is_array() ? std::move(j) : json::array(); }
}  // namespace

// ---------------------------------------------------------------------------------------------
// BlockCache

BlockCache::BlockCache(Eigen::Vector3i lo, Eigen::Vector3i hi, int ground_top)
    : lo_(lo), hi_(hi), size_(hi - lo + Eigen::Vector3i::Ones()), ground_top_(ground_top) {
  if ((size_.array() <= 0).any()) throw ConfigError("bounds", "the upper corner " + text(hi) + " is below the lower " + text(lo));
  cells_.assign(static_cast<std::size_t>(size_.x()) * size_.y() * size_.z(), 0);
}

std::size_t BlockCache::index(const Eigen::Vector3i& c) const {
  const Eigen::Vector3i d = c - lo_;
  return (static_cast<std::size_t>(d.z()) * size_.y() + d.y()) * size_.x() + d.x();
}

std::uint16_t BlockCache::code_of(const std::string& block) {
  auto it = codes_.find(block);
  if (it != codes_.end()) return it->second;
  palette_.push_back(block);
  auto code = static_cast<std::uint16_t>(palette_.size() - 1);
  codes_[block] = code;
  return code;
}

std::string BlockCache::block_at(const Eigen::Vector3i& cell) const {
  if (!in_bounds(cell)) return "air";
  return palette_[cells_[index(cell)]];
}

bool BlockCache::solid(const Eigen::Vector3i& cell) const { return in_bounds(cell) && cells_[index(cell)] != 0; }

std::string BlockCache::set(const Eigen::Vector3i& cell, const std::string& block) {
  if (!in_bounds(cell)) return "air";
  std::uint16_t& slot = cells_[index(cell)];
  std::string before = palette_[slot];
  slot = code_of(block);
  return before;
}

std::vector<std::pair<Eigen::Vector3i, std::string>> BlockCache::non_air() const {
  std::vector<std::pair<Eigen::Vector3i, std::string>> out;
  for (int x = lo_.x(); x <= hi_.x(); ++x)
    for (int y = lo_.y(); y <= hi_.y(); ++y)
      for (int z = lo_.z(); z <= hi_.z(); ++z)
        if (std::uint16_t c = cells_[index({x, y, z})]; c != 0) out.push_back({{x, y, z}, palette_[c]});
  return out;
}

// ---------------------------------------------------------------------------------------------
// Connection and setup

MinetestMover::MinetestMover(Config config)
    : config_(std::move(config)),
      cache_(std::make_shared<BlockCache>(config_.bounds_min, config_.bounds_max, config_.ground_top)),
      cell_(config_.start),
      yaw_(config_.start_yaw) {
  if (!conn_.connect(config_.host, config_.port, config_.connect_timeout))
    throw Error("minetest: cannot reach the droidlet_bridge mod: " + conn_.last_error());
  if (!handshake()) throw Error("minetest: the bridge did not complete the handshake: " + conn_.last_error());
}

MinetestMover::~MinetestMover() = default;

json MinetestMover::request(const json& cmds, double timeout) {
  if (in_flight_request_ != 0) {
    // An agent-step batch is still out: take its reply first so the two do not mix.
    auto r = conn_.receive(config_.reply_timeout);
    if (r) apply_reply(*r);
    else lose_connection(nullptr, conn_.connected() ? "no reply" : conn_.last_error());
  }
  if (!conn_.connected()) throw Error("minetest: not connected to the bridge");
  const std::uint64_t id = next_request_++;
  if (!conn_.send({{"id", id}, {"cmds", cmds}})) throw Error("minetest: send failed: " + conn_.last_error());
  const auto deadline = Clock::now() + std::chrono::microseconds(static_cast<long long>(timeout * 1e6));
  for (;;) {
    double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    auto r = conn_.receive(std::max(0.0, left));
    if (!r) throw Error("minetest: no reply from the bridge within " + std::to_string(timeout) + " s: " + conn_.last_error());
    if (r->contains("error")) throw Error("minetest: the bridge refused the request: " + (*r)["error"].dump());
    if (r->value("id", json()) != json(id)) continue;  // a late reply to an abandoned request
    if (r->contains("events")) apply_events((*r)["events"]);
    const json results = array_or_empty(r->value("results", json()));
    for (std::size_t i = 0; i < results.size() && i < cmds.size(); ++i)
      if (!results[i].value("ok", false))
        throw Error("minetest: " + cmds[i].value("op", std::string("?")) + ": " + results[i].value("error", std::string("failed")));
    return results;
  }
}

bool MinetestMover::handshake() {
  try {
    json hello = request(json::array({{{"op", "hello"}}}), 5.0);
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const auto& p : array_or_empty(hello[0].value("blocks", json())))
      if (p.is_array() && p.size() == 2 && p[0].is_string() && p[1].is_string()) pairs.push_back({p[0], p[1]});
    table_ = BlockTable::from_pairs(pairs, "hello.blocks");
    mob_types_.clear();
    for (const auto& t : array_or_empty(hello[0].value("mob_types", json())))
      if (t.is_string()) mob_types_.push_back(t);
    const Eigen::Vector3i lo = to_game_node(config_.bounds_min), hi = to_game_node(config_.bounds_max);
    const Eigen::Vector3i g1 = lo.cwiseMin(hi), g2 = lo.cwiseMax(hi);
    json r = request(json::array({{{"op", "emerge"}, {"p1", game_point(g1)}, {"p2", game_point(g2)}}}), 5.0);
    const json ticket = r[0]["ticket"];
    for (int i = 0;; ++i) {
      json d = request(json::array({{{"op", "emerge_done"}, {"ticket", ticket}}}), 5.0);
      if (d[0].value("done", false)) break;
      if (i > 300) throw Error("minetest: the game did not generate the area in time");
    }
    request(json::array({{{"op", "forceload"}, {"p1", game_point(g1)}, {"p2", game_point(g2)}},
                         {{"op", "spawn_agent"}, {"pos", game_point(game_feet_of(cell_))}, {"yaw", yaw_},
                          {"pitch", pitch_}, {"name", config_.name}}}),
            5.0);
    refresh_cache();
    return true;
  } catch (const Error& e) {
    conn_.close();
    log().warn("{}", e.what());
    return false;
  }
}

void MinetestMover::refresh_cache() {
  const Eigen::Vector3i lo = config_.bounds_min, hi = config_.bounds_max;
  // Slabs of z, so each reply stays well below the mod's box limit.
  const int per = std::max(1, 200000 / std::max(1, (hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1)));
  for (int z0 = lo.z(); z0 <= hi.z(); z0 += per) {
    const int z1 = std::min(hi.z(), z0 + per - 1);
    // our x runs opposite to the game's: read game x from -hi.x to -lo.x
    const Eigen::Vector3i g1(-hi.x(), lo.y(), z0), g2(-lo.x(), hi.y(), z1);
    json r = request(json::array({{{"op", "read_box"}, {"p1", game_point(g1)}, {"p2", game_point(g2)}}}), 10.0);
    const json& palette = r[0]["palette"];
    const json data = array_or_empty(r[0]["data"]);
    std::vector<std::string> names;
    for (const auto& p : array_or_empty(palette)) names.push_back(p.is_string() ? p.get<std::string>() : "air");
    std::size_t i = 0;
    for (int z = g1.z(); z <= g2.z(); ++z)
      for (int y = g1.y(); y <= g2.y(); ++y)
        for (int x = g1.x(); x <= g2.x(); ++x, ++i) {
          if (i >= data.size()) throw Error("minetest: read_box answered " + std::to_string(data.size()) + " nodes, fewer than asked");
          const std::size_t k = data[i].get<std::size_t>();
          std::string name = k < names.size() ? names[k] : "air";
          if (name == "ignore") name = "air";
          cache_->set(from_game_node({x, y, z}), name);
        }
  }
}

void MinetestMover::settle(double timeout) {
  const auto deadline = Clock::now() + std::chrono::microseconds(static_cast<long long>(timeout * 1e6));
  while (conn_.connected() && Clock::now() < deadline && (in_flight_request_ != 0 || queued() > 0 || !world_.empty())) {
    if (in_flight_request_ == 0) send_batch();
    if (in_flight_request_ == 0) break;
    double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    auto r = conn_.receive(std::max(0.0, std::min(left, config_.reply_timeout)));
    if (!r) {
      lose_connection(nullptr, conn_.connected() ? "no reply" : conn_.last_error());
      break;
    }
    if (r->value("id", json()) == json(in_flight_request_) || r->contains("error")) apply_reply(*r);
  }
}

void MinetestMover::lose_connection(AgentContext* ctx, const std::string& why) {
  conn_.close();
  ++disconnects_;
  // What was sent but not answered goes back to the front of its queue.
  for (auto it = in_flight_.rbegin(); it != in_flight_.rend(); ++it) {
    switch (it->kind) {
      case Kind::kStep: moves_.push_front(*it); break;
      case Kind::kPlace: case Kind::kRemove: edits_.push_front(*it); break;
      case Kind::kWorld: world_.push_front(*it); break;
      default: looks_.push_front(*it); break;
    }
  }
  in_flight_.clear();
  in_flight_request_ = 0;
  log().warn("lost the game server ({}); reconnecting", why);
  if (!lost_said_) {
    lost_said_ = true;
    const std::string line = "I lost the connection to the game server; I'll carry on when it is back.";
    if (ctx) ctx->say(line);
    else pending_says_.push_back(line);
  }
  next_attempt_ = Clock::now();
}

bool MinetestMover::try_reconnect(AgentContext* ctx) {
  if (Clock::now() < next_attempt_) return false;
  next_attempt_ = Clock::now() + std::chrono::milliseconds(static_cast<int>(config_.reconnect_every * 1000));
  if (!conn_.connect(config_.host, config_.port, std::min(0.2, config_.connect_timeout))) return false;
  if (!handshake()) return false;
  log().info("reconnected to the game server");
  if (lost_said_) {
    lost_said_ = false;
    if (ctx) ctx->say("The game server is back; carrying on.");
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Commands

MoveHandle MinetestMover::issue(Command c, std::deque<Command>& queue) {
  c.id = next_id_++;
  states_[c.id] = {CommandStatus::kRunning, ""};
  queue.push_back(std::move(c));
  return MoveHandle{queue.back().id};
}

MoveHandle MinetestMover::failed(const std::string& message) {
  const std::uint64_t id = next_id_++;
  finish(id, CommandStatus::kFailed, message);
  return MoveHandle{id};
}

void MinetestMover::finish(std::uint64_t id, CommandStatus status, std::string message) {
  states_[id] = {status, std::move(message)};
  finished_.push_back(id);
  while (finished_.size() > kKeptStates) {
    states_.erase(finished_.front());
    finished_.pop_front();
  }
}

MoveHandle MinetestMover::step_to(const Eigen::Vector3i& cell) {
  if (!cache_->in_bounds(cell)) return failed("step_to " + text(cell) + ": outside the world");
  Command c;
  c.kind = Kind::kStep;
  c.cell = cell;
  return issue(c, moves_);
}

MoveHandle MinetestMover::place_block(const Eigen::Vector3i& cell, const std::string& block) {
  if (!cache_->in_bounds(cell)) return failed("place_block " + text(cell) + ": outside the world");
  auto b = geometry::parse_block(block);
  if (!b) return failed("place_block " + text(cell) + ": " + b.error().message);
  if (b->id == geometry::kAirId) return failed("place_block " + text(cell) + ": cannot place air; use remove_block");
  if (table_.node_of(b->name()).empty()) return failed("place_block " + text(cell) + ": the game has no node for " + b->name());
  Command c;
  c.kind = Kind::kPlace;
  c.cell = cell;
  c.block = b->name();
  return issue(c, edits_);
}

MoveHandle MinetestMover::remove_block(const Eigen::Vector3i& cell) {
  if (!cache_->in_bounds(cell)) return failed("remove_block " + text(cell) + ": outside the world");
  Command c;
  c.kind = Kind::kRemove;
  c.cell = cell;
  return issue(c, edits_);
}

MoveHandle MinetestMover::set_look(double yaw, double pitch) {
  if (!std::isfinite(yaw) || !std::isfinite(pitch)) return failed("set_look: yaw and pitch must be finite");
  Command c;
  c.kind = Kind::kLook;
  c.yaw = wrap_angle(yaw);
  c.pitch = std::clamp(pitch, -M_PI / 2, M_PI / 2);
  return issue(c, looks_);
}

MoveHandle MinetestMover::look_at(const Eigen::Vector3d& target) {
  if (!target.allFinite()) return failed("look_at: target must be finite");
  // As the simulated body: yaw from the horizontal cell offset, pitch from the eye one cell up.
  const Eigen::Vector3d d = target - cell_.cast<double>() - Eigen::Vector3d(0, 1, 0);
  const double horiz = std::hypot(d.x(), d.z());
  return set_look(horiz > 1e-9 ? yaw_towards(d.x(), d.z()) : yaw_, std::atan2(d.y(), horiz));
}

MoveHandle MinetestMover::point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) {
  return look_at((from.cast<double>() + to.cast<double>()) / 2.0);
}

MoveHandle MinetestMover::hold(const std::string& item) {
  Command c;
  c.kind = Kind::kHold;
  c.block = item;
  return issue(c, looks_);
}

MoveHandle MinetestMover::spawn_mob(const std::string& type, const Eigen::Vector3i& cell) {
  if (std::find(mob_types_.begin(), mob_types_.end(), type) == mob_types_.end()) return {};
  if (!cache_->in_bounds(cell)) return failed("spawn_mob " + text(cell) + ": outside the world");
  Command c;
  c.kind = Kind::kSpawn;
  c.cell = cell;
  c.block = type;
  return issue(c, looks_);
}

MoveHandle MinetestMover::pick_up(const Eigen::Vector3i& cell) {
  Command c;
  c.kind = Kind::kPickUp;
  c.cell = cell;
  return issue(c, looks_);
}

MoveHandle MinetestMover::drop_item(const std::string& item, int count, const Eigen::Vector3i& cell) {
  if (count <= 0) return failed("drop_item: count must be positive");
  Command c;
  c.kind = Kind::kDrop;
  c.cell = cell;
  c.block = item;
  c.count = count;
  return issue(c, looks_);
}

void MinetestMover::queue_world_command(json cmd) {
  Command c;
  c.kind = Kind::kWorld;
  c.raw = std::move(cmd);
  c.id = 0;
  world_.push_back(std::move(c));
}

void MinetestMover::set_look_target(const std::string& player, std::optional<Eigen::Vector3d> target) {
  if (target) look_targets_[player] = *target;
  else look_targets_.erase(player);
}

std::vector<Chat> MinetestMover::take_chats() {
  std::vector<Chat> out;
  out.swap(chats_);
  return out;
}

// The mod command of a queued command, or nullopt when it fails here (already finished).
std::optional<json> MinetestMover::command_json(const Command& c) {
  switch (c.kind) {
    case Kind::kStep: {
      const Eigen::Vector3i d = c.cell - cell_;
      if (d.cwiseAbs().maxCoeff() != 1) {
        finish(c.id, CommandStatus::kFailed, "step_to " + text(c.cell) + ": not a neighbour of the agent's cell " + text(cell_));
        return std::nullopt;
      }
      if (cache_->solid(c.cell)) {
        finish(c.id, CommandStatus::kFailed, "step_to " + text(c.cell) + ": the cell holds " + cache_->block_at(c.cell));
        return std::nullopt;
      }
      return json{{"op", "move_agent"}, {"pos", game_point(game_feet_of(c.cell))}};
    }
    case Kind::kPlace:
      if (c.cell == cell_) {
        finish(c.id, CommandStatus::kFailed, "place_block " + text(c.cell) + ": the agent stands there");
        return std::nullopt;
      }
      return json{{"op", "place"}, {"pos", game_point(to_game_node(c.cell))}, {"block", c.block}};
    case Kind::kRemove:
      return json{{"op", "dig"}, {"pos", game_point(to_game_node(c.cell))}};
    case Kind::kLook:
      return json{{"op", "look_agent"}, {"yaw", c.yaw}, {"pitch", c.pitch}};
    case Kind::kHold:
      return json{{"op", "hold"}, {"item", c.block}};
    case Kind::kSpawn:
      return json{{"op", "spawn_mob"}, {"type", c.block}, {"pos", game_point(game_feet_of(c.cell))}};
    case Kind::kPickUp:
      return json{{"op", "pick_up"}, {"pos", game_point(to_game_node(c.cell))}};
    case Kind::kDrop:
      return json{{"op", "drop_item"}, {"item", c.block}, {"count", c.count}, {"pos", game_point(to_game_node(c.cell))}};
    case Kind::kWorld:
      return c.raw;
  }
  return std::nullopt;
}

void MinetestMover::send_batch() {
  json cmds = json::array();
  auto take = [&](std::deque<Command>& q, int limit) {
    for (int n = 0; !q.empty() && (limit < 0 || n < limit);) {
      Command c = std::move(q.front());
      q.pop_front();
      auto j = command_json(c);
      if (!j) continue;
      cmds.push_back(std::move(*j));
      in_flight_.push_back(std::move(c));
      ++n;
    }
  };
  take(world_, -1);
  take(moves_, config_.moves_per_step);
  take(edits_, config_.edits_per_step);
  take(looks_, -1);
  cmds.push_back({{"op", "observe"}});
  in_flight_request_ = next_request_++;
  sent_at_ = Clock::now();
  if (!conn_.send({{"id", in_flight_request_}, {"cmds", cmds}})) lose_connection(nullptr, conn_.last_error());
}

void MinetestMover::apply_events(const json& events) {
  if (!events.is_object()) return;
  for (const auto& n : array_or_empty(events.value("nodes", json()))) {
    const Eigen::Vector3i cell = from_game_node(round_cell(read_game_point(n["pos"], "events.nodes[].pos")));
    if (!cache_->in_bounds(cell)) continue;
    const std::string after = n.value("after", std::string("air"));
    const std::string before = cache_->set(cell, after);
    if (before == after) continue;
    changes_.push_back({cell, before, after, n.value("cause", std::string())});
  }
  for (const auto& c : array_or_empty(events.value("chats", json())))
    if (c.is_object() && c.value("name", std::string()) != config_.name)
      chats_.push_back({c.value("name", std::string()), c.value("text", std::string()), 0});
  if (events.value("dropped", 0) > 0) {
    log().warn("the bridge dropped {} events; re-reading the box", events.value("dropped", 0));
    refresh_cache();
  }
}

Eigen::Vector3d MinetestMover::look_point(const EntityState& e) const {
  // What a real player looks at: the first block along the gaze from the eye.
  const Eigen::Vector3d eye = e.position + Eigen::Vector3d(0.5, 1.6, 0.5);
  const Eigen::Vector3d dir(std::sin(e.yaw) * std::cos(e.pitch), std::sin(e.pitch), std::cos(e.yaw) * std::cos(e.pitch));
  if (auto hit = cache_->first_solid_on_ray(eye, dir, 64)) return hit->cast<double>();
  return eye + dir * 8;
}

void MinetestMover::apply_observe(const json& o) {
  if (!o.is_object()) return;
  entities_.clear();
  for (const auto& p : array_or_empty(o.value("players", json()))) {
    EntityState e;
    e.kind = "player";
    e.name = p.value("name", std::string());
    e.eid = static_cast<std::int64_t>(std::hash<std::string>{}(e.name) & 0x7fffffffffff);
    e.position = from_game_position(read_game_point(p["pos"], "observe.players[].pos"));
    e.yaw = p.value("yaw", 0.0);
    e.pitch = p.value("pitch", 0.0);
    auto t = look_targets_.find(e.name);
    e.look_target = t != look_targets_.end() ? t->second : look_point(e);
    entities_.push_back(std::move(e));
  }
  for (const auto& m : array_or_empty(o.value("entities", json()))) {
    EntityState e;
    e.kind = m.value("kind", std::string("mob"));
    e.name = m.value("name", std::string());
    e.eid = m.value("eid", std::int64_t{0}) + (std::int64_t{1} << 48);
    e.position = from_game_position(read_game_point(m["pos"], "observe.entities[].pos"));
    e.yaw = m.value("yaw", 0.0);
    entities_.push_back(std::move(e));
  }
  if (o.contains("agent") && o["agent"].is_object()) {
    const json& a = o["agent"];
    cell_ = round_cell(from_game_position(read_game_point(a["pos"], "observe.agent.pos")));
    yaw_ = a.value("yaw", yaw_);
    pitch_ = a.value("pitch", pitch_);
    holding_ = a.value("holding", holding_);
  }
  inventory_.clear();
  for (const auto& i : array_or_empty(o.value("inventory", json())))
    if (i.is_array() && i.size() == 2 && i[0].is_string() && i[1].is_number()) inventory_[i[0]] = i[1].get<int>();
}

void MinetestMover::apply_reply(const json& reply) {
  if (reply.contains("error")) {
    log().warn("the bridge refused a batch: {}", reply["error"].dump());
    for (const auto& c : in_flight_)
      if (c.id) finish(c.id, CommandStatus::kFailed, "the game refused the request: " + reply["error"].dump());
    in_flight_.clear();
    in_flight_request_ = 0;
    return;
  }
  if (reply.contains("events")) apply_events(reply["events"]);
  const json results = array_or_empty(reply.value("results", json()));
  for (std::size_t i = 0; i < in_flight_.size(); ++i) {
    const Command& c = in_flight_[i];
    const json r = i < results.size() ? results[i] : json{{"ok", false}, {"error", "no result"}};
    const bool ok = r.value("ok", false);
    if (c.kind == Kind::kWorld) {
      if (!ok) log().warn("world command {} failed: {}", c.raw.dump(), r.value("error", std::string()));
      continue;
    }
    if (ok) {
      if (c.kind == Kind::kStep) cell_ = c.cell;
      finish(c.id, CommandStatus::kSucceeded);
    } else {
      finish(c.id, CommandStatus::kFailed, r.value("error", std::string("failed")));
    }
  }
  if (results.size() > in_flight_.size()) apply_observe(results[in_flight_.size()]);
  in_flight_.clear();
  in_flight_request_ = 0;
}

CommandState MinetestMover::on_poll(MoveHandle handle) const {
  auto it = states_.find(handle.id);
  if (it == states_.end()) return {CommandStatus::kFailed, "unknown command handle"};
  return it->second;
}

void MinetestMover::on_stop() {
  for (auto* q : {&moves_, &edits_, &looks_}) {
    for (const auto& c : *q) finish(c.id, CommandStatus::kCancelled, "stopped");
    q->clear();
  }
}

Observation MinetestMover::on_observe(AgentContext& ctx) {
  for (auto& s : pending_says_) ctx.say(s);
  pending_says_.clear();
  if (!conn_.connected()) try_reconnect(&ctx);
  if (conn_.connected()) {
    // Collect the reply of the batch sent earlier (pipelined mode), then send this step's.
    if (in_flight_request_ != 0) {
      auto r = conn_.receive(0);
      while (r && r->value("id", json()) != json(in_flight_request_) && !r->contains("error")) r = conn_.receive(0);
      if (r) apply_reply(*r);
      else if (!conn_.connected()) lose_connection(&ctx, conn_.last_error());
      else if (std::chrono::duration<double>(Clock::now() - sent_at_).count() > config_.reply_timeout)
        lose_connection(&ctx, "no reply within " + std::to_string(config_.reply_timeout) + " s");
    }
    if (conn_.connected() && in_flight_request_ == 0) {
      send_batch();
      if (config_.wait_for_reply && in_flight_request_ != 0) {
        std::optional<json> r;
        const auto deadline = sent_at_ + std::chrono::microseconds(static_cast<long long>(config_.reply_timeout * 1e6));
        for (;;) {
          double left = std::chrono::duration<double>(deadline - Clock::now()).count();
          r = conn_.receive(std::max(0.0, left));
          if (!r || r->value("id", json()) == json(in_flight_request_) || r->contains("error")) break;
        }
        if (r) apply_reply(*r);
        else lose_connection(&ctx, conn_.connected() ? "no reply within " + std::to_string(config_.reply_timeout) + " s"
                                                     : conn_.last_error());
      }
    }
  }
  Observation obs;
  obs.frame_id = ++frame_;
  obs.time = ctx.now();
  obs.voxel_changes.swap(changes_);
  obs.entities = entities_;
  SelfState s;
  s.position = cell_.cast<double>();
  s.yaw = yaw_;
  s.pitch = pitch_;
  s.holding = holding_;
  obs.self = s;
  obs.voxels = cache_;
  obs.extra["minetest"] = {{"connected", conn_.connected()}, {"disconnects", disconnects_}};
  return obs;
}

void MinetestMover::on_say(const std::string& text) {
  queue_world_command({{"op", "say"}, {"text", text}, {"as", config_.name}});
}

}  // namespace droidlet::minetest
