#pragma once
// Shared helpers of the droidlet Python bindings: JSON <-> Python conversion, keeping Python
// subclasses alive while C++ holds them, and turning Python exceptions into droidlet errors.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "droidlet/core/error.hpp"

namespace droidlet::python {

namespace py = pybind11;

/// A Python value (dict, list, str, number, bool, None) as JSON; throws ConfigError otherwise.
nlohmann::json to_json(const py::handle& value, const std::string& path = "$");
/// A JSON value as the matching Python object.
py::object from_json(const nlohmann::json& value);

/// A shared_ptr to the C++ part of `obj` that also owns a reference to the Python object, so a
/// Python subclass (and its overrides) lives as long as C++ holds the pointer; the reference is
/// released under the GIL from whatever thread drops the last copy.
template <class T>
std::shared_ptr<T> keep_alive(py::object obj) {
  T* raw = obj.cast<T*>();
  auto* ref = new py::object(std::move(obj));
  return std::shared_ptr<T>(raw, [ref](T*) {
    py::gil_scoped_acquire gil;
    delete ref;
  });
}

/// The message of the Python exception being handled (type, message and traceback text).
std::string python_error_text(py::error_already_set& e);

/// Calls the Python override `name` of `self` (a trampoline) with the GIL held and hands its
/// result to `conv(result, found)` (also under the GIL; found is false when Python does not
/// override `name`). A Python exception becomes droidlet::Error carrying its text, so the C++
/// drivers mark the component failed with the Python message.
template <class T, class Conv, class... Args>
auto call_hook(const T* self, const char* name, Conv&& conv, Args&&... args)
    -> decltype(conv(py::object(), true)) {
  std::string failure;
  {
    py::gil_scoped_acquire gil;
    try {
      py::function fn = py::get_override(self, name);
      if (!fn) return conv(py::object(), false);
      return conv(fn(std::forward<Args>(args)...), true);
    } catch (py::error_already_set& e) {
      failure = python_error_text(e);
    }
  }
  throw Error(failure);
}

/// A converter for hooks that return nothing.
inline void ignore_result(const py::object&, bool) {}

}  // namespace droidlet::python

namespace droidlet::python {

/// A Python callable held from C++ and released under the GIL.
inline std::shared_ptr<py::function> keep_alive_function(py::function fn) {
  return std::shared_ptr<py::function>(new py::function(std::move(fn)), [](py::function* f) {
    py::gil_scoped_acquire gil;
    delete f;
  });
}

}  // namespace droidlet::python
