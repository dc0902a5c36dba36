// The voxel scenario backend on a Minetest server: world in, agent with the game body, report out.
#include "droidlet/agents/minetest_backend.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "agents/assembly.hpp"
#include "droidlet/agents/voxel_agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/interpreter/interpreter.hpp"
#include "droidlet/minetest/frame.hpp"
#include "droidlet/minetest/minetest_mover.hpp"
#include "droidlet/minetest/server.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/voxel_world.hpp"

namespace droidlet::agents {

using nlohmann::json;
namespace mt = droidlet::minetest;

int free_loopback_port(bool udp) {
  int fd = ::socket(AF_INET, udp ? SOCK_DGRAM : SOCK_STREAM, 0);
  if (fd < 0) throw Error("minetest: cannot open a socket to find a free port");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    throw Error("minetest: cannot bind 127.0.0.1 to find a free port");
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

namespace {

json point(const Eigen::Vector3i& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3i to_cell(const Eigen::Vector3d& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.z()))};
}

// Yaw and pitch of a player at `at` looking at `target`, as the simulator computes them.
std::pair<double, double> gaze(const Eigen::Vector3i& at, const Eigen::Vector3i& target) {
  sim::Player p;
  p.at = at;
  p.look_at = target;
  return {p.yaw(), p.pitch()};
}

}  // namespace

GameWorld::GameWorld(mt::MinetestMover& body, const sim::VoxelWorld& world) : body_(body) {
  const Eigen::Vector3i lo = world.bounds_min(), hi = world.bounds_max();
  const int per = std::max(1, 200000 / ((hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1)));
  body_.request(json::array({{{"op", "reset"}}}));
  for (int z0 = lo.z(); z0 <= hi.z(); z0 += per) {
    const int z1 = std::min(hi.z(), z0 + per - 1);
    const Eigen::Vector3i g1(-hi.x(), lo.y(), z0), g2(-lo.x(), hi.y(), z1);
    json palette = json::array({"air"});
    std::map<std::string, int> index{{"air", 0}};
    json data = json::array();
    for (int z = g1.z(); z <= g2.z(); ++z)
      for (int y = g1.y(); y <= g2.y(); ++y)
        for (int x = g1.x(); x <= g2.x(); ++x) {
          const std::string b = world.block_at(mt::from_game_node({x, y, z}));
          auto [it, fresh] = index.emplace(b, static_cast<int>(palette.size()));
          if (fresh) palette.push_back(b);
          data.push_back(it->second);
        }
    body_.request(json::array({{{"op", "write_box"}, {"p1", mt::game_point(g1)}, {"p2", mt::game_point(g2)},
                                {"palette", palette}, {"data", data}}}),
                  20.0);
  }
  json setup = json::array();
  for (const auto& p : world.players()) {
    players_[p.name] = {p.at, p.look_at};
    body_.set_look_target(p.name, p.look_at ? std::optional<Eigen::Vector3d>(p.look_at->cast<double>()) : std::nullopt);
    setup.push_back({{"op", "set_player"}, {"name", p.name}, {"pos", mt::game_point(mt::game_feet_of(p.at))},
                     {"yaw", p.yaw()}, {"pitch", p.pitch()}});
  }
  for (const auto& m : world.mobs()) {
    MobState s;
    s.at = m.at;
    s.path = m.path;
    s.loop = m.loop;
    mobs_.push_back(s);
    setup.push_back({{"op", "spawn_mob"}, {"type", m.type}, {"pos", mt::game_point(mt::game_feet_of(m.at))}});
  }
  setup.push_back({{"op", "spawn_agent"}, {"pos", mt::game_point(mt::game_feet_of(world.agent().at))},
                   {"yaw", world.agent().yaw}, {"pitch", world.agent().pitch}, {"name", body_.config().name}});
  json r = body_.request(setup);
  for (std::size_t i = 0; i < mobs_.size(); ++i) mobs_[i].eid = r[world.players().size() + i].value("eid", std::int64_t{0});
  body_.refresh_cache();
}

void GameWorld::step() {
  // Mobs walk their paths one point per world step, as in the simulator.
  for (auto& m : mobs_) {
    if (m.path.empty() || (m.next >= m.path.size() && !m.loop)) continue;
    if (m.next >= m.path.size()) m.next = 0;
    m.at = m.path[m.next++];
    body_.queue_world_command({{"op", "move_mob"}, {"eid", m.eid}, {"pos", mt::game_point(mt::game_feet_of(m.at))}});
  }
}

void GameWorld::set_player(const std::string& name, std::optional<Eigen::Vector3i> at, std::optional<Eigen::Vector3i> look) {
  auto& p = players_[name];
  if (at) p.at = *at;
  if (look) p.look = *look;
  json cmd = {{"op", "set_player"}, {"name", name}, {"pos", mt::game_point(mt::game_feet_of(p.at))}};
  if (p.look) {
    auto [yaw, pitch] = gaze(p.at, *p.look);
    cmd["yaw"] = yaw;
    cmd["pitch"] = pitch;
  }
  body_.set_look_target(name, p.look ? std::optional<Eigen::Vector3d>(p.look->cast<double>()) : std::nullopt);
  body_.queue_world_command(cmd);
}

