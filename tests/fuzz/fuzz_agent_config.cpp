// Agent configs: any JSON builds an agent or throws droidlet::Error naming the path.
#include <cstdlib>
#include <exception>

#include "cli/registry_all.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/runtime/agent.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(agent_config) {
  using namespace droidlet;
  static const ComponentRegistry registry = cli::full_registry();
  try {
    const nlohmann::json config = parse_json(droidlet_fuzz::text(data, size), "config");
    auto agent = runtime::Agent::from_json(registry, config);
    agent->run(3);
  } catch (const Error&) {
  } catch (const std::exception&) {
    std::abort();
  }
  return 0;
}
