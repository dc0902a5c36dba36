// Assembly steps shared by the example agents.
#include "agents/assembly.hpp"

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/clock.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::agents {

void SimAgentConfig::load(ConfigReader& r) {
  r.get("name", name).get("seed", seed).get("dt", dt).get("memory_path", memory_path);
  if (const auto* d = r.raw("dialogue")) dialogue = load_config<dialogue::DialogueManager::Config>(*d, json_path(r.path(), "dialogue"));
}

std::pair<std::unique_ptr<Agent>, std::shared_ptr<memory::SqliteMemory>> make_agent_core(const SimAgentConfig& config) {
  auto agent = std::make_unique<Agent>(AgentConfig{config.name, config.seed, false});
  agent->set_clock(std::make_shared<SimulatedClock>(config.dt));
  memory::SqliteMemory::Config mc;
  mc.path = config.memory_path;
  mc.agent_name = config.name;
  auto memory = std::make_shared<memory::SqliteMemory>(mc);
  agent->set_memory(memory);
  return {std::move(agent), std::move(memory)};
}

void wire_controller(Agent& agent, const std::shared_ptr<dialogue::DialogueManager>& dialogue,
                     const std::shared_ptr<interpreter::ActionRegistry>& actions,
                     const std::shared_ptr<memory::Memory>& memory) {
  std::weak_ptr<memory::Memory> mem = memory;
  dialogue->set_chat_recorder([mem](AgentContext& ctx, const Chat& c) {
    if (auto m = mem.lock()) m->add_chat(c.speaker, c.text, ctx.now());
  });
  interpreter::install_handlers(*dialogue, actions);
  // One ground-truth table that the dashboard's misparse queue teaches (DialogueManager::teach),
  // read before the rule and learned parsers: a labelled chat parses right without a restart.
  auto table = std::make_shared<nlu::GroundTruthTable>();
  std::shared_ptr<nlu::SemanticParser> parser = nlu::make_default_parser(table);
  dialogue->set_parser([parser](const std::string& text, const std::vector<std::string>& history) {
    return parser->parse(text, history);
  });
  dialogue->set_reading_fn([parser](const std::string& text, const std::vector<std::string>& history)
                               -> std::optional<dialogue::OfferedReading> {
    auto r = parser->best_reading(nlu::ParseRequest{text, history, {}});
    if (!r) return std::nullopt;
    return dialogue::OfferedReading{std::move(r->logical_form), std::move(r->source)};
  });
  dialogue->set_teacher([table](const std::string& text, const nlohmann::json& lf) { table->add(text, lf); });
  agent.set_controller(dialogue);
  agent.tasks().add_listener([mem](AgentContext& ctx, const task::Task& t) {
    auto m = mem.lock();
    if (!m) return;
    memory::TaskNode n;
    n.task_id = static_cast<std::int64_t>(t.id());
    n.name = t.name();
    n.priority = t.priority();
    n.status = task::to_string(t.status());
    n.run_count = static_cast<std::int64_t>(t.run_count());
    n.parent = t.parent() ? m->task_node(static_cast<std::int64_t>(t.parent())) : 0;
    n.created_step = static_cast<std::int64_t>(t.created_step());
    n.finished_step = task::is_terminal(t.status()) ? static_cast<std::int64_t>(t.ended_step()) : -1;
    m->set_time(ctx.now());
    m->upsert_task(n);
  });
}

void check_scenario_logical_form(const nlohmann::json& lf, const std::string& path) {
  try {
    dsl::parse_logical_form(lf);
  } catch (const ParseError& e) {
    throw scenario::nested_config_error(path, e.what());
  }
}

}  // namespace droidlet::agents
