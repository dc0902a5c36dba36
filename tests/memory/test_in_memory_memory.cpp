// InMemoryMemory: registration, transactions rolled back from its undo log, and agreement with
// SqliteMemory (the SQL engine) on a random world and many queries (the generic engine).
#include <catch2/catch.hpp>

#include <random>

#include "droidlet/core/registry.hpp"
#include "droidlet/memory/in_memory_memory.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

using namespace droidlet;
using namespace droidlet::memory;
using nlohmann::json;

TEST_CASE("memory/in_memory is registered with a strict config") {
  auto reg = ComponentRegistry::with_builtins();
  auto& r = reg.of<Memory>();
  REQUIRE(r.contains("memory/in_memory"));
  ComponentArgs args;
  auto mem = r.create("memory/in_memory", args, {{"agent_name", "robot"}, {"forget_after", 5}}, "memory");
  CHECK(mem->has_name(mem->self_id(), "robot"));
  CHECK(mem->forget_policy().forget_after == 5);
  args.json_path = "memory.config";
  CHECK_THROWS_WITH(r.create("memory/in_memory", args, {{"path", "x"}}, "memory"), Catch::Contains("memory.config.path"));
}

TEST_CASE("a failed transaction leaves nothing behind") {
  InMemoryMemory m;
  ReferenceObjectNode a;
  a.name = "table";
  a.position = {1, 1, 1};
  NodeId table = m.add(a);
  m.tag(table, "wooden");
  m.add_triple({0, TripleTerm::of(table), "near", TripleTerm::of(m.self_id()), 0.5});
  std::size_t count = m.node_count();
  CHECK_THROWS_WITH(m.transaction([&] {
    m.add(a);
    m.set_position(table, {9, 9, 9});
    m.untag(table, "wooden");
    m.add_triple({0, TripleTerm::of(table), "near", TripleTerm::of(m.self_id()), 0.9});
    m.archive(table);
    NodeId doomed = m.add(a);
    m.remove_node(doomed);
    m.remove_node(table);
    throw std::runtime_error("boom");
  }), "boom");
  CHECK(m.node_count() == count);
  REQUIRE(m.exists(table));
  CHECK(m.get_node(table)->position->isApprox(Eigen::Vector3d(1, 1, 1)));
  CHECK(m.has_tag(table, "wooden"));
  CHECK(m.has_name(table, "table"));
  auto near = m.get_triples({TripleTerm::of(table), std::string("near"), std::nullopt});
  REQUIRE(near.size() == 1);
  CHECK(near[0].confidence == 0.5);
  CHECK(m.archives_of(table).empty());
  CHECK(m.within_radius({1, 1, 1}, 0.1) == std::vector<NodeId>{table});
}

TEST_CASE("the generic engine agrees with SqliteMemory's SQL engine") {
  SqliteMemory sql;
  InMemoryMemory mem;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-20, 20);
  const std::vector<std::string> tags = {"red", "blue", "cube", "ball", "tall"};
  for (Memory* m : {static_cast<Memory*>(&sql), static_cast<Memory*>(&mem)}) {
    std::mt19937 r(5);
    std::uniform_real_distribution<double> v(-20, 20);
    PlayerNode p;
    p.name = "alice";
    p.position = {5, 0, 5};
    p.yaw = 1.0;
    NodeId alice = m->add(p);
    m->set_attention(alice, {0, 0, 0});
    for (int i = 0; i < 200; ++i) {
      m->set_time(i);
      ReferenceObjectNode a;
      a.position = {v(r), v(r), v(r)};
      double h = 1 + static_cast<double>(r() % 5);
      a.bounds = Eigen::AlignedBox3d(a.position - Eigen::Vector3d(0.5, 0, 0.5), a.position + Eigen::Vector3d(0.5, h, 0.5));
      if (r() % 4 == 0) a.name = "thing" + std::to_string(i % 7);
      NodeId id = m->add(a);
      for (int k = 0; k < 2; ++k) m->tag(id, tags[r() % tags.size()]);
      if (r() % 5 == 0) m->add_triple({0, TripleTerm::of(id), "has_colour", TripleTerm::of(tags[r() % 2]), 1});
    }
    TaskNode t;
    t.task_id = 3;
    t.name = "move";
    t.status = "running";
    m->upsert_task(t);
    m->add_chat("alice", "hello", 1);
  }
  const char* queries[] = {
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "red"}]})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "red"}, {"pred_text": "has_tag", "obj_text": "cube"}]})",
      R"({"triples": [{"pred_text": "has_colour", "obj_text": "blue"}]})",
      R"({"triples": [{"pred_text": "has_name", "obj_text": "thing3"}]})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "SELF"}]})",
      R"({"memory_type": "TASKS", "triples": [{"pred_text": "has_tag", "obj_text": "CURRENTLY_RUNNING"}]})",
      R"({"memory_type": "ALL", "triples": [{"pred_text": "has_tag", "obj_text": "ball"}]})",
      R"({"output": "COUNT", "triples": [{"pred_text": "has_tag", "obj_text": "tall"}]})",
      R"({"output": {"attribute": "HEIGHT"}, "triples": [{"pred_text": "has_tag", "obj_text": "ball"}]})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "cube"}],
          "selector": {"location": {"reference_object": {"special_reference": {"coordinates_span": "1 2 3"}}}}})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "cube"}],
          "selector": {"location": {"reference_object": {"special_reference": "SPEAKER"}}}})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "cube"}],
          "selector": {"location": {"reference_object": {"special_reference": "SPEAKER_LOOK"}, "relative_direction": "LEFT"}}})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "cube"}],
          "selector": {"return_quantity": {"argval": {"polarity": "MAX", "quantity": "HEIGHT", "ordinal": "THIRD"}}}})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "blue"}],
          "selector": {"return_quantity": {"random": "3"}, "same": "ALLOWED"}})",
      R"({"triples": [{"pred_text": "has_tag", "obj_text": "red"}],
          "comparator": {"input_left": {"value_extractor": {"attribute": "X"}}, "comparison_type": "GREATER_THAN",
                         "input_right": {"value_extractor": "0"}}})",
      R"({"triples": [{"pred_text": "has_tag", "obj": {"triples": [{"pred_text": "has_tag", "obj_text": "nothing"}]}}]})",
      R"({"memory_type": "CHAT", "author": "alice"})",
  };
  QueryContext ctx;
  ctx.speaker = "alice";
  ctx.now = 300;
  ctx.seed = 9;
  for (const char* text : queries) {
    INFO(text);
    Query parsed = parse_filters(json::parse(text));
    auto a = sql.execute(parsed, ctx), b = mem.execute(parsed, ctx);
    CHECK(a.ids == b.ids);
    CHECK(a.count == b.count);
    CHECK(a.kinds == b.kinds);
    CHECK(a.values == b.values);
  }
  for (int i = 0; i < 20; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    CHECK(sql.nearest(p, 3) == mem.nearest(p, 3));
    CHECK(sql.within_radius(p, 8) == mem.within_radius(p, 8));
  }
}
