// The robot example agents (locobot, habitat-like): perception into memory, handlers, tasks,
// assembly, and the scenario backends.
#include "droidlet/agents/robot_agent.hpp"

#include "agents/assembly.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/perception/dedup.hpp"
#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/core/component.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::agents {

using interpreter::HandlerResult;
using interpreter::InterpretContext;
using memory::NodeId;
using nlohmann::json;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Marks the percept of the object in the gripper (camera mode): it updates, never creates.
constexpr const char* kHeldTag = "_held";

// Ground-truth perception: every object and human as if perceived (scenario "ground_truth").
class GroundTruthPerception : public perception::PerceptionModule {
 public:
  explicit GroundTruthPerception(std::shared_ptr<const sim::RobotWorld> world)
      : PerceptionModule("ground_truth_perception"), world_(std::move(world)) {}

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override {
    perception::PerceptionOutput out;
    out.self = ctx.observation.self;  // proprioception: without it "forward" starts from the origin
    for (const auto& o : world_->objects()) {
      perception::ObjectPercept p;
      p.label = o.name;
      p.position = o.at;
      p.bounds = Eigen::AlignedBox3d(o.at - Eigen::Vector3d(o.size.x() / 2, 0, o.size.z() / 2),
                                     o.at + Eigen::Vector3d(o.size.x() / 2, o.size.y(), o.size.z() / 2));
      p.colour = o.colour;
      p.tags = o.tags;
      if (o.graspable) p.tags.push_back("_graspable");
      p.source_id = o.id;
      out.objects.push_back(std::move(p));
    }
    for (const auto& h : world_->humans()) {
      EntityState e;
      e.kind = "human";
      e.name = h.name;
      e.eid = h.id;
      e.position = h.at;
      e.yaw = h.yaw;
      e.look_target = h.look_at ? *h.look_at : h.at + Eigen::Vector3d(0, 1.5, 0) + 3.0 * forward_of(h.yaw);
      out.entities.push_back(std::move(e));
    }
    return out;
  }

 private:
  std::shared_ptr<const sim::RobotWorld> world_;
};

// Camera perception (scenario "camera"): only what the segmentation-channel detector finds in
// the rendered frame. The world supplies what Habitat's semantic annotations would (instance id
// -> name and tags, a person's gaze); positions come from depth and colours from the RGB.
class CameraPerception : public perception::PerceptionModule {
 public:
  explicit CameraPerception(std::shared_ptr<const sim::RobotWorld> world)
      : PerceptionModule("camera_perception"), world_(std::move(world)), detector_(detector_args(), {}) {}

 protected:
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override {
    perception::PerceptionOutput out;
    out.self = ctx.observation.self;
    if (!ctx.observation.rgbd) return out;
    json labels = json::object();
    std::unordered_map<std::int64_t, const sim::RobotObject*> objects;
    std::unordered_map<std::int64_t, const sim::RobotHuman*> humans;
    for (const auto& o : world_->objects()) {
      labels[std::to_string(o.id)] = o.name;
      objects[o.id] = &o;
    }
    for (const auto& h : world_->humans()) {
      labels[std::to_string(h.id)] = h.name;
      humans[h.id] = &h;
    }
    for (auto& d : detector_.detect(*ctx.observation.rgbd, labels)) {
      if (auto h = humans.find(d.source_id); h != humans.end()) {
        EntityState e;
        e.kind = "human";
        e.name = h->second->name;
        e.eid = h->second->id;
        e.position = Eigen::Vector3d(d.position.x(), 0, d.position.z());
        e.yaw = h->second->yaw;
        e.look_target = h->second->look_at ? *h->second->look_at
                                            : e.position + Eigen::Vector3d(0, 1.5, 0) + 3.0 * forward_of(h->second->yaw);
        out.entities.push_back(std::move(e));
      } else if (auto o = objects.find(d.source_id); o != objects.end()) {
        if (world_->agent().holding && *world_->agent().holding == o->second->id) continue;  // reported below
        d.tags = o->second->tags;
        if (o->second->graspable) d.tags.push_back("_graspable");
        d.source_id = -1;  // identity is the writer's de-duplication, not the simulator's id
        out.objects.push_back(std::move(d));
      }  // walls, obstacles and scene parts are not objects
    }
    // What the gripper holds is known by proprioception, not sight: it moves with the robot.
    if (const auto held = world_->agent().holding) {
      for (const auto& o : world_->objects()) {
        if (o.id != *held) continue;
        perception::ObjectPercept p;
        p.label = o.name;
        p.position = o.at;
        p.tags = {kHeldTag};
        out.objects.push_back(std::move(p));
      }
    }
    return out;
  }

