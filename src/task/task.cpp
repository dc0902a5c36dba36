// Task driver: status bookkeeping and the exception firewall around user hooks.
#include "droidlet/task/task.hpp"

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::task {

const char* to_string(TaskStatus s) noexcept {
  switch (s) {
    case TaskStatus::kCreated: return "created";
    case TaskStatus::kWaiting: return "waiting";
    case TaskStatus::kRunning: return "running";
    case TaskStatus::kPaused: return "paused";
    case TaskStatus::kFinished: return "finished";
    case TaskStatus::kStopped: return "stopped";
    case TaskStatus::kFailed: return "failed";
  }
  return "failed";
}

bool is_terminal(TaskStatus s) noexcept {
  return s == TaskStatus::kFinished || s == TaskStatus::kStopped || s == TaskStatus::kFailed;
}

void Task::Config::load(ConfigReader& r) { r.get("priority", priority); }

Task::Task(std::string name) : Task(std::move(name), Config{}) {}
Task::Task(std::string name, Config config) : name_(std::move(name)), config_(config) {}
Task::~Task() = default;

Result<void> Task::on_undo(AgentContext&) {
  return droidlet::fail(ErrorCode::kUnsupported, "'" + name_ + "' cannot be undone");
}

StepStatus Task::fail(std::string message) {
  failure_ = std::move(message);
  return StepStatus::kFailed;
}

TaskId Task::add_child(AgentContext& ctx, std::unique_ptr<Task> child) {
  return ctx.tasks().add(ctx, std::move(child), id_);
}

void Task::set_status(AgentContext& ctx, TaskStatus status) {
  if (status_ == status) return;
  status_ = status;
  if (is_terminal(status)) ended_step_ = ctx.step();
  ctx.tasks().notify(ctx, *this);
}

void Task::mark_failed(AgentContext& ctx, const std::string& message) {
  if (is_terminal(status_)) return;
  failure_ = message;
  ctx.report_error("task " + name_, message);
  set_status(ctx, TaskStatus::kFailed);
}

namespace {
template <class F>
bool firewall(Task& t, AgentContext& ctx, F&& fn) {
  try {
    fn();
    return true;
  } catch (const std::exception& e) {
    t.mark_failed(ctx, e.what());
    return false;
  }
}
}  // namespace

void Task::start(AgentContext& ctx) {
  if (status_ != TaskStatus::kCreated && status_ != TaskStatus::kWaiting) return;
  if (firewall(*this, ctx, [&] { on_start(ctx); })) set_status(ctx, TaskStatus::kRunning);
}

TaskStatus Task::step(AgentContext& ctx) {
  if (status_ == TaskStatus::kCreated || status_ == TaskStatus::kWaiting) start(ctx);
  if (status_ != TaskStatus::kRunning) return status_;
  ++steps_run_;
  StepStatus r = StepStatus::kRunning;
  if (!firewall(*this, ctx, [&] { r = on_step(ctx); })) return status_;
  if (status_ != TaskStatus::kRunning) return status_;  // the hook paused/cancelled itself
  if (r == StepStatus::kFinished) {
    ++run_count_;
    set_status(ctx, TaskStatus::kFinished);
  } else if (r == StepStatus::kFailed) {
    if (failure_.empty()) failure_ = "failed";
    set_status(ctx, TaskStatus::kFailed);
  }
  return status_;
}

void Task::pause(AgentContext& ctx) {
  if (is_terminal(status_) || status_ == TaskStatus::kPaused) return;
  if (firewall(*this, ctx, [&] { on_pause(ctx); })) set_status(ctx, TaskStatus::kPaused);
}

void Task::resume(AgentContext& ctx) {
  if (status_ != TaskStatus::kPaused) return;
  if (firewall(*this, ctx, [&] { on_resume(ctx); })) set_status(ctx, TaskStatus::kRunning);
}

void Task::cancel(AgentContext& ctx) {
  if (is_terminal(status_)) return;
  if (firewall(*this, ctx, [&] { on_cancel(ctx); })) set_status(ctx, TaskStatus::kStopped);
}

void Task::finish(AgentContext& ctx) {
  if (is_terminal(status_)) return;
  if (firewall(*this, ctx, [&] { on_cancel(ctx); })) {
    ++run_count_;
    set_status(ctx, TaskStatus::kFinished);
  }
}

Result<void> Task::undo(AgentContext& ctx) {
  if (!can_undo()) return droidlet::fail(ErrorCode::kUnsupported, "'" + name_ + "' cannot be undone");
  try {
    return on_undo(ctx);
  } catch (const std::exception& e) {
    ctx.report_error("task " + name_ + " (undo)", e.what());
    return droidlet::fail(ErrorCode::kFailed, e.what());
  }
}

namespace {
class LambdaTask final : public Task {
 public:
  LambdaTask(std::string name, std::function<StepStatus(AgentContext&)> fn)
      : Task(std::move(name)), fn_(std::move(fn)) {}

 protected:
  StepStatus on_step(AgentContext& ctx) override { return fn_(ctx); }

 private:
  std::function<StepStatus(AgentContext&)> fn_;
};
}  // namespace

std::unique_ptr<Task> make_task(std::string name, std::function<StepStatus(AgentContext&)> fn) {
  if (!fn) throw LogicError("make_task: empty function");
  return std::make_unique<LambdaTask>(std::move(name), std::move(fn));
}

// ---------------------------------------------------------------------------------------------
// Conditions

namespace {
class FnCondition final : public Condition {
 public:
  FnCondition(std::function<bool(AgentContext&)> fn, std::string d)
      : fn_(std::move(fn)), d_(std::move(d)) {}
  std::string describe() const override { return d_; }

 protected:
  bool on_check(AgentContext& ctx) override { return fn_(ctx); }

 private:
  std::function<bool(AgentContext&)> fn_;
  std::string d_;
};
}  // namespace

std::shared_ptr<Condition> make_condition(std::function<bool(AgentContext&)> fn,
                                          std::string description) {
  if (!fn) throw LogicError("make_condition: empty function");
  return std::make_shared<FnCondition>(std::move(fn), std::move(description));
}

std::shared_ptr<Condition> always() {
  return make_condition([](AgentContext&) { return true; }, "always");
}

std::shared_ptr<Condition> never() {
  return make_condition([](AgentContext&) { return false; }, "never");
}

}  // namespace droidlet::task
