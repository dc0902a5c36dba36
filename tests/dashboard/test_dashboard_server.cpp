#include <catch2/catch.hpp>

#include "dashboard/loopback_client.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/dashboard/dashboard_server.hpp"

using namespace droidlet;
using namespace droidlet::dashboard;
using namespace dashboard_test;
using json = nlohmann::json;

namespace {
DashboardConfig any_port(std::string token = "") {
  DashboardConfig c;
  c.port = 0;
  c.token = std::move(token);
  return c;
}
}  // namespace

TEST_CASE("the page and its pane modules are served from the library", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  server.start();
  REQUIRE(server.port() > 0);
  Reply index = http_request(server.port(), "GET", "/");
  CHECK(index.status == 200);
  CHECK(index.content_type.find("text/html") == 0);
  CHECK(index.body.find("dashboard.js") != std::string::npos);
  Reply js = http_request(server.port(), "GET", "/dashboard.js");
  CHECK(js.status == 200);
  CHECK(js.content_type.find("text/javascript") == 0);
  Reply panes = http_request(server.port(), "GET", "/api/panes");
  REQUIRE(panes.status == 200);
  auto list = json::parse(panes.body)["panes"];
  CHECK(std::find(list.begin(), list.end(), "panes/chat.js") != list.end());
  CHECK(http_request(server.port(), "GET", "/no/such/file.js").status == 404);
  server.stop();
}

TEST_CASE("path traversal is refused whether plain or percent-encoded", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  server.start();
  for (const char* target : {"/../etc/passwd", "/%2e%2e/etc/passwd", "/panes/..%2f..%2fdashboard_server.cpp",
                             "/panes/%2E%2E/index.html", "/./index.html", "/a\\..\\b"}) {
    INFO(target);
    CHECK(http_request(server.port(), "GET", target).status == 400);
  }
  CHECK(http_request(server.port(), "GET", "/index.html").status == 200);
}

TEST_CASE("with a token every request and upgrade must carry it", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port("s3cret"));
  server.start();
  CHECK(http_request(server.port(), "GET", "/").status == 401);
  CHECK(http_request(server.port(), "GET", "/?token=wrong").status == 401);
  CHECK(http_request(server.port(), "GET", "/api/panes", "", "Bearer nope").status == 401);
  CHECK(http_request(server.port(), "GET", "/?token=s3cret").status == 200);
  CHECK(http_request(server.port(), "GET", "/api/panes", "", "Bearer s3cret").status == 200);
  WsClient refused(server.port(), "/ws");
  CHECK_FALSE(refused.ok());
  CHECK(refused.handshake_status() == 401);
  AgentThread pump([&] { server.pump(); });
  WsClient accepted(server.port(), "/ws?token=s3cret");
  REQUIRE(accepted.ok());
  CHECK(accepted.read_json()["type"] == "hello");
}

TEST_CASE("binding off loopback without a token is a configuration error", "[dashboard]") {
  Agent agent;
  DashboardConfig c = any_port();
  c.host = "0.0.0.0";
  CHECK_THROWS_AS(DashboardServer(agent, c), ConfigError);
  CHECK_THROWS_WITH(DashboardServer(agent, c), Catch::Contains("needs a token"));
  c.token = "t";
  CHECK_NOTHROW(DashboardServer(agent, c));
  CHECK(is_loopback_host("127.0.0.1"));
  CHECK(is_loopback_host("localhost"));
  CHECK(is_loopback_host("::1"));
  CHECK_FALSE(is_loopback_host("0.0.0.0"));
  CHECK_FALSE(is_loopback_host("192.168.1.4"));
  DashboardConfig bad = any_port();
  bad.port = 70000;
  CHECK_THROWS_WITH(DashboardServer(agent, bad), Catch::Contains("dashboard.port"));
}

TEST_CASE("a WebSocket gets a hello with the snapshot, then broadcasts", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  server.set_snapshot([] { return json{{"agent", "test"}, {"answer", 42}}; });
  server.start();
  AgentThread pump([&] { server.pump(); });
  WsClient ws(server.port());
  REQUIRE(ws.ok());
  json hello = ws.read_json();
  CHECK(hello["type"] == "hello");
  CHECK(hello["answer"] == 42);
  CHECK(server.client_count() == 1);
  server.broadcast({{"type", "chat"}, {"text", "hi"}});
  json chat = ws.read_json();
  CHECK(chat["type"] == "chat");
  CHECK(chat["text"] == "hi");
}