 private:
  static ComponentArgs detector_args() {
    ComponentArgs a;
    a.type = "perception/segmentation";
    a.name = "segmentation";
    a.logger = Logger("perception.segmentation");
    return a;
  }

  std::shared_ptr<const sim::RobotWorld> world_;
  perception::SegmentationDetector detector_;
};

// Commits robot perception: detected objects keyed by source id, humans with attention, self.
class RobotMemoryWriter : public perception::OutputWriter {
 public:
  /// `dedup`: detections carry no identity (camera mode); the matcher decides new or known.
  explicit RobotMemoryWriter(bool dedup = false) : dedup_(dedup), matcher_(match_config()) {}

 protected:
  static perception::MatchConfig match_config() {
    perception::MatchConfig c;
    c.max_distance = 0.6;  // partial views shift an object's centroid by up to half its size
    c.max_height_difference = 0.5;
    return c;
  }

  void commit_deduplicated(memory::Memory& m, const perception::PerceptionOutput& out) {
    std::vector<perception::ObjectPercept> seen;
    for (const auto& o : out.objects) {
      bool held = std::find(o.tags.begin(), o.tags.end(), kHeldTag) != o.tags.end();
      if (!held) {
        seen.push_back(o);
        continue;
      }
      // The held object is the known one of that label nearest to the gripper; it jumps there.
      perception::KnownObject* best = nullptr;
      for (auto& k : known_)
        if (k.percept.label == o.label &&
            (!best || perception::horizontal_distance(k.percept.position, o.position) <
                          perception::horizontal_distance(best->percept.position, o.position)))
          best = &k;
      if (!best || (best->percept.position - o.position).squaredNorm() < 1e-10) continue;
      best->percept.position = o.position;
      if (auto n = m.get_node(static_cast<NodeId>(best->id))) {
        n->position = o.position;
        m.update_node(*n);
      }
    }
    auto decisions = matcher_.match_frame(seen, known_);
    for (std::size_t i = 0; i < seen.size(); ++i) {
      const auto& o = seen[i];
      const auto& dec = decisions[i];
      if (dec.is_new) {
        memory::DetectedObjectNode d;
        d.label = o.label;
        d.colour = o.colour;
        d.properties = o.properties;
        d.position = o.position;
        d.bounds = o.bounds;
        NodeId id = m.add(d);
        m.tag(id, "_physical_object");
        for (const auto& t : o.tags) m.tag(id, t);
        perception::KnownObject k;
        k.id = static_cast<std::int64_t>(id);
        k.percept = o;
        known_.push_back(std::move(k));
        continue;
      }
      auto k = std::find_if(known_.begin(), known_.end(), [&](const perception::KnownObject& x) { return x.id == dec.id; });
      if (k == known_.end()) continue;
      // Later views win over a running average: the closest, fullest view is usually the newest.
      double w = 1.0 / std::min(k->views + 1, 3);
      Eigen::Vector3d merged = (1 - w) * k->percept.position + w * o.position;
      ++k->views;
      if ((merged - k->percept.position).squaredNorm() > 1e-10) {
        k->percept.position = merged;
        if (auto n = m.get_node(static_cast<NodeId>(k->id))) {
          n->position = merged;
          if (o.bounds) n->bounds = o.bounds;
          m.update_node(*n);
        }
      } else {
        m.attend(static_cast<NodeId>(k->id));
      }
    }
  }

