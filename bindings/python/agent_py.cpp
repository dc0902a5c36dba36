// Agent: built from a JSON config (dict or string) with every built-in component plus the
// testing kit; stepped with the GIL released so Python hooks (which take it back) and other
// Python threads can run.
#include <pybind11/functional.h>

#include "common.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/interpreter/interpreter.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/sim/voxel_sim_mover.hpp"
#include "droidlet/task/task.hpp"
#include "droidlet/task/task_scheduler.hpp"
#include "droidlet/testing/scripted_perception.hpp"

namespace droidlet::python {

namespace {

const ComponentRegistry& registry() {
  static const ComponentRegistry reg = [] {
    auto r = ComponentRegistry::with_builtins();
    perception::register_components(r);
    sim::register_components(r);
    testing::register_components(r);
    return r;
  }();
  return reg;
}

nlohmann::json config_from(const py::object& config) {
  if (py::isinstance<py::str>(config)) {
    auto text = config.cast<std::string>();
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw ConfigError("$", std::string("invalid JSON: ") + e.what());
    }
  }
  if (!py::isinstance<py::dict>(config)) throw ConfigError("$", "expected a dict or a JSON string");
  return to_json(config, "$");
}

dialogue::DialogueManager& dialogue_manager(Agent& a) {
  auto* dm = dynamic_cast<dialogue::DialogueManager*>(a.controller());
  if (!dm) throw LogicError("agent has no dialogue manager controller (config: \"controller\": {\"type\": \"dialogue/manager\"})");
  return *dm;
}

}  // namespace

