// An example agent with its world and the dashboard: builds the agent, installs the panes and
// turns agent events into incremental browser messages.
#include "droidlet/dashboard/dashboard_app.hpp"

#include "droidlet/lowlevel/low_level_mover.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <deque>
#include <filesystem>

#include <dlfcn.h>

#include "dashboard/pane.hpp"
#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/scenario/scenario.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/sim/voxel_world.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

namespace {

// The demo's world: a red cube, a blue tower, a cow walking about, and you.

// A cup, a ball and a person in front of the robot's camera (yaw 0 faces +z).
json default_robot_world() {
  return json::parse(R"({
    "humans": [{"name": "you", "at": [0.6, 0, 3.2], "yaw": 3.14159}],
    "agent": {"at": [0, 0, 0], "yaw": 0.0, "pan": 0.0, "tilt": 0.0},
    "perception": "ground_truth",
    "objects": [
      {"name": "cup", "at": [-0.7, 0, 2.2], "size": [0.3, 0.35, 0.3], "colour": "green", "tags": ["cup"], "graspable": true},
      {"name": "ball", "at": [0.9, 0, 1.8], "size": [0.4, 0.4, 0.4], "colour": "red", "tags": ["ball"], "graspable": true}
    ]
  })");
}

// The habitat agent's own world: the two-room apartment scene (tests/data/apartment.obj), the
// robot in the east room facing its table, a cup and a person there and a vase in the west
// room, so that `serve --agent habitat` shows a mesh scene (walls, doorway, furniture) rather
// than the locobot floor.
json default_habitat_world() {
  return json::parse(R"({
    "bounds": [[-4, -3], [4, 3]],
    "scene": "apartment.obj",
    "humans": [{"name": "you", "at": [3.2, 0, -0.6], "yaw": 0.0}],
    "agent": {"at": [2, 0, 1.8], "yaw": 3.14159, "pan": 0.0, "tilt": 0.0},
    "perception": "ground_truth",
    "objects": [
      {"name": "cup", "at": [3.4, 0, -2.3], "size": [0.1, 0.12, 0.1], "colour": "green", "tags": ["cup"], "graspable": true},
      {"name": "vase", "at": [-2, 0, 2], "size": [0.2, 0.4, 0.2], "colour": "white", "tags": ["vase"], "graspable": false}
    ]
  })");
}

// A byte of this library: its address names the file this code was loaded from.
const char kHere = 0;

// The install tree's scene folders that could hold the apartment: beside the file this code is
// in (the shared library in <prefix>/<libdir>, or a program linked statically), and beside the
// running program (<prefix>/<bindir>), each through the relative path the build computed.
std::vector<std::filesystem::path> installed_scene_dirs() {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
#if defined(DROIDLET_SCENES_FROM_LIB) && defined(DROIDLET_SCENES_FROM_BIN)
  Dl_info info{};
  if (::dladdr(&kHere, &info) != 0 && info.dli_fname && *info.dli_fname) {
    auto file = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec) out.push_back((file.parent_path() / DROIDLET_SCENES_FROM_LIB).lexically_normal());
  }
  auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (!ec) {
    auto dir = (exe.parent_path() / DROIDLET_SCENES_FROM_BIN).lexically_normal();
    if (std::find(out.begin(), out.end(), dir) == out.end()) out.push_back(dir);
  }
#endif
  return out;
}

}  // namespace

std::filesystem::path default_scene_dir() {
  std::vector<std::filesystem::path> tried;
  if (const char* d = std::getenv("DROIDLET_SCENE_DIR"); d && *d) tried.emplace_back(d);
  for (auto& dir : installed_scene_dirs()) tried.push_back(std::move(dir));
#ifdef DROIDLET_SOURCE_DIR
  tried.push_back(std::filesystem::path(DROIDLET_SOURCE_DIR) / "tests" / "data");
#endif
  std::string where;
  for (const auto& dir : tried) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(dir / "apartment.obj", ec)) return dir;
    where += (where.empty() ? "" : ", ") + dir.string();
  }
  throw ConfigError("agent", "the habitat agent's default scene apartment.obj was not found (looked in: " +
                                 (where.empty() ? std::string("nowhere") : where) +
                                 "); set DROIDLET_SCENE_DIR to the folder holding it, or pass --scenario FILE");
}