  void on_commit(AgentContext& ctx, const perception::PerceptionOutput& out) override {
    memory::Memory& m = ctx.memory();
    m.set_time(ctx.now());
    m.transaction([&] {
      if (dedup_) commit_deduplicated(m, out);
      for (const auto& o : out.objects) {
        if (dedup_) break;
        auto key = o.source_id >= 0 ? o.source_id : static_cast<std::int64_t>(std::hash<std::string>{}(o.label));
        auto it = objects_.find(key);
        if (it == objects_.end()) {
          memory::DetectedObjectNode d;
          d.label = o.label;
          d.colour = o.colour;
          d.properties = o.properties;
          d.position = o.position;
          d.bounds = o.bounds;
          d.track_id = key;
          if (!o.feature.empty()) d.feature = Eigen::Map<const Eigen::VectorXf>(o.feature.data(), static_cast<Eigen::Index>(o.feature.size()));
          NodeId id = m.add(d);
          m.tag(id, "_physical_object");
          for (const auto& t : o.tags) m.tag(id, t);
          objects_[key] = {id, o.position};
        } else if ((it->second.second - o.position).squaredNorm() > 1e-10) {
          auto n = m.get_node(it->second.first);
          if (n) {
            n->position = o.position;
            if (o.bounds) n->bounds = o.bounds;
            m.update_node(*n);
          }
          it->second.second = o.position;
        } else {
          m.attend(it->second.first);
        }
      }
      for (const auto& e : out.entities) {
        auto& [id, pos] = humans_[e.name];
        if (!id) id = m.player_by_name(e.name);
        if (!id) {
          memory::PlayerNode p;
          p.name = e.name;
          p.eid = e.eid;
          p.position = e.position;
          p.yaw = e.yaw;
          p.ref_type = e.kind;
          id = m.add(p);
        } else if ((pos - e.position).squaredNorm() > 1e-12) {
          auto n = m.get_node(id);
          if (n) {
            n->position = e.position;
            n->yaw = e.yaw;
            m.update_node(*n);
          }
        }
        pos = e.position;
        if (e.look_target) {
          auto& last = looks_[e.name];
          if ((last - *e.look_target).squaredNorm() > 1e-12) {
            m.set_attention(id, *e.look_target);
            last = *e.look_target;
          }
        }
      }
      if (out.self) {
        if ((self_ - out.self->position).squaredNorm() > 1e-12 || std::abs(self_yaw_ - out.self->yaw) > 1e-9) {
          auto n = m.get_node(m.self_id());
          if (n) {
            n->position = out.self->position;
            n->yaw = out.self->yaw;
            n->pitch = out.self->tilt;
            m.update_node(*n);
          }
          self_ = out.self->position;
          self_yaw_ = out.self->yaw;
        }
      }
    });
  }

 private:
  bool dedup_ = false;
  perception::ObjectMatcher matcher_;
  std::vector<perception::KnownObject> known_;
  std::unordered_map<std::int64_t, std::pair<NodeId, Eigen::Vector3d>> objects_;
  std::unordered_map<std::string, std::pair<NodeId, Eigen::Vector3d>> humans_;
  std::unordered_map<std::string, Eigen::Vector3d> looks_;
  Eigen::Vector3d self_ = Eigen::Vector3d::Constant(1e300);
  double self_yaw_ = 1e300;
};

std::shared_ptr<task::Task> body_task(std::string name, std::function<lowlevel::MoveHandle(lowlevel::LowLevelMover&)> fn) {
  return std::make_shared<BodyCommandTask>(std::move(name), std::move(fn));
}

// A point `gap` metres short of `target` on the way from `from` (where to stand to reach it).
Eigen::Vector3d approach(const Eigen::Vector3d& from, const Eigen::Vector3d& target, double gap) {
  Eigen::Vector3d d = target - from;
  d.y() = 0;
  double n = d.norm();
  if (n <= gap) return Eigen::Vector3d(from.x(), 0, from.z());
  Eigen::Vector3d p = target - d / n * gap;
  p.y() = 0;
  return p;
}

// A move to a point. `near`: the point is where to stand next to something (an object, a
// person), so a free spot close to it will do; otherwise a point the robot cannot stand on is a
// failure the robot reports (after getting as close as the map allows).
std::shared_ptr<task::Task> move_task(const Eigen::Vector3d& p, bool near = false) {
  Pose2 goal{p.x(), p.z(), kNaN};
  return body_task("move", [goal, near](lowlevel::LowLevelMover& m) {
    if (!m.base()) return lowlevel::MoveHandle{};
    return near ? m.base()->move_near(goal) : m.base()->move_absolute(goal);
  });
}
}  // namespace

// ---------------------------------------------------------------------------------------------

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

