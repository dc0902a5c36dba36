// droidlet.parse(text) -> logical form dict, with the rule (grammar) parser.
#include "common.hpp"
#include "droidlet/nlu/semantic_parser.hpp"

namespace droidlet::python {

void init_nlu(py::module_& m) {
  m.def(
      "parse",
      [](const std::string& text, const std::vector<std::string>& history) {
        nlohmann::json lf;
        {
          py::gil_scoped_release release;
          // One parser per thread: parse() is not documented as thread-safe.
          thread_local auto parser = nlu::make_default_parser();
          lf = parser->parse(text, history);
        }
        return from_json(lf);
      },
      py::arg("text"), py::arg("history") = std::vector<std::string>{},
      "Parses a chat into a droidlet logical form (dict) with the default parser (nlu/default); never raises on text");
}

}  // namespace droidlet::python
