// Tutorial 4: assemble an agent from one JSON config. Every part is named by a registered type
// id; a typo in a key is an error that names its JSON path.
#include <droidlet/droidlet.hpp>
#include <droidlet/testing/scripted_perception.hpp>

#include <cstdio>

int main() {
  droidlet::ComponentRegistry registry = droidlet::ComponentRegistry::with_builtins();
  droidlet::testing::register_components(registry);  // fake body + scripted perception

  auto config = nlohmann::json::parse(R"({
    "agent": {"name": "from_json", "seed": 7},
    "clock": {"type": "simulated", "dt": 0.5},
    "mover": {"type": "testing/fake_mover", "config": {"command_seconds": 1.0}},
    "perception": [{"type": "testing/scripted_perception", "name": "eyes",
                    "config": {"script": [{"step": 1, "objects": [{"label": "cup", "position": [1, 0, 2]}]}]}}]
  })");
  auto agent = droidlet::Agent::from_json(registry, config);
  agent->run(2);
  std::printf("built from JSON: fake mover + %zu perception module, %.1f s after 2 steps\n",
              agent->perception().size(), agent->now());

  config["perception"][0]["config"]["colr"] = "red";
  try {
    droidlet::Agent::from_json(registry, config);
  } catch (const droidlet::ConfigError& e) {
    std::printf("unknown key rejected at %s\n", e.path().c_str());
    return 0;
  }
  return 1;
}
