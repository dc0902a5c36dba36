// DialogueObject driver: step counting, the max-steps guard and the exception firewall.
#include "droidlet/dialogue/dialogue_object.hpp"

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/json_limits.hpp"

namespace droidlet::dialogue {

void DialogueObject::Config::load(ConfigReader& r) {
  r.get("priority", priority).get("max_steps", max_steps);
}

DialogueObject::DialogueObject(std::string name, std::string speaker)
    : DialogueObject(std::move(name), std::move(speaker), Config{}) {}
DialogueObject::DialogueObject(std::string name, std::string speaker, Config config)
    : name_(std::move(name)), speaker_(std::move(speaker)), config_(config) {}

DialogueObject::~DialogueObject() = default;

DialogueStep DialogueObject::step(AgentContext& ctx, const std::optional<Chat>& incoming) {
  DialogueStep out;
  if (finished_) {
    out.finished = true;
    return out;
  }
  // Waiting for the speaker is not running long: an object awaiting an answer keeps its own
  // timeout on the agent clock (AwaitResponse: 60 s), which may be more steps than max_steps.
  if (!awaiting_ || incoming) ++steps_;
  if (config_.max_steps > 0 && steps_ > config_.max_steps) {
    finished_ = true;
    awaiting_ = false;
    out.finished = true;
    out.say.push_back(on_timeout_message());
    return out;
  }
  try {
    out = on_step(ctx, incoming);
  } catch (const std::exception& e) {
    ctx.report_error("dialogue " + name_, e.what());
    out = DialogueStep{};
    out.finished = true;
    out.say.push_back("Sorry, I ran into a problem: " + spoken_reason(e.what()));
  }
  finished_ = out.finished;
  bool was_awaiting = awaiting_;
  awaiting_ = out.awaiting_response && !out.finished;
  if (awaiting_ && !was_awaiting) awaiting_since_ = ctx.now();
  return out;
}

void DialogueObject::child_finished(AgentContext& ctx, const nlohmann::json& data) {
  try {
    // A child ended without an answer (cancelled, ended for running long) hands over no data:
    // subclasses always see an object, so `data.value(...)` is safe.
    on_child_finished(ctx, data.is_object() ? data : nlohmann::json::object());
  } catch (const std::exception& e) {
    ctx.report_error("dialogue " + name_, e.what());
    finished_ = true;
  }
}

}  // namespace droidlet::dialogue
