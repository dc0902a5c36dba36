#pragma once
/// @file MinetestMover: the voxel agent's body in a real Minetest (Luanti) game, through the
/// droidlet_bridge mod. Commands return at once and are carried out in the batch the next
/// observe() sends (one request line, one reply line per agent step); what the game reports
/// (block changes by anyone, players, mobs, chats) becomes the Observation, and a block cache
/// filled from the game's map is the body's voxel_view().

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "droidlet/core/types.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/minetest/block_table.hpp"
#include "droidlet/minetest/bridge.hpp"

namespace droidlet::minetest {

/// The blocks of a box of the game, in our frame, as the body last saw them.
class BlockCache : public VoxelView {
 public:
  /// A cache of the box lo..hi (inclusive, our cells), all air; `ground_top` as VoxelView says.
  BlockCache(Eigen::Vector3i lo, Eigen::Vector3i hi, int ground_top);
  std::string block_at(const Eigen::Vector3i& cell) const override;
  bool solid(const Eigen::Vector3i& cell) const override;
  Eigen::Vector3i bounds_min() const override { return lo_; }
  Eigen::Vector3i bounds_max() const override { return hi_; }
  int ground_top() const override { return ground_top_; }
  /// Sets one cell (ignored outside the box); returns the block it held.
  std::string set(const Eigen::Vector3i& cell, const std::string& block);
  /// Non-air cells, x then y then z ascending.
  std::vector<std::pair<Eigen::Vector3i, std::string>> non_air() const;

 private:
  std::size_t index(const Eigen::Vector3i& c) const;
  std::uint16_t code_of(const std::string& block);
  Eigen::Vector3i lo_, hi_, size_;
  int ground_top_;
  std::vector<std::uint16_t> cells_;
  std::vector<std::string> palette_{"air"};
  std::unordered_map<std::string, std::uint16_t> codes_{{"air", 0}};
};

/// A lowlevel::LowLevelMover with the lowlevel::VoxelActuator facet in a Minetest game.
///
/// Per observe(): at most `moves_per_step` moves and `edits_per_step` block changes (1 and 1:
/// the scenario rules), every look/hold, and world commands queued by the caller go out as one
/// request, followed by an `observe`. With `wait_for_reply` the reply is awaited (up to
/// `reply_timeout`) so the observation shows this step's results; without it the reply is
/// collected in a later step and the loop never waits on the server. No reply within
/// `reply_timeout` means the server is gone: the agent says so, the unfinished commands stay
/// pending, and the body reconnects (every `reconnect_every` seconds), re-creates its body in
/// the game and re-reads its box before going on.
class MinetestMover : public lowlevel::LowLevelMover, public lowlevel::VoxelActuator {
 public:
  /// Options.
  struct Config {
    std::string host = "127.0.0.1";  ///< the mod's address (loopback only)
    int port = 30100;                ///< the mod's port
    Eigen::Vector3i bounds_min{-16, 54, -16};  ///< the box the body reads and acts in (our cells)
    Eigen::Vector3i bounds_max{15, 85, 15};    ///< inclusive upper corner
    int ground_top = 62;             ///< VoxelView::ground_top of the box
    Eigen::Vector3i start{0, 63, 0}; ///< where the body appears
    double start_yaw = 0;            ///< its yaw
    std::string name = "agent";      ///< its name tag in the game
    int moves_per_step = 1;          ///< moves carried out per step
    int edits_per_step = 1;          ///< block changes carried out per step
    bool wait_for_reply = true;      ///< observe() waits for its batch's reply
    double reply_timeout = 1.0;      ///< seconds without a reply before the server counts as gone
    double connect_timeout = 1.0;    ///< seconds per connection attempt
    double reconnect_every = 0.5;    ///< seconds between attempts while disconnected
  };

  /// Connects (throws Error when the bridge cannot be reached or answers wrongly), reads the
  /// mod's block table, spawns the body and reads the box into the cache.
  explicit MinetestMover(Config config);
  ~MinetestMover() override;

  /// Finished command states kept for polling.
  static constexpr std::size_t kKeptStates = 65536;

