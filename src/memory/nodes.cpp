// Typed node classes <-> the generic stored Node.
#include "droidlet/memory/nodes.hpp"

#include <algorithm>
#include <concepts>
#include <limits>
#include <type_traits>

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

namespace {

// Where each typed field lives in the stored Node, written once per kind and read both ways:
// `bind` runs with a writer (typed → Node) or a reader (Node → typed), so the two directions can
// never drift apart.
struct NodeWriter {
  Node& n;
  void column(const Eigen::Vector3d& v, std::optional<Eigen::Vector3d> Node::*m) { n.*m = v; }
  template <class T>
  void column(const T& v, T Node::*m) { n.*m = v; }
  template <class T>
  void data(const char* key, const T& v, const T& /*fallback*/) { n.data[key] = v; }
  void ref_type(const char* fixed) { n.ref_type = fixed; }
};

struct NodeReader {
  const Node& n;
  void column(Eigen::Vector3d& v, std::optional<Eigen::Vector3d> Node::*m) {
    v = (n.*m).value_or(Eigen::Vector3d::Zero());
  }
  template <class T>
  void column(T& v, T Node::*m) { v = n.*m; }
  template <class T>
  void data(const char* key, T& v, const T& fallback) { v = value_or<T>(n.data, key, fallback); }
  void ref_type(const char* /*fixed*/) {}
};

template <class R, class T>
concept Is = std::same_as<std::remove_const_t<R>, T>;

template <class Io, Is<ReferenceObjectNode> R>
void bind(Io& io, R& r) {
  io.column(r.position, &Node::position);
  io.column(r.yaw, &Node::yaw);
  io.column(r.pitch, &Node::pitch);
  io.column(r.bounds, &Node::bounds);
  io.column(r.name, &Node::name);
  io.column(r.ref_type, &Node::ref_type);
  io.column(r.eid, &Node::eid);
}
template <class Io, Is<PlayerNode> R>
void bind(Io& io, R& p) {
  io.column(p.name, &Node::name);
  io.column(p.eid, &Node::eid);
  io.column(p.position, &Node::position);
  io.column(p.yaw, &Node::yaw);
  io.column(p.pitch, &Node::pitch);
  io.column(p.ref_type, &Node::ref_type);
}
template <class Io, Is<SelfNode> R>
void bind(Io& io, R& s) {
  io.column(s.name, &Node::name);
  io.column(s.eid, &Node::eid);
  io.column(s.position, &Node::position);
  io.column(s.yaw, &Node::yaw);
  io.column(s.pitch, &Node::pitch);
  io.ref_type("self");
}
template <class Io, Is<LocationNode> R>
void bind(Io& io, R& l) {
  io.column(l.position, &Node::position);
  io.ref_type("location");
}
template <class Io, Is<AttentionNode> R>
void bind(Io& io, R& a) {
  io.column(a.target, &Node::position);
  io.ref_type("attention");
  io.data("attender", a.attender, NodeId{0});
  io.data("how", a.how, std::string("look"));
}
template <class Io, Is<DetectedObjectNode> R>
void bind(Io& io, R& d) {
  io.column(d.label, &Node::name);
  io.column(d.position, &Node::position);
  io.column(d.bounds, &Node::bounds);
  io.column(d.track_id, &Node::eid);
  io.ref_type("detected_object");
  io.data("colour", d.colour, std::string());
  io.data("properties", d.properties, std::vector<std::string>{});
  io.column(d.feature, &Node::vec);
}
template <class Io, Is<MobNode> R>
void bind(Io& io, R& m) {
  io.column(m.eid, &Node::eid);
  io.column(m.mob_type, &Node::name);
  io.column(m.position, &Node::position);
  io.column(m.yaw, &Node::yaw);
  io.column(m.pitch, &Node::pitch);
  io.ref_type("mob");
}
template <class Io, Is<ItemStackNode> R>
void bind(Io& io, R& s) {
  io.column(s.eid, &Node::eid);
  io.column(s.type_name, &Node::name);
  io.column(s.position, &Node::position);
  io.ref_type("item_stack");
  io.data("count", s.count, 1);
}
template <class Io, Is<ChatNode> R>
void bind(Io& io, R& c) {
  io.column(c.speaker, &Node::name);
  io.data("text", c.text, std::string());
  io.data("time", c.time, 0.0);
}
template <class Io, Is<ProgramNode> R>
void bind(Io& io, R& p) {
  io.data("logical_form", p.logical_form, nlohmann::json::object());
}
template <class Io, Is<TimeNode> R>
void bind(Io& io, R& t) {
  io.data("time", t.time, 0.0);
}
template <class Io, Is<TaskNode> R>
void bind(Io& io, R& t) {
  io.column(t.task_id, &Node::eid);
  io.column(t.name, &Node::name);
  io.data("priority", t.priority, 0);
  io.data("status", t.status, std::string("waiting"));
  io.data("run_count", t.run_count, std::int64_t{0});
  io.data("parent", t.parent, NodeId{0});
  io.data("created_step", t.created_step, std::int64_t{0});
  io.data("finished_step", t.finished_step, std::int64_t{-1});
}
template <class Io, Is<NamedAbstractionNode> R>
void bind(Io& io, R& a) {
  io.column(a.name, &Node::name);
}
template <class Io, Is<SetNode> R>
void bind(Io& io, R& s) {
  io.column(s.name, &Node::name);
}
template <class Io, Is<DanceNode> R>
void bind(Io& io, R& d) {
  io.column(d.name, &Node::name);
  io.data("steps", d.steps, nlohmann::json::array());
}
template <class Io, Is<BlockTypeNode> R>
void bind(Io& io, R& b) {
  io.column(b.type_name, &Node::name);
  io.data("block_id", b.block_id, 0);
  io.data("meta", b.meta, 0);
}
template <class Io, Is<MobTypeNode> R>
void bind(Io& io, R& m) {
  io.column(m.type_name, &Node::name);
  io.data("mob_id", m.mob_id, 0);
}
template <class Io, Is<RewardNode> R>
void bind(Io& io, R& r) {
  io.data("value", r.value, std::string("POSITIVE"));
  io.data("time", r.time, 0.0);
}

template <class T>
Node write_node(const T& typed) {
  Node n = base(T::kKind, typed);
  NodeWriter io{n};
  bind(io, typed);
  return n;
}

template <class T>
T read_node(const Node& n) {
  T typed;
  typed.read_header(n);
  NodeReader io{n};
  bind(io, typed);
  return typed;
}

}  // namespace

