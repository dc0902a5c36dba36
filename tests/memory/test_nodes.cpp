#include <catch2/catch.hpp>

#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

using namespace droidlet;
using namespace droidlet::memory;

TEST_CASE("every node kind round-trips through the typed classes") {
  SqliteMemory m;
  m.set_time(3);
  PlayerNode p;
  p.name = "alice";
  p.eid = 42;
  p.position = {1, 0, 2};
  p.yaw = 1.0;
  p.ref_type = "human";
  NodeId pid = m.add(p);
  auto pb = m.get<PlayerNode>(pid);
  REQUIRE(pb);
  CHECK(pb->name == "alice");
  CHECK(pb->eid == 42);
  CHECK(pb->ref_type == "human");
  CHECK(m.player_by_name("alice") == pid);
  CHECK(m.player_by_eid(42) == pid);
  CHECK(m.has_tag(pid, "_player"));

  auto self = m.get<SelfNode>(m.self_id());
  REQUIRE(self);
  CHECK(self->name == "agent");

  LocationNode loc;
  loc.position = {4, 5, 6};
  CHECK(m.get<LocationNode>(m.add(loc))->position == Eigen::Vector3d(4, 5, 6));

  NodeId att = m.set_attention(pid, {7, 0, 7}, "point");
  auto ab = m.get<AttentionNode>(att);
  REQUIRE(ab);
  CHECK(ab->attender == pid);
  CHECK(ab->target == Eigen::Vector3d(7, 0, 7));
  CHECK(ab->how == "point");
  CHECK(m.set_attention(pid, {8, 0, 8}) == att);
  CHECK(m.get<AttentionNode>(att)->target == Eigen::Vector3d(8, 0, 8));
  CHECK(m.attention_of(pid) == att);

  HumanPoseNode hp;
  hp.keypoints.resize(17, 3);
  hp.keypoints.setRandom();
  hp.track_id = 5;
  auto hb = m.get<HumanPoseNode>(m.add(hp));
  REQUIRE(hb);
  CHECK(hb->keypoints.isApprox(hp.keypoints));
  CHECK(hb->track_id == 5);

  VoxelObjectNode v;
  v.blocks = {{{0, 0, 0}, "stone"}, {{1, 0, 0}, "red wool"}};
  v.agent_placed = true;
  NodeId vid = m.add(v);
  auto vb = m.get<VoxelObjectNode>(vid);
  REQUIRE(vb);
  CHECK(vb->blocks == v.blocks);
  CHECK(vb->agent_placed);
  CHECK(m.get_node(vid)->position->isApprox(Eigen::Vector3d(0.5, 0, 0)));
  CHECK(m.has_tag(vid, "VOXEL_OBJECT"));

  InstSegNode is;
  is.cells = {{1, 2, 3}};
  is.labels = {"hole"};
  NodeId isid = m.add(is);
  CHECK(m.get<InstSegNode>(isid)->cells == is.cells);
  CHECK(m.has_tag(isid, "hole"));

  MobNode mob;
  mob.mob_type = "pig";
  mob.eid = 9;
  NodeId mid = m.add(mob);
  CHECK(m.get<MobNode>(mid)->mob_type == "pig");
  CHECK(m.has_name(mid, "pig"));

  ItemStackNode it;
  it.type_name = "apple";
  it.count = 3;
  CHECK(m.get<ItemStackNode>(m.add(it))->count == 3);

  ProgramNode prog;
  prog.logical_form = {{"dialogue_type", "NOOP"}};
  CHECK(m.get<ProgramNode>(m.add(prog))->logical_form == prog.logical_form);

  TimeNode tn;
  tn.time = 12.5;
  CHECK(m.get<TimeNode>(m.add(tn))->time == 12.5);

  NodeId na = m.named_abstraction("furniture");
  CHECK(m.named_abstraction("furniture") == na);
  CHECK(m.get<NamedAbstractionNode>(na)->name == "furniture");

  SetNode set;
  set.name = "my things";
  NodeId sid = m.add(set);
  m.add_triple({0, TripleTerm::of(mid), "set_member_", TripleTerm::of(sid), 1});
  CHECK(m.get_triples({std::nullopt, std::string("set_member_"), TripleTerm::of(sid)}).size() == 1);

  DanceNode d;
  d.name = "wiggle";
  d.steps = {"left", "right"};
  CHECK(m.get<DanceNode>(m.add(d))->steps == d.steps);

  SchematicNode sch;
  sch.name = "cube";
  sch.blocks = {{{0, 0, 0}, "dirt"}};
  CHECK(m.get<SchematicNode>(m.add(sch))->blocks == sch.blocks);

  BlockTypeNode bt;
  bt.type_name = "red wool";
  bt.block_id = 35;
  bt.meta = 14;
  auto btb = m.get<BlockTypeNode>(m.add(bt));
  CHECK(btb->block_id == 35);
  CHECK(btb->meta == 14);

  MobTypeNode mt;
  mt.type_name = "cow";
  mt.mob_id = 92;
  CHECK(m.get<MobTypeNode>(m.add(mt))->mob_id == 92);

  RewardNode rw;
  rw.value = "NEGATIVE";
  rw.time = 4;
  NodeId rid = m.add(rw);
  CHECK(m.get<RewardNode>(rid)->value == "NEGATIVE");
  CHECK(m.has_tag(rid, "neg_reward"));

  for (NodeKind k : all_node_kinds()) CHECK(node_kind_from_string(to_string(k)) == k);
  CHECK(m.nodes_of_kind(NodeKind::kPlayer) == std::vector<NodeId>{pid});
}
