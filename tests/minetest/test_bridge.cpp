#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "droidlet/minetest/bridge.hpp"
#include "minetest/game_fixture.hpp"

using namespace droidlet;
using minetest::BridgeConnection;
using nlohmann::json;

namespace {
std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("bridge: one request line with many commands gets one reply line, in order", "[minetest][server]") {
  auto server = test::start_game_server();
  BridgeConnection c;
  REQUIRE(c.connect("127.0.0.1", server->config().bridge_port, 2));
  REQUIRE(c.send({{"id", 7}, {"cmds", {{{"op", "ping"}}, {{"op", "nonsense"}}, {{"op", "dig"}, {"pos", {0, 200, 0}}}}}}));
  auto r = c.receive(5);
  REQUIRE(r);
  CHECK((*r)["id"] == 7);
  REQUIRE((*r)["results"].size() == 3);
  CHECK((*r)["results"][0]["ok"] == true);
  CHECK((*r)["results"][1]["error"].get<std::string>().find("unknown op 'nonsense'") != std::string::npos);
  CHECK((*r)["results"][2]["ok"] == false);
}

TEST_CASE("bridge: malformed and oversized lines are refused with a log line, and the connection goes on", "[minetest][server]") {
  auto server = test::start_game_server();
  BridgeConnection c;
  REQUIRE(c.connect("127.0.0.1", server->config().bridge_port, 2));
  REQUIRE(c.send(json("not an object")));
  auto r = c.receive(5);
  REQUIRE(r);
  CHECK((*r)["error"].get<std::string>().find("malformed") != std::string::npos);
  REQUIRE(c.send({{"id", 1}, {"cmds", std::string(2'000'000, 'x')}}));  // > the mod's 1 MiB limit
  r = c.receive(10);
  REQUIRE(r);
  CHECK((*r)["error"].get<std::string>().find("too long") != std::string::npos);
  REQUIRE(c.send({{"id", 2}, {"cmds", {{{"op", "ping"}}}}}));
  r = c.receive(5);
  REQUIRE(r);
  CHECK((*r)["id"] == 2);
  server->stop();
  const std::string log = read_all(server->log_file());
  CHECK(log.find("[droidlet_bridge] rejected a malformed line") != std::string::npos);
  CHECK(log.find("[droidlet_bridge] rejected a line of") != std::string::npos);
}

TEST_CASE("bridge: the mod listens on 127.0.0.1 only", "[minetest][server]") {
  auto server = test::start_game_server();
  // /proc/net/tcp lists local_address as hex IP:port; 0100007F is 127.0.0.1, state 0A is LISTEN.
  char port_hex[8];
  std::snprintf(port_hex, sizeof port_hex, "%04X", server->config().bridge_port);
  std::ifstream tcp("/proc/net/tcp");
  bool found = false;
  for (std::string line; std::getline(tcp, line);) {
    std::istringstream ls(line);
    std::string sl, local, remote, state;
    ls >> sl >> local >> remote >> state;
    if (state != "0A" || local.size() < 5 || local.substr(local.size() - 4) != port_hex) continue;
    found = true;
    CHECK(local.substr(0, 8) == "0100007F");
  }
  CHECK(found);
  std::ifstream tcp6("/proc/net/tcp6");
  for (std::string line; std::getline(tcp6, line);) CHECK(line.find(std::string(":") + port_hex + " ") == std::string::npos);
}

TEST_CASE("bridge: the client refuses addresses off the machine", "[minetest]") {
  BridgeConnection c;
  CHECK_FALSE(c.connect("10.1.2.3", 30100, 0.1));
  CHECK(c.last_error().find("loopback") != std::string::npos);
  CHECK_FALSE(c.connect("example", 30100, 0.1));
}
