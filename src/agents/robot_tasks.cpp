// The robot agents' body-command task and the helpers that make moves of it.
#include "agents/robot_tasks.hpp"

#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/types.hpp"

namespace droidlet::agents {

BodyCommandTask::BodyCommandTask(std::string name, std::function<lowlevel::MoveHandle(lowlevel::LowLevelMover&)> command)
    : Task(std::move(name)), command_(std::move(command)) {}

task::StepStatus BodyCommandTask::on_step(AgentContext& ctx) {
  if (!pending_.valid()) {
    pending_ = command_(ctx.mover());
    if (!pending_.valid()) return fail("this body cannot do that");
  }
  auto s = ctx.mover().poll(pending_);
  if (!s.done()) return task::StepStatus::kRunning;
  if (s.status != lowlevel::CommandStatus::kSucceeded) {
    const std::string why = s.message.empty() ? "the command failed" : s.message;
    // A move that cannot be done says why, so "go into the wall" is not a silent no.
    if (name() == "move" && s.status == lowlevel::CommandStatus::kFailed) ctx.say("I could not finish moving: " + why);
    return fail(why);
  }
  return task::StepStatus::kFinished;
}

void BodyCommandTask::on_pause(AgentContext& ctx) {
  ctx.mover().stop();
  pending_ = {};  // re-issued on resume: move_absolute goes on from where it stopped
}

void BodyCommandTask::on_resume(AgentContext&) {}
void BodyCommandTask::on_cancel(AgentContext& ctx) { on_pause(ctx); }

namespace robot {

std::shared_ptr<task::Task> body_task(std::string name, std::function<lowlevel::MoveHandle(lowlevel::LowLevelMover&)> fn) {
  return std::make_shared<BodyCommandTask>(std::move(name), std::move(fn));
}

Eigen::Vector3d approach(const Eigen::Vector3d& from, const Eigen::Vector3d& target, double gap) {
  Eigen::Vector3d d = target - from;
  d.y() = 0;
  double n = d.norm();
  if (n <= gap) return Eigen::Vector3d(from.x(), 0, from.z());
  Eigen::Vector3d p = target - d / n * gap;
  p.y() = 0;
  return p;
}

std::shared_ptr<task::Task> move_task(const Eigen::Vector3d& p, bool near) {
  Pose2 goal{p.x(), p.z(), kNaN};
  return body_task("move", [goal, near](lowlevel::LowLevelMover& m) {
    if (!m.base()) return lowlevel::MoveHandle{};
    return near ? m.base()->move_near(goal) : m.base()->move_absolute(goal);
  });
}

}  // namespace robot
}  // namespace droidlet::agents
