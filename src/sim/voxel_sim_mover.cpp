// VoxelSimMover: queued voxel commands carried out at world steps, with legality checks.
#include "droidlet/sim/voxel_sim_mover.hpp"

#include <algorithm>
#include <cmath>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::sim {

using namespace droidlet::lowlevel;
namespace {

std::string text(const Eigen::Vector3i& p) {
  return "[" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + "]";
}

// Yaw and pitch from the agent's cell towards a point; yaw uses the horizontal cell offset (as
// the scenario checks do), pitch is measured from the eye one cell above the feet.
std::pair<double, double> aim(const Eigen::Vector3i& at, const Eigen::Vector3d& target, double yaw_now) {
  const Eigen::Vector3d d = target - at.cast<double>() - Eigen::Vector3d(0, 1, 0);
  const double horiz = std::hypot(d.x(), d.z());
  const double yaw = horiz > 1e-9 ? yaw_towards(d.x(), d.z()) : yaw_now;
  return {yaw, std::atan2(d.y(), horiz)};
}

}  // namespace

void VoxelSimMover::Config::load(ConfigReader& r) { r.get("world", world); }

const std::vector<std::string>& VoxelSimMover::known_mob_types() {
  static const std::vector<std::string> kTypes = {"cow",    "sheep",  "pig",      "chicken", "horse",
                                                  "rabbit", "wolf",   "cat",      "llama",   "zombie",
                                                  "skeleton", "spider", "creeper", "villager"};
  return kTypes;
}

VoxelSimulation::VoxelSimulation(std::shared_ptr<VoxelWorld> world) : world_(std::move(world)) {
  if (!world_) throw LogicError("VoxelSimulation: no world given");
}

void VoxelSimulation::step() {
  for (VoxelSimMover* body : bodies_) body->carry_out();
  world_->step();
}

VoxelSimMover::VoxelSimMover(std::shared_ptr<VoxelSimulation> simulation)
    : simulation_(simulation ? std::move(simulation) : throw LogicError("VoxelSimMover: no simulation given")),
      world_(simulation_->world()) {
  change_cursor_ = world_->change_log().size();
  simulation_->bodies_.push_back(this);
}

VoxelSimMover::VoxelSimMover(std::shared_ptr<sim::VoxelWorld> world)
    : VoxelSimMover(std::make_shared<VoxelSimulation>(world ? std::move(world)
                                                            : throw LogicError("VoxelSimMover: no world given"))) {}

VoxelSimMover::VoxelSimMover(const ComponentArgs& args, Config config)
    : VoxelSimMover(std::make_shared<sim::VoxelWorld>(
          sim::VoxelWorld::from_json(config.world, json_path(args.json_path, "world")))) {
  // This body owns its world: the agent steps it (weakly: the body may be replaced).
  if (args.add_world_step) {
    std::weak_ptr<VoxelSimulation> weak = simulation_;
    args.add_world_step(args.name + ".world", [weak] {
      if (auto s = weak.lock()) s->step();
    });
  }
}

VoxelSimMover::~VoxelSimMover() { std::erase(simulation_->bodies_, this); }

std::shared_ptr<const VoxelView> VoxelSimMover::voxel_view() const { return world_; }

MoveHandle VoxelSimMover::spawn_mob(const std::string& type, const Eigen::Vector3i& cell) {
  const auto& known = known_mob_types();
  if (std::find(known.begin(), known.end(), type) == known.end())
    return failed("spawn_mob: unknown mob type '" + type + "'");
  if (!world_->in_bounds(cell)) return failed("spawn_mob " + text(cell) + ": outside the world");
  world_->spawn_mob(type, cell);
  Command c;
  c.id = next_id_++;
  finish(c, CommandStatus::kSucceeded);
  return MoveHandle{c.id};
}

Eigen::Vector3i VoxelSimMover::cell() const { return world_->agent().at; }
double VoxelSimMover::yaw() const { return world_->agent().yaw; }
double VoxelSimMover::pitch() const { return world_->agent().pitch; }

MoveHandle VoxelSimMover::issue(Command c, std::deque<Command>& queue) {
  c.id = next_id_++;
  states_[c.id] = {CommandStatus::kRunning, ""};
  queue.push_back(std::move(c));
  return MoveHandle{queue.back().id};
}

MoveHandle VoxelSimMover::failed(const std::string& message) {
  Command c;
  c.id = next_id_++;
  finish(c, CommandStatus::kFailed, message);
  return MoveHandle{c.id};
}

void VoxelSimMover::finish(const Command& c, CommandStatus status, std::string message) {
  states_[c.id] = {status, std::move(message)};
  finished_.push_back(c.id);
  while (finished_.size() > kKeptStates) {
    states_.erase(finished_.front());
    finished_.pop_front();
  }
}

