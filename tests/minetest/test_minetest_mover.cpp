#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "droidlet/minetest/bridge.hpp"
#include "droidlet/minetest/frame.hpp"
#include "droidlet/minetest/minetest_mover.hpp"
#include "droidlet/runtime/agent.hpp"
#include "minetest/game_fixture.hpp"

using namespace droidlet;
using namespace droidlet::lowlevel;
using minetest::MinetestMover;
using nlohmann::json;
using V = Eigen::Vector3i;

namespace {
struct Rig {
  std::unique_ptr<minetest::MinetestServer> server = test::start_game_server();
  Agent agent;
  MinetestMover* body = nullptr;
  explicit Rig(MinetestMover::Config c = {}) {
    c.port = server->config().bridge_port;
    c.bounds_min = {-8, 58, -8};
    c.bounds_max = {7, 70, 7};
    c.ground_top = 62;
    auto b = std::make_unique<MinetestMover>(c);
    body = b.get();
    // a ground of dirt up to y = 62, written straight into the game
    body->request(json::array({{{"op", "fill"}, {"p1", {-7, 58, -8}}, {"p2", {8, 62, 7}}, {"block", "dirt"}}}));
    body->refresh_cache();
    agent.set_mover(std::move(b));
  }
  Observation observe() { return body->observe(agent.context()); }
  CommandState poll(MoveHandle h) const { return body->poll(h); }
  // the node the game itself holds at one of our cells (a second connection, not the cache)
  std::string game_node(const V& cell) {
    minetest::BridgeConnection c;
    REQUIRE(c.connect("127.0.0.1", server->config().bridge_port, 2));
    const V n = minetest::to_game_node(cell);
    REQUIRE(c.send({{"id", 1}, {"cmds", {{{"op", "read_box"}, {"p1", {n.x(), n.y(), n.z()}}, {"p2", {n.x(), n.y(), n.z()}}}}}}));
    auto r = c.receive(5);
    REQUIRE(r);
    const json& res = (*r)["results"][0];
    return res["palette"][res["data"][0].get<int>()];
  }
};
}  // namespace

TEST_CASE("mover: the block cache is the game's map, read at connect", "[minetest][server]") {
  Rig r;
  REQUIRE(r.body->capabilities().voxel);
  auto view = r.body->voxel_view();
  REQUIRE(view);
  CHECK(view->block_at({0, 62, 0}) == "dirt");
  CHECK(view->block_at({0, 63, 0}) == "air");
  CHECK(r.body->read_box({-1, 62, -1}, {1, 63, 1}).size() == 9);
}

TEST_CASE("mover: a place is carried out in the next step's batch and is in the game's map", "[minetest][server]") {
  Rig r;
  auto h = r.body->place_block({2, 63, 1}, "red wool");
  auto lb = r.body->place_block({3, 63, 1}, "light blue wool");
  CHECK(r.poll(h).status == CommandStatus::kRunning);
  auto obs = r.observe();
  CHECK(r.poll(h).status == CommandStatus::kSucceeded);
  CHECK(r.poll(lb).status == CommandStatus::kRunning);  // one block change per step
  REQUIRE(obs.voxel_changes.size() == 1);
  CHECK(obs.voxel_changes[0].cell == V(2, 63, 1));
  CHECK(obs.voxel_changes[0].after == "red wool");
  CHECK(obs.voxel_changes[0].cause == "agent");
  r.observe();
  CHECK(r.poll(lb).status == CommandStatus::kSucceeded);
  CHECK(r.game_node({2, 63, 1}) == "red wool");
  CHECK(r.game_node({3, 63, 1}) == "light blue wool");
  CHECK(r.body->voxel_view()->block_at({2, 63, 1}) == "red wool");
  auto again = r.body->place_block({2, 63, 1}, "stone");
  r.observe();
  CHECK(r.poll(again).status == CommandStatus::kFailed);
  CHECK(r.poll(again).message.find("already holds red wool") != std::string::npos);
  auto rm = r.body->remove_block({2, 63, 1});
  r.observe();
  CHECK(r.poll(rm).status == CommandStatus::kSucceeded);
  CHECK(r.game_node({2, 63, 1}) == "air");
}

TEST_CASE("mover: steps to neighbouring free cells only, and the game entity follows", "[minetest][server]") {
  Rig r;
  r.body->place_block({1, 63, 0}, "stone");
  r.observe();
  auto into = r.body->step_to({1, 63, 0});
  r.observe();
  CHECK(r.poll(into).status == CommandStatus::kFailed);
  auto ok = r.body->step_to({0, 63, 1});
  auto far = r.body->step_to({5, 63, 5});
  auto obs = r.observe();
  CHECK(r.poll(ok).status == CommandStatus::kSucceeded);
  CHECK(r.body->cell() == V(0, 63, 1));
  REQUIRE(obs.self);
  CHECK(obs.self->position == Eigen::Vector3d(0, 63, 1));
  r.observe();
  CHECK(r.poll(far).status == CommandStatus::kFailed);
  auto look = r.body->set_look(1.0, 0.2);
  r.observe();
  r.observe();
  CHECK(r.poll(look).status == CommandStatus::kSucceeded);
  CHECK(r.body->yaw() == Approx(1.0).margin(1e-4));
}

