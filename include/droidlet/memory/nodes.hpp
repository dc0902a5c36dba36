#pragma once
/// @file Memory node kinds: one generic row (Node) that every backend stores, and typed classes
/// over it with their own fields. Typed classes convert with to_node() / from_node().

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace droidlet::memory {

/// Id of a memory node; 0 means none.
using NodeId = std::int64_t;

/// Every kind of node. Reference-object kinds come first (values below kChat) so a backend can
/// select "any reference object" with one range test.
enum class NodeKind : int {
  kReferenceObject = 1,  ///< a generic thing with a position
  kPlayer = 2,           ///< a player or a human (ref_type "player" / "human")
  kSelf = 3,             ///< the agent itself, created with the memory
  kLocation = 4,         ///< a point in space
  kAttention = 5,        ///< where someone is looking or pointing
  kDetectedObject = 6,   ///< robot: an object seen by the camera
  kHumanPose = 7,        ///< robot: keypoints of a person
  kVoxelObject = 8,      ///< voxel: a connected block object
  kInstSeg = 9,          ///< voxel: an instance segment (region)
  kMob = 10,             ///< voxel: an animal or monster
  kItemStack = 11,       ///< voxel: items lying on the ground
  kChat = 32,            ///< one line of conversation
  kProgram = 33,         ///< a logical form
  kTime = 34,            ///< a moment
  kTask = 35,            ///< mirror of a scheduler task
  kNamedAbstraction = 36,  ///< a named concept or predicate
  kSet = 37,             ///< a set of nodes (members via `set_member_` triples)
  kDance = 38,           ///< robot/voxel: a named movement pattern
  kSchematic = 39,       ///< voxel: blocks plus a name, something to build
  kBlockType = 40,       ///< voxel: a block type
  kMobType = 41,         ///< voxel: a mob type
  kReward = 42,          ///< a positive or negative reward
};

/// Snake-case name of a kind ("reference_object", "detected_object", ...).
const char* to_string(NodeKind kind) noexcept;
/// The kind named `name` (as printed by to_string), or nullopt.
std::optional<NodeKind> node_kind_from_string(const std::string& name);
/// True for kinds that live in space (value below kChat).
constexpr bool is_reference_object(NodeKind k) noexcept { return static_cast<int>(k) < 32; }
/// Every kind, in enum order.
const std::vector<NodeKind>& all_node_kinds();

/// A voxel cell (integer x, y, z).
using Cell = std::array<int, 3>;
/// Blocks of a voxel object or schematic: cell → block type name.
using BlockMap = std::map<Cell, std::string>;

/// The generic stored form of a node. Typed classes below are views over it; backends store the
/// common columns natively and `data` / `vec` as table data.
struct Node {
  NodeId id = 0;                ///< unique id (0 before insertion)
  NodeKind kind = NodeKind::kReferenceObject;  ///< what it is
  double create_time = 0;       ///< agent time of creation
  double updated_time = 0;      ///< agent time of the last change
  double attended_time = 0;     ///< agent time it was last attended (seen, referred to)
  NodeId archive_of = 0;        ///< for an archive: the live node it is a snapshot of
  std::string name;             ///< name (players, objects, tasks, schematics), may be ""
  std::int64_t eid = -1;        ///< external id (world eid, track id, task id), -1 when none
  std::string ref_type;         ///< sub-type of a reference object ("player", "human", ...)
  std::optional<Eigen::Vector3d> position;  ///< where it is (reference objects)
  double yaw = 0;               ///< radians, canonical frame
  double pitch = 0;             ///< radians, positive looks up
  std::optional<Eigen::AlignedBox3d> bounds;  ///< world axis-aligned bounds
  nlohmann::json data = nlohmann::json::object();  ///< kind-specific fields
  Eigen::VectorXf vec;          ///< float vector (features, keypoints), stored as a BLOB
};

/// Common fields of every typed node (filled by from_node, ignored by to_node except id).
struct NodeHeader {
  NodeId id = 0;             ///< id, 0 before insertion
  double create_time = 0;    ///< agent time of creation
  double updated_time = 0;   ///< agent time of the last change
  double attended_time = 0;  ///< agent time last attended
  NodeId archive_of = 0;     ///< live node when this is an archive
  /// Copies the header fields of `n`.
  void read_header(const Node& n);
};

/// A generic reference object.
struct ReferenceObjectNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kReferenceObject;  ///< stored kind
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where it is
  double yaw = 0;    ///< facing
  double pitch = 0;  ///< tilt
  std::optional<Eigen::AlignedBox3d> bounds;  ///< extent
  std::string name;       ///< its name ("" when unnamed); also written as a has_name triple
  std::string ref_type;   ///< free sub-type
  std::int64_t eid = -1;  ///< external id
  Node to_node() const;   ///< the stored form
  static ReferenceObjectNode from_node(const Node& n);  ///< the typed view
};