void add_robot_handlers(interpreter::ActionRegistry& reg) {
  interpreter::add_common_handlers(reg);
  auto& h = reg.hooks;
  h.default_steps = 1.0;
  h.metres_per_unit = 1.0;
  h.move_to = [](InterpretContext& ic, const Eigen::Vector3d& target, bool near) {
    Eigen::Vector3d p = near ? approach(ic.agent_position(), target, 0.8) : Eigen::Vector3d(target.x(), 0, target.z());
    return move_task(p, near);
  };
  h.turn = [](InterpretContext&, double dyaw) {
    return body_task("turn", [dyaw](lowlevel::LowLevelMover& m) { return m.base() ? m.base()->turn(dyaw) : lowlevel::MoveHandle{}; });
  };
  h.look_turn = [](InterpretContext&, double dyaw, double dpitch) {
    return body_task("look", [dyaw, dpitch](lowlevel::LowLevelMover& m) {
      auto* c = m.camera();
      return c ? c->set_pan_tilt(c->pan() + dyaw, c->tilt() + dpitch) : lowlevel::MoveHandle{};
    });
  };
  h.look_at = [](InterpretContext&, const Eigen::Vector3d& p) {
    return body_task("look", [p](lowlevel::LowLevelMover& m) { return m.camera() ? m.camera()->look_at(p) : lowlevel::MoveHandle{}; });
  };
  h.point_at = [](InterpretContext&, const Eigen::Vector3d& p) {
    return body_task("point", [p](lowlevel::LowLevelMover& m) { return m.arm() ? m.arm()->point_at(p) : lowlevel::MoveHandle{}; });
  };
  h.dance = [](InterpretContext& ic, const std::string& name) -> std::shared_ptr<task::Task> {
    std::vector<std::shared_ptr<task::Task>> parts;
    Eigen::Vector3d at = ic.agent_position();
    double yaw = ic.agent_yaw();
    if (name == "wave") {
      // The arm sweeps left and right in front of the robot.
      for (int i = 0; i < 4; ++i) {
        Eigen::Vector3d p = at + Eigen::Vector3d(0, 1.0, 0) + forward_of(yaw) * 0.5 + left_of(yaw) * (i % 2 ? -0.3 : 0.3);
        parts.push_back(body_task("wave", [p](lowlevel::LowLevelMover& m) { return m.arm() ? m.arm()->point_at(p) : lowlevel::MoveHandle{}; }));
      }
    } else if (name == "dance" || name == "spin" || name == "twirl") {
      for (int i = 0; i < 4; ++i)
        parts.push_back(body_task("dance", [](lowlevel::LowLevelMover& m) { return m.base() ? m.base()->turn(kPi / 2) : lowlevel::MoveHandle{}; }));
    } else if (name == "nod") {
      for (double t : {0.4, -0.4, 0.4, 0.0})
        parts.push_back(body_task("nod", [t](lowlevel::LowLevelMover& m) {
          auto* c = m.camera();
          return c ? c->set_pan_tilt(c->pan(), t) : lowlevel::MoveHandle{};
        }));
    } else {
      return nullptr;
    }
    return std::make_shared<task::Sequence>(parts, "dance");
  };

  reg.add("GET", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    auto objs = ic.resolve_reference_objects(a.value("reference_object", json::object()));
    if (!objs) return objs.error();
    NodeId target = objs->front();
    if (ic.memory().kind_of(target) == memory::NodeKind::kPlayer) return fail(ErrorCode::kUnsupported, "I can't get a person, sorry!");
    auto p = ic.position_of(target);
    if (!p) return p.error();
    Eigen::Vector3d where = *p;
    HandlerResult r;
    r.tasks.push_back(move_task(approach(ic.agent_position(), where, 0.4), true));
    r.tasks.push_back(body_task("get", [where](lowlevel::LowLevelMover& m) { return m.arm() ? m.arm()->grasp(where) : lowlevel::MoveHandle{}; }));
    if (a.contains("receiver")) {
      const json& rc = a["receiver"];
      Result<Eigen::Vector3d> to = rc.contains("location") ? ic.resolve_location(rc["location"], "SPEAKER")
                                                            : Result<Eigen::Vector3d>(fail(ErrorCode::kNotFound, ""));
      if (rc.contains("reference_object")) {
        auto who = ic.resolve_reference_objects(rc["reference_object"]);
        if (!who) return who.error();
        to = ic.position_of(who->front());
      }
      if (!to) return to.error();
      r.tasks.push_back(move_task(approach(where, *to, 0.8), true));
      r.tasks.push_back(body_task("drop", [](lowlevel::LowLevelMover& m) { return m.arm() ? m.arm()->drop() : lowlevel::MoveHandle{}; }));
    }
    r.tasks = {std::make_shared<task::Sequence>(r.tasks, "get")};
    return r;
  });
  reg.add("DROP", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    HandlerResult r;
    if (a.contains("location")) {
      auto p = ic.resolve_location(a["location"], "SPEAKER");
      if (!p) return p.error();
      r.tasks.push_back(move_task(*p));
    }
    r.tasks.push_back(body_task("drop", [](lowlevel::LowLevelMover& m) { return m.arm() ? m.arm()->drop() : lowlevel::MoveHandle{}; }));
    if (r.tasks.size() > 1) r.tasks = {std::make_shared<task::Sequence>(r.tasks, "drop")};
    return r;
  });
  reg.add("SCOUT", [](InterpretContext& ic, const json& a) -> Result<HandlerResult> {
    HandlerResult r;
    auto explore = body_task("scout", [](lowlevel::LowLevelMover& m) {
      auto* sim = dynamic_cast<sim::RobotSimMover*>(&m);
      return sim ? sim->explore() : lowlevel::MoveHandle{};
    });
    // "find the cup": explore until it is known, then say where it is
    auto t = interpreter::scout_for(ic, a.value("reference_object", json()), explore);
    if (!t) return t.error();
    r.tasks.push_back(*t);
    return r;
  });
}