TEST_CASE("mover: players, mobs and other clients' block changes come in as observations", "[minetest][server]") {
  Rig r;
  REQUIRE_FALSE(r.body->mob_types().empty());
  auto spawn = r.body->spawn_mob("cow", {3, 63, 3});
  r.body->queue_world_command({{"op", "set_player"}, {"name", "alice"}, {"pos", {-4, 62.5, 2}}, {"yaw", 0.5}});
  r.observe();
  CHECK(r.poll(spawn).status == CommandStatus::kSucceeded);
  auto obs = r.observe();
  bool cow = false, alice = false;
  for (const auto& e : obs.entities) {
    if (e.kind == "mob" && e.name == "cow") {
      cow = true;
      CHECK(e.position.isApprox(Eigen::Vector3d(3, 63, 3)));
    }
    if (e.kind == "player" && e.name == "alice") {
      alice = true;
      CHECK(e.position.isApprox(Eigen::Vector3d(4, 63, 2)));
      CHECK(e.yaw == Approx(0.5).margin(1e-4));
    }
  }
  CHECK(cow);
  CHECK(alice);
  // someone else edits the map: the change reaches this body's observation and cache
  minetest::BridgeConnection other;
  REQUIRE(other.connect("127.0.0.1", r.server->config().bridge_port, 2));
  const V n = minetest::to_game_node({-3, 63, -3});
  REQUIRE(other.send({{"id", 1}, {"cmds", {{{"op", "place"}, {"pos", {n.x(), n.y(), n.z()}}, {"block", "gold"}}}}}));
  REQUIRE(other.receive(5));
  bool seen = false;
  for (int i = 0; i < 5 && !seen; ++i)
    for (const auto& c : r.observe().voxel_changes) seen = seen || (c.cell == V(-3, 63, -3) && c.after == "gold");
  CHECK(seen);
  CHECK(r.body->voxel_view()->block_at({-3, 63, -3}) == "gold");
}

TEST_CASE("mover: an item lying in the game is picked up into the inventory, and dropped again", "[minetest][server]") {
  Rig r;
  auto none = r.body->pick_up({1, 63, 1});
  r.observe();
  CHECK(r.poll(none).status == CommandStatus::kFailed);  // nothing lies there yet
  const V n = minetest::to_game_node({1, 63, 1});
  r.body->request(json::array({{{"op", "add_item"}, {"pos", {n.x(), n.y(), n.z()}}, {"item", "gold"}, {"count", 3}}}));
  auto take = r.body->pick_up({1, 63, 1});
  r.observe();
  CHECK(r.poll(take).status == CommandStatus::kSucceeded);
  CHECK(r.body->inventory() == std::map<std::string, int>{{"gold", 3}});
  auto too_many = r.body->drop_item("gold", 5, {2, 63, 2});
  auto drop = r.body->drop_item("gold", 2, {2, 63, 2});
  r.observe();
  CHECK(r.poll(too_many).status == CommandStatus::kFailed);
  CHECK(r.poll(drop).status == CommandStatus::kSucceeded);
  CHECK(r.body->inventory() == std::map<std::string, int>{{"gold", 1}});
  const V d = minetest::to_game_node({2, 63, 2});
  json items = r.body->request(json::array({{{"op", "items"}, {"pos", {d.x(), d.y(), d.z()}}, {"r", 1.5}}}));
  REQUIRE(items[0]["items"].size() == 1);
  CHECK(items[0]["items"][0][0] == "gold");
  CHECK(items[0]["items"][0][1] == 2);
}

TEST_CASE("mover: the server killed mid-build is noticed within a second, said, and the build resumes when it is back",
          "[minetest][server][fault]") {
  Rig r;
  std::vector<MoveHandle> hs;
  for (int x = 0; x < 6; ++x) hs.push_back(r.body->place_block({x - 3, 63, 4}, "red wool"));
  r.observe();
  r.observe();
  CHECK(r.poll(hs[1]).status == CommandStatus::kSucceeded);
  r.server->kill();
  const auto t0 = std::chrono::steady_clock::now();
  while (r.body->connected() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3)) r.observe();
  const double noticed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK_FALSE(r.body->connected());
  CHECK(noticed < 1.0);
  bool said = false;
  for (const auto& c : r.agent.said()) said = said || c.text.find("lost the connection to the game server") != std::string::npos;
  CHECK(said);
  CHECK(r.poll(hs[5]).status == CommandStatus::kRunning);  // waiting, not failed
  r.server->start();
  for (int i = 0; i < 400 && r.poll(hs[5]).status == CommandStatus::kRunning; ++i) {
    r.observe();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto h : hs) CHECK(r.poll(h).status == CommandStatus::kSucceeded);
  CHECK(r.game_node({2, 63, 4}) == "red wool");
  CHECK(r.body->disconnects() >= 1);
}
