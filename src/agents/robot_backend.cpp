// The "locobot" and "habitat" scenario backends: a robot world from the scenario, the robot
// agent in it, and the world's and memory's report.
#include "agents/assembly.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::agents {

using nlohmann::json;

namespace {
// What the two robot backends share: the agent's memory report and the logical-form checks; the
// body and the world (in this process or another) are each one's own.
class RobotBackendBase : public scenario::Backend {
 public:
  Agent& agent() override { return robot().agent(); }
  void step_world() override {}
  json memory_report() const override { return robot().memory_report(); }
  json report_logical_form(const json& lf, const Chat& chat) const override {
    return interpreter::text_leaves(lf, chat, false);
  }
  void validate_logical_form(const json& lf, const std::string& path) const override {
    check_scenario_logical_form(lf, path);
  }

 protected:
  static RobotAgentConfig config_for(const scenario::Scenario& s, bool habitat) {
    RobotAgentConfig c;
    c.name = habitat ? "habitat" : "locobot";
    c.seed = s.seed;
    c.dt = s.dt;
    c.perception_lockstep = true;  // reports must not depend on how fast the detector ran
    return c;
  }
  virtual RobotAgent& robot() const = 0;
};

class RobotBackend : public RobotBackendBase {
 public:
  RobotBackend(const scenario::Scenario& s, bool habitat) {
    world_ = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(s.world, "world", s.dir, habitat));
    agent_ = std::make_unique<RobotAgent>(world_, config_for(s, habitat));
  }
  std::vector<std::string> speakers() const override {
    std::vector<std::string> out;
    for (const auto& h : world_->humans()) out.push_back(h.name);
    return out;
  }
  void apply(const scenario::Event& e, const std::string& speaker) override {
    agent_->settle_perception();  // the event's step is answered from that step's own frame
    if (e.move_to) world_->move_human(speaker, *e.move_to);
    if (e.look_at) world_->set_human_look(speaker, *e.look_at);
  }
  json world_report() const override { return world_->report_json(); }

 private:
  RobotAgent& robot() const override { return *agent_; }
  std::shared_ptr<sim::RobotWorld> world_;
  std::unique_ptr<RobotAgent> agent_;
};

// The same run with the body and its world in another process (RemoteRobotLink): the agent's
// own parts are identical, so its report must be the in-process one.
class RemoteRobotBackend : public RobotBackendBase {
 public:
  RemoteRobotBackend(const scenario::Scenario& s, bool habitat, const RemoteRobotLinkFactory& make) : link_(make(s, habitat)) {
    agent_ = std::make_unique<RobotAgent>(link_->body(), config_for(s, habitat));
    Agent& a = agent_->agent();
    a.add_world_step("world", [link = link_.get(), &a] { link->step(a.now()); });
  }
  std::vector<std::string> speakers() const override { return link_->humans(); }
  void apply(const scenario::Event& e, const std::string& speaker) override {
    if (e.move_to || e.look_at) link_->event(speaker, e.move_to, e.look_at);
  }
  json world_report() const override { return link_->world_report(); }

 private:
  RobotAgent& robot() const override { return *agent_; }
  std::unique_ptr<RemoteRobotLink> link_;  // outlives the agent: declared first, destroyed last
  std::unique_ptr<RobotAgent> agent_;
};
}  // namespace

void register_remote_robot_backends(scenario::BackendRegistry& registry, RemoteRobotLinkFactory make) {
  if (!make) throw LogicError("register_remote_robot_backends: no link factory");
  registry.add("locobot", [make](const scenario::Scenario& s) { return std::make_unique<RemoteRobotBackend>(s, false, make); });
  registry.add("habitat", [make](const scenario::Scenario& s) { return std::make_unique<RemoteRobotBackend>(s, true, make); });
}

void register_robot_backends(scenario::BackendRegistry& registry) {
  registry.add("locobot", [](const scenario::Scenario& s) { return std::make_unique<RobotBackend>(s, false); });
  registry.add("habitat", [](const scenario::Scenario& s) { return std::make_unique<RobotBackend>(s, true); });
}

}  // namespace droidlet::agents