void init_agent(py::module_& m) {
  py::class_<Agent>(m, "Agent", "An agent: memory, perception, controller, tasks and a body in one loop")
      .def(py::init([](const py::object& config, const std::string& base_dir) {
             return Agent::from_json(registry(), config_from(config), base_dir);
           }),
           py::arg("config") = py::dict(), py::arg("base_dir") = "",
           "Builds an agent from a JSON config (dict or JSON string) as Agent::from_json does")
      .def("step", &Agent::step, py::call_guard<py::gil_scoped_release>(), "Runs the loop once")
      .def("run", &Agent::run, py::arg("steps"), py::call_guard<py::gil_scoped_release>(), "Runs `steps` steps")
      .def(
          "run_until",
          [](Agent& a, py::function done, std::uint64_t max_steps) {
            auto fn = keep_alive_function(std::move(done));
            py::gil_scoped_release release;
            return a.run_until(
                [&fn](const Agent& agent) {
                  std::string failure;
                  {
                    py::gil_scoped_acquire gil;
                    try {
                      return (*fn)(py::cast(agent, py::return_value_policy::reference)).cast<bool>();
                    } catch (py::error_already_set& e) {
                      failure = python_error_text(e);
                    }
                  }
                  throw Error(failure);
                },
                max_steps);
          },
          py::arg("done"), py::arg("max_steps"), "Steps until done(agent) is true; returns whether it became true")
      .def(
          "add_task",
          [](Agent& a, py::object task) { return a.tasks().add(a.context(), keep_alive<task::Task>(std::move(task))); },
          py::arg("task"), "Schedules a task (the agent keeps it alive); returns its id")
      .def(
          "task", [](const Agent& a, task::TaskId id) { return a.tasks().find(id); }, py::arg("id"),
          py::return_value_policy::reference_internal, "The task with `id`, or None")
      .def("cancel_task", [](Agent& a, task::TaskId id) { a.tasks().cancel(a.context(), id); }, py::arg("id"))
      .def(
          "add_perception",
          [](Agent& a, py::object module) { a.add_perception(keep_alive<perception::PerceptionModule>(std::move(module))); },
          py::arg("module"))
      .def(
          "set_perception_writer",
          [](Agent& a, py::object writer) { a.set_perception_writer(keep_alive<perception::OutputWriter>(std::move(writer))); },
          py::arg("writer"))
      .def(
          "set_mover",
          [](Agent& a, py::object mover) { a.set_mover(keep_alive<lowlevel::LowLevelMover>(std::move(mover))); },
          py::arg("mover"))
      .def(
          "set_memory", [](Agent& a, std::shared_ptr<memory::Memory> mem) { a.set_memory(std::move(mem)); },
          py::arg("memory"))
      .def(
          "push_dialogue",
          [](Agent& a, py::object obj) {
            dialogue_manager(a).push(keep_alive<dialogue::DialogueObject>(std::move(obj)));
          },
          py::arg("dialogue_object"), "Pushes a dialogue object onto the dialogue manager's queue")
      .def(
          "chat",
          [](Agent& a, const std::string& speaker, const std::string& text) {
            Chat c;
            c.speaker = speaker;
            c.text = text;
            c.time = a.now();
            c.step = a.step_count();
            a.push_chat(std::move(c));
          },
          py::arg("speaker"), py::arg("text"), "Queues an incoming chat")
      .def(
          "install_actions",
          [](Agent& a, const std::string& actions) {
            auto reg = std::make_shared<interpreter::ActionRegistry>();
            if (actions == "robot") agents::add_robot_handlers(*reg);
            else if (actions == "voxel") agents::add_voxel_handlers(*reg);
            else throw ConfigError("actions", "unknown action set '" + actions + "' (known: robot, voxel)");
            auto& dm = dialogue_manager(a);
            interpreter::install_handlers(dm, reg);
            std::shared_ptr<nlu::SemanticParser> parser = nlu::make_default_parser();
            dm.set_parser([parser](const std::string& text, const std::vector<std::string>& history) {
              return parser->parse(text, history);
            });
          },
          py::arg("actions"),
          "Makes chats commands: the default parser (nlu/default) and the interpreter with the robot or voxel action handlers, "
          "whose tasks drive the body's facets (a Python body's facet methods included)")
      .def(
          "set_parser",
          [](Agent& a, py::function parse) {
            auto fn = keep_alive_function(std::move(parse));
            dialogue_manager(a).set_parser([fn](const std::string& text, const std::vector<std::string>& history) {
              std::string failure;
              {
                py::gil_scoped_acquire gil;
                try {
                  py::object lf = (*fn)(text, history);
                  if (py::isinstance<py::str>(lf)) return config_from(lf);  // a JSON string
                  if (!py::isinstance<py::dict>(lf))
                    throw ConfigError("parser", "must return a logical form (dict or JSON string), got " +
                                                    std::string(py::str(py::type::of(lf).attr("__name__"))));
                  return to_json(lf, "logical_form");
                } catch (py::error_already_set& e) {
                  failure = python_error_text(e);
                }
              }
              throw Error(failure);
            });
          },
          py::arg("parse"),
          "Replaces the parser: parse(text, history) returns a logical form (dict or JSON string); a dialogue_type "
          "of your own reaches the handler given to set_dialogue_handler")
      .def(
          "set_dialogue_handler",
          [](Agent& a, const std::string& dialogue_type, py::function make) {
            auto fn = keep_alive_function(std::move(make));
            dialogue_manager(a).set_handler(
                dialogue_type,
                [fn, dialogue_type](AgentContext& ctx, const Chat& chat,
                                    const nlohmann::json& lf) -> std::shared_ptr<dialogue::DialogueObject> {
                  std::string failure;
                  {
                    py::gil_scoped_acquire gil;
                    try {
                      py::object obj = (*fn)(py::cast(&ctx, py::return_value_policy::reference), chat, from_json(lf));
                      if (obj.is_none()) return nullptr;
                      if (!py::isinstance<dialogue::DialogueObject>(obj))
                        throw LogicError("the " + dialogue_type + " handler must return a droidlet.DialogueObject or None, got " +
                                         std::string(py::str(py::type::of(obj).attr("__name__"))));
                      return keep_alive<dialogue::DialogueObject>(std::move(obj));
                    } catch (py::error_already_set& e) {
                      failure = python_error_text(e);
                    }
                  }
                  throw Error(failure);
                });
          },
          py::arg("dialogue_type"), py::arg("make"),
          "Handles chats whose logical form has this dialogue_type: make(ctx, chat, logical_form) returns a "
          "droidlet.DialogueObject (pushed on the dialogue queue) or None")
      .def("say", &Agent::say, py::arg("text"))
      .def_property_readonly("said", [](const Agent& a) {
        py::list out;
        for (const auto& c : a.said()) out.append(py::make_tuple(c.speaker, c.text));
        return out;
      })
      .def_property_readonly("errors", [](const Agent& a) {
        py::list out;
        for (const auto& e : a.errors()) {
          py::dict d;
          d["step"] = e.step;
          d["component"] = e.component;
          d["message"] = e.message;
          d["count"] = e.count;
          d["last_step"] = e.last_step;
          out.append(d);
        }
        return out;
      })
      .def_property_readonly("memory", &Agent::memory, py::return_value_policy::reference_internal)
      .def_property_readonly("context", &Agent::context, py::return_value_policy::reference_internal)
      .def_property_readonly("step_count", &Agent::step_count)
      .def_property_readonly("now", &Agent::now)
      .def_property_readonly("idle", &Agent::idle)
      .def_property_readonly("perception", &Agent::perception);
}

}  // namespace droidlet::python
