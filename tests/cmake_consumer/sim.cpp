// A user's program on droidlet::sim alone: an agent built from JSON on the simulated voxel body
// steps up one block.
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/sim/voxel_sim_mover.hpp>

int main() {
  using namespace droidlet;
  ComponentRegistry registry = ComponentRegistry::with_builtins();
  sim::register_components(registry);
  auto agent = Agent::from_json(registry, nlohmann::json::parse(R"({
    "mover": {"type": "voxel/sim_mover", "config": {"world": {"agent": {"at": [3, 63, 3]}}}}})"));
  auto* voxel = agent->mover()->voxel();
  voxel->step_to({3, 64, 3});
  agent->run(3);
  Eigen::Vector3i at = voxel->cell();
  bool ok = at == Eigen::Vector3i(3, 64, 3);
  std::printf("%s (the body is at %d %d %d)\n", ok ? "consumer ok" : "consumer FAILED", at.x(),
              at.y(), at.z());
  return ok ? 0 : 1;
}
