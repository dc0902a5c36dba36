#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "dashboard/loopback_client.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/dashboard/dashboard_app.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"

using namespace droidlet;
using namespace droidlet::dashboard;
using namespace dashboard_test;
using json = nlohmann::json;

namespace {
DashboardConfig any_port() {
  DashboardConfig c;
  c.port = 0;
  return c;
}

int start(DashboardApp& app) {
  app.start();
  return app.server().port();
}

// An app of `options` on a free port, a thread stepping it, and a WebSocket that had its hello.
struct Connected {
  explicit Connected(DashboardAppOptions options = {}) : app(std::move(options), any_port()) {
    REQUIRE(ws.ok());
    hello = ws.read_until("hello");
    REQUIRE(hello.is_object());
  }
  DashboardApp app;
  int port = start(app);
  AgentThread loop{[this] { app.step(); }};
  WsClient ws{port};
  json hello;
};
}  // namespace

TEST_CASE("a voxel app's hello has the world, memory and conversation", "[dashboard]") {
  Connected c;
  CHECK(c.app.agent_kind() == "voxel");
  CHECK(c.app.url() == "http://127.0.0.1:" + std::to_string(c.port) + "/");
  const json& hello = c.hello;
  CHECK(hello["agent"] == "voxel");
  CHECK(hello["speaker"] == "you");
  std::size_t red = 0;
  for (const auto& b : hello["voxels"]["blocks"]) red += b[3].get<std::string>().find("red") != std::string::npos;
  CHECK(red == 27);  // the 3x3x3 red cube
  bool self = false, player = false;
  for (const auto& r : hello["memory"]) {
    self = self || r["kind"] == "self";
    player = player || (r["kind"] == "player" && r["name"] == "you");
  }
  CHECK(self);
  CHECK(player);
  CHECK(hello["tasks"].is_array());
  CHECK(hello["timeline"].is_array());
}

TEST_CASE("a chat from the browser gets a reply, a logical form, tasks and new blocks", "[dashboard]") {
  Connected c;
  WsClient& ws = c.ws;
  ws.send(json{{"type", "chat"}, {"text", "build a red cube"}, {"id", 1}});
  json ack = ws.read_until("chat_reply");
  CHECK(ack["ok"] == true);
  CHECK(ack["id"] == 1);
  bool echoed = false, replied = false, parsed = false, task = false;
  std::size_t new_red = 0;
  for (int i = 0; i < 20000 && !(echoed && replied && parsed && task && new_red >= 8); ++i) {
    json m = ws.read_json();
    if (m.is_null()) break;
    const std::string type = m.value("type", "");
    if (type == "chat" && m["speaker"] == "you" && m["text"] == "build a red cube") echoed = true;
    if (type == "chat" && m["speaker"] == "agent" && echoed) replied = true;
    if (type == "logical_form" && m["chat"] == "build a red cube") parsed = m["logical_form"].contains("dialogue_type");
    if (type == "task") task = true;
    if (type == "voxels")
      for (const auto& b : m["blocks"]) new_red += b[3].get<std::string>().find("red") != std::string::npos;
  }
  CHECK(echoed);
  CHECK(replied);
  CHECK(parsed);
  CHECK(task);
  CHECK(new_red >= 8);
}

TEST_CASE("memory changes arrive as rows, the memory API searches and shows a node's details", "[dashboard]") {
  Connected c;
  WsClient& ws = c.ws;
  const int port = c.port;
  // The cow walks: its node's new position comes as a memory message with its row.
  json mem = ws.read_until("memory", 20000, [](const json& m) { return !m["nodes"].empty(); });
  REQUIRE(mem.is_object());
  CHECK(mem["nodes"][0].contains("kind"));
  CHECK(mem["nodes"][0].contains("tags"));
  Reply found = http_request(port, "GET", "/api/memory?q=cube");
  REQUIRE(found.status == 200);
  json rows = json::parse(found.body)["rows"];
  REQUIRE_FALSE(rows.empty());
  auto id = rows[0]["id"].get<std::int64_t>();
  Reply d = http_request(port, "GET", "/api/memory/node?id=" + std::to_string(id));
  REQUIRE(d.status == 200);
  json details = json::parse(d.body);
  CHECK(details["node"]["id"] == id);
  CHECK(details["triples"].is_array());
  CHECK_FALSE(details["triples"].empty());
  CHECK(details["archives"].is_array());
  CHECK(http_request(port, "GET", "/api/memory/node?id=999999").status == 404);
  CHECK(http_request(port, "GET", "/api/memory/node?id=x").status == 400);
  ws.send(json{{"type", "query_memory"}, {"q", "tower"}});
  json q = ws.read_until("query_memory_reply");
  CHECK(q["total"].get<int>() >= 1);
}

