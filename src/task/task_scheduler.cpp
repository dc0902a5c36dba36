// The task scheduler: owns tasks and runs their state machine once per agent step.
#include "droidlet/task/task_scheduler.hpp"

#include <algorithm>
#include <unordered_map>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/error.hpp"

namespace droidlet::task {

struct TaskScheduler::Impl {
  std::vector<std::shared_ptr<Task>> tasks;  // in the order added
  std::unordered_map<TaskId, Task*> by_id;
  std::vector<StatusListener> listeners;
  TaskId next_id = 1;
  std::size_t first_live = 0;  // tasks before this index are all terminal
};

TaskScheduler::TaskScheduler() : impl_(std::make_unique<Impl>()) {}
TaskScheduler::~TaskScheduler() = default;

TaskId TaskScheduler::add(AgentContext& ctx, std::shared_ptr<Task> task, TaskId parent) {
  if (!task) throw LogicError("TaskScheduler::add: null task");
  if (task->id_ != 0) throw LogicError("task '" + task->name() + "' was already added");
  if (parent != 0 && !find(parent))
    throw LogicError("TaskScheduler::add: parent task " + std::to_string(parent) + " does not exist");
  task->id_ = impl_->next_id++;
  task->parent_ = parent;
  task->created_step_ = ctx.step();
  Task* raw = task.get();
  impl_->by_id[raw->id_] = raw;
  impl_->tasks.push_back(std::move(task));
  ctx.publish(EventKind::kTaskAdded, "tasks",
              {{"id", raw->id()}, {"name", raw->name()}, {"parent", parent}});
  notify(ctx, *raw);
  return raw->id();
}

Task* TaskScheduler::find(TaskId id) const {
  auto it = impl_->by_id.find(id);
  return it == impl_->by_id.end() ? nullptr : it->second;
}

std::vector<Task*> TaskScheduler::all() const {
  std::vector<Task*> out;
  out.reserve(impl_->tasks.size());
  for (const auto& t : impl_->tasks) out.push_back(t.get());
  return out;
}

std::vector<Task*> TaskScheduler::active() const {
  std::vector<Task*> out;
  for (std::size_t i = impl_->first_live; i < impl_->tasks.size(); ++i)
    if (!is_terminal(impl_->tasks[i]->status())) out.push_back(impl_->tasks[i].get());
  std::stable_sort(out.begin(), out.end(),
                   [](const Task* a, const Task* b) { return a->priority() > b->priority(); });
  return out;
}

std::vector<Task*> TaskScheduler::children(TaskId id) const {
  std::vector<Task*> out;
  for (const auto& t : impl_->tasks)
    if (t->parent() == id) out.push_back(t.get());
  return out;
}

bool TaskScheduler::idle() const {
  for (std::size_t i = impl_->first_live; i < impl_->tasks.size(); ++i) {
    auto s = impl_->tasks[i]->status();
    if (s == TaskStatus::kCreated || s == TaskStatus::kWaiting || s == TaskStatus::kRunning)
      return false;
  }
  return true;
}

namespace {
bool has_active_child(const TaskScheduler& s, const Task& t) {
  for (Task* c : s.children(t.id()))
    if (!is_terminal(c->status())) return true;
  return false;
}

bool check(Task& t, AgentContext& ctx, Condition* c) {
  if (!c) return false;
  try {
    return c->check(ctx);
  } catch (const std::exception& e) {
    t.mark_failed(ctx, std::string("condition '") + c->describe() + "' threw: " + e.what());
    return false;
  }
}
}  // namespace

void TaskScheduler::step(AgentContext& ctx) {
  auto& I = *impl_;
  while (I.first_live < I.tasks.size() && is_terminal(I.tasks[I.first_live]->status()))
    ++I.first_live;
  for (Task* t : active()) {
    if (is_terminal(t->status()) || t->status() == TaskStatus::kPaused) continue;
    if (t->parent() != 0) {
      Task* p = find(t->parent());
      if (p && p->status() == TaskStatus::kPaused) continue;
    }
    if (t->status() == TaskStatus::kCreated || t->status() == TaskStatus::kWaiting) {
      Condition* init = t->init_condition();
      if (init && !check(*t, ctx, init)) {
        if (!is_terminal(t->status())) t->set_status(ctx, TaskStatus::kWaiting);
        continue;
      }
      if (is_terminal(t->status())) continue;
      t->start(ctx);
      if (t->status() != TaskStatus::kRunning) continue;
    }
    // Conditions are checked even while a child runs: "follow the cow for 18 s" is a loop whose
    // child is the walk, and the loop must end when the time is up.
    if (check(*t, ctx, t->remove_condition()) || check(*t, ctx, t->stop_condition())) {
      t->finish(ctx);
      for (Task* c : children(t->id())) cancel(ctx, c->id());
      continue;
    }
    if (has_active_child(*this, *t)) continue;
    if (is_terminal(t->status())) continue;
    t->step(ctx);
  }
  // A parent that ended takes its unfinished children with it.
  for (Task* t : active())
    if (t->parent() != 0) {
      Task* p = find(t->parent());
      if (p && is_terminal(p->status())) t->cancel(ctx);
    }
}

std::size_t TaskScheduler::pause_all(AgentContext& ctx) {
  std::size_t n = 0;
  for (Task* t : active()) {
    if (t->status() == TaskStatus::kPaused) continue;
    t->pause(ctx);
    if (t->status() == TaskStatus::kPaused) ++n;
  }
  return n;
}

std::size_t TaskScheduler::resume_all(AgentContext& ctx) {
  std::size_t n = 0;
  for (Task* t : active()) {
    if (t->status() != TaskStatus::kPaused) continue;
    t->resume(ctx);
    if (t->status() == TaskStatus::kRunning) ++n;
  }
  return n;
}

void TaskScheduler::cancel(AgentContext& ctx, TaskId id) {
  for (Task* c : children(id)) cancel(ctx, c->id());
  if (Task* t = find(id)) t->cancel(ctx);
}

void TaskScheduler::cancel_all(AgentContext& ctx) {
  for (Task* t : active()) t->cancel(ctx);
}

Task* TaskScheduler::last_undoable() const {
  for (auto it = impl_->tasks.rbegin(); it != impl_->tasks.rend(); ++it) {
    Task* t = it->get();
    if (t->parent() == 0 && t->status() == TaskStatus::kFinished && t->can_undo()) return t;
  }
  return nullptr;
}

void TaskScheduler::add_listener(StatusListener listener) {
  impl_->listeners.push_back(std::move(listener));
}

void TaskScheduler::notify(AgentContext& ctx, const Task& task) {
  for (auto& l : impl_->listeners) {
    try {
      l(ctx, task);
    } catch (const std::exception& e) {
      ctx.report_error("task listener", e.what());
    }
  }
  ctx.publish(EventKind::kTaskStatus, "tasks",
              {{"id", task.id()}, {"name", task.name()}, {"status", to_string(task.status())}});
}

void TaskScheduler::prune(std::size_t keep) {
  auto& I = *impl_;
  std::size_t terminal_before = I.first_live;
  if (terminal_before <= keep) return;
  std::size_t drop = terminal_before - keep;
  for (std::size_t i = 0; i < drop; ++i) I.by_id.erase(I.tasks[i]->id());
  I.tasks.erase(I.tasks.begin(), I.tasks.begin() + static_cast<std::ptrdiff_t>(drop));
  I.first_live -= drop;
}

}  // namespace droidlet::task