namespace {

// A short text of an event for the timeline.
std::string summary(const AgentEvent& e) {
  const json& d = e.data;
  auto str = [&](const char* k) { return d.contains(k) && d[k].is_string() ? d[k].get<std::string>() : std::string(); };
  switch (e.kind) {
    case EventKind::kChatIn: return str("speaker") + ": " + str("text");
    case EventKind::kChatOut: return "agent: " + str("text");
    case EventKind::kLogicalForm:
      return "parsed \"" + str("chat") + "\"" +
             (d.contains("logical_form") && d["logical_form"].contains("dialogue_type")
                  ? " as " + d["logical_form"]["dialogue_type"].dump()
                  : "");
    case EventKind::kTaskAdded: return "task " + d.value("name", std::string()) + " added";
    case EventKind::kTaskStatus: return "task " + str("name") + " " + str("status");
    case EventKind::kDialogue: return "dialogue queue: " + std::to_string(d.value("queue", json::array()).size());
    case EventKind::kComponentError: return str("component") + " failed: " + str("message");
    default: return d.is_object() ? d.dump().substr(0, 120) : std::string();
  }
}

// Collects agent events on the agent thread (cheap: a copy) and turns them into browser
// messages in pump(); keeps the recent ones for a new browser's snapshot.
class EventCollector : public AgentObserver {
 public:
  void on_event(const AgentEvent& event) override {
    // Per-step noise: steps and perception outputs come every step; memory has its own stream.
    if (event.kind == EventKind::kStep || event.kind == EventKind::kMemory || event.kind == EventKind::kPerception) return;
    pending_.push_back(event);
  }

  void flush(DashboardServer& server, Agent& agent) {
    std::vector<AgentEvent> events;
    events.swap(pending_);
    for (const auto& e : events) {
      const json& d = e.data;
      switch (e.kind) {
        case EventKind::kChatIn:
        case EventKind::kChatOut:
          server.broadcast({{"type", "chat"}, {"speaker", d.value("speaker", std::string())},
                            {"text", d.value("text", std::string())}, {"time", e.time}, {"step", e.step}});
          break;
        case EventKind::kLogicalForm: {
          json m = {{"type", "logical_form"}, {"speaker", d.value("speaker", std::string())},
                    {"chat", d.value("chat", std::string())}, {"logical_form", d.value("logical_form", json())},
                    {"time", e.time}, {"step", e.step}};
          server.broadcast(m);
          push_bounded(logical_forms_, std::move(m), 50);
          break;
        }
        case EventKind::kTaskStatus: {
          json m = task_row(agent, d.value("id", std::int64_t{0}));
          if (m.is_null()) m = {{"id", d.value("id", 0)}, {"name", d.value("name", "")}, {"status", d.value("status", "")}};
          m["type"] = "task";
          server.broadcast(std::move(m));
          break;
        }
        case EventKind::kDialogue:
          dialogue_ = d.value("queue", json::array());
          server.broadcast({{"type", "dialogue"}, {"queue", dialogue_}});
          break;
        default: break;
      }
      json t = {{"type", "event"}, {"kind", to_string(e.kind)}, {"source", e.source},
                {"time", e.time},  {"step", e.step},           {"summary", summary(e)}};
      // A task's events name it and its parent, so the timeline can fold a child's under it.
      if ((e.kind == EventKind::kTaskAdded || e.kind == EventKind::kTaskStatus) && d.contains("id") &&
          d["id"].is_number_integer()) {
        const auto id = d["id"].get<std::int64_t>();
        t["task"] = id;
        if (const task::Task* task = agent.tasks().find(id); task && task->parent()) t["parent"] = task->parent();
      }
      server.broadcast(t);
      push_bounded(timeline_, std::move(t), 200);
    }
  }

  static json task_row(Agent& agent, std::int64_t id) {
    const task::Task* t = agent.tasks().find(id);
    if (!t) return nullptr;
    return {{"id", t->id()},       {"name", t->name()},         {"status", task::to_string(t->status())},
            {"parent", t->parent()}, {"priority", t->priority()}, {"failure", t->failure()}};
  }

  json logical_forms() const { return json(std::vector<json>(logical_forms_.begin(), logical_forms_.end())); }
  json timeline() const { return json(std::vector<json>(timeline_.begin(), timeline_.end())); }
  const json& dialogue() const { return dialogue_; }