MoveHandle VoxelSimMover::step_to(const Eigen::Vector3i& cell) {
  if (!world_->in_bounds(cell)) return failed("step_to " + text(cell) + ": outside the world");
  Command c;
  c.kind = Kind::kStep;
  c.cell = cell;
  return issue(c, moves_);
}

MoveHandle VoxelSimMover::place_block(const Eigen::Vector3i& cell, const std::string& block) {
  if (!world_->in_bounds(cell)) return failed("place_block " + text(cell) + ": outside the world");
  auto b = geometry::parse_block(block);
  if (!b) return failed("place_block " + text(cell) + ": " + b.error().message);
  if (b->id == geometry::kAirId) return failed("place_block " + text(cell) + ": cannot place air; use remove_block");
  Command c;
  c.kind = Kind::kPlace;
  c.cell = cell;
  c.block = b->name();
  return issue(c, edits_);
}

MoveHandle VoxelSimMover::remove_block(const Eigen::Vector3i& cell) {
  if (!world_->in_bounds(cell)) return failed("remove_block " + text(cell) + ": outside the world");
  Command c;
  c.kind = Kind::kRemove;
  c.cell = cell;
  return issue(c, edits_);
}

MoveHandle VoxelSimMover::set_look(double yaw, double pitch) {
  if (!std::isfinite(yaw) || !std::isfinite(pitch)) return failed("set_look: yaw and pitch must be finite");
  Command c;
  c.kind = Kind::kLook;
  c.yaw = yaw;
  c.pitch = pitch;
  return issue(c, looks_);
}

MoveHandle VoxelSimMover::look_at(const Eigen::Vector3d& target) {
  if (!target.allFinite()) return failed("look_at: target must be finite");
  Command c;
  c.kind = Kind::kLookAt;
  c.target = target;
  return issue(c, looks_);
}

MoveHandle VoxelSimMover::point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) {
  Command c;
  c.kind = Kind::kPoint;
  c.cell = from;
  c.target = (from.cast<double>() + to.cast<double>()) / 2.0;
  return issue(c, looks_);
}

MoveHandle VoxelSimMover::hold(const std::string& item) {
  Command c;
  c.kind = Kind::kHold;
  c.block = item;
  return issue(c, looks_);
}

MoveHandle VoxelSimMover::pick_up(const Eigen::Vector3i& cell) {
  Command c;
  c.kind = Kind::kPickUp;
  c.cell = cell;
  return issue(c, looks_);
}

MoveHandle VoxelSimMover::drop_item(const std::string& item, int count, const Eigen::Vector3i& cell) {
  Command c;
  c.kind = Kind::kDrop;
  c.cell = cell;
  c.block = item;
  c.count = count;
  return issue(c, looks_);
}

std::map<std::string, int> VoxelSimMover::inventory() const { return world_->agent().inventory; }

