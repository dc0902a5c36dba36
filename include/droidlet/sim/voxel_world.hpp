#pragma once
/// @file VoxelWorld: the headless Minecraft-like world of the voxel agent (bounds, ground,
/// blocks, known objects, mobs walking paths, players with look targets, the agent's body),
/// built strictly from a scenario's `world` JSON and reported back as the scenario report's
/// `world` object. Dense storage: every lookup is an index computation.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/geometry/block_types.hpp"

namespace droidlet::sim {

// Block names live in geometry (shapes and perception use them too); the world speaks them.
using geometry::BlockId;
using geometry::BlockType;
using geometry::kAirId;

/// A block given by name at one cell.
struct PlacedBlock {
  Eigen::Vector3i at = Eigen::Vector3i::Zero();  ///< the cell
  std::string block;                             ///< canonical name
};

/// Blocks the agent knows from the start as one object (scenario `objects`): kept as metadata
/// for whoever fills memory.
struct WorldObject {
  std::vector<PlacedBlock> blocks;  ///< its blocks (placed in the world)
  std::vector<std::string> tags;    ///< `has_tag` values
  std::string name;                 ///< `has_name`, "" when absent
  std::string colour;               ///< `has_colour`, "" when absent
  /// Mean of its block cells.
  Eigen::Vector3d centroid() const;
};

/// A mob: stands still, or walks its path one point per world step.
struct Mob {
  std::int64_t eid = 0;    ///< id stable for the run
  std::string type;        ///< "cow", "sheep", ...
  Eigen::Vector3i at = Eigen::Vector3i::Zero();  ///< current cell
  std::vector<Eigen::Vector3i> path;  ///< points visited one per step, path[0] first
  bool loop = false;       ///< start the path over after its last point
  std::size_t next = 0;    ///< index of the next path point
};

/// A player (a person in the game): faces its look_at, yaw 0 without one.
struct Player {
  std::int64_t eid = 0;  ///< id stable for the run
  std::string name;      ///< speaker name
  Eigen::Vector3i at = Eigen::Vector3i::Zero();  ///< the cell it stands in (feet)
  std::optional<Eigen::Vector3i> look_at;        ///< the cell it looks at
  /// Eye position: the centre of the cell above the feet cell (cell c covers [c, c+1)).
  Eigen::Vector3d eye() const { return at.cast<double>() + Eigen::Vector3d(0.5, 1.5, 0.5); }
  /// Body yaw: towards look_at, else 0.
  double yaw() const;
  /// Head pitch: towards look_at (positive up), else 0.
  double pitch() const;
};

/// The agent's body state in the world.
struct AgentBody {
  Eigen::Vector3i at{0, 63, 0};  ///< the cell it stands in
  double yaw = 0;                ///< body yaw
  double pitch = 0;              ///< head pitch, positive up
  std::string holding;           ///< held item, "" for none
  std::map<std::string, int> inventory;  ///< carried items: name → count
};

/// Items lying on the ground (droidlet's item stacks: what a player or the agent dropped).
struct ItemStack {
  std::int64_t eid = 0;  ///< id stable for the run
  std::string item;      ///< a block name ("gold", "red wool")
  int count = 1;         ///< how many
  Eigen::Vector3i at = Eigen::Vector3i::Zero();  ///< the cell it lies in
};

/// A cell that differs from the start.
struct CellChange {
  Eigen::Vector3i at = Eigen::Vector3i::Zero();  ///< the cell
  std::string before;  ///< block at the start
  std::string after;   ///< block now
};

/// One line the agent said in the world.
struct WorldChat {
  std::uint64_t step = 0;  ///< world step when said
  std::string text;        ///< what was said
};

/// The voxel world. Also the VoxelView observations share.
class VoxelWorld : public VoxelView {
 public:
  /// The default world: bounds [[-16,54,-16],[15,85,15]], dirt ground with grass on top at 62,
  /// agent at [0,63,0] facing +z.
  VoxelWorld();
  /// An empty world with these inclusive bounds (no ground when ground_top < min.y).
  VoxelWorld(const Eigen::Vector3i& min, const Eigen::Vector3i& max);

