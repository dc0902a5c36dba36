#pragma once
/// @file The voxel agent's tasks: move (3-D paths), turn/look/point, build, destroy, dig, fill,
/// spawn, dance. Each drives the VoxelActuator facet with non-blocking commands and polls them,
/// and reads blocks only through the facet's voxel_view(), so they run on any voxel body.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::agents {

/// A block to place: cell → block name.
using BlockList = std::vector<std::pair<Eigen::Vector3i, std::string>>;

/// Which build placed which cell, so the memory writer keeps every build its own object:
/// blocks one build places join each other (its connected components), never an object another
/// build or a player made, however they touch (droidlet keeps a build's blocks as one object and
/// does not hand its tags to later builds). A build records a cell before placing it; the writer
/// takes the record when it sees the block appear.
class VoxelBuildLedger {
 public:
  /// Cell `cell` is about to be placed by build `build` (a task id, never 0).
  void claim(const Eigen::Vector3i& cell, std::uint64_t build) { claims_[key(cell)] = build; }
  /// The build that claimed `cell` and forgets the claim; 0 when none did (a player, a repair).
  std::uint64_t take(const Eigen::Vector3i& cell) {
    auto it = claims_.find(key(cell));
    if (it == claims_.end()) return 0;
    std::uint64_t b = it->second;
    claims_.erase(it);
    return b;
  }
  /// Claims not yet taken (a placement the body refused leaves one until the cell is claimed again).
  std::size_t pending() const noexcept { return claims_.size(); }

 private:
  using Key = std::tuple<int, int, int>;
  static Key key(const Eigen::Vector3i& c) { return {c.x(), c.y(), c.z()}; }
  std::map<Key, std::uint64_t> claims_;
};

/// Walks to `target` along a 3-D path, one neighbouring cell per step, replanning when blocked.
/// Ends on the target cell (or within `tolerance` cells when it is occupied).
class VoxelMoveTask : public task::Task {
 public:
  /// Moves to `target`; `tolerance` is how close is close enough (cells).
  VoxelMoveTask(Eigen::Vector3d target, double tolerance = 1.0);
  /// The goal.
  const Eigen::Vector3d& target() const noexcept { return target_; }

 protected:
  task::StepStatus on_step(AgentContext& ctx) override;
  void on_pause(AgentContext& ctx) override;
  void on_cancel(AgentContext& ctx) override;
  /// A new goal (a follow's moving target): the path is planned again from here.
  void retarget(const Eigen::Vector3d& target);

 private:
  Eigen::Vector3d target_;
  double tolerance_;
  std::vector<Eigen::Vector3i> path_;
  std::size_t next_ = 0;
  lowlevel::MoveHandle pending_;
  int failures_ = 0;
};

/// "follow me", "follow the cow": one task that walks to a moving target and stays by it until
/// its stop condition holds. It re-resolves the target every step and walks itself (no child
/// move per step), so a long follow is one task in the scheduler, memory and the dashboard, and
/// memory does not grow while the agent stands by a still target.
class VoxelFollowTask : public VoxelMoveTask {
 public:
  /// Where the target is now, or nullopt when it cannot be found this step.
  using Locate = std::function<std::optional<Eigen::Vector3d>(AgentContext&)>;
  /// Follows whatever `locate` finds; the task's name is "move" (a MOVE with a stop condition).
  explicit VoxelFollowTask(Locate locate);
  /// Steps on which the agent walked (the others it stood by the target or lost it).
  int walking_steps() const noexcept { return walking_; }

 protected:
  task::StepStatus on_step(AgentContext& ctx) override;

 private:
  Locate locate_;
  std::optional<Eigen::Vector3i> goal_;
  int walking_ = 0;
};

/// One body command (turn, look, point, hold) issued once and polled until done.
class VoxelCommandTask : public task::Task {
 public:
  /// A task called `name` that issues `command` once.
  VoxelCommandTask(std::string name, std::function<lowlevel::MoveHandle(lowlevel::VoxelActuator&)> command);

 protected:
  task::StepStatus on_step(AgentContext& ctx) override;

 private:
  std::function<lowlevel::MoveHandle(lowlevel::VoxelActuator&)> command_;
  lowlevel::MoveHandle pending_;
};

/// Changes blocks one per step (place or remove), stepping aside when the agent stands in the
/// way; undoable: undo schedules an edit that puts back what was there, block for block, and
/// re-applies the tags of the objects this edit removed.
class VoxelEditTask : public task::Task {
 public:
  /// A task called `name` ("build", "destroy", "dig", "fill") that makes each listed cell hold
  /// its block ("air" removes). `restore_tags` are re-applied to the object rebuilt by undo.
  VoxelEditTask(std::string name, BlockList edits);
  /// How far (cells, from the agent's feet and head) a block can be placed or broken; the agent
  /// walks within this distance first (droidlet's reach).
  static constexpr double kReach = 4.0;
  bool can_undo() const override { return !done_.empty(); }
  /// Cells changed so far with their previous blocks.
  const BlockList& previous() const noexcept { return done_; }
  /// Tags (and name) to give back to the rebuilt object on undo (destroy).
  void set_restore(std::vector<std::pair<std::string, std::string>> triples) { restore_ = std::move(triples); }
  /// Tags to put on the object the edit creates (build: the schematic's name and tags).
  void set_result_tags(std::vector<std::pair<std::string, std::string>> triples) { result_ = std::move(triples); }
  /// The blocks placed make objects of their own (a build, a copy): each cell is claimed in the
  /// agent's VoxelBuildLedger service, when it has one, before it is placed.
  void set_new_object(bool on) noexcept { new_object_ = on; }

 protected:
  task::StepStatus on_step(AgentContext& ctx) override;
  Result<void> on_undo(AgentContext& ctx) override;
  void on_pause(AgentContext& ctx) override;
  void on_cancel(AgentContext& ctx) override;

 private:
  BlockList edits_;
  std::size_t next_ = 0;
  int tries_ = 0;
  int walks_ = 0;                 // walks toward the current cell (reach)
  bool clearing_ = false;         // removing another block first, to put this one in its place
  std::vector<std::string> out_of_reach_;  // cells skipped because no walk brought them in reach
  lowlevel::MoveHandle pending_;
  std::string pending_before_;
  BlockList done_;
  std::vector<std::pair<std::string, std::string>> restore_, result_;
  bool new_object_ = false;
  std::string last_refusal_;  // the body's answer when it last refused a cell
};

/// Spawns `count` mobs of a type around a cell through the body's spawn_mob, one at a time
/// (the next once the body reports the last one done).
class VoxelSpawnTask : public task::Task {
 public:
  /// Spawns `count` × `type` near `at`.
  VoxelSpawnTask(std::string type, int count, Eigen::Vector3i at);

 protected:
  task::StepStatus on_step(AgentContext& ctx) override;

 private:
  std::string type_;
  int count_;
  int spawned_ = 0;
  Eigen::Vector3i at_;
  lowlevel::MoveHandle pending_;
};

}  // namespace droidlet::agents
