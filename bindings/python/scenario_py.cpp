// droidlet.run_scenario(path) -> report dict (the same report as `droidlet run`).

#include "common.hpp"
#include "droidlet/agents/scenario_backends.hpp"
#include "droidlet/scenario/scenario.hpp"

namespace droidlet::python {

void init_scenario(py::module_& m) {
  m.def(
      "run_scenario",
      [](const std::string& path) {
        nlohmann::json report;
        {
          py::gil_scoped_release release;
          static const scenario::BackendRegistry backends = agents::scenario_backends();
          auto scn = scenario::load_scenario(path);
          report = scenario::run_scenario(scn, backends);
        }
        return from_json(report);
      },
      py::arg("path"), "Loads and runs a scenario file; returns its report as a dict");
}

}  // namespace droidlet::python
