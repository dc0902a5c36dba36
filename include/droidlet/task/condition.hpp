#pragma once
/// @file Conditions that gate tasks: when a task may start, when it must stop, when it is done.

#include <functional>
#include <memory>
#include <string>

namespace droidlet {
class AgentContext;
}

namespace droidlet::task {

/// A yes/no question about the world, asked by the scheduler on the agent thread.
class Condition {
 public:
  virtual ~Condition() = default;
  /// Evaluates the condition now.
  bool check(AgentContext& ctx) { return on_check(ctx); }
  /// Words for logs and the dashboard ("time > 18 s").
  virtual std::string describe() const { return "condition"; }

 protected:
  /// The test itself.
  virtual bool on_check(AgentContext& ctx) = 0;
};

/// A condition from a function.
std::shared_ptr<Condition> make_condition(std::function<bool(AgentContext&)> fn,
                                          std::string description = "condition");
/// A condition that always holds.
std::shared_ptr<Condition> always();
/// A condition that never holds.
std::shared_ptr<Condition> never();

}  // namespace droidlet::task
