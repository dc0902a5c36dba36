// The robot agents' action handlers: MOVE, GET (and bring), DROP, SCOUT, and the robot hooks.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "agents/assembly.hpp"
#include "agents/robot_tasks.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_sim_mover.hpp"
#include "droidlet/task/control.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::agents {

using interpreter::HandlerResult;
using interpreter::InterpretContext;
using memory::NodeId;
using nlohmann::json;
using robot::approach;
using robot::body_task;
using robot::kNaN;
using robot::kPi;
using robot::move_task;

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
      // Any body that explores on its own: the simulated one here or behind a robot-server.
      auto* explorer = dynamic_cast<lowlevel::Explorer*>(&m);
      return explorer ? explorer->explore() : lowlevel::MoveHandle{};
    });
    // "find the cup": explore until it is known, then say where it is
    auto t = interpreter::scout_for(ic, a.value("reference_object", json()), explore);
    if (!t) return t.error();
    r.tasks.push_back(*t);
    return r;
  });
}

}  // namespace droidlet::agents