TEST_CASE("bad JSON, a missing type and an unknown type get errors and the connection stays", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  server.add_message_handler("chat", [](const json&) { return json{{"ok", true}}; });
  server.start();
  AgentThread pump([&] { server.pump(); });
  WsClient ws(server.port());
  REQUIRE(ws.ok());
  REQUIRE(ws.read_json()["type"] == "hello");
  ws.send(std::string("{not json"));
  json e1 = ws.read_json();
  CHECK(e1["type"] == "error");
  CHECK_THAT(e1["error"].get<std::string>(), Catch::StartsWith("bad JSON: at byte"));
  ws.send(json::array({1, 2}));
  CHECK(ws.read_json()["error"] == "a message must be a JSON object");
  ws.send(json{{"text", "no type"}});
  CHECK(ws.read_json()["error"] == "a message needs a string 'type'");
  ws.send(json{{"type", "frobnicate"}});
  json e4 = ws.read_json();
  CHECK(e4["type"] == "error");
  CHECK_THAT(e4["error"].get<std::string>(), Catch::Contains("unknown message type 'frobnicate'") && Catch::Contains("chat"));
  ws.send(json{{"type", "ping"}, {"n", 7}});
  json pong = ws.read_json();
  CHECK(pong["type"] == "pong");
  CHECK(pong["n"] == 7);
}

TEST_CASE("message handlers run on the agent thread and their replies carry the request id", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  std::thread::id handler_thread;
  server.add_message_handler("echo", [&](const json& m) {
    handler_thread = std::this_thread::get_id();
    return json{{"said", m["text"]}};
  });
  server.add_message_handler("boom", [](const json&) -> json { throw ParseError("no good"); });
  server.add_agent_route("GET", "/api/steps", [&](const HttpRequest& r) {
    return json_response({{"steps", agent.step_count()}, {"q", query_param(r.query, "q")}});
  });
  server.add_route("POST", "/api/io", [](const HttpRequest& r) { return json_response({{"len", r.body.size()}}, 201); });
  server.start();
  std::thread::id pump_thread;
  {
    AgentThread pump([&] { server.pump(); });
    pump_thread = pump.id();
    WsClient ws(server.port());
    REQUIRE(ws.ok());
    REQUIRE(ws.read_json()["type"] == "hello");
    ws.send(json{{"type", "echo"}, {"text", "hello"}, {"id", 5}});
    json r = ws.read_json();
    CHECK(r["type"] == "echo_reply");
    CHECK(r["said"] == "hello");
    CHECK(r["id"] == 5);
    ws.send(json{{"type", "boom"}});
    json e = ws.read_json();
    CHECK(e["type"] == "error");
    CHECK(e["error"] == "boom: no good");
    Reply steps = http_request(server.port(), "GET", "/api/steps?q=a%20b");
    REQUIRE(steps.status == 200);
    CHECK(json::parse(steps.body)["q"] == "a b");
    Reply io = http_request(server.port(), "POST", "/api/io", "abcd");
    CHECK(io.status == 201);
    CHECK(json::parse(io.body)["len"] == 4);
  }
  CHECK(handler_thread == pump_thread);
}

TEST_CASE("an oversized message closes the connection with 1009, an oversized body gets 413", "[dashboard]") {
  Agent agent;
  DashboardConfig c = any_port();
  c.max_message_bytes = 2048;
  DashboardServer server(agent, c);
  server.start();
  AgentThread pump([&] { server.pump(); });
  WsClient ws(server.port());
  REQUIRE(ws.ok());
  REQUIRE(ws.read_json()["type"] == "hello");
  const bool sent = ws.send(json{{"type", "ping"}, {"pad", std::string(4096, 'x')}}.dump());
  CHECK_FALSE(ws.read().has_value());
  // The server fails the connection with 1009 without reading the rest of the frame, so TCP may
  // reset the socket before the client has read the close frame, or even before the client's
  // write finished (then the write fails and Beast aborts every later read): either way it is
  // closed, never left open or answered.
  INFO("sent " << sent << ", close code " << ws.close_code() << ", last error: " << ws.last_error().message());
  CHECK((ws.close_code() == 1009 || ws.last_error() == boost::asio::error::connection_reset ||
         (!sent && ws.last_error() == boost::asio::error::operation_aborted)));
  CHECK(http_request(server.port(), "POST", "/api/panes", std::string(4096, 'y')).status == 413);
  // Other browsers are unaffected.
  WsClient other(server.port());
  REQUIRE(other.ok());
  CHECK(other.read_json()["type"] == "hello");
}

TEST_CASE("a message nested 150,000 deep gets an error naming the depth, and the server stays up", "[dashboard][reliability]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  server.start();
  AgentThread pump([&] { server.pump(); });
  WsClient ws(server.port());
  REQUIRE(ws.ok());
  REQUIRE(ws.read_json()["type"] == "hello");
  const std::size_t depth = 150000;
  ws.send(R"({"type":"ping","id":)" + std::string(depth, '[') + std::string(depth, ']') + "}");
  json e = ws.read_json();
  CHECK(e["type"] == "error");
  CHECK_THAT(e["error"].get<std::string>(), Catch::Contains("id") && Catch::Contains("nested deeper than 64 levels"));
  ws.send(json{{"type", "ping"}, {"id", json::array({json::array({1})})}});
  CHECK(ws.read_json()["type"] == "pong");
  // Deeper than the limit, but well inside it, is fine.
  CHECK(http_request(server.port(), "GET", "/api/panes").status == 200);
}

