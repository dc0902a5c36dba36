// check_mover_contract: what every body must do, through the LowLevelMover interface only.
#include "droidlet/testing/mover_contract.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "droidlet/core/error.hpp"

namespace droidlet::testing {

using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::MoveHandle;

namespace {

struct Checker {
  lowlevel::LowLevelMover& mover;
  runtime::Agent& agent;
  MoverContractOptions options;
  std::vector<std::string> failures;
  std::set<std::uint64_t> ids;

  void expect(bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  }

  // A command just issued: valid, new, pollable at once.
  bool issued(const std::string& what, MoveHandle h) {
    if (!h.valid()) {
      failures.push_back(what + ": returned an invalid handle (a supported command must return a valid one)");
      return false;
    }
    expect(ids.insert(h.id).second, fmt::format("{}: handle {} was already returned for another command", what, h.id));
    const CommandState s = mover.poll(h);
    expect(s.status != CommandStatus::kFailed || !s.message.empty(), what + ": failed at once without a message");
    return true;
  }

  // Steps the agent until `h` is done; returns its final state, or nullopt when it never ended.
  std::optional<CommandState> finish(const std::string& what, MoveHandle h) {
    for (int i = 0; i <= options.max_steps; ++i) {
      const CommandState s = mover.poll(h);
      if (s.done()) {
        expect(s.status != CommandStatus::kFailed || !s.message.empty(), what + ": failed without a message");
        // Terminal states stay put.
        agent.step();
        const CommandState again = mover.poll(h);
        expect(again.status == s.status && again.message == s.message,
               fmt::format("{}: state changed after it was done ({} -> {})", what, lowlevel::to_string(s.status),
                           lowlevel::to_string(again.status)));
        return s;
      }
      agent.step();
    }
    failures.push_back(fmt::format("{}: still running after {} agent steps", what, options.max_steps));
    return std::nullopt;
  }