TEST_CASE("teleop moves the voxel body, stop and resume answer", "[dashboard]") {
  Connected c;
  WsClient& ws = c.ws;
  ws.send(json{{"type", "teleop"}, {"command", "forward"}});
  json r = ws.read_until("teleop_reply");
  CHECK(r["ok"] == true);
  CHECK(r["to"] == json::array({0, 63, 1}));  // yaw 0 faces +z
  ws.send(json{{"type", "teleop"}, {"command", "moonwalk"}});
  json e = ws.read_until("error");
  CHECK_THAT(e["error"].get<std::string>(), Catch::Contains("unknown teleop command 'moonwalk'"));
  ws.send(json{{"type", "stop"}});
  CHECK(ws.read_until("stop_reply").contains("paused"));
  ws.send(json{{"type", "resume"}});
  CHECK(ws.read_until("resume_reply").contains("resumed"));
  ws.send(json{{"type", "chat"}, {"text", ""}});
  CHECK_THAT(ws.read_until("error")["error"].get<std::string>(), Catch::Contains("text must be"));
}

TEST_CASE("a robot app sends camera frames with detections, the PNG is served", "[dashboard]") {
  DashboardAppOptions o;
  o.agent = "locobot";
  Connected c(o);
  WsClient& ws = c.ws;
  const int port = c.port;
  const json& hello = c.hello;
  CHECK(hello["camera"] == true);
  CHECK_FALSE(hello.contains("voxels"));
  json frame = ws.read_until("frame");
  REQUIRE(frame.is_object());
  CHECK(frame["width"] == 320);
  CHECK(frame["pose"].contains("yaw"));
  REQUIRE_FALSE(frame["detections"].empty());
  for (const auto& d : frame["detections"]) {
    CHECK(d["label"].get<std::string>().rfind(d["kind"].get<std::string>(), 0) == 0);  // names its kind
    CHECK((d["kind"] == "detected_object" || d["kind"] == "attention" || d["kind"] == "human_pose"));
  }
  Reply png = http_request(port, "GET", "/api/frame.png?id=1");
  REQUIRE(png.status == 200);
  CHECK(png.content_type == "image/png");
  CHECK(png.body.substr(1, 3) == "PNG");
  CHECK(http_request(port, "GET", "/api/depth.png").status == 200);
}

// The locobot world has a person in view; no pose or face module runs, so the pane must not show
// a skeleton or a face for them (the simulator's body is not a percept). A pose node that a pose
// module would write does show, with its stored keypoints.
TEST_CASE("the camera pane draws only what perception wrote into memory", "[dashboard]") {
  DashboardAppOptions o;
  o.agent = "locobot";
  DashboardApp app(std::move(o), any_port());
  Agent& agent = app.agent();
  REQUIRE(agent.memory());
  memory::Memory& mem = *agent.memory();
  bool pose_written = GENERATE(false, true);
  memory::NodeId pose_id = 0;
  if (pose_written) {
    memory::HumanPoseNode pose;
    pose.keypoints.resize(17, 3);
    for (int r = 0; r < 17; ++r) pose.keypoints.row(r) << 100.0f + 3.0f * r, 50.0f + 8.0f * r, 0.9f;
    mem.set_time(agent.now());
    pose_id = mem.add(pose);
  }
  const int port = start(app);
  // A pose module rewrites its node every step; so does this loop (on the agent thread).
  json people;
  {
    AgentThread loop{[&] {
      if (pose_id) {
        mem.set_time(agent.now());
        mem.update_node(*mem.get_node(pose_id));
      }
      app.step();
    }};
    WsClient ws{port};
    REQUIRE(ws.ok());
    REQUIRE(ws.read_until("hello").is_object());
    json frame = ws.read_until("frame");
    REQUIRE(frame.is_object());
    people = ws.read_until("frame");  // a later frame: the simulated person is perceived by now
  }  // the loop stops: memory may be read here
  bool person = false;
  for (auto id : mem.nodes_of_kind(memory::NodeKind::kPlayer))
    if (auto n = mem.get_node(id); n && n->ref_type == "human") person = true;
  CHECK(person);  // the person was perceived (a player node), so their absence below is not vacuous
  std::size_t poses = 0;
  for (const auto& d : people["detections"]) {
    CHECK_FALSE(d.contains("face"));
    if (d["kind"] != "human_pose") {
      CHECK_FALSE(d.contains("keypoints"));
      continue;
    }
    ++poses;
    REQUIRE(d["keypoints"].size() == 17);
    CHECK(d["keypoints"][0][0].get<double>() == Approx(100));
    CHECK(d["keypoints"][16][1].get<double>() == Approx(178));
    CHECK(d["keypoints"][0][2].get<double>() == Approx(0.9));
    CHECK(d["box"] == json::array({100.0, 50.0, 148.0, 178.0}));
  }
  CHECK(poses == (pose_written ? 1u : 0u));
}