TEST_CASE("a page of another origin cannot open the WebSocket or change state", "[dashboard][reliability]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  int posts = 0;
  server.add_route("POST", "/api/act", [&](const HttpRequest&) {
    ++posts;
    return json_response({{"done", true}});
  });
  server.start();
  AgentThread pump([&] { server.pump(); });
  const std::string self = "http://127.0.0.1:" + std::to_string(server.port());
  const std::string host = "127.0.0.1:" + std::to_string(server.port());
  WsClient foreign(server.port(), "/ws", "http://evil.example");
  CHECK_FALSE(foreign.ok());
  CHECK(foreign.handshake_status() == 403);
  WsClient null_origin(server.port(), "/ws", "null");
  CHECK_FALSE(null_origin.ok());
  WsClient own(server.port(), "/ws", self, host);
  REQUIRE(own.ok());
  CHECK(own.read_json()["type"] == "hello");
  // A cross-site form's POST (text/plain, no preflight) and a foreign Origin are refused.
  CHECK(http_request_with(server.port(), "POST", "/api/act", "{}", {{"Content-Type", "text/plain"}}).status == 415);
  CHECK(http_request_with(server.port(), "POST", "/api/act", "a=1", {{"Content-Type", "application/x-www-form-urlencoded"}}).status == 415);
  CHECK(http_request_with(server.port(), "POST", "/api/act", "", {}).status == 415);
  CHECK(http_request_with(server.port(), "POST", "/api/act", "{}",
                          {{"Content-Type", "application/json"}, {"Origin", "http://evil.example"}})
            .status == 403);
  CHECK(posts == 0);
  CHECK(http_request_with(server.port(), "POST", "/api/act", "{}",
                          {{"Content-Type", "application/json; charset=utf-8"}, {"Origin", self}, {"Host", host}})
            .status == 200);
  CHECK(http_request(server.port(), "POST", "/api/act", "{}").status == 200);  // curl-like: no Origin
  CHECK(posts == 2);
}

TEST_CASE("only the bound host names are accepted in Host (no DNS rebinding)", "[dashboard][reliability]") {
  Agent agent;
  DashboardConfig c = any_port();
  c.allowed_hosts = {"robot.local"};
  DashboardServer server(agent, c);
  server.start();
  const std::string port = ":" + std::to_string(server.port());
  auto get = [&](const std::string& host) { return http_request_with(server.port(), "GET", "/api/panes", "", {{"Host", host}}).status; };
  CHECK(get("127.0.0.1" + port) == 200);
  CHECK(get("localhost" + port) == 200);
  CHECK(get("LOCALHOST") == 200);
  CHECK(get("[::1]" + port) == 200);
  CHECK(get("robot.local" + port) == 200);
  CHECK(get("evil.example" + port) == 403);
  CHECK(get("127.0.0.1.evil.example") == 403);
  Reply r = http_request_with(server.port(), "GET", "/api/panes", "", {{"Host", "evil.example"}});
  CHECK_THAT(r.body, Catch::Contains("DNS rebinding"));
  WsClient ws(server.port(), "/ws", "", "evil.example" + port);
  CHECK_FALSE(ws.ok());
}

TEST_CASE("the bearer scheme is case-insensitive and a non-UTF-8 path gets 400", "[dashboard][reliability]") {
  Agent agent;
  DashboardServer server(agent, any_port("s3cret"));
  server.start();
  CHECK(http_request(server.port(), "GET", "/api/panes", "", "bearer s3cret").status == 200);
  CHECK(http_request(server.port(), "GET", "/api/panes", "", "BEARER s3cret").status == 200);
  CHECK(http_request(server.port(), "GET", "/api/panes", "", "Basic s3cret").status == 401);
  Reply bad = http_request(server.port(), "GET", "/%FF?token=s3cret");
  CHECK(bad.status == 400);
  CHECK_NOTHROW(json::parse(bad.body));
  Reply missing = http_request(server.port(), "GET", "/%C3%A9t%C3%A9?token=s3cret");  // valid UTF-8, unknown
  CHECK(missing.status == 404);
  CHECK_NOTHROW(json::parse(missing.body));
}

TEST_CASE("query_param decodes and finds keys", "[dashboard]") {
  CHECK(query_param("a=1&token=x%20y&b", "token") == "x y");
  CHECK(query_param("a=1&b", "b").empty());
  CHECK(query_param("", "a").empty());
  CHECK(query_param("q=red+cube", "q") == "red cube");
}

TEST_CASE("the latest frame is kept for the camera pane", "[dashboard]") {
  Agent agent;
  DashboardServer server(agent, any_port());
  CHECK(server.latest_frame_png().empty());
  server.set_frame_png("\x89PNG...");
  CHECK(server.latest_frame_png() == "\x89PNG...");
}
