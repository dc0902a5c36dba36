// droidlet.run_scenario(path) -> report dict (the same report as `droidlet run`).
#include <mutex>

#include "common.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "scenario/backends.hpp"

namespace droidlet::python {

void init_scenario(py::module_& m) {
  m.def(
      "run_scenario",
      [](const std::string& path) {
        nlohmann::json report;
        {
          py::gil_scoped_release release;
          static std::once_flag once;
          std::call_once(once, [] { scenario::register_builtin_backends(); });
          auto scn = scenario::load_scenario(path);
          report = scenario::run_scenario(scn);
        }
        return from_json(report);
      },
      py::arg("path"), "Loads and runs a scenario file; returns its report as a dict");
}

}  // namespace droidlet::python
