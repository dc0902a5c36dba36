#pragma once
/// @file Task: one thing the agent does over several steps (move, build, point, ...). Users
/// subclass it and write the protected on_* hooks; the scheduler drives the state machine
/// created → waiting → running ⇄ paused → finished | stopped | failed.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "droidlet/core/result.hpp"
#include "droidlet/task/condition.hpp"

namespace droidlet {
class AgentContext;
class ConfigReader;
}  // namespace droidlet

namespace droidlet::task {

/// Scheduler-wide id of a task; 0 means none.
using TaskId = std::uint64_t;

/// Where a task is in its life.
enum class TaskStatus {
  kCreated,   ///< scheduled, not yet looked at
  kWaiting,   ///< its init condition does not hold yet
  kRunning,   ///< stepped every agent step
  kPaused,    ///< stopped by request ("stop"); "resume" continues it
  kFinished,  ///< done (terminal)
  kStopped,   ///< cancelled (terminal)
  kFailed,    ///< could not be done or threw (terminal)
};

/// Lower-case name of a status ("running", ...), as in scenario reports.
const char* to_string(TaskStatus status) noexcept;
/// True for finished, stopped and failed.
bool is_terminal(TaskStatus status) noexcept;

/// What one on_step() call says about the task.
enum class StepStatus {
  kRunning,   ///< call me again next step
  kFinished,  ///< done
  kFailed,    ///< cannot be done (set a message with fail())
};

/// A unit of agent work. Not copyable; owned by the TaskScheduler once added.
class Task {
 public:
  /// Options common to every task.
  struct Config {
    int priority = 0;  ///< higher runs first
    /// Reads `priority`.
    void load(ConfigReader& r);
  };

  /// A task called `name` (lower-case action name, e.g. "move"; it appears in reports).
  explicit Task(std::string name);
  /// A task called `name` with options.
  Task(std::string name, Config config);
  virtual ~Task();
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  /// Name given at construction.
  const std::string& name() const noexcept { return name_; }
  /// Id assigned by the scheduler (0 before it is added).
  TaskId id() const noexcept { return id_; }
  /// Parent task id, 0 for a root task.
  TaskId parent() const noexcept { return parent_; }
  /// Current status.
  TaskStatus status() const noexcept { return status_; }
  /// Priority (higher first).
  int priority() const noexcept { return config_.priority; }
  /// Changes the priority.
  void set_priority(int priority) noexcept { config_.priority = priority; }
  /// How many times on_step() has been called.
  std::uint64_t steps_run() const noexcept { return steps_run_; }
  /// How many times the task (or a loop around it) has completed a run.
  std::uint64_t run_count() const noexcept { return run_count_; }
  /// Why the task failed, or "".
  const std::string& failure() const noexcept { return failure_; }
  /// Agent step at which it was added, and at which it ended (0 while not ended).
  std::uint64_t created_step() const noexcept { return created_step_; }
  /// Agent step at which it reached a terminal status (0 while running).
  std::uint64_t ended_step() const noexcept { return ended_step_; }
  /// Memory node that mirrors the task (0 when not mirrored).
  std::int64_t memory_id() const noexcept { return memory_id_; }
  /// Sets the mirroring memory node (used by the scheduler's mirror).
  void set_memory_id(std::int64_t id) noexcept { memory_id_ = id; }

  /// The task may start only once this holds (status waiting until then).
  void set_init_condition(std::shared_ptr<Condition> c) { init_ = std::move(c); }
  /// The task finishes as soon as this holds ("until ..."); checked before each step.
  void set_stop_condition(std::shared_ptr<Condition> c) { stop_ = std::move(c); }
  /// The task is removed (finished) once this holds, e.g. "3 times".
  void set_remove_condition(std::shared_ptr<Condition> c) { remove_ = std::move(c); }
  /// The init condition, or nullptr.
  Condition* init_condition() const noexcept { return init_.get(); }
  /// The stop condition, or nullptr.
  Condition* stop_condition() const noexcept { return stop_.get(); }
  /// The remove condition, or nullptr.
  Condition* remove_condition() const noexcept { return remove_.get(); }

  /// True when undo() can reverse what the task did.
  virtual bool can_undo() const { return false; }

  // -- Driver, called by the scheduler (or directly in unit tests). Each catches exceptions
  // from the hook and turns them into kFailed with the message.
  /// Starts the task (on_start) and marks it running.
  void start(AgentContext& ctx);
  /// One step (on_step); returns the status afterwards.
  TaskStatus step(AgentContext& ctx);
  /// Pauses a running task (on_pause).
  void pause(AgentContext& ctx);
  /// Resumes a paused task (on_resume).
  void resume(AgentContext& ctx);
  /// Cancels the task (on_cancel); status becomes stopped.
  void cancel(AgentContext& ctx);
  /// Finishes the task from outside (stop/remove condition held).
  void finish(AgentContext& ctx);
  /// Reverses the task's effect (on_undo).
  Result<void> undo(AgentContext& ctx);
  /// Marks the task failed with `message` (for hooks: `return fail("...")` is shorter).
  void mark_failed(AgentContext& ctx, const std::string& message);

 protected:
  /// Called once before the first step.
  virtual void on_start(AgentContext& ctx) {}
  /// One step of work; return kRunning to be called again.
  virtual StepStatus on_step(AgentContext& ctx) = 0;
  /// Called when paused (stop the body here).
  virtual void on_pause(AgentContext& ctx) {}
  /// Called when resumed.
  virtual void on_resume(AgentContext& ctx) {}
  /// Called when cancelled (stop the body here).
  virtual void on_cancel(AgentContext& ctx) {}
  /// Reverses the effect; default: unsupported.
  virtual Result<void> on_undo(AgentContext& ctx);
  /// Records `message` as the failure reason and returns kFailed.
  StepStatus fail(std::string message);
  /// Adds a child task; this task is not stepped while the child is active. Returns its id.
  TaskId add_child(AgentContext& ctx, std::unique_ptr<Task> child);
  /// Counts one completed run (for "repeat N times").
  void count_run() noexcept { ++run_count_; }

 private:
  friend class TaskScheduler;
  void set_status(AgentContext& ctx, TaskStatus status);
  std::string name_;
  Config config_;
  TaskId id_ = 0;
  TaskId parent_ = 0;
  TaskStatus status_ = TaskStatus::kCreated;
  std::uint64_t steps_run_ = 0;
  std::uint64_t run_count_ = 0;
  std::uint64_t created_step_ = 0;
  std::uint64_t ended_step_ = 0;
  std::int64_t memory_id_ = 0;
  std::string failure_;
  std::shared_ptr<Condition> init_, stop_, remove_;
};

/// A task from a function: `make_task("count", [](AgentContext&) { return StepStatus::kFinished; })`.
std::unique_ptr<Task> make_task(std::string name, std::function<StepStatus(AgentContext&)> fn);

}  // namespace droidlet::task