void VoxelSimMover::execute(const Command& c) {
  sim::AgentBody& body = world_->agent();
  switch (c.kind) {
    case Kind::kStep: {
      const Eigen::Vector3i d = c.cell - body.at;
      if (d.cwiseAbs().maxCoeff() != 1)
        return finish(c, CommandStatus::kFailed,
                      "step_to " + text(c.cell) + ": not a neighbour of the agent's cell " + text(body.at));
      if (world_->solid(c.cell))
        return finish(c, CommandStatus::kFailed,
                      "step_to " + text(c.cell) + ": the cell holds " + world_->block_at(c.cell));
      body.at = c.cell;
      return finish(c, CommandStatus::kSucceeded);
    }
    case Kind::kPlace: {
      if (world_->solid(c.cell))
        return finish(c, CommandStatus::kFailed,
                      "place_block " + text(c.cell) + ": the cell already holds " + world_->block_at(c.cell));
      if (c.cell == body.at)
        return finish(c, CommandStatus::kFailed, "place_block " + text(c.cell) + ": the agent stands there");
      world_->set_block(c.cell, c.block, kAgentSpeaker);
      return finish(c, CommandStatus::kSucceeded);
    }
    case Kind::kRemove: {
      const geometry::BlockId id = world_->id_at(c.cell);
      if (id == geometry::kAirId)
        return finish(c, CommandStatus::kFailed, "remove_block " + text(c.cell) + ": there is no block (air)");
      if (geometry::is_unbreakable(id))
        return finish(c, CommandStatus::kFailed,
                      "remove_block " + text(c.cell) + ": " + geometry::block_name(id) + " cannot be removed");
      world_->set_block_id(c.cell, geometry::kAirId, kAgentSpeaker);
      return finish(c, CommandStatus::kSucceeded);
    }
    case Kind::kLook:
      body.yaw = wrap_angle(c.yaw);
      body.pitch = std::clamp(c.pitch, -M_PI / 2, M_PI / 2);
      return finish(c, CommandStatus::kSucceeded);
    case Kind::kLookAt:
    case Kind::kPoint: {
      auto [yaw, pitch] = aim(body.at, c.target, body.yaw);
      body.yaw = yaw;
      body.pitch = pitch;
      return finish(c, CommandStatus::kSucceeded);
    }
    case Kind::kHold:
      body.holding = c.block;
      return finish(c, CommandStatus::kSucceeded);
    case Kind::kPickUp: {
      if ((c.cell - body.at).cwiseAbs().maxCoeff() > kReach)
        return finish(c, CommandStatus::kFailed, "pick_up " + text(c.cell) + ": farther than " + std::to_string(kReach) +
                                                     " cells from the agent at " + text(body.at));
      auto st = world_->take_item(c.cell);
      if (!st) return finish(c, CommandStatus::kFailed, "pick_up " + text(c.cell) + ": no item lies there");
      body.inventory[st->item] += st->count;
      return finish(c, CommandStatus::kSucceeded);
    }
    case Kind::kDrop: {
      auto it = body.inventory.find(c.block);
      if (it == body.inventory.end() || it->second <= 0)
        return finish(c, CommandStatus::kFailed, "drop_item: the agent carries no " + c.block);
      const int n = c.count <= 0 ? it->second : c.count;
      if (n > it->second)
        return finish(c, CommandStatus::kFailed, "drop_item: the agent carries only " + std::to_string(it->second) + " " + c.block);
      Eigen::Vector3i at = c.cell;
      while (world_->in_bounds(at) && world_->solid(at)) ++at.y();
      if (!world_->in_bounds(at)) return finish(c, CommandStatus::kFailed, "drop_item " + text(c.cell) + ": outside the world");
      if ((at - body.at).cwiseAbs().maxCoeff() > kReach)
        return finish(c, CommandStatus::kFailed, "drop_item " + text(at) + ": farther than " + std::to_string(kReach) +
                                                     " cells from the agent at " + text(body.at));
      world_->add_item(c.block, n, at);
      if ((it->second -= n) == 0) body.inventory.erase(it);
      return finish(c, CommandStatus::kSucceeded);
    }
  }
}

void VoxelSimMover::carry_out() {
  if (!moves_.empty()) {
    Command c = std::move(moves_.front());
    moves_.pop_front();
    execute(c);
  }
  if (!edits_.empty()) {
    Command c = std::move(edits_.front());
    edits_.pop_front();
    execute(c);
  }
  while (!looks_.empty()) {
    Command c = std::move(looks_.front());
    looks_.pop_front();
    execute(c);
  }
}

CommandState VoxelSimMover::on_poll(MoveHandle handle) const {
  auto it = states_.find(handle.id);
  if (it == states_.end()) return {CommandStatus::kFailed, "unknown command handle"};
  return it->second;
}

void VoxelSimMover::on_stop() {
  for (auto* q : {&moves_, &edits_, &looks_}) {
    for (const auto& c : *q) finish(c, CommandStatus::kCancelled, "stopped");
    q->clear();
  }
}

Observation VoxelSimMover::on_observe(AgentContext& ctx) {
  Observation obs;
  obs.frame_id = ++frame_;
  obs.time = ctx.now();
  obs.voxel_changes = world_->changes_since(change_cursor_);
  obs.entities.reserve(world_->mobs().size() + world_->players().size());
  for (const auto& p : world_->players()) {
    EntityState e;
    e.kind = "player";
    e.name = p.name;
    e.eid = p.eid;
    e.position = p.at.cast<double>();
    e.yaw = p.yaw();
    e.pitch = p.pitch();
    if (p.look_at) e.look_target = p.look_at->cast<double>();
    obs.entities.push_back(std::move(e));
  }
  for (const auto& m : world_->mobs()) {
    EntityState e;
    e.kind = "mob";
    e.name = m.type;
    e.eid = m.eid;
    e.position = m.at.cast<double>();
    obs.entities.push_back(std::move(e));
  }
  const sim::AgentBody& body = world_->agent();
  SelfState s;
  s.position = body.at.cast<double>();
  s.yaw = body.yaw;
  s.pitch = body.pitch;
  s.holding = body.holding;
  obs.self = s;
  obs.voxels = world_;
  return obs;
}

void VoxelSimMover::on_say(const std::string& text) { world_->add_agent_chat(text); }

void register_voxel_sim_mover(ComponentRegistry& registry) {
  registry.of<LowLevelMover>("mover").add<VoxelSimMover>(
      "voxel/sim_mover",
      "Voxel body in a simulated VoxelWorld built from config.world (one move and one block change per step)",
      {"sim", "voxel"});
}

}  // namespace droidlet::sim
