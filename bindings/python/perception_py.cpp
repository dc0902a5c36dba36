// Perception: PerceptionModule and OutputWriter subclassable from Python, and their data.
#include <pybind11/eigen.h>

#include "common.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/perception/perception_output.hpp"

namespace droidlet::python {

namespace {

using perception::OutputWriter;
using perception::PerceptionContext;
using perception::PerceptionModule;
using perception::PerceptionOutput;

/// Forwards on_perceive to Python; None means "nothing seen".
class PyPerceptionModule : public PerceptionModule {
 public:
  using PerceptionModule::PerceptionModule;

  PerceptionOutput on_perceive(const PerceptionContext& ctx) override {
    return call_hook<PerceptionModule>(
        this, "on_perceive",
        [this](const py::object& r, bool found) {
          if (!found)
            throw LogicError("perception module '" + name() + "': the Python class does not define on_perceive");
          if (r.is_none()) return PerceptionOutput{};
          if (!py::isinstance<PerceptionOutput>(r))
            throw Error("perception module '" + name() +
                        "': on_perceive must return a droidlet.PerceptionOutput or None, got " +
                        std::string(py::str(py::type::of(r).attr("__name__"))));
          return r.cast<PerceptionOutput>();
        },
        &ctx);
  }
};

/// Forwards on_commit to Python.
class PyOutputWriter : public OutputWriter {
 public:
  using OutputWriter::OutputWriter;

  void on_commit(AgentContext& ctx, const PerceptionOutput& output) override {
    call_hook<OutputWriter>(
        this, "on_commit",
        [](const py::object&, bool found) {
          if (!found) throw LogicError("perception writer: the Python class does not define on_commit");
        },
        std::ref(ctx), &output);
  }
};

}  // namespace

void init_perception(py::module_& m) {
  py::class_<perception::ObjectPercept>(m, "ObjectPercept", "One detected object")
      .def(py::init([](std::string label, Eigen::Vector3d position, double confidence, std::string colour,
                       std::vector<std::string> properties, std::vector<std::string> tags, std::int64_t track_id) {
             perception::ObjectPercept p;
             p.label = std::move(label);
             p.position = position;
             p.confidence = confidence;
             p.colour = std::move(colour);
             p.properties = std::move(properties);
             p.tags = std::move(tags);
             p.track_id = track_id;
             return p;
           }),
           py::arg("label"), py::arg("position") = Eigen::Vector3d::Zero().eval(), py::arg("confidence") = 1.0,
           py::arg("colour") = "", py::arg("properties") = std::vector<std::string>{},
           py::arg("tags") = std::vector<std::string>{}, py::arg("track_id") = -1)
      .def_readwrite("label", &perception::ObjectPercept::label)
      .def_readwrite("confidence", &perception::ObjectPercept::confidence)
      .def_readwrite("position", &perception::ObjectPercept::position)
      .def_readwrite("colour", &perception::ObjectPercept::colour)
      .def_readwrite("properties", &perception::ObjectPercept::properties)
      .def_readwrite("tags", &perception::ObjectPercept::tags)
      .def_readwrite("track_id", &perception::ObjectPercept::track_id);

  py::class_<PerceptionOutput>(m, "PerceptionOutput", "What one perception module produced")
      .def(py::init([](std::vector<perception::ObjectPercept> objects) {
             PerceptionOutput o;
             o.objects = std::move(objects);
             return o;
           }),
           py::arg("objects") = std::vector<perception::ObjectPercept>{})
      .def_readonly("frame_id", &PerceptionOutput::frame_id)
      .def_readonly("source", &PerceptionOutput::source)
      .def_readwrite("objects", &PerceptionOutput::objects)
      .def_property(
          "extra", [](const PerceptionOutput& o) { return from_json(o.extra); },
          [](PerceptionOutput& o, const py::object& v) { o.extra = to_json(v, "extra"); })
      .def("empty", &PerceptionOutput::empty);

  py::class_<PerceptionContext>(m, "PerceptionContext", "What on_perceive gets (valid during the call)")
      .def_property_readonly(
          "observation", [](const PerceptionContext& c) { return &c.observation; }, py::return_value_policy::reference)
      .def_property_readonly(
          "memory", [](const PerceptionContext& c) { return c.memory; }, py::return_value_policy::reference)
      .def_readonly("time", &PerceptionContext::time)
      .def_readonly("step", &PerceptionContext::step);

  py::class_<PerceptionModule, PyPerceptionModule, std::shared_ptr<PerceptionModule>>(
      m, "PerceptionModule", "A perception module; subclass it and define on_perceive(ctx)")
      .def(py::init([](std::string name, int every) {
             if (every < 1) throw ConfigError("every", "must be at least 1");
             PerceptionModule::Config c;
             c.every = every;
             return new PyPerceptionModule(std::move(name), c);
           }),
           py::arg("name"), py::arg("every") = 1)
      .def_property_readonly("name", &PerceptionModule::name)
      .def_property_readonly("runs", &PerceptionModule::runs);

  py::class_<OutputWriter, PyOutputWriter, std::shared_ptr<OutputWriter>>(
      m, "OutputWriter", "Commits perception outputs to memory; subclass it and define on_commit(ctx, output)")
      .def(py::init<>());
}

}  // namespace droidlet::python
