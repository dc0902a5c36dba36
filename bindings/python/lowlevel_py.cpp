// LowLevelMover subclassable from Python: on_observe(ctx) -> Observation, on_say, on_stop, on_poll.
#include "common.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet::python {

namespace {

using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::LowLevelMover;
using lowlevel::MoveHandle;

/// Forwards the hooks to Python; a body without facets (observe and say only).
class PyLowLevelMover : public LowLevelMover {
 public:
  CommandState on_poll(MoveHandle handle) const override {
    return call_hook<LowLevelMover>(
        this, "on_poll",
        [](const py::object& r, bool found) {
          CommandState s;
          if (!found) {
            s.status = CommandStatus::kFailed;
            s.message = "this body runs no commands";
          } else if (!r.is_none()) {
            s.status = r.cast<CommandStatus>();
          }
          return s;
        },
        handle.id);
  }
  void on_stop() override { call_hook<LowLevelMover>(this, "on_stop", ignore_result); }
  Observation on_observe(AgentContext& ctx) override {
    return call_hook<LowLevelMover>(
        this, "on_observe",
        [&ctx](const py::object& r, bool found) {
          Observation o;
          if (found && !r.is_none()) {
            if (!py::isinstance<Observation>(r))
              throw Error("mover: on_observe must return a droidlet.Observation or None");
            o = r.cast<Observation>();
          }
          o.time = ctx.now();
          o.frame_id = ctx.step();
          return o;
        },
        std::ref(ctx));
  }
  void on_say(const std::string& text) override { call_hook<LowLevelMover>(this, "on_say", ignore_result, text); }
};

}  // namespace

void init_lowlevel(py::module_& m) {
  py::enum_<CommandStatus>(m, "CommandStatus", "State of a body command")
      .value("RUNNING", CommandStatus::kRunning)
      .value("SUCCEEDED", CommandStatus::kSucceeded)
      .value("FAILED", CommandStatus::kFailed)
      .value("CANCELLED", CommandStatus::kCancelled);

  py::class_<LowLevelMover, PyLowLevelMover, std::shared_ptr<LowLevelMover>>(
      m, "LowLevelMover", "The body; subclass it and define on_observe(ctx) and on_say(text)")
      .def(py::init<>())
      .def("say", &LowLevelMover::say, py::arg("text"))
      .def("stop", &LowLevelMover::stop);
}

}  // namespace droidlet::python
