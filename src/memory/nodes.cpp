// Typed node classes <-> the generic stored Node.
#include "droidlet/memory/nodes.hpp"

#include <algorithm>
#include <limits>

namespace droidlet::memory {

namespace {

struct KindName {
  NodeKind kind;
  const char* name;
};

constexpr KindName kKindNames[] = {
    {NodeKind::kReferenceObject, "reference_object"},
    {NodeKind::kPlayer, "player"},
    {NodeKind::kSelf, "self"},
    {NodeKind::kLocation, "location"},
    {NodeKind::kAttention, "attention"},
    {NodeKind::kDetectedObject, "detected_object"},
    {NodeKind::kHumanPose, "human_pose"},
    {NodeKind::kVoxelObject, "voxel_object"},
    {NodeKind::kInstSeg, "inst_seg"},
    {NodeKind::kMob, "mob"},
    {NodeKind::kItemStack, "item_stack"},
    {NodeKind::kChat, "chat"},
    {NodeKind::kProgram, "program"},
    {NodeKind::kTime, "time"},
    {NodeKind::kTask, "task"},
    {NodeKind::kNamedAbstraction, "named_abstraction"},
    {NodeKind::kSet, "set"},
    {NodeKind::kDance, "dance"},
    {NodeKind::kSchematic, "schematic"},
    {NodeKind::kBlockType, "block_type"},
    {NodeKind::kMobType, "mob_type"},
    {NodeKind::kReward, "reward"},
};

Node base(NodeKind kind, const NodeHeader& h) {
  Node n;
  n.kind = kind;
  n.id = h.id;
  return n;
}

nlohmann::json blocks_to_json(const BlockMap& blocks) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [c, name] : blocks) a.push_back({c[0], c[1], c[2], name});
  return a;
}

BlockMap blocks_from_json(const nlohmann::json& a) {
  BlockMap out;
  if (!a.is_array()) return out;
  for (const auto& e : a) out[{e[0].get<int>(), e[1].get<int>(), e[2].get<int>()}] = e[3].get<std::string>();
  return out;
}

template <class T>
T value_or(const nlohmann::json& d, const char* key, T fallback) {
  auto it = d.find(key);
  if (it == d.end() || it->is_null()) return fallback;
  return it->get<T>();
}

Eigen::Vector3d pos_or_zero(const Node& n) { return n.position.value_or(Eigen::Vector3d::Zero()); }

}  // namespace

const char* to_string(NodeKind kind) noexcept {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "unknown";
}

std::optional<NodeKind> node_kind_from_string(const std::string& name) {
  for (const auto& k : kKindNames)
    if (name == k.name) return k.kind;
  return std::nullopt;
}

const std::vector<NodeKind>& all_node_kinds() {
  static const std::vector<NodeKind> kAll = [] {
    std::vector<NodeKind> v;
    for (const auto& k : kKindNames) v.push_back(k.kind);
    return v;
  }();
  return kAll;
}

void NodeHeader::read_header(const Node& n) {
  id = n.id;
  create_time = n.create_time;
  updated_time = n.updated_time;
  attended_time = n.attended_time;
  archive_of = n.archive_of;
}

Node ReferenceObjectNode::to_node() const {
  Node n = base(kKind, *this);
  n.position = position;
  n.yaw = yaw;
  n.pitch = pitch;
  n.bounds = bounds;
  n.name = name;
  n.ref_type = ref_type;
  n.eid = eid;
  return n;
}
ReferenceObjectNode ReferenceObjectNode::from_node(const Node& n) {
  ReferenceObjectNode r;
  r.read_header(n);
  r.position = pos_or_zero(n);
  r.yaw = n.yaw;
  r.pitch = n.pitch;
  r.bounds = n.bounds;
  r.name = n.name;
  r.ref_type = n.ref_type;
  r.eid = n.eid;
  return r;
}

Node PlayerNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  n.eid = eid;
  n.position = position;
  n.yaw = yaw;
  n.pitch = pitch;
  n.ref_type = ref_type;
  return n;
}
PlayerNode PlayerNode::from_node(const Node& n) {
  PlayerNode p;
  p.read_header(n);
  p.name = n.name;
  p.eid = n.eid;
  p.position = pos_or_zero(n);
  p.yaw = n.yaw;
  p.pitch = n.pitch;
  p.ref_type = n.ref_type;
  return p;
}

Node SelfNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  n.eid = eid;
  n.position = position;
  n.yaw = yaw;
  n.pitch = pitch;
  n.ref_type = "self";
  return n;
}
SelfNode SelfNode::from_node(const Node& n) {
  SelfNode s;
  s.read_header(n);
  s.name = n.name;
  s.eid = n.eid;
  s.position = pos_or_zero(n);
  s.yaw = n.yaw;
  s.pitch = n.pitch;
  return s;
}

Node LocationNode::to_node() const {
  Node n = base(kKind, *this);
  n.position = position;
  n.ref_type = "location";
  return n;
}
LocationNode LocationNode::from_node(const Node& n) {
  LocationNode l;
  l.read_header(n);
  l.position = pos_or_zero(n);
  return l;
}