  /// Builds a world from a scenario's `world` object (null = every default), strictly: unknown
  /// keys, wrong types, unknown blocks and points outside the world throw ConfigError naming
  /// the JSON path below `path` ("world.blocks[3].at: expected 3 integers").
  static VoxelWorld from_json(const nlohmann::json& world, const std::string& path = "world");

  /// The canonical block name at `cell` ("air" outside the bounds).
  std::string block_at(const Eigen::Vector3i& cell) const override;
  /// True when `cell` holds a block: one index computation, no strings.
  bool solid(const Eigen::Vector3i& cell) const override {
    return in_bounds_fast(cell) && cells_[index(cell)] != kAirId;
  }
  /// Lowest corner, inclusive.
  Eigen::Vector3i bounds_min() const override { return min_; }
  /// Highest corner, inclusive.
  Eigen::Vector3i bounds_max() const override { return max_; }
  /// The y of the ground's top layer.
  int ground_top() const override { return ground_top_; }

  /// The block id at `cell` (air outside the bounds).
  BlockId id_at(const Eigen::Vector3i& cell) const {
    return in_bounds_fast(cell) ? cells_[index(cell)] : kAirId;
  }
  /// Fills every cell with y <= top (top layer `surface`) and makes this the start state of
  /// those cells; meant for building a world before it runs.
  void set_ground(int top, const std::string& block, const std::string& surface);
  /// Sets a block (canonical or not) at `cell`; throws LogicError outside the bounds and
  /// ConfigError for an unknown block. `cause` is recorded with the change ("agent", a name).
  void set_block(const Eigen::Vector3i& cell, const std::string& block, const std::string& cause = "");
  /// Sets a block by id; same rules as set_block().
  void set_block_id(const Eigen::Vector3i& cell, BlockId id, const std::string& cause = "");
  /// Forgets every change: the current blocks become the start (end of world construction).
  void mark_start();

  /// Known objects (scenario `objects`).
  const std::vector<WorldObject>& objects() const noexcept { return objects_; }
  /// Adds a known object and places its blocks.
  void add_object(WorldObject object);

  /// Mobs in spawn order.
  const std::vector<Mob>& mobs() const noexcept { return mobs_; }
  /// Adds a mob; returns its eid. Throws LogicError outside the bounds.
  std::int64_t spawn_mob(const std::string& type, const Eigen::Vector3i& at,
                         std::vector<Eigen::Vector3i> path = {}, bool loop = false);

  /// Item stacks on the ground, oldest first.
  const std::vector<ItemStack>& items() const noexcept { return items_; }
  /// Puts `count` of `item` at `cell` (merged into a stack of the same item there); returns the
  /// stack's eid. Throws ConfigError for an unknown block name, a count below 1 or a cell
  /// outside the world.
  std::int64_t add_item(const std::string& item, int count, const Eigen::Vector3i& cell);
  /// Takes the whole stack lying at `cell` (the first one), or nullopt when none lies there.
  std::optional<ItemStack> take_item(const Eigen::Vector3i& cell);

  /// Players in scenario order.
  const std::vector<Player>& players() const noexcept { return players_; }
  /// Adds a player; returns its eid.
  std::int64_t add_player(const std::string& name, const Eigen::Vector3i& at,
                          std::optional<Eigen::Vector3i> look_at = std::nullopt);
  /// The player called `name`, or nullptr.
  const Player* player(const std::string& name) const;
  /// Moves a player (scenario `move_to`); throws NotFoundError for an unknown name.
  void move_player(const std::string& name, const Eigen::Vector3i& at);
  /// Turns a player to look at a cell (scenario `look_at`); throws NotFoundError.
  void set_player_look(const std::string& name, const Eigen::Vector3i& target);

