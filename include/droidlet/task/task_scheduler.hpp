#pragma once
/// @file The scheduler that owns every task and runs the state machine each agent step.

#include <functional>
#include <memory>
#include <vector>

#include "droidlet/task/task.hpp"

namespace droidlet::task {

/// Owns tasks; each step it starts tasks whose init condition holds, finishes those whose stop
/// or remove condition holds, and steps the running ones by priority (a parent waits while one
/// of its children is active). A task that throws is marked failed; the others go on.
class TaskScheduler {
 public:
  /// Called whenever a task changes status (for the memory mirror and the dashboard).
  using StatusListener = std::function<void(AgentContext&, const Task&)>;

  TaskScheduler();
  ~TaskScheduler();
  TaskScheduler(const TaskScheduler&) = delete;
  TaskScheduler& operator=(const TaskScheduler&) = delete;

  /// Adds a root task (or a child when `parent` != 0); returns its id.
  TaskId add(AgentContext& ctx, std::shared_ptr<Task> task, TaskId parent = 0);
  /// One scheduler step.
  void step(AgentContext& ctx);

  /// The task with `id`, or nullptr (terminal tasks stay findable).
  Task* find(TaskId id) const;
  /// Every task ever added, in the order added.
  std::vector<Task*> all() const;
  /// Tasks that are not terminal, highest priority first.
  std::vector<Task*> active() const;
  /// Children of `id`.
  std::vector<Task*> children(TaskId id) const;
  /// True when no task is running or waiting (paused tasks do not count).
  bool idle() const;

  /// Pauses every running or waiting root task ("stop"); returns how many were paused.
  std::size_t pause_all(AgentContext& ctx);
  /// Resumes every paused task ("resume"); returns how many.
  std::size_t resume_all(AgentContext& ctx);
  /// Cancels a task and its descendants.
  void cancel(AgentContext& ctx, TaskId id);
  /// Cancels every non-terminal task.
  void cancel_all(AgentContext& ctx);
  /// The most recently finished root task that can be undone, or nullptr.
  Task* last_undoable() const;

  /// Adds a listener for status changes.
  void add_listener(StatusListener listener);
  /// Drops terminal tasks that ended more than `keep` tasks ago, bounding memory use.
  void prune(std::size_t keep = 1000);

  /// Used by Task: notify listeners of a status change.
  void notify(AgentContext& ctx, const Task& task);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::task