Node AttentionNode::to_node() const {
  Node n = base(kKind, *this);
  n.position = target;
  n.ref_type = "attention";
  n.data = {{"attender", attender}, {"how", how}};
  return n;
}
AttentionNode AttentionNode::from_node(const Node& n) {
  AttentionNode a;
  a.read_header(n);
  a.target = pos_or_zero(n);
  a.attender = value_or<NodeId>(n.data, "attender", 0);
  a.how = value_or<std::string>(n.data, "how", "look");
  return a;
}

Node DetectedObjectNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = label;
  n.position = position;
  n.bounds = bounds;
  n.eid = track_id;
  n.ref_type = "detected_object";
  n.data = {{"colour", colour}, {"properties", properties}};
  n.vec = feature;
  return n;
}
DetectedObjectNode DetectedObjectNode::from_node(const Node& n) {
  DetectedObjectNode d;
  d.read_header(n);
  d.label = n.name;
  d.position = pos_or_zero(n);
  d.bounds = n.bounds;
  d.track_id = n.eid;
  d.colour = value_or<std::string>(n.data, "colour", "");
  d.properties = value_or<std::vector<std::string>>(n.data, "properties", {});
  d.feature = n.vec;
  return d;
}

Node HumanPoseNode::to_node() const {
  Node n = base(kKind, *this);
  n.position = position;
  n.eid = track_id;
  n.ref_type = "human_pose";
  n.data = {{"rows", keypoints.rows()}};
  n.vec.resize(keypoints.rows() * 3);
  for (Eigen::Index r = 0; r < keypoints.rows(); ++r)
    for (int c = 0; c < 3; ++c) n.vec[r * 3 + c] = keypoints(r, c);
  return n;
}
HumanPoseNode HumanPoseNode::from_node(const Node& n) {
  HumanPoseNode h;
  h.read_header(n);
  h.position = pos_or_zero(n);
  h.track_id = n.eid;
  auto rows = static_cast<Eigen::Index>(n.vec.size() / 3);
  h.keypoints.resize(rows, 3);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (int c = 0; c < 3; ++c) h.keypoints(r, c) = n.vec[r * 3 + c];
  return h;
}

Eigen::Vector3d VoxelObjectNode::position() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  if (blocks.empty()) return sum;
  for (const auto& [c, _] : blocks) sum += Eigen::Vector3d(c[0], c[1], c[2]);
  return sum / static_cast<double>(blocks.size());
}
Eigen::AlignedBox3d VoxelObjectNode::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& [c, _] : blocks) {
    b.extend(Eigen::Vector3d(c[0], c[1], c[2]));
    b.extend(Eigen::Vector3d(c[0] + 1, c[1] + 1, c[2] + 1));
  }
  return b;
}
Node VoxelObjectNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  n.ref_type = "block_object";
  n.position = position();
  if (!blocks.empty()) n.bounds = bounds();
  n.data = {{"blocks", blocks_to_json(blocks)}, {"agent_placed", agent_placed}, {"player_placed", player_placed}};
  return n;
}
VoxelObjectNode VoxelObjectNode::from_node(const Node& n) {
  VoxelObjectNode v;
  v.read_header(n);
  v.name = n.name;
  v.blocks = blocks_from_json(n.data.value("blocks", nlohmann::json::array()));
  v.agent_placed = value_or<bool>(n.data, "agent_placed", false);
  v.player_placed = value_or<bool>(n.data, "player_placed", false);
  return v;
}

Node InstSegNode::to_node() const {
  Node n = base(kKind, *this);
  n.ref_type = "inst_seg";
  nlohmann::json cs = nlohmann::json::array();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d b;
  for (const auto& c : cells) {
    cs.push_back({c[0], c[1], c[2]});
    sum += Eigen::Vector3d(c[0], c[1], c[2]);
    b.extend(Eigen::Vector3d(c[0], c[1], c[2]));
    b.extend(Eigen::Vector3d(c[0] + 1, c[1] + 1, c[2] + 1));
  }
  if (!cells.empty()) {
    n.position = sum / static_cast<double>(cells.size());
    n.bounds = b;
  }
  n.data = {{"cells", cs}, {"labels", labels}};
  return n;
}
InstSegNode InstSegNode::from_node(const Node& n) {
  InstSegNode s;
  s.read_header(n);
  for (const auto& c : n.data.value("cells", nlohmann::json::array()))
    s.cells.push_back({c[0].get<int>(), c[1].get<int>(), c[2].get<int>()});
  s.labels = value_or<std::vector<std::string>>(n.data, "labels", {});
  return s;
}

Node MobNode::to_node() const {
  Node n = base(kKind, *this);
  n.eid = eid;
  n.name = mob_type;
  n.position = position;
  n.yaw = yaw;
  n.pitch = pitch;
  n.ref_type = "mob";
  return n;
}
MobNode MobNode::from_node(const Node& n) {
  MobNode m;
  m.read_header(n);
  m.eid = n.eid;
  m.mob_type = n.name;
  m.position = pos_or_zero(n);
  m.yaw = n.yaw;
  m.pitch = n.pitch;
  return m;
}

