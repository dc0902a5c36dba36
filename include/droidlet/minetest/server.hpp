#pragma once
/// @file A headless minetestserver this process starts and stops: a fresh world folder with the
/// droidlet_bridge mod installed and trusted, everything bound to 127.0.0.1.

#include <filesystem>
#include <string>

namespace droidlet::minetest {

/// Where the bridge mod lives in the source tree (DROIDLET_MINETEST_MOD overrides it).
std::filesystem::path default_mod_dir();
/// The minetestserver program: DROIDLET_MINETESTSERVER, else the first of PATH, /usr/games,
/// /usr/lib/minetest; "" when none exists.
std::filesystem::path find_server_program();

/// One server process.
class MinetestServer {
 public:
  /// Options.
  struct Config {
    std::filesystem::path program;     ///< "" = find_server_program()
    std::filesystem::path world_dir;   ///< "" = a new temporary folder, removed by stop()
    std::filesystem::path mod_dir;     ///< "" = default_mod_dir()
    std::string game = "minetest";     ///< gameid (minetest_game); "devtest" works too
    int port = 30000;                  ///< the game's UDP port (clients join here)
    int bridge_port = 30100;           ///< the mod's TCP port
    double step = 0.03;                ///< dedicated_server_step, seconds
    double start_timeout = 15;         ///< seconds to wait for the bridge to answer
    bool keep_world = false;           ///< keep a temporary world folder after stop()
  };
  /// Prepares (does not start) a server.
  explicit MinetestServer(Config config);
  /// Stops the server if it runs.
  ~MinetestServer();
  MinetestServer(const MinetestServer&) = delete;
  MinetestServer& operator=(const MinetestServer&) = delete;

  /// Writes the world (world.mt, server.conf, worldmods/droidlet_bridge) on first use, starts the
  /// process and waits until the bridge accepts connections; throws Error saying why not
  /// (program missing, port taken, mod failed to load: the log's last lines).
  void start();
  /// SIGTERM, then SIGKILL after 3 s; the world stays for a restart until the destructor.
  void stop();
  /// SIGKILL at once (what a crash looks like to the agent).
  void kill();
  /// True while the process runs.
  bool running();
  /// The world folder.
  const std::filesystem::path& world_dir() const noexcept { return world_; }
  /// The server's log file.
  std::filesystem::path log_file() const { return world_ / "server.log"; }
  /// The options.
  const Config& config() const noexcept { return config_; }

 private:
  void prepare();
  Config config_;
  std::filesystem::path world_;
  bool temporary_ = false, prepared_ = false;
  int pid_ = -1;
};

}  // namespace droidlet::minetest