/// A player or a human (ref_type "player" or "human").
struct PlayerNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kPlayer;  ///< stored kind
  std::string name;        ///< player name, also the chat speaker name
  std::int64_t eid = -1;   ///< world entity id
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< feet position
  double yaw = 0;          ///< body yaw
  double pitch = 0;        ///< head pitch
  std::string ref_type = "player";  ///< "player" or "human"
  Node to_node() const;    ///< the stored form
  static PlayerNode from_node(const Node& n);  ///< the typed view
};

/// The agent itself; one per memory, created at construction.
struct SelfNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kSelf;  ///< stored kind
  std::string name = "agent";  ///< the agent's name
  std::int64_t eid = -1;       ///< own entity id
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where the agent stands
  double yaw = 0;              ///< body yaw
  double pitch = 0;            ///< head pitch
  Node to_node() const;        ///< the stored form
  static SelfNode from_node(const Node& n);  ///< the typed view
};

/// A point in space ("there").
struct LocationNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kLocation;  ///< stored kind
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the point
  Node to_node() const;  ///< the stored form
  static LocationNode from_node(const Node& n);  ///< the typed view
};

/// Where a player or human is looking/pointing; position is the attended point.
struct AttentionNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kAttention;  ///< stored kind
  NodeId attender = 0;   ///< the player node looking
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< point attended to
  std::string how = "look";  ///< "look", "point", "laser"
  Node to_node() const;  ///< the stored form
  static AttentionNode from_node(const Node& n);  ///< the typed view
};

/// Robot: an object seen by perception.
struct DetectedObjectNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kDetectedObject;  ///< stored kind
  std::string label;     ///< class name; written as has_name and as a tag
  std::string colour;    ///< colour name; written as has_colour and as a tag
  std::vector<std::string> properties;  ///< written as has_properties and tags
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< bottom centre
  std::optional<Eigen::AlignedBox3d> bounds;  ///< 3-D bounds
  Eigen::VectorXf feature;  ///< appearance feature
  std::int64_t track_id = -1;  ///< tracker / de-duplication id
  Node to_node() const;  ///< the stored form
  static DetectedObjectNode from_node(const Node& n);  ///< the typed view
};

/// Robot: a person's keypoints.
struct HumanPoseNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kHumanPose;  ///< stored kind
  Eigen::Matrix<float, Eigen::Dynamic, 3> keypoints;  ///< one row per keypoint: x, y, score
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world position when known
  std::int64_t track_id = -1;  ///< tracker id
  Node to_node() const;  ///< the stored form
  static HumanPoseNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: a block object; position and bounds are derived from its blocks.
struct VoxelObjectNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kVoxelObject;  ///< stored kind
  BlockMap blocks;        ///< cell → block name
  std::string name;       ///< optional name
  bool agent_placed = false;   ///< built by the agent
  bool player_placed = false;  ///< built by a player
  Eigen::Vector3d position() const;  ///< mean of the cells (zero when empty)
  Eigen::AlignedBox3d bounds() const;  ///< cells' box, each cell spanning [c, c+1)
  Node to_node() const;  ///< the stored form
  static VoxelObjectNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: an instance segment (a region such as a hole or a part).
struct InstSegNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kInstSeg;  ///< stored kind
  std::vector<Cell> cells;  ///< cells in the region
  std::vector<std::string> labels;  ///< written as tags
  Node to_node() const;  ///< the stored form
  static InstSegNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: a mob.
struct MobNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kMob;  ///< stored kind
  std::int64_t eid = -1;     ///< world entity id
  std::string mob_type;      ///< "pig", ...; written as has_name and tag
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where it is
  double yaw = 0;            ///< facing
  double pitch = 0;          ///< head pitch
  Node to_node() const;  ///< the stored form
  static MobNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: items lying on the ground.
