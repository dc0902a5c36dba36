#pragma once
/// @file Control blocks: tasks that run other tasks — a sequence ("go there and then build"),
/// a repeat N times, a repeat until a condition ("follow the cow until ...").

#include <functional>
#include <memory>
#include <vector>

#include "droidlet/task/task.hpp"

namespace droidlet::task {

/// Runs its tasks one after another as children; finishes when the last one finishes, fails
/// when one fails. Undoable when every part is, undoing in reverse order.
class Sequence : public Task {
 public:
  /// A sequence called `name` (the first part's name by default) of `parts`.
  explicit Sequence(std::vector<std::shared_ptr<Task>> parts, std::string name = "");
  bool can_undo() const override;
  /// The parts, in order.
  const std::vector<std::shared_ptr<Task>>& parts() const noexcept { return parts_; }

 protected:
  StepStatus on_step(AgentContext& ctx) override;
  Result<void> on_undo(AgentContext& ctx) override;

 private:
  std::vector<std::shared_ptr<Task>> parts_;
  std::size_t next_ = 0;
};

/// Makes the task for one iteration of a Repeat (`iteration` counts from 0), or nullptr to end.
using TaskFactory = std::function<std::shared_ptr<Task>(AgentContext& ctx, int iteration)>;

/// Runs a fresh child from `factory` again and again: `times` times (-1 = until its stop
/// condition holds or the factory returns nullptr). iterations() counts finished children.
class Repeat : public Task {
 public:
  /// A repeat called `name`.
  Repeat(std::string name, TaskFactory factory, int times);
  /// Iterations completed.
  int iterations() const noexcept { return done_; }

 protected:
  StepStatus on_step(AgentContext& ctx) override;

 private:
  TaskFactory factory_;
  int times_;
  int done_ = 0;
  TaskId current_ = 0;
};

}  // namespace droidlet::task
