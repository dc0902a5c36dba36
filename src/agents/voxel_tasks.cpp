// The voxel agent's tasks.
#include "droidlet/agents/voxel_tasks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/geometry/voxel_path.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::agents {

using lowlevel::CommandStatus;
using task::StepStatus;

namespace {
lowlevel::VoxelActuator& body(AgentContext& ctx) {
  auto* v = ctx.mover().voxel();
  if (!v) throw LogicError("this body has no voxel actuator");
  return *v;
}

// The blocks as the body sees them; the body keeps the view alive.
const VoxelView& view(AgentContext& ctx) {
  auto v = body(ctx).voxel_view();
  if (!v) throw LogicError("this body cannot see blocks");
  return *v;
}

Eigen::Vector3i round_cell(const Eigen::Vector3d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())),
          static_cast<int>(std::lround(p.z()))};
}

std::string cell_text(const Eigen::Vector3i& c) { return fmt::format("({}, {}, {})", c.x(), c.y(), c.z()); }
}  // namespace

// ---------------------------------------------------------------------------------------------

VoxelMoveTask::VoxelMoveTask(Eigen::Vector3d target, double tolerance)
    : Task("move"), target_(std::move(target)), tolerance_(tolerance) {}

void VoxelMoveTask::on_pause(AgentContext& ctx) {
  ctx.mover().stop();
  pending_ = {};
  path_.clear();
}

void VoxelMoveTask::on_cancel(AgentContext& ctx) { on_pause(ctx); }

void VoxelMoveTask::retarget(const Eigen::Vector3d& target) {
  target_ = target;
  path_.clear();  // a step under way finishes; the next one follows the new plan
  next_ = 0;
  failures_ = 0;
}

StepStatus VoxelMoveTask::on_step(AgentContext& ctx) {
  auto& b = body(ctx);
  if (pending_.valid()) {
    auto s = ctx.mover().poll(pending_);
    if (!s.done()) return StepStatus::kRunning;
    pending_ = {};
    if (s.status == CommandStatus::kSucceeded) {
      ++next_;
    } else {
      path_.clear();  // blocked: replan
      if (++failures_ > 5) return fail("I can't get there: " + s.message);
    }
  }
  const Eigen::Vector3i here = b.cell();
  const Eigen::Vector3i goal = round_cell(target_);
  const VoxelView& v = view(ctx);
  const bool goal_blocked = !v.in_bounds(goal) || v.solid(goal);
  const double dist = (here.cast<double>() - target_).norm();
  if (here == goal) return StepStatus::kFinished;
  if (dist <= tolerance_ + 1e-9 && (goal_blocked || tolerance_ > 1.0)) return StepStatus::kFinished;
  if (path_.empty() || next_ >= path_.size() || path_[next_ - 1] != here) {
    geometry::VoxelPathOptions opt;
    opt.goal_tolerance = tolerance_ > 1.0 ? tolerance_ : goal_blocked ? std::max(tolerance_, 1.0) : 0.0;
    Eigen::Vector3i g = goal;
    if (!v.in_bounds(g)) g = g.cwiseMax(v.bounds_min()).cwiseMin(v.bounds_max());
    auto p = geometry::find_voxel_path(v, here, g, opt);
    if (!p) return fail("I can't find a way to " + cell_text(goal) + ": " + p.error().message);
    path_ = p->cells;
    next_ = 1;
    if (path_.size() <= 1) return StepStatus::kFinished;
  }
  // Face where we go, then step.
  pending_ = b.step_to(path_[next_]);
  return StepStatus::kRunning;
}

// ---------------------------------------------------------------------------------------------

VoxelFollowTask::VoxelFollowTask(Locate locate) : VoxelMoveTask(Eigen::Vector3d::Zero(), 1.0), locate_(std::move(locate)) {}

StepStatus VoxelFollowTask::on_step(AgentContext& ctx) {
  std::optional<Eigen::Vector3d> where = locate_(ctx);
  if (where) {
    // Walk to the target's own cell (people and mobs do not block), on the ground below it when
    // it floats and on top when it is inside blocks, as a plain move there does.
    const VoxelView& v = view(ctx);
    Eigen::Vector3i c = round_cell(*where);
    if (v.in_bounds(c)) {
      for (int i = 0; i < 64 && v.solid(c) && c.y() < v.bounds_max().y(); ++i) ++c.y();
      for (int i = 0; i < 64 && c.y() > v.bounds_min().y() && !v.solid(c - Eigen::Vector3i(0, 1, 0)); ++i) --c.y();
    }
    if (!goal_ || *goal_ != c) {
      goal_ = c;
      retarget(c.cast<double>());
    }
  }
  if (!goal_) return StepStatus::kRunning;  // not found yet: wait for it to be seen
  StepStatus s = VoxelMoveTask::on_step(ctx);
  if (s == StepStatus::kFailed) return s;
  if (s == StepStatus::kRunning) ++walking_;
  return StepStatus::kRunning;  // arrived: stand by until the target moves or the stop condition holds
}