namespace {

class MinetestBackend : public scenario::Backend {
 public:
  MinetestBackend(const scenario::Scenario& s, const MinetestBackendOptions& options) {
    world_ = std::make_shared<sim::VoxelWorld>(sim::VoxelWorld::from_json(s.world, "world"));
    int bridge = options.bridge_port;
    if (bridge == 0) {
      mt::MinetestServer::Config sc;
      sc.game = options.game;
      sc.port = free_loopback_port(true);
      sc.bridge_port = bridge = free_loopback_port(false);
      server_ = std::make_unique<mt::MinetestServer>(sc);
      server_->start();
    }
    mt::MinetestMover::Config mc;
    mc.port = bridge;
    mc.bounds_min = world_->bounds_min();
    mc.bounds_max = world_->bounds_max();
    mc.ground_top = world_->ground_top();
    mc.start = world_->agent().at;
    mc.start_yaw = world_->agent().yaw;
    auto body = std::make_unique<mt::MinetestMover>(mc);
    body_ = body.get();
    game_ = std::make_unique<GameWorld>(*body_, *world_);
    VoxelAgentConfig c;
    c.seed = s.seed;
    c.dt = s.dt;
    agent_ = std::make_unique<VoxelAgent>(world_, c, std::move(body));
  }

  ~MinetestBackend() override {
    agent_.reset();  // closes the connection before the server goes
    server_.reset();
  }

  Agent& agent() override { return agent_->agent(); }
  std::vector<std::string> speakers() const override {
    std::vector<std::string> out;
    for (const auto& p : world_->players()) out.push_back(p.name);
    return out;
  }
  void apply(const scenario::Event& e, const std::string& speaker) override {
    game_->set_player(speaker, e.move_to ? std::optional<Eigen::Vector3i>(to_cell(*e.move_to)) : std::nullopt,
                      e.look_at ? std::optional<Eigen::Vector3i>(to_cell(*e.look_at)) : std::nullopt);
  }
  void step_world() override { game_->step(); }
  json world_report() const override {
    // Read back from the game: its map, its entities (after what the last step issued is done).
    body_->settle();
    body_->refresh_cache();
    const mt::BlockCache& now = body_->cache();
    json blocks = json::array(), changes = json::array(), players = json::array(), mobs = json::array();
    for (const auto& [c, b] : now.non_air())
      if (c.y() > world_->ground_top()) blocks.push_back({{"at", point(c)}, {"block", b}});
    const Eigen::Vector3i lo = now.bounds_min(), hi = now.bounds_max();
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const Eigen::Vector3i c(x, y, z);
          std::string before = world_->block_at(c), after = now.block_at(c);
          if (before != after) changes.push_back({{"at", point(c)}, {"before", before}, {"after", after}});
        }
    for (const auto& e : body_->entities()) {
      if (e.kind == "player") players.push_back({{"name", e.name}, {"at", point(to_cell(e.position))}});
      else mobs.push_back({{"type", e.name}, {"at", point(to_cell(e.position))}});
    }
    const auto& v = *body_;
    return {{"agent", {{"at", point(v.cell())}, {"yaw", v.yaw()}, {"pitch", v.pitch()}}},
            {"players", players},
            {"mobs", mobs},
            {"blocks", blocks},
            {"changes", changes},
            {"backend",
             {{"name", "minetest"},
              {"disconnects", v.disconnects()},
              // What the game holds in place of what the scenario names (nothing is skipped).
              {"substitutes",
               {"players: named stand-in entities of the bridge mod (not game clients); they look where the scenario says",
                "mobs: the bridge mod's entities (minetest_game has no animals), walking their paths as the backend moves them"}}}}};
  }
  json memory_report() const override { return agent_->memory_report(); }
  json report_logical_form(const json& lf, const Chat& chat) const override { return interpreter::text_leaves(lf, chat, false); }
  void validate_logical_form(const json& lf, const std::string& path) const override {
    check_scenario_logical_form(lf, path);
  }

 private:
  std::shared_ptr<sim::VoxelWorld> world_;
  std::unique_ptr<mt::MinetestServer> server_;
  mt::MinetestMover* body_ = nullptr;
  std::unique_ptr<VoxelAgent> agent_;
  std::unique_ptr<GameWorld> game_;
};

}  // namespace

void register_minetest_backend(scenario::BackendRegistry& registry, MinetestBackendOptions options) {
  registry.add("voxel", [options](const scenario::Scenario& s) { return std::make_unique<MinetestBackend>(s, options); });
}

}  // namespace droidlet::agents