Node ReferenceObjectNode::to_node() const { return write_node(*this); }
ReferenceObjectNode ReferenceObjectNode::from_node(const Node& n) { return read_node<ReferenceObjectNode>(n); }
Node PlayerNode::to_node() const { return write_node(*this); }
PlayerNode PlayerNode::from_node(const Node& n) { return read_node<PlayerNode>(n); }
Node SelfNode::to_node() const { return write_node(*this); }
SelfNode SelfNode::from_node(const Node& n) { return read_node<SelfNode>(n); }
Node LocationNode::to_node() const { return write_node(*this); }
LocationNode LocationNode::from_node(const Node& n) { return read_node<LocationNode>(n); }
Node AttentionNode::to_node() const { return write_node(*this); }
AttentionNode AttentionNode::from_node(const Node& n) { return read_node<AttentionNode>(n); }
Node DetectedObjectNode::to_node() const { return write_node(*this); }
DetectedObjectNode DetectedObjectNode::from_node(const Node& n) { return read_node<DetectedObjectNode>(n); }
Node MobNode::to_node() const { return write_node(*this); }
MobNode MobNode::from_node(const Node& n) { return read_node<MobNode>(n); }
Node ItemStackNode::to_node() const { return write_node(*this); }
ItemStackNode ItemStackNode::from_node(const Node& n) { return read_node<ItemStackNode>(n); }
Node ChatNode::to_node() const { return write_node(*this); }
ChatNode ChatNode::from_node(const Node& n) { return read_node<ChatNode>(n); }
Node ProgramNode::to_node() const { return write_node(*this); }
ProgramNode ProgramNode::from_node(const Node& n) { return read_node<ProgramNode>(n); }
Node TimeNode::to_node() const { return write_node(*this); }
TimeNode TimeNode::from_node(const Node& n) { return read_node<TimeNode>(n); }
Node TaskNode::to_node() const { return write_node(*this); }
TaskNode TaskNode::from_node(const Node& n) { return read_node<TaskNode>(n); }
Node NamedAbstractionNode::to_node() const { return write_node(*this); }
NamedAbstractionNode NamedAbstractionNode::from_node(const Node& n) { return read_node<NamedAbstractionNode>(n); }
Node SetNode::to_node() const { return write_node(*this); }
SetNode SetNode::from_node(const Node& n) { return read_node<SetNode>(n); }
Node DanceNode::to_node() const { return write_node(*this); }
DanceNode DanceNode::from_node(const Node& n) { return read_node<DanceNode>(n); }
Node BlockTypeNode::to_node() const { return write_node(*this); }
BlockTypeNode BlockTypeNode::from_node(const Node& n) { return read_node<BlockTypeNode>(n); }
Node MobTypeNode::to_node() const { return write_node(*this); }
MobTypeNode MobTypeNode::from_node(const Node& n) { return read_node<MobTypeNode>(n); }
Node RewardNode::to_node() const { return write_node(*this); }
RewardNode RewardNode::from_node(const Node& n) { return read_node<RewardNode>(n); }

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

}  // namespace droidlet::memory
