#include <catch2/catch.hpp>

#include <fmt/ranges.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/testing/memory_contract.hpp"

using namespace droidlet;
using namespace droidlet::memory;

namespace {
std::string temp_db(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("droidlet_memory_test_" + name + "_" + std::to_string(::getpid()) + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p.string();
}
SqliteMemory::Config file_config(const std::string& path) {
  SqliteMemory::Config c;
  c.path = path;
  return c;
}
}  // namespace

TEST_CASE("contract holds in memory") {
  SqliteMemory m;
  auto failures = droidlet::testing::check_memory_contract(m);
  INFO(fmt::format("{}", fmt::join(failures, "\n")));
  CHECK(failures.empty());
}

TEST_CASE("contract holds on a file") {
  auto path = temp_db("contract");
  {
    SqliteMemory m(file_config(path));
    auto failures = droidlet::testing::check_memory_contract(m);
    INFO(fmt::format("{}", fmt::join(failures, "\n")));
    CHECK(failures.empty());
  }
  std::filesystem::remove(path);
}

TEST_CASE("tasks mirror status, parent and name") {
  SqliteMemory m;
  TaskNode parent;
  parent.task_id = 1;
  parent.name = "build";
  parent.status = "running";
  NodeId pn = m.upsert_task(parent);
  TaskNode child;
  child.task_id = 2;
  child.name = "move";
  child.status = "paused";
  child.parent = pn;
  child.run_count = 4;
  NodeId cn = m.upsert_task(child);
  CHECK(m.has_tag(cn, "PAUSED"));
  CHECK(m.has_name(pn, "BUILD"));
  CHECK(m.get_triples({TripleTerm::of(cn), std::string("_has_parent_task"), TripleTerm::of(pn)}).size() == 1);
  CHECK(m.task_node(2) == cn);
  CHECK(m.task_node(99) == 0);
  auto back = m.get<TaskNode>(cn);
  REQUIRE(back);
  CHECK(back->run_count == 4);
  CHECK(back->status == "paused");
  CHECK(back->parent == pn);
  m.set_time(50);
  child.status = "failed";
  m.upsert_task(child);
  CHECK(m.has_tag(cn, "FINISHED"));
  CHECK_FALSE(m.has_tag(cn, "PAUSED"));
  CHECK(m.get_node(cn)->data["finished_time"] == 50.0);
}

TEST_CASE("triples with text subjects and node objects") {
  SqliteMemory m;
  ReferenceObjectNode a;
  NodeId id = m.add(a);
  m.add_triple({0, TripleTerm::of(std::string("alice")), "likes", TripleTerm::of(id), 0.9});
  auto ts = m.get_triples({TripleTerm::of(std::string("alice")), std::nullopt, std::nullopt});
  REQUIRE(ts.size() == 1);
  CHECK(ts[0].object.node == id);
  CHECK(ts[0].confidence == Approx(0.9));
  // A duplicate replaces the confidence instead of adding a row.
  m.add_triple({0, TripleTerm::of(std::string("alice")), "likes", TripleTerm::of(id), 0.4});
  ts = m.get_triples({TripleTerm::of(std::string("alice")), std::nullopt, std::nullopt});
  REQUIRE(ts.size() == 1);
  CHECK(ts[0].confidence == Approx(0.4));
  CHECK(m.remove_triples({std::nullopt, std::string("likes"), std::nullopt}) == 1);
  CHECK_THROWS_WITH(m.add_triple({0, TripleTerm::of(NodeId{999999}), "x", TripleTerm::of(std::string("y")), 1}),
                    Catch::Contains("subject 999999 does not exist"));
  CHECK_THROWS_WITH(m.add_triple({0, TripleTerm::of(id), "", TripleTerm::of(std::string("y")), 1}),
                    Catch::Contains("needs a predicate"));
}

TEST_CASE("hostile tag text is data") {
  SqliteMemory m;
  ReferenceObjectNode a;
  NodeId id = m.add(a);
  const std::string evil = "'); DROP TABLE triples; --";
  const std::string quote = "it's \"quoted\" % _ \\";
  m.tag(id, evil);
  m.tag(id, quote);
  CHECK(m.nodes_with_tag(evil) == std::vector<NodeId>{id});
  CHECK(m.nodes_with_tag(quote) == std::vector<NodeId>{id});
  CHECK(m.nodes_with_tag("%").empty());
  auto q = parse_filters({{"triples", {{{"pred_text", "has_tag"}, {"obj_text", evil}}}}});
  CHECK(m.execute(q, {}).ids == std::vector<NodeId>{id});
  CHECK(m.tags_of(id) == std::vector<std::string>{evil, quote});
}

TEST_CASE("reopening a file restores nodes, triples and archives") {
  auto path = temp_db("reopen");
  NodeId id = 0, arch = 0, chat = 0, self = 0;
  {
    SqliteMemory m(file_config(path));
    self = m.self_id();
    m.set_time(5);
    DetectedObjectNode d;
    d.label = "cup";
    d.position = {1, 1, 1};
    d.feature = Eigen::VectorXf::Constant(4, 0.25f);
    id = m.add(d);
    m.tag(id, "mine");
    arch = m.archive(id);
    m.set_position(id, {2, 2, 2});
    chat = m.add_chat("bob", "where is my cup", 4);
  }
  {
    SqliteMemory m(file_config(path));
    CHECK(m.self_id() == self);
    CHECK(m.nodes_of_kind(NodeKind::kSelf).size() == 1);
    auto d = m.get<DetectedObjectNode>(id);
    REQUIRE(d);
    CHECK(d->label == "cup");
    CHECK(d->position == Eigen::Vector3d(2, 2, 2));
    CHECK(d->feature.isApprox(Eigen::VectorXf::Constant(4, 0.25f)));
    CHECK(m.has_tag(id, "mine"));
    CHECK(m.archives_of(id) == std::vector<NodeId>{arch});
    CHECK(m.get<DetectedObjectNode>(arch)->position == Eigen::Vector3d(1, 1, 1));
    CHECK(m.most_recent_incoming_chat()->id == chat);
    CHECK(m.nearest({2, 2, 2}, 1) == std::vector<NodeId>{id});
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

TEST_CASE("update events carry what changed") {
  SqliteMemory m;
  std::vector<MemoryEvent> events;
  m.subscribe([&](const MemoryEvent& e) { events.push_back(e); });
  ReferenceObjectNode a;
  NodeId id = m.add(a);
  m.tag(id, "red");
  m.untag(id, "red");
  m.set_position(id, {1, 1, 1});
  NodeId ar = m.archive(id);
  m.remove_node(id);
  std::vector<std::string> kinds;
  for (const auto& e : events) kinds.push_back(to_string(e.kind));
  CHECK(kinds == std::vector<std::string>{"insert", "tag", "untag", "update", "archive", "delete"});
  CHECK(events[1].triple->object.text == "red");
  CHECK(events[2].triple->predicate == "has_tag");
  CHECK(events[4].archive == ar);
  CHECK(events[5].node == id);
}

TEST_CASE("forgetting drops stale objects and bounds archives") {
  SqliteMemory m;
  ForgetPolicy policy;
  policy.forget_after = 10;
  policy.max_archives_per_node = 2;
  m.set_forget_policy(policy);
  m.set_time(0);
  ReferenceObjectNode a;
  NodeId stale = m.add(a);
  NodeId kept = m.add(a);
  m.tag(kept, "_keep");
  NodeId fresh = m.add(a);
  PlayerNode p;
  p.name = "alice";
  NodeId player = m.add(p);
  for (int i = 0; i < 4; ++i) m.archive(fresh);
  CHECK(m.archives_of(fresh).size() == 2);
  m.set_time(15);
  m.attend(fresh);
  m.apply_forget_policy();
  CHECK_FALSE(m.exists(stale));
  CHECK(m.exists(kept));
  CHECK(m.exists(fresh));
  CHECK(m.exists(player));
  CHECK(m.exists(m.self_id()));
}

TEST_CASE("housekeeping runs the forget policy from the agent loop") {
  Agent agent;
  SqliteMemory::Config c;
  c.forget_after = 1.0;
  auto mem = std::make_shared<SqliteMemory>(c);
  ReferenceObjectNode a;
  NodeId id = mem->add(a);
  agent.set_memory(mem);
  agent.run(30);  // 3 s of simulated time
  CHECK(mem->time() == Approx(agent.now() - 0.1).margin(0.11));
  CHECK_FALSE(mem->exists(id));
}

TEST_CASE("transactions roll back on exceptions") {
  SqliteMemory m;
  std::size_t before = m.node_count();
  CHECK_THROWS_WITH(m.transaction([&] {
    ReferenceObjectNode a;
    m.add(a);
    throw std::runtime_error("boom");
  }), "boom");
  CHECK(m.node_count() == before);
  CHECK(m.nodes_of_kind(NodeKind::kReferenceObject).empty());
}

TEST_CASE("spatial index: nearest, radius, box") {
  SqliteMemory m;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-50, 50);
  std::vector<std::pair<NodeId, Eigen::Vector3d>> pts;
  m.transaction([&] {
    for (int i = 0; i < 300; ++i) {
      ReferenceObjectNode a;
      a.position = {u(rng), u(rng), u(rng)};
      pts.emplace_back(m.add(a), a.position);
    }
  });
  Eigen::Vector3d q(3, -4, 5);
  std::vector<std::pair<double, NodeId>> brute;
  for (auto& [id, p] : pts) brute.emplace_back((p - q).norm(), id);
  std::sort(brute.begin(), brute.end());
  auto near = m.nearest(q, 5, {NodeKind::kReferenceObject});
  REQUIRE(near.size() == 5);
  for (int i = 0; i < 5; ++i) CHECK(near[i] == brute[i].second);
  auto within = m.within_radius(q, 15, {NodeKind::kReferenceObject});
  std::size_t expect = std::count_if(brute.begin(), brute.end(), [](auto& b) { return b.first <= 15; });
  CHECK(within.size() == expect);
  auto box = m.within_box({0, 0, 0}, {50, 50, 50}, {NodeKind::kReferenceObject});
  std::size_t in_box = std::count_if(pts.begin(), pts.end(), [](auto& e) { return (e.second.array() >= 0).all(); });
  CHECK(box.size() == in_box);
}

TEST_CASE("memory/sqlite is registered with a strict config") {
  auto reg = ComponentRegistry::with_builtins();
  auto& r = reg.of<Memory>();
  CHECK(r.contains("memory/sqlite"));
  ComponentArgs args;
  auto mem = r.create("memory/sqlite", args, {{"path", ":memory:"}}, "memory");
  CHECK(mem->self_id() != 0);
  args.json_path = "memory.config";
  CHECK_THROWS_WITH(r.create("memory/sqlite", args, {{"pth", "x"}}, "memory"), Catch::Contains("memory.config.pth"));
}

TEST_CASE("misuse throws errors that say what is wrong") {
  SqliteMemory m;
  ReferenceObjectNode a;
  NodeId id = m.add(a);
  NodeId ar = m.archive(id);
  CHECK_THROWS_WITH(m.remove_node(m.self_id()), "memory: the self node cannot be removed");
  CHECK_THROWS_WITH(m.tag(ar, "x"), Catch::Contains("archives are read-only"));
  CHECK_THROWS_WITH(m.set_position(ar, {1, 1, 1}), Catch::Contains("no live node"));
  CHECK_THROWS_WITH(m.set_position(424242, {1, 1, 1}), Catch::Contains("no live node 424242"));
  CHECK_THROWS_WITH(m.archive(424242), Catch::Contains("no live node 424242"));
  PlayerNode p;
  p.id = id;
  CHECK_THROWS_WITH(m.update(p), Catch::Contains("is a reference_object, not a player"));
  ReferenceObjectNode missing;
  missing.id = 424242;
  CHECK_THROWS_AS(m.update(missing), NotFoundError);
  CHECK_FALSE(m.get_node(424242).has_value());
  CHECK_FALSE(m.get<ReferenceObjectNode>(424242).has_value());
}

TEST_CASE("set_positions moves many nodes in one transaction and reports each") {
  SqliteMemory m;
  ReferenceObjectNode a;
  NodeId x = m.add(a), y = m.add(a);
  int updates = 0;
  m.subscribe([&](const MemoryEvent& e) { updates += e.kind == MemoryEventKind::kUpdate; });
  m.set_time(2);
  m.set_positions({{x, {1, 0, 0}}, {y, {0, 0, 1}}});
  CHECK(updates == 2);
  CHECK(m.get_node(x)->position == Eigen::Vector3d(1, 0, 0));
  CHECK(m.get_node(y)->updated_time == 2);
  CHECK(m.within_radius({0, 0, 1}, 0.1) == std::vector<NodeId>{y});
  CHECK_THROWS_WITH(m.set_positions({{x, {5, 5, 5}}, {999999, {1, 1, 1}}}), Catch::Contains("no live node 999999"));
  CHECK(m.get_node(x)->position == Eigen::Vector3d(1, 0, 0));  // rolled back
}
