// DialogueObject subclassable from Python: on_step(ctx, incoming) returns a DialogueStep.
#include "common.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/dialogue/dialogue_object.hpp"
#include "droidlet/task/task.hpp"

namespace droidlet::python {

namespace {

using dialogue::DialogueObject;
using dialogue::DialogueStep;

/// Forwards the hooks to Python overrides.
class PyDialogueObject : public DialogueObject {
 public:
  using DialogueObject::DialogueObject;

  DialogueStep on_step(AgentContext& ctx, const std::optional<Chat>& incoming) override {
    return call_hook<DialogueObject>(
        this, "on_step",
        [this](const py::object& r, bool found) {
          if (!found) throw LogicError("dialogue object '" + name() + "': the Python class does not define on_step");
          if (r.is_none()) return DialogueStep{};
          if (!py::isinstance<DialogueStep>(r))
            throw Error("dialogue object '" + name() + "': on_step must return a droidlet.DialogueStep or None, got " +
                        std::string(py::str(py::type::of(r).attr("__name__"))));
          return r.cast<DialogueStep>();
        },
        std::ref(ctx), incoming);  // converted to a Chat or None under the GIL
  }
  void on_child_finished(AgentContext& ctx, const nlohmann::json& data) override {
    // The JSON is converted only once the GIL is held.
    std::string failure;
    {
      py::gil_scoped_acquire gil;
      try {
        if (py::function fn = py::get_override(static_cast<const DialogueObject*>(this), "on_child_finished"))
          fn(std::ref(ctx), from_json(data));
        return;
      } catch (py::error_already_set& e) {
        failure = python_error_text(e);
      }
    }
    throw Error(failure);
  }
};

}  // namespace

void init_dialogue(py::module_& m) {
  py::class_<DialogueStep>(m, "DialogueStep", "What one dialogue step says and does")
      .def(py::init([](std::vector<std::string> say, bool finished, bool awaiting_response, const py::list& tasks,
                       const py::object& data) {
             DialogueStep s;
             s.say = std::move(say);
             s.finished = finished;
             s.awaiting_response = awaiting_response;
             for (auto t : tasks) s.tasks.push_back(keep_alive<task::Task>(py::reinterpret_borrow<py::object>(t)));
             s.data = to_json(data, "data");
             return s;
           }),
           py::arg("say") = std::vector<std::string>{}, py::arg("finished") = false,
           py::arg("awaiting_response") = false, py::arg("tasks") = py::list(), py::arg("data") = py::none())
      .def_readwrite("say", &DialogueStep::say)
      .def_readwrite("finished", &DialogueStep::finished)
      .def_readwrite("awaiting_response", &DialogueStep::awaiting_response);

  py::class_<DialogueObject, PyDialogueObject, std::shared_ptr<DialogueObject>>(
      m, "DialogueObject", "One entry of the dialogue queue; subclass it and define on_step(ctx, incoming)")
      .def(py::init([](std::string name, std::string speaker, int priority, int max_steps) {
             DialogueObject::Config c;
             c.priority = priority;
             c.max_steps = max_steps;
             return new PyDialogueObject(std::move(name), std::move(speaker), c);
           }),
           py::arg("name"), py::arg("speaker") = "", py::arg("priority") = 0, py::arg("max_steps") = 500)
      .def_property_readonly("name", &DialogueObject::name)
      .def_property_readonly("speaker", &DialogueObject::speaker)
      .def_property_readonly("finished", &DialogueObject::finished)
      .def_property_readonly("awaiting_response", &DialogueObject::awaiting_response)
      .def_property_readonly("steps_taken", &DialogueObject::steps_taken);
}

}  // namespace droidlet::python
