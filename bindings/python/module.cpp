// The `droidlet` Python module: one init function per bound module, plus the JSON helpers.
#include <pybind11/pybind11.h>

#include "common.hpp"

namespace droidlet::python {

void init_core(py::module_& m);
void init_memory(py::module_& m);
void init_task(py::module_& m);
void init_perception(py::module_& m);
void init_dialogue(py::module_& m);
void init_lowlevel(py::module_& m);
void init_nlu(py::module_& m);
void init_scenario(py::module_& m);
void init_agent(py::module_& m);
void init_agents(py::module_& m);

nlohmann::json to_json(const py::handle& value, const std::string& path) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<std::int64_t>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw ConfigError(path, "dictionary keys must be strings, got " +
                                    std::string(py::str(py::type::of(item.first).attr("__name__"))));
      auto key = item.first.cast<std::string>();
      out[key] = to_json(item.second, path + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json out = nlohmann::json::array();
    std::size_t i = 0;
    for (auto item : value) out.push_back(to_json(item, path + "[" + std::to_string(i++) + "]"));
    return out;
  }
  throw ConfigError(path, "cannot convert a Python " +
                              std::string(py::str(py::type::of(value).attr("__name__"))) + " to JSON");
}

py::object from_json(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
    case nlohmann::json::value_t::string: return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : value) out.append(from_json(v));
      return std::move(out);
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : value.items()) out[py::str(k)] = from_json(v);
      return std::move(out);
    }
    default: return py::none();
  }
}

std::string python_error_text(py::error_already_set& e) {
  // what() is "Type: message" followed by the traceback ("At: ...").
  return std::string("python: ") + e.what();
}

}  // namespace droidlet::python

PYBIND11_MODULE(droidlet, m) {
  namespace dp = droidlet::python;
  m.doc() = "libdroidlet: modular, multi-modal agents (C++20) from Python";
  auto error = pybind11::register_exception<droidlet::Error>(m, "Error", PyExc_RuntimeError);
  pybind11::register_exception<droidlet::ConfigError>(m, "ConfigError", error.ptr());
  dp::init_core(m);
  dp::init_memory(m);
  dp::init_task(m);
  dp::init_perception(m);
  dp::init_dialogue(m);
  dp::init_lowlevel(m);
  dp::init_nlu(m);
  dp::init_scenario(m);
  dp::init_agent(m);
  dp::init_agents(m);
}
