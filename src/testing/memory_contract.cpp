// check_memory_contract: what every Memory backend must do, through the interface only.
#include "droidlet/testing/memory_contract.hpp"

#include <algorithm>

#include "droidlet/memory/query.hpp"

namespace droidlet::testing {

using namespace droidlet::memory;

std::vector<std::string> check_memory_contract(Memory& m) {
  std::vector<std::string> failures;
  auto expect = [&](bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  };
  auto contains = [](const std::vector<NodeId>& v, NodeId id) { return std::find(v.begin(), v.end(), id) != v.end(); };

  // Events: every change is seen.
  std::vector<MemoryEventKind> seen;
  int handle = m.subscribe([&](const MemoryEvent& e) { seen.push_back(e.kind); });
  auto saw = [&](MemoryEventKind k) { return std::find(seen.begin(), seen.end(), k) != seen.end(); };

  m.set_time(10);
  // Self.
  NodeId self = m.self_id();
  expect(self != 0, "self_id() is 0: the memory must create a self node");
  expect(m.kind_of(self) == NodeKind::kSelf, "self node has kind self");
  expect(m.has_tag(self, "SELF"), "self node is tagged SELF");

  // Nodes.
  ReferenceObjectNode cube;
  cube.name = "cube";
  cube.position = {1, 2, 3};
  cube.yaw = 0.5;
  cube.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0.5, 1.5, 2.5), Eigen::Vector3d(1.5, 2.5, 3.5));
  NodeId c = m.add(cube);
  expect(c != 0 && c != self, "add() returns a fresh id");
  auto back = m.get<ReferenceObjectNode>(c);
  expect(back.has_value(), "get<ReferenceObjectNode>() finds the new node");
  if (back) {
    expect(back->position.isApprox(Eigen::Vector3d(1, 2, 3)), "position round-trips");
    expect(back->yaw == 0.5, "yaw round-trips");
    expect(back->bounds && back->bounds->max().isApprox(Eigen::Vector3d(1.5, 2.5, 3.5)), "bounds round-trip");
    expect(back->create_time == 10, "create_time is the memory time");
  }
  expect(m.has_name(c, "cube"), "a named reference object has_name its name");
  expect(!m.get<PlayerNode>(c).has_value(), "get<T>() of another kind is nullopt");
  expect(saw(MemoryEventKind::kInsert), "subscriber sees inserts");

  DetectedObjectNode chair;
  chair.label = "chair";
  chair.colour = "red";
  chair.properties = {"wooden"};
  chair.position = {5, 0, 5};
  chair.feature = Eigen::VectorXf::LinSpaced(8, 0, 1);
  NodeId ch = m.add(chair);
  auto chair_back = m.get<DetectedObjectNode>(ch);
  expect(chair_back && chair_back->feature.isApprox(chair.feature), "feature vector round-trips");
  expect(m.has_colour(ch, "red") && m.has_tag(ch, "wooden"), "detected object colour/properties are searchable");

  // Triples, including hostile text.
  const std::string hostile = "'); DROP TABLE triples; --";
  m.tag(c, "blue");
  m.tag(c, hostile);
  expect(m.has_tag(c, "blue"), "has_tag after tag");
  expect(m.has_tag(c, hostile), "hostile tag text is stored literally");
  expect(contains(m.nodes_with_tag(hostile), c), "nodes_with_tag finds the hostile tag");
  expect(saw(MemoryEventKind::kTag), "subscriber sees tag changes");
  auto tags = m.tags_of(c);
  expect(std::find(tags.begin(), tags.end(), "blue") != tags.end(), "tags_of lists the tag");
  expect(m.untag(c, "blue") && !m.has_tag(c, "blue"), "untag removes the tag");
  expect(!m.untag(c, "blue"), "untag of a missing tag returns false");
  expect(saw(MemoryEventKind::kUntag), "subscriber sees untags");
  m.add_triple({0, TripleTerm::of(ch), "near", TripleTerm::of(c), 0.5});
  auto ts = m.get_triples({std::nullopt, std::string("near"), TripleTerm::of(c)});
  expect(ts.size() == 1 && ts[0].subject.node == ch && ts[0].confidence == 0.5, "get_triples by predicate and object");

  // Queries.
  QueryContext ctx;
  Query q;
  q.triples.push_back({"has_tag", hostile, nullptr, std::nullopt, nullptr});
  auto r = m.execute(q, ctx);
  expect(r.ids == std::vector<NodeId>{c}, "FILTERS has_tag finds exactly the tagged node");
  Query qn;
  qn.triples.push_back({"has_name", std::string("wooden"), nullptr, std::nullopt, nullptr});
  expect(m.execute(qn, ctx).ids == std::vector<NodeId>{ch}, "has_name also matches tags");
  Query none;
  none.triples.push_back({"has_tag", std::string("no such tag"), nullptr, std::nullopt, nullptr});
  expect(m.execute(none, ctx).empty(), "nothing matched is an empty result");
  Query all;
  auto everything = m.execute(all, ctx);
  expect(!contains(everything.ids, self), "SELF is excluded from REFERENCE_OBJECT results");

  // Archives.
  m.set_time(20);
  NodeId a = m.archive(c);
  m.set_position(c, {9, 9, 9});
  auto arch = m.get<ReferenceObjectNode>(a);
  expect(arch && arch->position.isApprox(Eigen::Vector3d(1, 2, 3)), "an archive keeps the state at snapshot time");
  expect(arch && arch->archive_of == c, "an archive links to the live node");
  expect(m.archives_of(c) == std::vector<NodeId>{a}, "archives_of lists the archive");
  auto at = m.archived_tags(a);
  expect(std::find(at.begin(), at.end(), hostile) != at.end(), "archived tags are kept");
  expect(!contains(m.execute(q, ctx).ids, a), "archives do not appear in searches");
  expect(saw(MemoryEventKind::kUpdate), "subscriber sees updates");

  // Spatial.
  auto near = m.nearest({9, 9, 8}, 1);
  expect(near == std::vector<NodeId>{c}, "nearest finds the moved node");
  expect(contains(m.within_radius({5, 0, 5}, 1.0), ch), "within_radius finds a node at the centre");
  expect(!contains(m.within_box({0, 0, 0}, {1, 1, 1}), ch), "within_box excludes a node outside");

  // Chats.
  m.add_chat("alice", "hello", 1);
  m.add_chat(kAgentSpeaker, "hi alice", 2);
  auto recent = m.recent_chats(2);
  expect(recent.size() == 2 && recent[0].text == "hello" && recent[1].text == "hi alice", "recent_chats oldest first");
  auto incoming = m.most_recent_incoming_chat();
  expect(incoming && incoming->speaker == "alice", "most recent incoming chat skips the agent");

  // Tasks.
  TaskNode t;
  t.task_id = 7;
  t.name = "move";
  t.status = "running";
  NodeId tn = m.upsert_task(t);
  expect(m.has_tag(tn, "CURRENTLY_RUNNING"), "a running task is tagged CURRENTLY_RUNNING");
  t.status = "finished";
  expect(m.upsert_task(t) == tn, "upsert_task keeps one node per task");
  expect(m.has_tag(tn, "FINISHED") && !m.has_tag(tn, "CURRENTLY_RUNNING"), "a finished task is re-tagged FINISHED");
  Query tq;
  tq.memory_type = MemoryType::kTasks;
  tq.triples.push_back({"has_tag", std::string("FINISHED"), nullptr, std::nullopt, nullptr});
  expect(m.execute(tq, ctx).ids == std::vector<NodeId>{tn}, "memory_type TASKS finds the task");

  // Players, attention, abstractions: one node each, found again by key.
  PlayerNode bob;
  bob.name = "bob";
  bob.eid = 77;
  bob.position = {0, 0, 1};
  NodeId b = m.add(bob);
  expect(m.player_by_name("bob") == b && m.player_by_eid(77) == b, "player_by_name / player_by_eid find the player");
  NodeId look = m.set_attention(b, {1, 2, 3});
  expect(m.set_attention(b, {3, 2, 1}) == look && m.attention_of(b) == look, "one attention node per attender");
  expect(m.named_abstraction("idea") == m.named_abstraction("idea"), "named_abstraction is get-or-create");
  m.set_time(30);
  bob.id = b;
  bob.name = "robert";
  m.update(bob);
  auto bob_back = m.get<PlayerNode>(b);
  expect(bob_back && bob_back->create_time == 20 && bob_back->updated_time == 30, "update keeps create_time, stamps updated_time");
  expect(m.has_name(b, "robert") && !m.has_triple(b, "has_name", "bob"), "update re-writes has_name");
  std::size_t live = m.node_count();
  expect(m.nodes_of_kind(NodeKind::kPlayer) == std::vector<NodeId>{b}, "nodes_of_kind lists live nodes of the kind");

  // Deleting removes triples and archives.
  expect(m.remove_node(c), "remove_node returns true");
  expect(!m.exists(c) && !m.exists(a), "removed node and its archives are gone");
  expect(m.get_triples({std::nullopt, std::string("near"), TripleTerm::of(c)}).empty(), "triples pointing at a removed node are gone");
  expect(!m.has_tag(c, hostile), "a removed node's tags are gone");
  expect(saw(MemoryEventKind::kDelete), "subscriber sees deletes");
  expect(!m.remove_node(c), "removing twice returns false");
  expect(m.node_count() == live - 1, "node_count drops by one (archives are not counted)");

  expect(m.unsubscribe(handle), "unsubscribe returns true");
  std::size_t before = seen.size();
  m.tag(ch, "after");
  expect(seen.size() == before, "no events after unsubscribe");
  return failures;
}

}  // namespace droidlet::testing