TEST_CASE("an unknown agent kind or a scenario for another agent is a configuration error", "[dashboard]") {
  DashboardAppOptions o;
  o.agent = "toaster";
  CHECK_THROWS_WITH(DashboardApp(o, any_port()), Catch::Contains("unknown agent kind 'toaster'"));
  DashboardAppOptions s;
  s.agent = "locobot";
  s.scenario = std::string(DROIDLET_SOURCE_DIR) + "/tests/dashboard/browser/data/chair_world.json";
  CHECK_THROWS_WITH(DashboardApp(s, any_port()), Catch::Contains("is for the voxel agent"));
}

TEST_CASE("the browser's clock pauses the agent and single-steps it exactly", "[dashboard]") {
  Connected c;
  WsClient& ws = c.ws;
  ws.send(json{{"type", "clock"}, {"paused", true}});
  json r = ws.read_until("clock_reply");
  REQUIRE(r["paused"] == true);
  const auto held = r["step"].get<std::uint64_t>();
  // Paused: the loop keeps serving the browser but the agent does not step.
  for (int i = 0; i < 5; ++i) {
    ws.send(json{{"type", "clock"}});
    CHECK(ws.read_until("clock_reply")["step"] == held);
  }
  ws.send(json{{"type", "clock"}, {"steps", 3}});
  CHECK(ws.read_until("clock_reply")["steps_left"] == 3);
  json now;
  for (int i = 0; i < 200; ++i) {  // bounded: three steps come within a few loop turns
    ws.send(json{{"type", "clock"}});
    now = ws.read_until("clock_reply");
    if (now["steps_left"] == 0) break;
  }
  CHECK(now["step"] == held + 3);
  ws.send(json{{"type", "clock"}});
  CHECK(ws.read_until("clock_reply")["step"] == held + 3);
  ws.send(json{{"type", "clock"}, {"paused", "yes"}});
  CHECK_THAT(ws.read_until("error")["error"].get<std::string>(), Catch::Contains("'paused' must be true or false"));
  ws.send(json{{"type", "clock"}, {"steps", -1}});
  CHECK_THAT(ws.read_until("error")["error"].get<std::string>(), Catch::Contains("'steps' must be an integer"));
  ws.send(json{{"type", "clock"}, {"paused", false}});
  CHECK(ws.read_until("clock_reply")["paused"] == false);
}

TEST_CASE("a habitat app without a scenario is the apartment, with its walls on the map", "[dashboard]") {
  DashboardAppOptions o;
  o.agent = "habitat";
  Connected c(o);
  const json& hello = c.hello;
  CHECK(hello["capabilities"]["scene"] == true);
  CHECK(hello["capabilities"]["body"] == "robot");
  CHECK(hello["floor"]["bounds"] == json::parse("[[-4, -3], [4, 3]]"));
  const json& walls = hello["floor"]["walls"];
  const std::string cells = walls["cells"].get<std::string>();
  const double cell = walls["cell"].get<double>();
  const int width = walls["width"].get<int>();
  auto at = [&](double x, double z) {
    return cells[static_cast<std::size_t>(std::floor((z + 3) / cell)) * width + static_cast<std::size_t>(std::floor((x + 4) / cell))];
  };
  CHECK(at(0.0, -2.0) == '2');  // the inner wall
  CHECK(at(0.0, 1.0) == '0');   // its doorway
  CHECK(at(2.0, 0.0) == '0');   // the east room's floor
  CHECK(at(2.0, -1.5) == '2');  // the table
}

TEST_CASE("the app's capabilities are the agent's handlers and body", "[dashboard]") {
  DashboardAppOptions o;
  o.agent = "locobot";
  Connected c(o);
  const json info = json::parse(http_request(c.port, "GET", "/api/info").body);
  const auto actions = info["capabilities"]["actions"].get<std::vector<std::string>>();
  CHECK(info["capabilities"]["body"] == "robot");
  CHECK(std::find(actions.begin(), actions.end(), "get") != actions.end());
  CHECK(std::find(actions.begin(), actions.end(), "stop") != actions.end());
  CHECK(std::find(actions.begin(), actions.end(), "build") == actions.end());
  CHECK(std::find(actions.begin(), actions.end(), "dig") == actions.end());
}

TEST_CASE("a voxel app's hello lists the holes dug into the ground", "[dashboard]") {
  // A world with a 1 x 2 x 1 hole carved into the ground (top 62) at x 3, z -2.
  const auto path = std::filesystem::temp_directory_path() / ("dashboard_holes_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream f(path);
    f << R"({"name": "holes", "agent": "voxel", "seed": 0, "events": [],
             "world": {"blocks": [{"from": [3, 61, -2], "to": [3, 62, -2], "block": "air"}],
                       "agent": {"at": [0, 63, 0], "yaw": 0}}})";
  }
  DashboardAppOptions o;
  o.scenario = path.string();
  Connected c(o);
  std::filesystem::remove(path);
  const json& holes = c.hello["voxels"]["holes"];
  CHECK(holes.size() == 2);
  CHECK(std::find(holes.begin(), holes.end(), json::array({3, 62, -2})) != holes.end());
  CHECK(std::find(holes.begin(), holes.end(), json::array({3, 61, -2})) != holes.end());
}