  // stop(): nothing of `h` runs after one step, and the body stays still after that.
  template <class Pose>
  void stops(const std::string& what, MoveHandle h, const std::function<Pose()>& pose,
             const std::function<bool(const Pose&, const Pose&)>& same) {
    if (!issued(what, h)) return;
    mover.stop();
    agent.step();
    const CommandState s = mover.poll(h);
    expect(s.done(), what + ": still running one step after stop()");
    const Pose before = pose();
    for (int i = 0; i < 3; ++i) agent.step();
    expect(same(before, pose()), what + ": the body kept moving after stop()");
  }
};

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

}  // namespace

std::vector<std::string> check_mover_contract(lowlevel::LowLevelMover& mover, runtime::Agent& agent,
                                              const MoverContractOptions& options) {
  if (agent.mover() != &mover) throw LogicError("check_mover_contract: the mover must be the agent's body (set_mover)");
  Checker c{mover, agent, options, {}, {}};

  // Observation: works, stamped with the agent's time.
  agent.step();
  if (!agent.errors().empty()) c.failures.push_back("an agent step recorded a failure: " + agent.errors().back().message);
  {
    auto& now_ctx = agent.context();
    const Observation o = mover.observe(now_ctx);
    c.expect(near(o.time, now_ctx.now(), 1e-9),
             fmt::format("observe(): time is {} but the agent's time is {}", o.time, now_ctx.now()));
    const Observation o2 = mover.observe(agent.context());
    c.expect(o2.frame_id >= o.frame_id, "observe(): frame ids went backwards");
  }

  // Capabilities agree with the facets, both ways and through the const accessors.
  const lowlevel::MoverCapabilities caps = mover.capabilities();
  const auto& cm = static_cast<const lowlevel::LowLevelMover&>(mover);
  c.expect(caps.base == (mover.base() != nullptr) && caps.base == (cm.base() != nullptr), "capabilities().base disagrees with base()");
  c.expect(caps.camera == (mover.camera() != nullptr) && caps.camera == (cm.camera() != nullptr),
           "capabilities().camera disagrees with camera()");
  c.expect(caps.arm == (mover.arm() != nullptr) && caps.arm == (cm.arm() != nullptr), "capabilities().arm disagrees with arm()");
  c.expect(caps.voxel == (mover.voxel() != nullptr) && caps.voxel == (cm.voxel() != nullptr),
           "capabilities().voxel disagrees with voxel()");
  c.expect(mover.base() == mover.base() && mover.voxel() == mover.voxel(), "a facet pointer changed between calls");

  // Handles: invalid and unknown ones read failed, with a message.
  for (MoveHandle h : {MoveHandle{}, MoveHandle{std::numeric_limits<std::uint64_t>::max()}}) {
    const CommandState s = mover.poll(h);
    c.expect(s.status == CommandStatus::kFailed, fmt::format("poll() of a handle never given ({}) reads {}, not failed", h.id,
                                                             lowlevel::to_string(s.status)));
    c.expect(!s.message.empty(), fmt::format("poll() of a handle never given ({}) has no message", h.id));
  }
  // stop() with nothing running is harmless.
  mover.stop();
  agent.step();

  if (auto* base = mover.base()) {
    const Pose2 p = base->base_state();
    c.expect(std::isfinite(p.x) && std::isfinite(p.z) && std::isfinite(p.yaw), "base_state() is not finite");
    if (options.move) {
      const MoveHandle t = base->turn(0.2);
      if (c.issued("base turn(0.2)", t)) c.finish("base turn(0.2)", t);
      c.stops<Pose2>("base move_relative(5, 0, 0) then stop()", base->move_relative(5, 0, 0), [base] { return base->base_state(); },
                     [](const Pose2& a, const Pose2& b) { return near(a.x, b.x, 1e-9) && near(a.z, b.z, 1e-9) && near(a.yaw, b.yaw, 1e-9); });
    }
  }
  if (auto* cam = mover.camera()) {
    c.expect(std::isfinite(cam->pan()) && std::isfinite(cam->tilt()), "camera pan()/tilt() are not finite");
    if (options.move) {
      const MoveHandle h = cam->set_pan_tilt(0.1, -0.1);
      if (c.issued("camera set_pan_tilt(0.1, -0.1)", h)) {
        auto s = c.finish("camera set_pan_tilt(0.1, -0.1)", h);
        if (s && s->status == CommandStatus::kSucceeded)
          c.expect(near(cam->pan(), 0.1, 0.02) && near(cam->tilt(), -0.1, 0.02),
                   fmt::format("camera set_pan_tilt(0.1, -0.1) succeeded but pan/tilt read {}, {}", cam->pan(), cam->tilt()));
      }
    }
  }
  if (auto* arm = mover.arm()) {
    (void)arm->holding();  // answers without a command
  }
  if (auto* vox = mover.voxel()) {
    c.expect(std::isfinite(vox->yaw()) && std::isfinite(vox->pitch()), "voxel yaw()/pitch() are not finite");
    auto view = vox->voxel_view();
    if (view) {
      c.expect(view->in_bounds(vox->cell()), "the voxel body stands outside its own voxel_view()'s bounds");
      const Eigen::Vector3i at = vox->cell();
      auto box = vox->read_box(at - Eigen::Vector3i::Constant(2), at + Eigen::Vector3i::Constant(2));
      for (const auto& [cell, block] : box)
        if (block == "air" || block != view->block_at(cell)) {
          c.failures.push_back("read_box() disagrees with voxel_view() at a cell");
          break;
        }
    }
    if (options.move) {
      const double yaw = wrap_angle(vox->yaw() + 0.5);
      const MoveHandle look = vox->set_look(yaw, 0.0);
      if (c.issued("voxel set_look", look)) {
        auto s = c.finish("voxel set_look", look);
        if (s && s->status == CommandStatus::kSucceeded)
          c.expect(std::abs(wrap_angle(vox->yaw() - yaw)) < 1e-6, "voxel set_look succeeded but yaw() did not change to it");
      }
      // One free neighbouring cell, as the body's view shows it (any cell without a view).
      Eigen::Vector3i to = vox->cell() + Eigen::Vector3i(1, 0, 0);
      if (view)
        for (const Eigen::Vector3i& d : {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(0, 0, 1),
                                         Eigen::Vector3i(0, 0, -1), Eigen::Vector3i(0, 1, 0)})
          if (view->in_bounds(vox->cell() + d) && !view->solid(vox->cell() + d)) {
            to = vox->cell() + d;
            break;
          }
      const Eigen::Vector3i start = vox->cell();
      const MoveHandle step = vox->step_to(to);
      if (c.issued("voxel step_to a free neighbour", step)) {
        auto s = c.finish("voxel step_to a free neighbour", step);
        if (s && s->status == CommandStatus::kSucceeded)
          c.expect(vox->cell() == to, "voxel step_to succeeded but cell() is not the target");
      }
      // Back where it came from (or there again, if that step failed), stopped at once.
      c.stops<Eigen::Vector3i>("voxel step_to then stop()", vox->step_to(vox->cell() == start ? to : start),
                               [vox] { return vox->cell(); },
                               [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return a == b; });
    }
    // Optional abilities: an unsupported one says so with an invalid handle; a supported one
    // gives a handle that ends.
    if (!vox->mob_types().empty() && options.move) {
      const MoveHandle h = vox->spawn_mob(vox->mob_types().front(), vox->cell() + Eigen::Vector3i(2, 0, 0));
      if (c.issued("voxel spawn_mob", h)) c.finish("voxel spawn_mob", h);
    }
    for (const auto& [item, count] : vox->inventory())
      c.expect(count > 0, "inventory() lists '" + item + "' with a count that is not positive");
  }
  if (!agent.errors().empty()) c.failures.push_back("the agent recorded a failure: " + agent.errors().back().message);
  return c.failures;
}

}  // namespace droidlet::testing