// ---------------------------------------------------------------------------------------------

VoxelCommandTask::VoxelCommandTask(std::string name, std::function<lowlevel::MoveHandle(lowlevel::VoxelActuator&)> command)
    : Task(std::move(name)), command_(std::move(command)) {}

StepStatus VoxelCommandTask::on_step(AgentContext& ctx) {
  if (!pending_.valid()) {
    pending_ = command_(body(ctx));
    if (!pending_.valid()) return fail("the body refused the command");
    return StepStatus::kRunning;
  }
  auto s = ctx.mover().poll(pending_);
  if (!s.done()) return StepStatus::kRunning;
  if (s.status != CommandStatus::kSucceeded) return fail(s.message);
  return StepStatus::kFinished;
}

// ---------------------------------------------------------------------------------------------

VoxelEditTask::VoxelEditTask(std::string name, BlockList edits) : Task(std::move(name)), edits_(std::move(edits)) {
  // Build bottom-up, remove top-down, so nothing floats half-way and diggers are not buried.
  std::stable_sort(edits_.begin(), edits_.end(), [](const auto& a, const auto& b) {
    bool ra = a.second == "air", rb = b.second == "air";
    if (ra != rb) return !ra;
    return ra ? a.first.y() > b.first.y() : a.first.y() < b.first.y();
  });
}

void VoxelEditTask::on_pause(AgentContext& ctx) {
  ctx.mover().stop();
  pending_ = {};
}

void VoxelEditTask::on_cancel(AgentContext& ctx) { on_pause(ctx); }

namespace {
// The voxel object holding `cell`, or 0.
memory::NodeId object_at(memory::Memory& m, const Eigen::Vector3i& cell) {
  const memory::Cell c{cell.x(), cell.y(), cell.z()};
  for (memory::NodeId id : m.within_radius(cell.cast<double>(), 8.0, {memory::NodeKind::kVoxelObject})) {
    auto v = m.get<memory::VoxelObjectNode>(id);
    if (v && v->blocks.count(c)) return id;
  }
  for (memory::NodeId id : m.nodes_of_kind(memory::NodeKind::kVoxelObject)) {
    auto v = m.get<memory::VoxelObjectNode>(id);
    if (v && v->blocks.count(c)) return id;
  }
  return 0;
}
}  // namespace

StepStatus VoxelEditTask::on_step(AgentContext& ctx) {
  auto& b = body(ctx);
  const VoxelView& v = view(ctx);
  if (pending_.valid()) {
    auto s = ctx.mover().poll(pending_);
    if (!s.done()) return StepStatus::kRunning;
    pending_ = {};
    if (s.status == CommandStatus::kSucceeded) {
      done_.push_back({edits_[next_].first, pending_before_});
      if (!clearing_) ++next_;  // a cleared cell still wants its new block
      clearing_ = false;
      tries_ = 0;
    } else if (++tries_ >= 3) {
      clearing_ = false;
      last_refusal_ = fmt::format("{}: {}", cell_text(edits_[next_].first), s.message);
      ctx.logger().info("skipping {}: {}", cell_text(edits_[next_].first), s.message);
      ++next_;
      tries_ = 0;
    }
  }
  while (next_ < edits_.size() && v.block_at(edits_[next_].first) == edits_[next_].second) ++next_;
  // An edit that changed nothing fails, and says why to the speaker: never a silent no-op
  // reported as done (the speaker would see "ok" and no block).
  auto give_up = [&](const std::string& why) {
    ctx.say(why);
    return fail(why);
  };
  if (next_ >= edits_.size() && !out_of_reach_.empty() && done_.empty())
    return give_up(fmt::format("I can't reach {}: no way leads within {} blocks of it", out_of_reach_.front(), kReach));
  if (next_ >= edits_.size() && done_.empty() && !edits_.empty()) {
    if (!last_refusal_.empty()) return give_up("I couldn't " + name() + " anything: " + last_refusal_);
    const auto& [c0, b0] = edits_.front();
    if (b0 == "air") return give_up(fmt::format("there is nothing to {} at {}", name(), cell_text(c0)));
    return give_up(fmt::format("there is already {} at {}: nothing to {}", b0, cell_text(c0), name()));
  }
  if (next_ >= edits_.size()) {
    if (!out_of_reach_.empty())
      ctx.logger().info("{}: {} blocks were out of reach, first {}", name(), out_of_reach_.size(), out_of_reach_.front());
    if (!result_.empty() && ctx.has_memory() && !edits_.empty()) {
      // Every object the edit's blocks make up (a build whose parts do not touch is several).
      std::set<memory::NodeId> tagged;
      std::set<memory::Cell> covered;  // cells of the objects tagged so far: no second lookup
      for (const auto& [cell, block] : edits_) {
        if (block == "air" || covered.count(memory::Cell{cell.x(), cell.y(), cell.z()})) continue;
        memory::NodeId id = object_at(ctx.memory(), cell);
        if (!id || !tagged.insert(id).second) continue;
        if (auto o = ctx.memory().get<memory::VoxelObjectNode>(id))
          for (const auto& [c, _] : o->blocks) covered.insert(c);
        for (const auto& [pred, obj] : result_)
          ctx.memory().add_triple({0, memory::TripleTerm::of(id), pred, memory::TripleTerm::of(obj), 1.0});
        if (tagged.size() == 1) ctx.memory().attend(id);
      }
    }
    return StepStatus::kFinished;
  }
  const auto& [cell, block] = edits_[next_];
  {
    // Reach: from the feet or the head; beyond it, walk closer first (a child task), and give
    // the cell up when two walks did not bring it within reach.
    const Eigen::Vector3i feet = b.cell(), head = feet + Eigen::Vector3i(0, 1, 0);
    const double d = std::min((cell - feet).cast<double>().norm(), (cell - head).cast<double>().norm());
    if (d > kReach + 1e-9) {
      if (walks_ < 2) {
        ++walks_;
        ctx.tasks().add(ctx, std::make_shared<VoxelMoveTask>(cell.cast<double>(), kReach - 0.5), id());
        return StepStatus::kRunning;
      }
      out_of_reach_.push_back(cell_text(cell));
      ++next_;
      walks_ = 0;
      return StepStatus::kRunning;
    }
    walks_ = 0;
  }
  if (block != "air" && b.cell() == cell) {
    // We stand where the block goes: step up out of the way first.
    Eigen::Vector3i up = cell + Eigen::Vector3i(0, 1, 0);
    if (!v.solid(up)) {
      pending_ = {};
      auto h = b.step_to(up);
      (void)h;
      return StepStatus::kRunning;
    }
  }
  pending_before_ = v.block_at(cell);
  if (block != "air" && v.solid(cell)) {
    // another block is there (a repaint, a modify): remove it, then place this one
    clearing_ = true;
    pending_ = b.remove_block(cell);
    return StepStatus::kRunning;
  }
  if (block != "air" && new_object_)
    if (auto* ledger = ctx.service<VoxelBuildLedger>()) ledger->claim(cell, id());
  pending_ = block == "air" ? b.remove_block(cell) : b.place_block(cell, block);
  return StepStatus::kRunning;
}

