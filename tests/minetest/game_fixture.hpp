#pragma once
// A minetestserver of the test's own, on free loopback ports inside a private network namespace.
#include <catch2/catch.hpp>

#include <memory>

#include "droidlet/agents/minetest_backend.hpp"
#include "droidlet/minetest/server.hpp"
#include "minetest/private_net.hpp"

namespace droidlet::test {

/// Starts a server for one test (stopped by the destructor); REQUIREs that it can.
inline std::unique_ptr<minetest::MinetestServer> start_game_server() {
  const std::string why = enter_private_network();
  INFO(why);
  REQUIRE(why.empty());
  INFO("the game server is missing: install the Debian package minetest-server (./droidlet installs its PACKAGES)");
  REQUIRE_FALSE(minetest::find_server_program().empty());
  minetest::MinetestServer::Config c;
  c.port = agents::free_loopback_port(true);
  c.bridge_port = agents::free_loopback_port(false);
  auto s = std::make_unique<minetest::MinetestServer>(c);
  s->start();
  return s;
}

}  // namespace droidlet::test