 private:
  static void push_bounded(std::deque<json>& q, json m, std::size_t n) {
    q.push_back(std::move(m));
    while (q.size() > n) q.pop_front();
  }
  std::vector<AgentEvent> pending_;
  std::deque<json> logical_forms_, timeline_;
  json dialogue_ = json::array();
};

}  // namespace

json default_voxel_world() {
  return json::parse(R"({
    "objects": [
      {"blocks": [{"from": [4, 63, -6], "to": [6, 65, -4], "block": "red wool"}], "name": "cube", "tags": ["cube"], "colour": "red"},
      {"blocks": [{"from": [-6, 63, 3], "to": [-5, 66, 4], "block": "blue wool"}], "name": "tower", "tags": ["tower"], "colour": "blue"}
    ],
    "mobs": [{"type": "cow", "at": [-8, 63, -8], "path": [[-8, 63, -8], [-7, 63, -8], [-6, 63, -8], [-7, 63, -8]], "loop": true}],
    "players": [{"name": "you", "at": [0, 63, 6], "look_at": [0, 62, -2]}],
    "agent": {"at": [0, 63, 0], "yaw": 0}
  })");
}

std::vector<std::string> dashboard_agent_kinds() { return {"habitat", "locobot", "voxel"}; }

struct DashboardApp::Impl {
  DashboardAppOptions options;
  std::string kind;
  std::shared_ptr<sim::VoxelWorld> voxel_world;
  std::shared_ptr<sim::RobotWorld> robot_world;
  std::unique_ptr<agents::VoxelAgent> voxel;
  std::unique_ptr<agents::RobotAgent> robot;
  Agent* agent = nullptr;
  std::unique_ptr<DashboardServer> server;
  std::shared_ptr<EventCollector> events = std::make_shared<EventCollector>();
  std::map<std::string, std::function<json()>> snapshot;
  std::unique_ptr<PaneContext> pane_ctx;
  // The browser's clock control: while paused, step() only serves the browser, except for
  // `steps_left` single steps asked for (what lets a test catch a task mid-move every time).
  bool paused = false;
  std::uint64_t steps_left = 0;
};

