// Task, subclassable from Python: override on_start / on_step / on_pause / on_resume / on_cancel.
#include "common.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::python {

namespace {

using task::StepStatus;
using task::Task;

/// Forwards the hooks to Python overrides.
class PyTask : public Task {
 public:
  using Task::Task;

  void on_start(AgentContext& ctx) override { hook("on_start", ctx); }
  StepStatus on_step(AgentContext& ctx) override {
    return call_hook<Task>(
        this, "on_step",
        [this](const py::object& r, bool found) {
          if (!found) throw LogicError("task '" + name() + "': the Python class does not define on_step");
          if (r.is_none()) return StepStatus::kRunning;
          if (py::isinstance<py::bool_>(r)) return r.cast<bool>() ? StepStatus::kFinished : StepStatus::kRunning;
          if (!py::isinstance<StepStatus>(r))
            throw Error("task '" + name() + "': on_step must return a droidlet.StepStatus, a bool or None, got " +
                        std::string(py::str(py::type::of(r).attr("__name__"))));
          return r.cast<StepStatus>();
        },
        ctx);
  }
  void on_pause(AgentContext& ctx) override { hook("on_pause", ctx); }
  void on_resume(AgentContext& ctx) override { hook("on_resume", ctx); }
  void on_cancel(AgentContext& ctx) override { hook("on_cancel", ctx); }

 private:
  void hook(const char* name, AgentContext& ctx) { call_hook<Task>(this, name, ignore_result, ctx); }
};

/// Exposes the protected helpers to the bindings.
class TaskPublicist : public Task {
 public:
  using Task::count_run;
  using Task::fail;
};

}  // namespace

void init_task(py::module_& m) {
  py::enum_<StepStatus>(m, "StepStatus", "What one on_step() call says about the task")
      .value("RUNNING", StepStatus::kRunning)
      .value("FINISHED", StepStatus::kFinished)
      .value("FAILED", StepStatus::kFailed);

  py::class_<Task, PyTask, std::shared_ptr<Task>>(m, "Task",
                                                   "A unit of agent work; subclass it and define on_step(ctx)")
      .def(py::init<std::string>(), py::arg("name"))
      .def_property_readonly("name", &Task::name)
      .def_property_readonly("id", &Task::id)
      .def_property_readonly("parent", &Task::parent)
      .def_property_readonly("status", [](const Task& t) { return std::string(task::to_string(t.status())); })
      .def_property("priority", &Task::priority, &Task::set_priority)
      .def_property_readonly("steps_run", &Task::steps_run)
      .def_property_readonly("run_count", &Task::run_count)
      .def_property_readonly("failure", &Task::failure)
      .def_property_readonly("ended_step", &Task::ended_step)
      .def("fail", &TaskPublicist::fail, py::arg("message"),
           "Records why the task failed and returns StepStatus.FAILED (`return self.fail('...')`)")
      .def("count_run", &TaskPublicist::count_run);
}

}  // namespace droidlet::python