struct ItemStackNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kItemStack;  ///< stored kind
  std::int64_t eid = -1;   ///< world entity id
  std::string type_name;   ///< item type
  int count = 1;           ///< items in the stack
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where it lies
  Node to_node() const;  ///< the stored form
  static ItemStackNode from_node(const Node& n);  ///< the typed view
};

/// One line of conversation.
struct ChatNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kChat;  ///< stored kind
  std::string speaker;  ///< speaker name ("agent" for the agent's own)
  std::string text;     ///< what was said
  double time = 0;      ///< agent time said
  Node to_node() const;  ///< the stored form
  static ChatNode from_node(const Node& n);  ///< the typed view
};

/// A logical form (program).
struct ProgramNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kProgram;  ///< stored kind
  nlohmann::json logical_form = nlohmann::json::object();  ///< the LF
  Node to_node() const;  ///< the stored form
  static ProgramNode from_node(const Node& n);  ///< the typed view
};

/// A moment in agent time.
struct TimeNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kTime;  ///< stored kind
  double time = 0;  ///< agent seconds
  Node to_node() const;  ///< the stored form
  static TimeNode from_node(const Node& n);  ///< the typed view
};

/// Mirror of a scheduler task; upsert_task keys it by task_id and tags it by status.
struct TaskNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kTask;  ///< stored kind
  std::int64_t task_id = 0;   ///< scheduler id (the upsert key)
  std::string name;           ///< action name ("move", "BUILD"); written as has_name
  int priority = 0;           ///< scheduler priority
  std::string status = "waiting";  ///< task::to_string(TaskStatus): running, paused, finished...
  std::int64_t run_count = 0;  ///< steps run
  NodeId parent = 0;          ///< parent task node, 0 for a root
  std::int64_t created_step = 0;   ///< agent step created
  std::int64_t finished_step = -1;  ///< agent step finished, -1 while not
  Node to_node() const;  ///< the stored form
  static TaskNode from_node(const Node& n);  ///< the typed view
};

/// A named concept or predicate; get-or-create by name (Memory::named_abstraction).
struct NamedAbstractionNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kNamedAbstraction;  ///< stored kind
  std::string name;  ///< the concept
  Node to_node() const;  ///< the stored form
  static NamedAbstractionNode from_node(const Node& n);  ///< the typed view
};

/// A set of nodes; members are `set_member_` triples (node → set).
struct SetNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kSet;  ///< stored kind
  std::string name;  ///< optional name
  Node to_node() const;  ///< the stored form
  static SetNode from_node(const Node& n);  ///< the typed view
};

/// A named dance (movement pattern); the steps live with the agent, the name here.
struct DanceNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kDance;  ///< stored kind
  std::string name;  ///< dance name; written as has_name
  nlohmann::json steps = nlohmann::json::array();  ///< optional description of the moves
  Node to_node() const;  ///< the stored form
  static DanceNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: something to build (blocks relative to an origin, plus a name).
struct SchematicNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kSchematic;  ///< stored kind
  std::string name;  ///< "cube", "house"; written as has_name
  BlockMap blocks;   ///< cell → block name
  Node to_node() const;  ///< the stored form
  static SchematicNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: a block type.
struct BlockTypeNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kBlockType;  ///< stored kind
  std::string type_name;  ///< "red wool"; written as has_name
  int block_id = 0;       ///< numeric id
  int meta = 0;           ///< variant
  Node to_node() const;  ///< the stored form
  static BlockTypeNode from_node(const Node& n);  ///< the typed view
};

/// Voxel: a mob type.
struct MobTypeNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kMobType;  ///< stored kind
  std::string type_name;  ///< "pig"; written as has_name
  int mob_id = 0;         ///< numeric id
  Node to_node() const;  ///< the stored form
  static MobTypeNode from_node(const Node& n);  ///< the typed view
};

/// A reward the agent received.
struct RewardNode : NodeHeader {
  static constexpr NodeKind kKind = NodeKind::kReward;  ///< stored kind
  std::string value = "POSITIVE";  ///< "POSITIVE" or "NEGATIVE"
  double time = 0;  ///< agent time received
  Node to_node() const;  ///< the stored form
  static RewardNode from_node(const Node& n);  ///< the typed view
};

}  // namespace droidlet::memory
