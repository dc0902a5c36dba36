// Chat pane: a browser line becomes a chat from the world's person; replies arrive as `chat`
// events; a new browser gets the recent conversation.
#include "dashboard/pane.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::dashboard {

namespace {
constexpr std::size_t kMaxChatChars = 2000;
}

void install_chat_pane(PaneContext& ctx) {
  std::string speaker = "you";
  if (ctx.voxel_world && !ctx.voxel_world->players().empty()) speaker = ctx.voxel_world->players().front().name;
  if (ctx.robot_world && !ctx.robot_world->humans().empty()) speaker = ctx.robot_world->humans().front().name;
  Agent* agent = &ctx.agent;
  ctx.server.add_message_handler("chat", [agent, speaker](const nlohmann::json& m) -> nlohmann::json {
    if (!m.contains("text") || !m["text"].is_string()) throw ParseError("needs a string 'text'");
    std::string text = m["text"].get<std::string>();
    if (text.empty() || text.size() > kMaxChatChars) throw ParseError("text must be 1.." + std::to_string(kMaxChatChars) + " characters");
    agent->push_chat(Chat{speaker, text, agent->now(), agent->step_count(), std::nullopt});
    return {{"ok", true}, {"speaker", speaker}};
  });
  ctx.snapshot_part("speaker", [speaker] { return nlohmann::json(speaker); });
  ctx.snapshot_part("chats", [agent] {
    nlohmann::json out = nlohmann::json::array();
    if (!agent->memory()) return out;
    for (const auto& c : agent->memory()->recent_chats(50))
      out.push_back({{"speaker", c.speaker}, {"text", c.text}, {"time", c.time}});
    return out;
  });
}

}  // namespace droidlet::dashboard
