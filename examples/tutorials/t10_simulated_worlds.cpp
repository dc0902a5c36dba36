// Tutorial 10: the simulated worlds and their bodies (docs/voxel_world.md, docs/robot_world.md,
// docs/writing_a_mover.md). Whoever owns a world shares it with the body and hands its step to
// the agent; the robot camera model maps pixels to the world and back.
#include <cmath>
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/geometry/camera.hpp>
#include <droidlet/perception/perception.hpp>
#include <droidlet/sim/robot_sim_mover.hpp>
#include <droidlet/sim/robot_world.hpp>
#include <droidlet/sim/voxel_sim_mover.hpp>
#include <droidlet/sim/voxel_world.hpp>
#include <droidlet/testing/scripted_perception.hpp>
#include <filesystem>
#include <limits>

namespace {
const nlohmann::json kVoxelWorld = nlohmann::json::parse(R"({
  "ground": {"top": 62, "block": "dirt", "surface": "grass"}, "agent": {"at": [0, 63, 0]}})");
const nlohmann::json kScenario = nlohmann::json::parse(R"({"world": {
  "objects": [{"name": "toy", "at": [2, 0, 4], "size": [0.2, 0.2, 0.2]}], "agent": {"at": [0, 0, 0]}}})");

// docs/writing_a_mover.md: the voxel world steps itself, fully qualified.
bool voxel_body_walks() {
  droidlet::Agent agent;
  auto world = std::make_shared<droidlet::sim::VoxelWorld>(
      droidlet::sim::VoxelWorld::from_json(kVoxelWorld));
  auto simulation = std::make_shared<droidlet::sim::VoxelSimulation>(world);
  agent.set_mover(std::make_shared<droidlet::sim::VoxelSimMover>(simulation));
  agent.add_world_step("world", [simulation] { simulation->step(); });
  auto h = agent.mover()->voxel()->step_to({1, 63, 0});
  agent.run(5);
  std::printf("voxel body: %s, agent at x = %d\n",
              droidlet::lowlevel::to_string(agent.mover()->poll(h).status), world->agent().at.x());
  return world->agent().at.x() == 1;
}
}  // namespace

namespace droidlet {
namespace {
// docs/voxel_world.md and docs/robot_world.md use the library's namespaces unqualified.
bool voxel_world_page(Agent& agent, std::shared_ptr<sim::VoxelWorld> world) {
  auto simulation = std::make_shared<sim::VoxelSimulation>(world);
  agent.set_mover(std::make_shared<sim::VoxelSimMover>(simulation));
  agent.add_world_step("world", [simulation] { simulation->step(); });
  return agent.mover()->voxel() != nullptr;
}

// Pixel (u, v) at `depth` back to the world, and the world point back to its pixel: the distance
// from `expected`, or infinity when the point is behind the camera.
double camera_page(const sim::RobotWorld& world, double u, double v, double depth, double pan,
                   double tilt, const Eigen::Vector3d& expected) {
  auto cam = geometry::CameraModel::for_robot(world.agent().base, pan, tilt);
  Eigen::Vector3d p = cam.pixel_to_world(u, v, depth);  // what a detection's pixel is in the world
  auto px = cam.world_to_pixel(p);                      // nullopt behind the camera
  if (!px) return std::numeric_limits<double>::infinity();
  return (p - expected).norm() + std::abs(px->u - u) + std::abs(px->v - v);
}

// docs/architecture.md: a program registers the components it links; the core knows only its own.
bool registry_page() {
  ComponentRegistry r = ComponentRegistry::with_builtins();
  perception::register_components(r);  // droidlet::perception: "perception/centernet", ...
  sim::register_components(r);         // droidlet::sim: "voxel/sim_mover", "robot/sim_mover"
  testing::register_components(r);     // droidlet::testing: "testing/fake_mover", ...
  auto agent =
      Agent::from_json(r, nlohmann::json::parse(R"({"mover": {"type": "testing/fake_mover"},
    "perception": [{"type": "perception/self"}]})"));
  std::printf("registered components: fake mover %s, self perception %zu\n",
              agent->mover() ? "yes" : "no", agent->perception().size());
  return agent->mover() && agent->perception().size() == 1;
}

bool robot_world_page(Agent& agent, const nlohmann::json& scenario,
                      const std::filesystem::path& dir, bool habitat) {
  auto world = std::make_shared<sim::RobotWorld>(
      sim::RobotWorld::from_json(scenario["world"], "world", dir, habitat));
  auto mover = std::make_shared<sim::RobotSimMover>(world);
  agent.set_mover(mover);

  const double pan = 0.2, tilt = -0.3;
  const Eigen::Vector3d toy(2, 0.1, 4);
  const auto seen =
      geometry::CameraModel::for_robot(world->agent().base, pan, tilt).world_to_pixel(toy);
  if (!seen) return false;
  const double error = camera_page(*world, seen->u, seen->v, seen->depth, pan, tilt, toy);
  std::printf("robot body: base %s, camera %s, arm %s; the toy's pixel maps back %.3f m from it\n",
              mover->base() ? "yes" : "no", mover->camera() ? "yes" : "no",
              mover->arm() ? "yes" : "no", error);
  return error < 1e-6 && mover->base() && mover->camera();
}
}  // namespace
}  // namespace droidlet

int main() {
  const bool walked = voxel_body_walks();
  droidlet::Agent voxel_agent, robot_agent;
  const bool voxel_ok = droidlet::voxel_world_page(
      voxel_agent, std::make_shared<droidlet::sim::VoxelWorld>(
                       droidlet::sim::VoxelWorld::from_json(kVoxelWorld)));
  const bool robot_ok =
      droidlet::robot_world_page(robot_agent, kScenario, {}, false) && droidlet::registry_page();
  std::printf("worlds: %s\n", walked && voxel_ok && robot_ok ? "ok" : "FAILED");
  return walked && voxel_ok && robot_ok ? 0 : 1;
}
