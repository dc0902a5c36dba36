// Task queue pane: stop pauses every task, resume continues them, cancel ends one; the queue
// itself arrives as `task` and `dialogue` events.
#include "dashboard/pane.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::dashboard {

void install_tasks_pane(PaneContext& ctx) {
  Agent* agent = &ctx.agent;
  ctx.server.add_message_handler("stop", [agent](const nlohmann::json&) -> nlohmann::json {
    std::size_t n = agent->tasks().pause_all(agent->context());
    if (agent->mover()) agent->mover()->stop();
    return {{"paused", n}};
  });
  ctx.server.add_message_handler("resume", [agent](const nlohmann::json&) -> nlohmann::json {
    return {{"resumed", agent->tasks().resume_all(agent->context())}};
  });
  ctx.server.add_message_handler("cancel_task", [agent](const nlohmann::json& m) -> nlohmann::json {
    if (!m.contains("id") || !m["id"].is_number_integer()) throw ParseError("needs an integer 'id'");
    auto id = m["id"].get<std::int64_t>();
    if (!agent->tasks().find(id)) throw NotFoundError("no task " + std::to_string(id));
    agent->tasks().cancel(agent->context(), id);
    return {{"cancelled", id}};
  });
}

}  // namespace droidlet::dashboard