Node ItemStackNode::to_node() const {
  Node n = base(kKind, *this);
  n.eid = eid;
  n.name = type_name;
  n.position = position;
  n.ref_type = "item_stack";
  n.data = {{"count", count}};
  return n;
}
ItemStackNode ItemStackNode::from_node(const Node& n) {
  ItemStackNode s;
  s.read_header(n);
  s.eid = n.eid;
  s.type_name = n.name;
  s.position = pos_or_zero(n);
  s.count = value_or<int>(n.data, "count", 1);
  return s;
}

Node ChatNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = speaker;
  n.data = {{"text", text}, {"time", time}};
  return n;
}
ChatNode ChatNode::from_node(const Node& n) {
  ChatNode c;
  c.read_header(n);
  c.speaker = n.name;
  c.text = value_or<std::string>(n.data, "text", "");
  c.time = value_or<double>(n.data, "time", 0.0);
  return c;
}

Node ProgramNode::to_node() const {
  Node n = base(kKind, *this);
  n.data = {{"logical_form", logical_form}};
  return n;
}
ProgramNode ProgramNode::from_node(const Node& n) {
  ProgramNode p;
  p.read_header(n);
  p.logical_form = n.data.value("logical_form", nlohmann::json::object());
  return p;
}

Node TimeNode::to_node() const {
  Node n = base(kKind, *this);
  n.data = {{"time", time}};
  return n;
}
TimeNode TimeNode::from_node(const Node& n) {
  TimeNode t;
  t.read_header(n);
  t.time = value_or<double>(n.data, "time", 0.0);
  return t;
}

Node TaskNode::to_node() const {
  Node n = base(kKind, *this);
  n.eid = task_id;
  n.name = name;
  n.data = {{"priority", priority},       {"status", status},
            {"run_count", run_count},     {"parent", parent},
            {"created_step", created_step}, {"finished_step", finished_step}};
  return n;
}
TaskNode TaskNode::from_node(const Node& n) {
  TaskNode t;
  t.read_header(n);
  t.task_id = n.eid;
  t.name = n.name;
  t.priority = value_or<int>(n.data, "priority", 0);
  t.status = value_or<std::string>(n.data, "status", "waiting");
  t.run_count = value_or<std::int64_t>(n.data, "run_count", 0);
  t.parent = value_or<NodeId>(n.data, "parent", 0);
  t.created_step = value_or<std::int64_t>(n.data, "created_step", 0);
  t.finished_step = value_or<std::int64_t>(n.data, "finished_step", -1);
  return t;
}

Node NamedAbstractionNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  return n;
}
NamedAbstractionNode NamedAbstractionNode::from_node(const Node& n) {
  NamedAbstractionNode a;
  a.read_header(n);
  a.name = n.name;
  return a;
}

Node SetNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  return n;
}
SetNode SetNode::from_node(const Node& n) {
  SetNode s;
  s.read_header(n);
  s.name = n.name;
  return s;
}

Node DanceNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  n.data = {{"steps", steps}};
  return n;
}
DanceNode DanceNode::from_node(const Node& n) {
  DanceNode d;
  d.read_header(n);
  d.name = n.name;
  d.steps = n.data.value("steps", nlohmann::json::array());
  return d;
}

Node SchematicNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = name;
  n.data = {{"blocks", blocks_to_json(blocks)}};
  return n;
}
SchematicNode SchematicNode::from_node(const Node& n) {
  SchematicNode s;
  s.read_header(n);
  s.name = n.name;
  s.blocks = blocks_from_json(n.data.value("blocks", nlohmann::json::array()));
  return s;
}

Node BlockTypeNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = type_name;
  n.data = {{"block_id", block_id}, {"meta", meta}};
  return n;
}
BlockTypeNode BlockTypeNode::from_node(const Node& n) {
  BlockTypeNode b;
  b.read_header(n);
  b.type_name = n.name;
  b.block_id = value_or<int>(n.data, "block_id", 0);
  b.meta = value_or<int>(n.data, "meta", 0);
  return b;
}

Node MobTypeNode::to_node() const {
  Node n = base(kKind, *this);
  n.name = type_name;
  n.data = {{"mob_id", mob_id}};
  return n;
}
MobTypeNode MobTypeNode::from_node(const Node& n) {
  MobTypeNode m;
  m.read_header(n);
  m.type_name = n.name;
  m.mob_id = value_or<int>(n.data, "mob_id", 0);
  return m;
}

Node RewardNode::to_node() const {
  Node n = base(kKind, *this);
  n.data = {{"value", value}, {"time", time}};
  return n;
}
RewardNode RewardNode::from_node(const Node& n) {
  RewardNode r;
  r.read_header(n);
  r.value = value_or<std::string>(n.data, "value", "POSITIVE");
  r.time = value_or<double>(n.data, "time", 0.0);
  return r;
}

}  // namespace droidlet::memory
