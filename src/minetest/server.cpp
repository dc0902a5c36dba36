// MinetestServer: a headless minetestserver in a fresh world with the bridge mod.
#include "droidlet/minetest/server.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/minetest/bridge.hpp"

namespace droidlet::minetest {
namespace fs = std::filesystem;

fs::path default_mod_dir() {
  if (const char* e = std::getenv("DROIDLET_MINETEST_MOD"); e && *e) return e;
#ifdef DROIDLET_SOURCE_DIR
  return fs::path(DROIDLET_SOURCE_DIR) / "minetest" / "mods" / "droidlet_bridge";
#else
  return {};
#endif
}

fs::path find_server_program() {
  if (const char* e = std::getenv("DROIDLET_MINETESTSERVER"); e && *e) return e;
  std::vector<fs::path> dirs;
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty()) dirs.emplace_back(d);
  }
  dirs.emplace_back("/usr/games");
  dirs.emplace_back("/usr/lib/minetest");
  for (const auto& d : dirs)
    if (::access((d / "minetestserver").c_str(), X_OK) == 0) return d / "minetestserver";
  return {};
}

namespace {
std::string tail(const fs::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string l; std::getline(in, l);) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "\n  " + all[i];
  return out;
}
}  // namespace

MinetestServer::MinetestServer(Config config) : config_(std::move(config)) {
  if (config_.program.empty()) config_.program = find_server_program();
  if (config_.mod_dir.empty()) config_.mod_dir = default_mod_dir();
}

MinetestServer::~MinetestServer() {
  stop();
  if (temporary_ && !config_.keep_world) {
    std::error_code ec;
    fs::remove_all(world_, ec);
  }
}

void MinetestServer::prepare() {
  if (prepared_) return;
  if (config_.program.empty())
    throw Error("minetest: no minetestserver program found (install the Debian package minetest-server, or set DROIDLET_MINETESTSERVER)");
  if (!fs::exists(config_.mod_dir / "init.lua"))
    throw Error("minetest: the droidlet_bridge mod is not at " + config_.mod_dir.string() + " (set DROIDLET_MINETEST_MOD)");
  world_ = config_.world_dir;
  if (world_.empty()) {
    std::random_device rd;
    world_ = fs::temp_directory_path() / ("droidlet-minetest-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000));
    temporary_ = true;
  }
  fs::create_directories(world_ / "worldmods");
  const fs::path mod = world_ / "worldmods" / "droidlet_bridge";
  fs::remove_all(mod);
  fs::copy(config_.mod_dir, mod, fs::copy_options::recursive);
  if (!fs::exists(world_ / "world.mt")) {
    std::ofstream w(world_ / "world.mt");
    // singlenode: an empty (air) map; scenarios and `play` lay their own ground.
    w << "gameid = " << config_.game << "\nbackend = sqlite3\nplayer_backend = sqlite3\nauth_backend = sqlite3\n"
      << "mod_storage_backend = sqlite3\nmg_name = singlenode\n";
  }
  std::ofstream c(world_ / "server.conf");
  c << "# written by libdroidlet: loopback only, the bridge trusted\n"
    << "bind_address = 127.0.0.1\nserver_announce = false\nenable_ipv6 = false\nipv6_server = false\n"
    << "dedicated_server_step = " << config_.step << "\n"
    << "secure.trusted_mods = droidlet_bridge\n"
    << "droidlet_bridge.port = " << config_.bridge_port << "\n"
    << "max_forceloaded_blocks = 256\ncreative_mode = true\nenable_damage = false\nserver_map_save_interval = 1\n"
    << "mg_name = singlenode\nstatic_spawnpoint = 0,63,0\ndisallow_empty_password = false\n"
    << "default_privs = interact, shout, fly, fast, teleport\n";
  prepared_ = true;
}

void MinetestServer::start() {
  if (running()) return;
  prepare();
  const std::string log = log_file().string();
  pid_ = ::fork();
  if (pid_ < 0) throw Error("minetest: fork failed");
  if (pid_ == 0) {
    int fd = ::open((world_ / "server.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::setpgid(0, 0);
    const std::string prog = config_.program.string(), conf = (world_ / "server.conf").string(), world = world_.string(),
                      port = std::to_string(config_.port);
    ::execl(prog.c_str(), prog.c_str(), "--config", conf.c_str(), "--world", world.c_str(), "--gameid",
            config_.game.c_str(), "--port", port.c_str(), "--logfile", log.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(config_.start_timeout * 1000));
  BridgeConnection probe;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!running())
      throw Error("minetest: the server exited during start; its log:" + tail(log_file(), 12) + tail(world_ / "server.out", 4));
    if (probe.connect("127.0.0.1", config_.bridge_port, 0.2)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill();
  throw Error("minetest: the bridge did not answer on 127.0.0.1:" + std::to_string(config_.bridge_port) + " within " +
              std::to_string(config_.start_timeout) + " s; the server's log:" + tail(log_file(), 12));
}

bool MinetestServer::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    return false;
  }
  return true;
}

void MinetestServer::stop() {
  if (!running()) return;
  ::kill(pid_, SIGTERM);
  for (int i = 0; i < 60; ++i) {
    if (!running()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill();
}

void MinetestServer::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
}

}  // namespace droidlet::minetest
