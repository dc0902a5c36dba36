// Control blocks and the memory-free condition types.
#include "droidlet/task/control.hpp"

#include <fmt/format.h>

#include <cmath>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/task/conditions.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::task {

Sequence::Sequence(std::vector<std::shared_ptr<Task>> parts, std::string name)
    : Task(name.empty() ? (parts.empty() ? std::string("sequence") : parts.front()->name()) : name),
      parts_(std::move(parts)) {
  for (const auto& p : parts_)
    if (!p) throw LogicError("Sequence: null part");
}

bool Sequence::can_undo() const {
  if (parts_.empty()) return false;
  for (const auto& p : parts_)
    if (!p->can_undo()) return false;
  return true;
}

StepStatus Sequence::on_step(AgentContext& ctx) {
  // The scheduler does not step us while a child is active; so here the previous part ended.
  if (next_ > 0) {
    const auto& prev = parts_[next_ - 1];
    if (prev->status() == TaskStatus::kFailed) return fail(prev->name() + ": " + prev->failure());
    if (prev->status() == TaskStatus::kStopped) return fail(prev->name() + " was stopped");
  }
  if (next_ == parts_.size()) return StepStatus::kFinished;
  ctx.tasks().add(ctx, parts_[next_++], id());
  return StepStatus::kRunning;
}

Result<void> Sequence::on_undo(AgentContext& ctx) {
  for (auto it = parts_.rbegin(); it != parts_.rend(); ++it) {
    auto r = (*it)->undo(ctx);
    if (!r.ok()) return r;
  }
  return ok();
}

Repeat::Repeat(std::string name, TaskFactory factory, int times)
    : Task(std::move(name)), factory_(std::move(factory)), times_(times) {
  if (!factory_) throw LogicError("Repeat: empty factory");
}

StepStatus Repeat::on_step(AgentContext& ctx) {
  if (current_ != 0) {
    Task* c = ctx.tasks().find(current_);
    if (c && c->status() == TaskStatus::kFailed) return fail(c->name() + ": " + c->failure());
    ++done_;
    current_ = 0;
  }
  if (times_ >= 0 && done_ >= times_) return StepStatus::kFinished;
  auto next = factory_(ctx, done_);
  if (!next) return StepStatus::kFinished;
  current_ = ctx.tasks().add(ctx, std::move(next), id());
  return StepStatus::kRunning;
}

// ---------------------------------------------------------------------------------------------

Comparison parse_comparison(const std::string& n) {
  if (n == "GREATER_THAN") return Comparison::kGreater;
  if (n == "GREATER_THAN_EQUAL") return Comparison::kGreaterEqual;
  if (n == "LESS_THAN") return Comparison::kLess;
  if (n == "LESS_THAN_EQUAL") return Comparison::kLessEqual;
  if (n == "EQUAL") return Comparison::kEqual;
  if (n == "NOT_EQUAL") return Comparison::kNotEqual;
  throw ParseError("unknown comparison_type \"" + n + "\"");
}

bool compare(double l, Comparison c, double r, double tol) {
  switch (c) {
    case Comparison::kGreater: return l > r;
    case Comparison::kGreaterEqual: return l >= r - 1e-9;
    case Comparison::kLess: return l < r;
    case Comparison::kLessEqual: return l <= r + 1e-9;
    case Comparison::kEqual: return std::abs(l - r) <= tol;
    case Comparison::kNotEqual: return std::abs(l - r) > tol;
  }
  return false;
}

namespace {
const char* cmp_text(Comparison c) {
  switch (c) {
    case Comparison::kGreater: return ">";
    case Comparison::kGreaterEqual: return ">=";
    case Comparison::kLess: return "<";
    case Comparison::kLessEqual: return "<=";
    case Comparison::kEqual: return "==";
    case Comparison::kNotEqual: return "!=";
  }
  return "?";
}

class TimeCondition final : public Condition {
 public:
  TimeCondition(double s, Comparison c) : seconds_(s), cmp_(c) {}
  std::string describe() const override { return fmt::format("time {} {} s", cmp_text(cmp_), seconds_); }

 protected:
  bool on_check(AgentContext& ctx) override {
    if (start_ < 0) start_ = ctx.now();
    return compare(ctx.now() - start_, cmp_, seconds_, 1e-6);
  }

 private:
  double seconds_;
  Comparison cmp_;
  double start_ = -1;
};

class Combined final : public Condition {
 public:
  Combined(std::vector<std::shared_ptr<Condition>> p, bool all) : parts_(std::move(p)), all_(all) {
    for (const auto& c : parts_)
      if (!c) throw LogicError("condition list holds a null condition");
  }
  std::string describe() const override {
    std::string s;
    for (const auto& p : parts_) s += (s.empty() ? "" : (all_ ? " and " : " or ")) + p->describe();
    return "(" + s + ")";
  }

 protected:
  bool on_check(AgentContext& ctx) override {
    // Every part is checked each time, so time conditions inside start their clocks together.
    bool any = false, every = true;
    for (auto& p : parts_) {
      bool v = p->check(ctx);
      any = any || v;
      every = every && v;
    }
    return all_ ? every : any;
  }

 private:
  std::vector<std::shared_ptr<Condition>> parts_;
  bool all_;
};

class Negated final : public Condition {
 public:
  explicit Negated(std::shared_ptr<Condition> p) : part_(std::move(p)) {
    if (!part_) throw LogicError("negate: null condition");
  }
  std::string describe() const override { return "not " + part_->describe(); }

 protected:
  bool on_check(AgentContext& ctx) override { return !part_->check(ctx); }

 private:
  std::shared_ptr<Condition> part_;
};
}  // namespace

std::shared_ptr<Condition> time_condition(double seconds, Comparison cmp) {
  if (!std::isfinite(seconds) || seconds < 0) throw ParseError("time condition: seconds must be >= 0");
  return std::make_shared<TimeCondition>(seconds, cmp);
}

std::shared_ptr<Condition> all_of(std::vector<std::shared_ptr<Condition>> parts) {
  return std::make_shared<Combined>(std::move(parts), true);
}

std::shared_ptr<Condition> any_of(std::vector<std::shared_ptr<Condition>> parts) {
  return std::make_shared<Combined>(std::move(parts), false);
}

std::shared_ptr<Condition> negate(std::shared_ptr<Condition> part) {
  return std::make_shared<Negated>(std::move(part));
}

std::shared_ptr<Condition> run_count_condition(const Task& task, Comparison cmp, std::uint64_t n) {
  const Task* t = &task;
  return make_condition(
      [t, cmp, n](AgentContext&) { return compare(static_cast<double>(t->run_count()), cmp, static_cast<double>(n)); },
      fmt::format("run count {} {}", cmp_text(cmp), n));
}

}  // namespace droidlet::task