DashboardApp::DashboardApp(DashboardAppOptions options, DashboardConfig config) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.options = std::move(options);
  I.kind = I.options.agent;
  auto kinds = dashboard_agent_kinds();
  if (std::find(kinds.begin(), kinds.end(), I.kind) == kinds.end())
    throw ConfigError("agent", "unknown agent kind '" + I.kind + "' (known: habitat, locobot, voxel)");
  json world = I.kind == "voxel" ? default_voxel_world() : default_robot_world();
  std::uint64_t seed = 0;
  double dt = 0.1;
  std::filesystem::path dir;
  if (I.options.scenario.empty() && I.kind == "habitat") {
    world = default_habitat_world();
    dir = default_scene_dir();
  }
  if (!I.options.scenario.empty()) {
    auto scn = scenario::load_scenario(I.options.scenario);
    if (scn.agent != I.kind)
      throw ConfigError("agent", "scenario " + I.options.scenario + " is for the " + scn.agent + " agent, not " + I.kind);
    world = scn.world;
    seed = scn.seed;
    dt = scn.dt;
    dir = scn.dir;
  }
  dialogue::DialogueManager* dm = nullptr;
  if (I.kind == "voxel") {
    I.voxel_world = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(world, "world"));
    agents::VoxelAgentConfig c;
    c.seed = seed;
    c.dt = dt;
    if (I.options.voxel_body)
      I.voxel = std::make_unique<agents::VoxelAgent>(I.voxel_world, c, I.options.voxel_body(world));
    else
      I.voxel = std::make_unique<agents::VoxelAgent>(I.voxel_world, c);
    I.agent = &I.voxel->agent();
    dm = &I.voxel->dialogue();
  } else {
    I.robot_world = std::make_shared<sim::RobotWorld>(
        sim::RobotWorld::from_json(world, "world", dir, I.kind == "habitat"));
    agents::RobotAgentConfig c;
    c.name = I.kind;
    c.seed = seed;
    c.dt = dt;
    I.robot = std::make_unique<agents::RobotAgent>(I.robot_world, c);
    I.agent = &I.robot->agent();
    dm = &I.robot->dialogue();
  }
  I.server = std::make_unique<DashboardServer>(*I.agent, std::move(config));
  I.agent->add_observer(I.events);

  I.pane_ctx = std::make_unique<PaneContext>(PaneContext{*I.server, *I.agent, I.kind, I.voxel_world.get(),
                                                         I.robot_world.get(), dm, &I.snapshot});
  auto* impl = &I;
  I.snapshot["agent"] = [impl] { return json(impl->kind); };
  I.snapshot["step"] = [impl] { return json(impl->agent->step_count()); };
  I.snapshot["logical_forms"] = [impl] { return impl->events->logical_forms(); };
  I.snapshot["timeline"] = [impl] { return impl->events->timeline(); };
  I.snapshot["dialogue"] = [impl] { return impl->events->dialogue(); };
  I.snapshot["tasks"] = [impl] {
    json out = json::array();
    for (const task::Task* t : impl->agent->tasks().all()) out.push_back(EventCollector::task_row(*impl->agent, t->id()));
    return out;
  };
  for (const auto& pane : pane_table()) pane.install(*I.pane_ctx);
  I.server->set_snapshot([impl] {
    json hello = json::object();
    for (const auto& [key, fn] : impl->snapshot) hello[key] = fn();
    return hello;
  });
  I.server->add_pump_hook([impl] { impl->events->flush(*impl->server, *impl->agent); });
  I.server->add_message_handler("clock", [impl](const json& m) -> json {
    if (m.contains("paused")) {
      if (!m["paused"].is_boolean()) throw ParseError("clock: 'paused' must be true or false");
      impl->paused = m["paused"].get<bool>();
      if (!impl->paused) impl->steps_left = 0;
    }
    if (m.contains("steps")) {
      if (!m["steps"].is_number_unsigned() || m["steps"].get<std::uint64_t>() > 100000)
        throw ParseError("clock: 'steps' must be an integer in 0..100000");
      impl->paused = true;
      impl->steps_left += m["steps"].get<std::uint64_t>();
    }
    return {{"paused", impl->paused}, {"step", impl->agent->step_count()}, {"steps_left", impl->steps_left}};
  });
  I.snapshot["clock"] = [impl] { return json{{"paused", impl->paused}}; };
  // What the agent can do, so the panes offer only that: the actions its interpreter has
  // handlers for, and its body (a voxel body builds and digs; a robot has a camera and a base).
  interpreter::ActionRegistry& registry = I.voxel ? I.voxel->actions() : I.robot->actions();
  std::vector<std::string> actions = registry.names();  // names() leaves out the control actions
  for (const char* control : {"STOP", "RESUME", "UNDO"})
    if (registry.find(control)) actions.emplace_back(control);
  for (auto& a : actions) std::transform(a.begin(), a.end(), a.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  json capabilities = {{"actions", actions},
                       {"body", I.voxel ? "voxel" : "robot"},
                       {"camera", I.robot_world != nullptr},
                       {"scene", I.robot_world && I.robot_world->scene() != nullptr}};
  I.snapshot["capabilities"] = [capabilities] { return capabilities; };
  I.server->add_route("GET", "/api/info", [kind = I.kind, capabilities](const HttpRequest&) {
    return json_response({{"agent", kind}, {"capabilities", capabilities}});
  });
  install_extensions(*I.server, I.server->config(), dm);
}

DashboardApp::~DashboardApp() {
  if (impl_->server) impl_->server->stop();
}

void DashboardApp::start() { impl_->server->start(); }
void DashboardApp::stop() { impl_->server->stop(); }

void DashboardApp::step() {
  auto& I = *impl_;
  if (!I.paused || I.steps_left > 0) {
    if (I.paused) --I.steps_left;
    I.agent->step();
  }
  I.server->pump();
}

Agent& DashboardApp::agent() { return *impl_->agent; }
DashboardServer& DashboardApp::server() { return *impl_->server; }
const std::string& DashboardApp::agent_kind() const { return impl_->kind; }

std::string DashboardApp::url() const {
  const auto& c = impl_->server->config();
  std::string host = c.host == "0.0.0.0" ? "127.0.0.1" : c.host;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  std::string u = "http://" + host + ":" + std::to_string(impl_->server->port()) + "/";
  if (!c.token.empty()) u += "?token=" + c.token;
  return u;
}

}  // namespace droidlet::dashboard