  /// Sends commands outside the agent's step and waits for their results (world setup, reports).
  /// Throws Error when the connection fails or a command fails (naming it).
  nlohmann::json request(const nlohmann::json& cmds, double timeout = 10.0);
  /// A mod command (game coordinates) sent with the next step's batch; its result is dropped
  /// unless it failed (logged).
  void queue_world_command(nlohmann::json cmd);
  /// Says what a player looks at (stand-ins of scenario players); nullopt = from their gaze.
  void set_look_target(const std::string& player, std::optional<Eigen::Vector3d> target);
  /// Chats players typed in the game since the last call (the agent's own are not included).
  std::vector<Chat> take_chats();
  /// True while connected to the mod.
  bool connected() const noexcept { return conn_.connected(); }
  /// The block cache (our frame).
  const BlockCache& cache() const noexcept { return *cache_; }
  /// The name table the running mod reported.
  const BlockTable& blocks() const noexcept { return table_; }
  /// The last players/entities the game reported.
  const std::vector<EntityState>& entities() const noexcept { return entities_; }
  /// Carries out every queued command now (batch after batch, waiting for each reply) for up to
  /// `timeout` seconds: what a run issued in its last step takes effect before it is reported.
  void settle(double timeout = 5.0);
  /// Re-reads the whole box from the game into the cache.
  void refresh_cache();
  /// Steps in which the server did not answer in time (lost connections).
  int disconnects() const noexcept { return disconnects_; }
  /// Commands not yet carried out.
  std::size_t queued() const noexcept { return moves_.size() + edits_.size() + looks_.size(); }
  /// The options.
  const Config& config() const noexcept { return config_; }

  lowlevel::VoxelActuator* voxel() override { return this; }

  // lowlevel::VoxelActuator
  lowlevel::MoveHandle step_to(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle place_block(const Eigen::Vector3i& cell, const std::string& block) override;
  lowlevel::MoveHandle remove_block(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle set_look(double yaw, double pitch) override;
  lowlevel::MoveHandle look_at(const Eigen::Vector3d& target) override;
  lowlevel::MoveHandle point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) override;
  lowlevel::MoveHandle hold(const std::string& item) override;
  std::shared_ptr<const VoxelView> voxel_view() const override { return cache_; }
  lowlevel::MoveHandle spawn_mob(const std::string& type, const Eigen::Vector3i& cell) override;
  std::vector<std::string> mob_types() const override { return mob_types_; }
  lowlevel::MoveHandle pick_up(const Eigen::Vector3i& cell) override;
  lowlevel::MoveHandle drop_item(const std::string& item, int count, const Eigen::Vector3i& cell) override;
  std::map<std::string, int> inventory() const override { return inventory_; }
  Eigen::Vector3i cell() const override { return cell_; }
  double yaw() const override { return yaw_; }
  double pitch() const override { return pitch_; }

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;
  void on_say(const std::string& text) override;

 private:
  enum class Kind { kStep, kPlace, kRemove, kLook, kHold, kSpawn, kPickUp, kDrop, kWorld };
  struct Command {
    std::uint64_t id = 0;
    Kind kind = Kind::kStep;
    Eigen::Vector3i cell = Eigen::Vector3i::Zero();
    std::string block;
    int count = 0;
    double yaw = 0, pitch = 0;
    nlohmann::json raw;  // kWorld
  };
  using Clock = std::chrono::steady_clock;

  lowlevel::MoveHandle issue(Command c, std::deque<Command>& queue);
  lowlevel::MoveHandle failed(const std::string& message);
  void finish(std::uint64_t id, lowlevel::CommandStatus status, std::string message = "");
  bool handshake();
  bool try_reconnect(AgentContext* ctx);
  void lose_connection(AgentContext* ctx, const std::string& why);
  void send_batch();
  void apply_reply(const nlohmann::json& reply);
  void apply_observe(const nlohmann::json& o);
  void apply_events(const nlohmann::json& events);
  std::optional<nlohmann::json> command_json(const Command& c);
  Eigen::Vector3d look_point(const EntityState& e) const;

  Config config_;
  BridgeConnection conn_;
  BlockTable table_;
  std::shared_ptr<BlockCache> cache_;
  std::vector<std::string> mob_types_;
  std::uint64_t next_id_ = 1, next_request_ = 1;
  std::deque<Command> moves_, edits_, looks_, world_;
  std::vector<Command> in_flight_;
  std::uint64_t in_flight_request_ = 0;
  Clock::time_point sent_at_{};
  std::unordered_map<std::uint64_t, lowlevel::CommandState> states_;
  std::deque<std::uint64_t> finished_;
  Eigen::Vector3i cell_;
  double yaw_ = 0, pitch_ = 0;
  std::string holding_;
  std::map<std::string, int> inventory_;
  std::vector<EntityState> entities_;
  std::map<std::string, Eigen::Vector3d> look_targets_;
  std::vector<VoxelChange> changes_;
  std::vector<Chat> chats_;
  std::vector<std::string> pending_says_;
  bool lost_said_ = false;
  Clock::time_point next_attempt_{};
  int disconnects_ = 0;
  std::uint64_t frame_ = 0;
};

}  // namespace droidlet::minetest