  /// The agent's body.
  const AgentBody& agent() const noexcept { return agent_; }
  /// The agent's body, for the mover.
  AgentBody& agent() noexcept { return agent_; }
  /// The agent's position at the start.
  const Eigen::Vector3i& agent_start() const noexcept { return agent_start_; }

  /// Records a line the agent said.
  void add_agent_chat(const std::string& text) { chats_.push_back({steps_, text}); }
  /// What the agent said, in order.
  const std::vector<WorldChat>& agent_chats() const noexcept { return chats_; }

  /// Advances one step: every mob with a path moves to its next point.
  void step();
  /// Steps taken.
  std::uint64_t steps() const noexcept { return steps_; }

  /// Every cell that differs from the start, sorted by (x, y, z).
  std::vector<CellChange> changes() const;
  /// Number of cells that differ from the start.
  std::size_t changed_count() const;
  /// Block changes as they happened, for observers; read with a cursor (changes_since).
  const std::vector<VoxelChange>& change_log() const noexcept { return log_; }
  /// The changes logged after `cursor`, which is then moved to the end.
  std::vector<VoxelChange> changes_since(std::size_t& cursor) const;
  /// The first non-air cell on the ray from `from` along `direction`, up to `max_distance`
  /// cells (a voxel traversal, so no cell is skipped).
  std::optional<Eigen::Vector3i> first_block_on_ray(const Eigen::Vector3d& from, const Eigen::Vector3d& direction,
                                                    double max_distance = 64) const;
  /// Every non-air block with y above the ground top, sorted by (x, y, z).
  std::vector<PlacedBlock> blocks_above_ground() const;

  /// The report's voxel `world` object: agent at/yaw/pitch, players, mobs, every non-air block
  /// above the ground top, and every change with before/after.
  nlohmann::json report_json() const;

 private:
  bool in_bounds_fast(const Eigen::Vector3i& c) const {
    return static_cast<unsigned>(c.x() - min_.x()) < static_cast<unsigned>(dims_.x()) &&
           static_cast<unsigned>(c.y() - min_.y()) < static_cast<unsigned>(dims_.y()) &&
           static_cast<unsigned>(c.z() - min_.z()) < static_cast<unsigned>(dims_.z());
  }
  std::size_t index(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.y() - min_.y()) * dims_.z() + (c.z() - min_.z())) * dims_.x() +
           (c.x() - min_.x());
  }
  Eigen::Vector3i cell_of(std::size_t i) const;

  Eigen::Vector3i min_, max_, dims_;
  int ground_top_ = 62;
  std::vector<BlockId> cells_, start_;
  std::unordered_set<std::size_t> dirty_;  // cells written since the start (may equal it again)
  std::vector<VoxelChange> log_;
  std::vector<WorldObject> objects_;
  std::vector<Mob> mobs_;
  std::vector<ItemStack> items_;
  std::vector<Player> players_;
  AgentBody agent_;
  Eigen::Vector3i agent_start_{0, 63, 0};
  std::vector<WorldChat> chats_;
  std::uint64_t steps_ = 0;
  std::int64_t next_eid_ = 1;
};

/// A point as JSON [x, y, z].
nlohmann::json to_json_point(const Eigen::Vector3i& p);

/// Reads a cell [x, y, z] at JSON path `path` (for scenario events' `look_at` / `move_to`):
/// ConfigError "expected 3 integers" for anything else, and, when `world` is given, "point
/// ... is outside the world bounds" for a cell outside it.
Eigen::Vector3i read_cell(const nlohmann::json& value, const std::string& path, const VoxelView* world = nullptr);

/// A text map of the columns within `radius` of `centre` (rows +z downwards, columns +x to the
/// right), for terminal sessions: `A` agent, `P` player, `m` mob, the first letter of the top
/// block above the ground (upper case for coloured blocks), `.` untouched ground, `_` a dug
/// column; a legend line follows.
std::string top_down_view(const VoxelWorld& world, const Eigen::Vector3i& centre, int radius);

}  // namespace droidlet::sim