// ---------------------------------------------------------------------------------------------

struct RobotAgent::Impl {
  std::shared_ptr<sim::RobotWorld> world;
  std::unique_ptr<Agent> agent;
  std::shared_ptr<memory::SqliteMemory> memory;
  std::shared_ptr<dialogue::DialogueManager> dialogue;
  std::shared_ptr<interpreter::ActionRegistry> actions;
};

RobotAgent::RobotAgent(std::shared_ptr<sim::RobotWorld> world, RobotAgentConfig config) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.world = std::move(world);
  std::tie(I.agent, I.memory) = make_agent_core(config);
  sim::RobotSimMover::Config bc;
  bc.step_world = true;
  I.agent->set_mover(std::make_shared<sim::RobotSimMover>(I.world, bc));
  const bool camera = I.world->perception() == sim::PerceptionMode::kCamera;
  if (camera)
    I.agent->add_perception(std::make_shared<CameraPerception>(I.world));
  else
    I.agent->add_perception(std::make_shared<GroundTruthPerception>(I.world));
  I.agent->set_perception_writer(std::make_shared<RobotMemoryWriter>(camera));
  I.actions = std::make_shared<interpreter::ActionRegistry>();
  add_robot_handlers(*I.actions);
  I.dialogue = std::make_shared<dialogue::DialogueManager>(config.dialogue);
  wire_controller(*I.agent, I.dialogue, I.actions, I.memory);
}

RobotAgent::~RobotAgent() = default;
Agent& RobotAgent::agent() { return *impl_->agent; }
sim::RobotWorld& RobotAgent::world() { return *impl_->world; }
memory::Memory& RobotAgent::memory() { return *impl_->memory; }
dialogue::DialogueManager& RobotAgent::dialogue() { return *impl_->dialogue; }
interpreter::ActionRegistry& RobotAgent::actions() { return *impl_->actions; }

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

// ---------------------------------------------------------------------------------------------

namespace {
class RobotBackend : public scenario::Backend {
 public:
  RobotBackend(const scenario::Scenario& s, bool habitat) {
    world_ = std::make_shared<sim::RobotWorld>(sim::RobotWorld::from_json(s.world, "world", s.dir, habitat));
    RobotAgentConfig c;
    c.name = habitat ? "habitat" : "locobot";
    c.seed = s.seed;
    c.dt = s.dt;
    agent_ = std::make_unique<RobotAgent>(world_, c);
  }
  Agent& agent() override { return agent_->agent(); }
  std::vector<std::string> speakers() const override {
    std::vector<std::string> out;
    for (const auto& h : world_->humans()) out.push_back(h.name);
    return out;
  }
  void apply(const scenario::Event& e, const std::string& speaker) override {
    if (e.move_to) world_->move_human(speaker, *e.move_to);
    if (e.look_at) world_->set_human_look(speaker, *e.look_at);
  }
  void step_world() override {}
  json world_report() const override { return world_->report_json(); }
  json memory_report() const override { return agent_->memory_report(); }
  json report_logical_form(const json& lf, const Chat& chat) const override {
    return interpreter::text_leaves(lf, chat, false);
  }
  void validate_logical_form(const json& lf, const std::string& path) const override {
    check_scenario_logical_form(lf, path);
  }

 private:
  std::shared_ptr<sim::RobotWorld> world_;
  std::unique_ptr<RobotAgent> agent_;
};
}  // namespace

void register_robot_backends(scenario::BackendRegistry& registry) {
  registry.add("locobot", [](const scenario::Scenario& s) { return std::make_unique<RobotBackend>(s, false); });
  registry.add("habitat", [](const scenario::Scenario& s) { return std::make_unique<RobotBackend>(s, true); });
}

}  // namespace droidlet::agents
