// The example agents from Python, as from C++: voxel and robot worlds built from the scenario
// spec's world JSON, the voxel / Locobot / Habitat-like agents living in them, and the dashboard
// (an example agent with its server, started on a loopback port).
#include <array>

#include "common.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/dashboard/dashboard_app.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::python {

namespace {

template <class C>
C sim_config(const std::string& name, std::uint64_t seed, double dt) {
  C c;
  if (!name.empty()) c.name = name;
  c.seed = seed;
  if (!(dt > 0))
    throw ConfigError("dt", "must be a positive number of seconds, got " + std::to_string(dt));
  c.dt = dt;
  return c;
}

// Cells and points as Python lists or tuples (no numpy needed).
Eigen::Vector3i cell_of(const std::array<int, 3>& c) { return {c[0], c[1], c[2]}; }
Eigen::Vector3d point_of(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

nlohmann::json world_json(const py::object& world) {
  if (!py::isinstance<py::dict>(world))
    throw ConfigError("world", "expected a dict (the scenario spec's world object)");
  return to_json(world, "world");
}

}  // namespace

void init_agents(py::module_& m) {
  py::class_<sim::VoxelWorld, std::shared_ptr<sim::VoxelWorld>>(
      m, "VoxelWorld",
      "A voxel world (blocks, players, mobs) from the scenario spec's world object")
      .def(py::init([](const py::object& world) {
             return std::make_shared<sim::VoxelWorld>(
                 sim::VoxelWorld::from_json(world_json(world), "world"));
           }),
           py::arg("world") = py::dict(),
           "Reads the world strictly; errors name the JSON path (world.players[0].at)")
      .def(
          "block_at",
          [](const sim::VoxelWorld& w, const std::array<int, 3>& c) {
            return w.block_at(cell_of(c));
          },
          py::arg("cell"), "The block in a cell [x, y, z] (\"air\" for none)")
      .def(
          "move_player",
          [](sim::VoxelWorld& w, const std::string& name, const std::array<int, 3>& at) {
            w.move_player(name, cell_of(at));
          },
          py::arg("name"), py::arg("at"))
      .def(
          "set_player_look",
          [](sim::VoxelWorld& w, const std::string& name, const std::array<int, 3>& target) {
            w.set_player_look(name, cell_of(target));
          },
          py::arg("name"), py::arg("target"))
      .def(
          "report", [](const sim::VoxelWorld& w) { return from_json(w.report_json()); },
          "The world as a scenario report lists it (agent, blocks, changes, players, mobs)");

  py::class_<sim::RobotWorld, std::shared_ptr<sim::RobotWorld>>(
      m, "RobotWorld",
      "A robot floor world (objects, humans, obstacles, optionally a mesh scene) from a world "
      "object")
      .def(py::init([](const py::object& world, const std::string& base_dir, bool allow_scene) {
             return std::make_shared<sim::RobotWorld>(
                 sim::RobotWorld::from_json(world_json(world), "world", base_dir, allow_scene));
           }),
           py::arg("world") = py::dict(), py::arg("base_dir") = "", py::arg("allow_scene") = true,
           "Reads the world strictly; `base_dir` is where relative scene paths are found")
      .def(
          "move_human",
          [](sim::RobotWorld& w, const std::string& name, const std::array<double, 3>& at) {
            w.move_human(name, point_of(at));
          },
          py::arg("name"), py::arg("at"))
      .def(
          "report", [](const sim::RobotWorld& w) { return from_json(w.report_json()); },
          "The world as a scenario report lists it");

  py::class_<agents::VoxelAgent>(
      m, "VoxelAgent", "The voxel (CraftAssist-like) example agent living in a VoxelWorld")
      .def(py::init([](std::shared_ptr<sim::VoxelWorld> world, const std::string& name,
                       std::uint64_t seed, double dt) {
             if (!world) throw ConfigError("world", "expected a droidlet.VoxelWorld");
             return new agents::VoxelAgent(std::move(world),
                                           sim_config<agents::VoxelAgentConfig>(name, seed, dt));
           }),
           py::arg("world"), py::arg("name") = "", py::arg("seed") = 0, py::arg("dt") = 0.1)
      .def_property_readonly("agent", &agents::VoxelAgent::agent,
                             py::return_value_policy::reference_internal,
                             "The agent (step, run, chat, set_parser, set_dialogue_handler, ...)")
      .def_property_readonly(
          "world", [](agents::VoxelAgent& a) { return &a.world(); },
          py::return_value_policy::reference_internal)
      .def(
          "memory_report", [](const agents::VoxelAgent& a) { return from_json(a.memory_report()); },
          "Reference objects in memory, as the scenario report lists them");

  py::class_<agents::RobotAgent>(
      m, "RobotAgent",
      "The Locobot (name \"locobot\") or Habitat-like (\"habitat\") example agent in a RobotWorld")
      .def(py::init([](std::shared_ptr<sim::RobotWorld> world, const std::string& name,
                       std::uint64_t seed, double dt) {
             if (!world) throw ConfigError("world", "expected a droidlet.RobotWorld");
             return new agents::RobotAgent(std::move(world),
                                           sim_config<agents::RobotAgentConfig>(name, seed, dt));
           }),
           py::arg("world"), py::arg("name") = "", py::arg("seed") = 0, py::arg("dt") = 0.1)
      .def_property_readonly("agent", &agents::RobotAgent::agent,
                             py::return_value_policy::reference_internal)
      .def_property_readonly(
          "world", [](agents::RobotAgent& a) { return &a.world(); },
          py::return_value_policy::reference_internal)
      .def(
          "memory_report", [](const agents::RobotAgent& a) { return from_json(a.memory_report()); },
          "Reference objects in memory, as the scenario report lists them");

  py::class_<dashboard::DashboardApp>(m, "Dashboard",
                                      "An example agent (voxel, locobot, habitat) with its world "
                                      "and the dashboard server, as `droidlet serve` runs it")
      .def(py::init([](const std::string& agent, const std::string& scenario,
                       const std::string& host, int port, const std::string& token) {
             dashboard::DashboardAppOptions o;
             o.agent = agent;
             o.scenario = scenario;
             dashboard::DashboardConfig c;
             c.host = host;
             c.port = port;
             c.token = token;
             return new dashboard::DashboardApp(std::move(o), std::move(c));
           }),
           py::arg("agent") = "voxel", py::arg("scenario") = "", py::arg("host") = "127.0.0.1",
           py::arg("port") = 0, py::arg("token") = "",
           "Builds the agent and the server (not started); port 0 picks a free one. Anything but "
           "loopback needs a token")
      .def("start", &dashboard::DashboardApp::start, "Binds and starts serving")
      .def("stop", &dashboard::DashboardApp::stop, py::call_guard<py::gil_scoped_release>())
      .def("step", &dashboard::DashboardApp::step, py::call_guard<py::gil_scoped_release>(),
           "One agent step, then the browsers' requests and events of that step")
      .def(
          "run",
          [](dashboard::DashboardApp& d, std::uint64_t steps) {
            for (std::uint64_t i = 0; i < steps; ++i) d.step();
          },
          py::arg("steps"), py::call_guard<py::gil_scoped_release>(),
          "`steps` agent steps with the browser work")
      .def_property_readonly("agent", &dashboard::DashboardApp::agent,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("agent_kind", &dashboard::DashboardApp::agent_kind)
      .def_property_readonly("url", &dashboard::DashboardApp::url, "http://HOST:PORT/ once started")
      .def_property_readonly("port", [](dashboard::DashboardApp& d) { return d.server().port(); });
}

}  // namespace droidlet::python
