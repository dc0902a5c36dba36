#include <catch2/catch.hpp>

#include "droidlet/minetest/bridge.hpp"
#include "minetest/game_fixture.hpp"

using namespace droidlet;

TEST_CASE("server: starts in a fresh world with the mod trusted, stops, and starts again on the same world", "[minetest][server]") {
  auto server = test::start_game_server();
  REQUIRE(server->running());
  const auto world = server->world_dir();
  CHECK(std::filesystem::exists(world / "worldmods" / "droidlet_bridge" / "init.lua"));
  server->kill();
  CHECK_FALSE(server->running());
  minetest::BridgeConnection c;
  CHECK_FALSE(c.connect("127.0.0.1", server->config().bridge_port, 0.2));
  server->start();
  CHECK(c.connect("127.0.0.1", server->config().bridge_port, 1));
  server.reset();
  CHECK_FALSE(std::filesystem::exists(world));  // a temporary world goes with the server
}

TEST_CASE("server: a missing program is named", "[minetest]") {
  minetest::MinetestServer::Config c;
  c.program = "/nonexistent/minetestserver";
  c.bridge_port = agents::free_loopback_port(false);
  minetest::MinetestServer s(c);
  CHECK_THROWS_WITH(s.start(), Catch::Contains("exited during start") || Catch::Contains("minetestserver"));
}