Result<void> VoxelEditTask::on_undo(AgentContext& ctx) {
  // Each cell goes back to what it held first (a repainted cell was cleared, then placed).
  BlockList back;
  std::set<std::tuple<int, int, int>> seen;
  for (const auto& [cell, before] : done_)
    if (seen.insert({cell.x(), cell.y(), cell.z()}).second) back.push_back({cell, before});
  std::reverse(back.begin(), back.end());
  auto restore = std::make_shared<VoxelEditTask>("undo " + name(), std::move(back));
  restore->set_result_tags(restore_);
  ctx.tasks().add(ctx, restore);
  done_.clear();
  return ok();
}

// ---------------------------------------------------------------------------------------------

VoxelSpawnTask::VoxelSpawnTask(std::string type, int count, Eigen::Vector3i at)
    : Task("spawn"), type_(std::move(type)), count_(count), at_(std::move(at)) {}

StepStatus VoxelSpawnTask::on_step(AgentContext& ctx) {
  auto& b = body(ctx);
  if (pending_.valid()) {
    auto s = ctx.mover().poll(pending_);
    if (!s.done()) return StepStatus::kRunning;
    pending_ = {};
    if (s.status != CommandStatus::kSucceeded) return fail("I couldn't spawn a " + type_);
    if (++spawned_ >= count_) return StepStatus::kFinished;
  }
  const VoxelView& v = view(ctx);
  // Spread them on free cells around the point.
  static const int kOffsets[][2] = {{0, 0}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1},
                                    {2, 0}, {0, 2}, {-2, 0}, {0, -2}};
  int k = spawned_ % 13;
  Eigen::Vector3i c = at_ + Eigen::Vector3i(kOffsets[k][0], 0, kOffsets[k][1]);
  for (int dy = 0; dy < 4 && v.solid(c); ++dy) c.y() += 1;
  if (!v.in_bounds(c)) c = at_;
  pending_ = b.spawn_mob(type_, c);
  if (!pending_.valid()) return fail("I can't spawn anything here");
  // A body that spawns at once (the simulator, a game's summon) is done now: count it this step.
  auto s = ctx.mover().poll(pending_);
  if (!s.done()) return StepStatus::kRunning;
  pending_ = {};
  if (s.status != CommandStatus::kSucceeded) return fail("I couldn't spawn a " + type_);
  return ++spawned_ >= count_ ? StepStatus::kFinished : StepStatus::kRunning;
}

}  // namespace droidlet::agents
