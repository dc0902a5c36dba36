// Scenario files: read with the bounded JSON reader, validated, their world built and a few
// steps run. Bad input must be a droidlet::Error (the CLI's exit 2 for ConfigError); anything
// else escaping (bad_alloc, a JSON library exception) is a bug, so it aborts.
#include <cstdlib>
#include <exception>

#include "droidlet/agents/scenario_backends.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(scenario) {
  using namespace droidlet;
  static const scenario::BackendRegistry backends = agents::scenario_backends();
  try {
    const nlohmann::json doc = parse_json(droidlet_fuzz::text(data, size), "scenario");
    const scenario::Scenario s = scenario::parse_scenario(doc);
    scenario::RunOptions opt;
    opt.max_steps = 20;  // bounded: the harness checks loading and the first steps
    (void)scenario::run_scenario(s, backends, opt).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const Error&) {
  } catch (const std::exception&) {
    std::abort();
  }
  return 0;
}
