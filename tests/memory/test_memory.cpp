// Memory's drivers over the storage hooks: the contract on every backend in the tree (SQL,
// in-process, and the thirteen-hook TinyMemory the backend guide shows), and what the drivers
// do for a backend that implements nothing but the hooks.
#include <catch2/catch.hpp>

#include <fmt/ranges.h>

#include <fstream>
#include <sstream>

#include "droidlet/memory/in_memory_memory.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/testing/memory_contract.hpp"
#include "memory/tiny_memory.hpp"

using namespace droidlet;
using namespace droidlet::memory;

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEMPLATE_TEST_CASE("every backend keeps the memory contract", "", SqliteMemory, InMemoryMemory, TinyMemory) {
  TestType m;
  auto failures = droidlet::testing::check_memory_contract(m);
  INFO(fmt::format("{}", fmt::join(failures, "\n")));
  CHECK(failures.empty());
}

TEST_CASE("the backend guide shows TinyMemory as it is compiled here") {
  std::string doc = read_text(std::string(DROIDLET_SOURCE_DIR) + "/docs/writing_a_memory_backend.md");
  std::string code = read_text(std::string(DROIDLET_SOURCE_DIR) + "/tests/memory/tiny_memory.hpp");
  REQUIRE_FALSE(code.empty());
  // The guide quotes the class from its first line to the end of the file.
  auto from = code.find("class TinyMemory");
  REQUIRE(from != std::string::npos);
  INFO("docs/writing_a_memory_backend.md must quote tests/memory/tiny_memory.hpp from 'class TinyMemory' on, verbatim");
  CHECK(doc.find(code.substr(from)) != std::string::npos);
}

TEST_CASE("drivers give a hooks-only backend times, implied triples, cascades and events") {
  TinyMemory m("robot");
  std::vector<MemoryEvent> events;
  m.subscribe([&](const MemoryEvent& e) { events.push_back(e); });
  CHECK(m.has_name(m.self_id(), "robot"));
  m.set_time(3);
  PlayerNode p;
  p.name = "alice";
  p.eid = 42;
  p.position = {1, 0, 0};
  NodeId alice = m.add(p);
  CHECK(m.player_by_name("alice") == alice);
  CHECK(m.player_by_eid(42) == alice);
  CHECK(m.has_tag(alice, "_player"));
  CHECK(m.get_node(alice)->create_time == 3);

  m.set_time(5);
  NodeId look = m.set_attention(alice, {0, 0, 4});
  CHECK(m.set_attention(alice, {0, 0, 5}) == look);  // one attention node per attender
  CHECK(m.attention_of(alice) == look);
  CHECK(m.get<AttentionNode>(look)->target.isApprox(Eigen::Vector3d(0, 0, 5)));
  CHECK(m.named_abstraction("chair") == m.named_abstraction("chair"));

  p.id = alice;
  p.name = "alicia";
  m.update(p);
  CHECK(m.has_name(alice, "alicia"));
  CHECK_FALSE(m.has_triple(alice, "has_name", "alice"));  // the old name's triple goes with it
  CHECK(m.get_node(alice)->create_time == 3);
  CHECK(m.get_node(alice)->updated_time == 5);

  m.set_time(6);
  m.attend(alice);
  CHECK(m.get_node(alice)->attended_time == 6);
  m.set_position(alice, {2, 0, 0});
  CHECK(m.nearest({2, 0, 0.1}, 1, {NodeKind::kPlayer}) == std::vector<NodeId>{alice});

  ReferenceObjectNode cube;
  cube.position = {0, 0, 0};
  NodeId c = m.add(cube);
  m.add_triple({0, TripleTerm::of(alice), "owns", TripleTerm::of(c), 1});
  NodeId a = m.archive(c);
  CHECK(m.remove_node(c));
  CHECK_FALSE(m.exists(a));
  CHECK(m.get_triples({std::nullopt, std::string("owns"), std::nullopt}).empty());
  auto kinds = [&] {
    std::vector<MemoryEventKind> k;
    for (const auto& e : events) k.push_back(e.kind);
    return k;
  }();
  for (auto want : {MemoryEventKind::kInsert, MemoryEventKind::kUpdate, MemoryEventKind::kTag, MemoryEventKind::kArchive,
                    MemoryEventKind::kDelete})
    CHECK(std::find(kinds.begin(), kinds.end(), want) != kinds.end());
}

TEST_CASE("drivers validate before a hook runs") {
  TinyMemory m;
  CHECK_THROWS_WITH(m.tag(777, "x"), Catch::Contains("triple subject 777 does not exist"));
  CHECK_THROWS_WITH(m.add_triple({0, TripleTerm::of(m.self_id()), "", TripleTerm::of("x"), 1}), Catch::Contains("needs a predicate"));
  CHECK_THROWS_WITH(m.add_triple({0, TripleTerm::of(m.self_id()), "p", TripleTerm::of(std::string()), 1}),
                    Catch::Contains("needs an object"));
  CHECK_THROWS_WITH(m.set_attention(777, {0, 0, 0}), Catch::Contains("no attender node 777"));
  CHECK_THROWS_WITH(m.attend(777), Catch::Contains("no node 777"));
  CHECK_THROWS_WITH(m.remove_node(m.self_id()), "memory: the self node cannot be removed");
  Query q;
  q.selector = Selector{};
  q.selector->quantity = Selector::Quantity::kArgval;
  q.selector->ordinal = 0;
  CHECK_THROWS_WITH(m.execute(q, {}), Catch::Contains("filters.selector.return_quantity.argval.ordinal"));
}

TEST_CASE("recent chats come newest last and skip the agent for incoming") {
  TinyMemory m;
  m.add_chat("alice", "one", 1);
  m.add_chat(kAgentSpeaker, "two", 2);
  m.add_chat("bob", "zero", 0.5);  // said earlier, recorded later: ordered by chat time
  auto recent = m.recent_chats(3);
  REQUIRE(recent.size() == 3);
  CHECK(recent[0].text == "zero");
  CHECK(recent[2].text == "two");
  CHECK(m.most_recent_incoming_chat()->text == "one");
  CHECK_FALSE(m.most_recent_incoming_chat(1.5).has_value());
}

TEST_CASE("forgetting works through the default hooks") {
  TinyMemory m;
  ForgetPolicy policy;
  policy.forget_after = 10;
  policy.max_archives_per_node = 1;
  ReferenceObjectNode a;
  NodeId old = m.add(a), kept = m.add(a);
  m.tag(kept, "_keep");
  m.archive(kept);
  m.archive(kept);
  CHECK(m.archives_of(kept).size() == 2);
  m.set_forget_policy(policy);
  m.set_time(20);
  NodeId fresh = m.add(a);
  CHECK(m.apply_forget_policy() == 2);  // `old` and one archive of `kept`
  CHECK_FALSE(m.exists(old));
  CHECK(m.exists(kept));
  CHECK(m.exists(fresh));
  CHECK(m.archives_of(kept).size() == 1);
}
