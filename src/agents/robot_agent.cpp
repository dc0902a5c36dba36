// The robot example agents (locobot, habitat-like) assembled: the simulated body and its world
// step, perception, the memory writer, the dialogue manager and the robot handlers. The parts
// live beside this file by role: robot_perception, robot_tasks, robot_handlers, robot_backend;
// memory is written by the generic perception::MemoryWriter, as a user's modules would.
#include "droidlet/agents/robot_agent.hpp"

#include <tuple>

#include "agents/assembly.hpp"
#include "agents/robot_perception.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/lowlevel/body_link.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/perception/async_module.hpp"
#include "droidlet/perception/memory_writer.hpp"
#include "droidlet/perception/model_pipeline.hpp"
#include "droidlet/perception/self_perception.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::agents {

using memory::NodeId;
using nlohmann::json;

struct RobotAgent::Impl {
  std::shared_ptr<sim::RobotWorld> world;
  std::unique_ptr<Agent> agent;
  std::shared_ptr<memory::SqliteMemory> memory;
  std::shared_ptr<dialogue::DialogueManager> dialogue;
  std::shared_ptr<interpreter::ActionRegistry> actions;
  std::shared_ptr<perception::AsyncModule> models;  // "models" mode's worker, else null
};

namespace {
// The generic perception writer as the robot agents use it: `dedup` when percepts carry no
// identity of their own (camera, models), and what the body carries tagged as held.
std::shared_ptr<perception::MemoryWriter> make_writer(bool dedup) {
  perception::MemoryWriter::Config writer;
  writer.dedup = dedup;
  writer.carried_tag = kHeldTag;
  return std::make_shared<perception::MemoryWriter>(writer);
}
// A body behind a link (lowlevel::BodyLink): when the link drops the agent stops the base,
// pauses every task and says so, once; when it comes back it says so and waits for "resume",
// because the world may have changed while nobody was watching.
void watch_body_link(Agent& agent, std::shared_ptr<const lowlevel::BodyLink> link) {
  agent.add_world_step("body_link", [&agent, link = std::move(link), up = true, paused = std::size_t{0}]() mutable {
    const bool now_up = link->link_up();
    if (now_up == up) return;
    up = now_up;
    if (!now_up) {
      paused = agent.tasks().pause_all(agent.context());
      if (agent.mover()) agent.mover()->stop();
      agent.say("I lost contact with my body (" + link->link_down_reason() + "). I stopped" +
                (paused > 0 ? " and paused what I was doing" : "") + "; say \"resume\" when it is back.");
    } else {
      agent.say(paused > 0 ? "My body is back. Say \"resume\" to go on." : "My body is back.");
    }
  });
}


// "models" mode: the pose comes from proprioception on the agent thread, every step; the networks
// run on a worker (perception/async), their percepts reaching memory at the step that collects
// them, positions lifted with the camera pose of the frame they were computed from.
std::shared_ptr<perception::AsyncModule> add_model_perception(Agent& agent, bool lockstep) {
  ComponentArgs self;
  self.type = "perception/self";
  self.name = "self";
  agent.add_perception(std::make_shared<perception::SelfPerception>(self, perception::SelfPerception::Config{}));
  ComponentArgs a;
  a.type = "perception/models";
  a.name = "models";
  a.logger = Logger("perception.models");
  auto models = std::make_unique<perception::ModelPipeline>(a, perception::ModelPipeline::Config{});  // NotFoundError names `zoo fetch`
  auto async = std::make_shared<perception::AsyncModule>("model_perception", std::move(models), 1, 5);
  async->set_lockstep(lockstep);
  agent.add_perception(async);
  return async;
}
}  // namespace

RobotAgent::RobotAgent(std::shared_ptr<sim::RobotWorld> world, RobotAgentConfig config) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.world = std::move(world);
  std::tie(I.agent, I.memory) = make_agent_core(config);
  // The simulated world steps itself at the start of every agent step; the body only commands.
  auto simulation = std::make_shared<sim::RobotSimulation>(I.world);
  I.agent->set_mover(std::make_shared<sim::RobotSimMover>(simulation, sim::RobotSimMover::Config{}));
  I.agent->add_world_step("world", [simulation] { simulation->step(); });
  const auto mode = I.world->perception();
  if (mode == sim::PerceptionMode::kCamera)
    I.agent->add_perception(std::make_shared<CameraPerception>(I.world));
  else if (mode == sim::PerceptionMode::kModels)
    I.models = add_model_perception(*I.agent, config.perception_lockstep);
  else
    I.agent->add_perception(std::make_shared<GroundTruthPerception>());
  // Ground truth keys objects by their instance id; camera and model percepts carry no identity,
  // so the writer matches them against what memory holds.
  I.agent->set_perception_writer(make_writer(mode != sim::PerceptionMode::kGroundTruth));
  I.actions = std::make_shared<interpreter::ActionRegistry>();
  add_robot_handlers(*I.actions);
  I.dialogue = std::make_shared<dialogue::DialogueManager>(config.dialogue);
  wire_controller(*I.agent, I.dialogue, I.actions, I.memory);
}

// The same parts as above except the body and its world step, which the body's owner supplies;
// the camera detector needs a world's instance labels, so only ground truth is offered here.
RobotAgent::RobotAgent(std::shared_ptr<lowlevel::LowLevelMover> body, RobotAgentConfig config) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  if (!body) throw LogicError("RobotAgent: no body");
  std::tie(I.agent, I.memory) = make_agent_core(config);
  if (const auto* link = dynamic_cast<const lowlevel::BodyLink*>(body.get()))
    watch_body_link(*I.agent, std::shared_ptr<const lowlevel::BodyLink>(body, link));
  I.agent->set_mover(std::move(body));
  I.agent->add_perception(std::make_shared<GroundTruthPerception>());
  I.agent->set_perception_writer(make_writer(false));
  I.actions = std::make_shared<interpreter::ActionRegistry>();
  add_robot_handlers(*I.actions);
  I.dialogue = std::make_shared<dialogue::DialogueManager>(config.dialogue);
  wire_controller(*I.agent, I.dialogue, I.actions, I.memory);
}

RobotAgent::~RobotAgent() = default;
Agent& RobotAgent::agent() { return *impl_->agent; }
sim::RobotWorld& RobotAgent::world() {
  if (!impl_->world) throw LogicError("RobotAgent::world: this agent's body is remote; its world is in the body's process");
  return *impl_->world;
}
memory::Memory& RobotAgent::memory() { return *impl_->memory; }
dialogue::DialogueManager& RobotAgent::dialogue() { return *impl_->dialogue; }
interpreter::ActionRegistry& RobotAgent::actions() { return *impl_->actions; }

void RobotAgent::settle_perception() {
  if (impl_->models) impl_->models->settle_next();
}

json RobotAgent::memory_report() const {
  json ros = json::array();
  auto& m = *impl_->memory;
  for (NodeId id : m.nodes_of_kind(memory::NodeKind::kDetectedObject)) {
    auto n = m.get_node(id);
    if (!n) continue;
    auto d = memory::DetectedObjectNode::from_node(*n);
    json tags = json::array();
    for (const auto& t : m.tags_of(id))
      if (!t.empty() && t[0] != '_') tags.push_back(t);
    ros.push_back({{"memid", std::to_string(id)}, {"node_type", "DetectedObject"},
                   {"at", {d.position.x(), d.position.y(), d.position.z()}}, {"name", d.label}, {"tags", tags}});
  }
  return {{"reference_objects", ros}};
}

}  // namespace droidlet::agents
