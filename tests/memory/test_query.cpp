#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "droidlet/memory/in_memory_memory.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

using namespace droidlet;
using namespace droidlet::memory;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A small world: the agent at the origin facing +z, alice at (10,0,0) facing +x looking at the
// blue cube, a red cube, a blue cube and a tall sphere. Every test runs on both backends: the
// SQL engine of SqliteMemory and the generic engine InMemoryMemory gets from the drivers.
template <class M>
struct World {
  M m;
  NodeId self = 0, alice = 0, red = 0, blue = 0, sphere = 0;
  QueryContext ctx;
  World() {
    self = m.self_id();
    PlayerNode p;
    p.name = "alice";
    p.position = {10, 0, 0};
    p.yaw = kPi / 2;
    alice = m.add(p);
    ReferenceObjectNode a;
    a.position = {2, 0, 0};
    red = m.add(a);
    m.tag(red, "cube");
    m.tag(red, "red");
    a.position = {-3, 0, 0};
    blue = m.add(a);
    m.tag(blue, "cube");
    m.tag(blue, "blue");
    a.position = {0, 0, 5};
    a.name = "sphere";
    a.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, 0, 4), Eigen::Vector3d(1, 4, 6));
    sphere = m.add(a);
    m.set_attention(alice, {-3, 0, 0});
    ctx.speaker = "alice";
    ctx.seed = 7;
  }
  std::vector<NodeId> ids(const json& filters) { return m.execute(parse_filters(filters), ctx).ids; }
  std::set<NodeId> set(const json& filters) {
    auto v = ids(filters);
    return {v.begin(), v.end()};
  }
  QueryResult run(const json& filters) { return m.execute(parse_filters(filters), ctx); }
};

json tag(const std::string& t) { return {{"pred_text", "has_tag"}, {"obj_text", t}}; }
json triples(std::initializer_list<json> ts) { return {{"triples", json(ts)}}; }

}  // namespace

TEMPLATE_TEST_CASE("triples: tags, has_* convention, intersection as a set", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  CHECK(w.set(triples({tag("cube")})) == std::set<NodeId>{w.red, w.blue});
  CHECK(w.ids(triples({{{"pred_text", "has_colour"}, {"obj_text", "red"}}})) == std::vector<NodeId>{w.red});
  CHECK(w.ids(triples({{{"pred_text", "has_name"}, {"obj_text", "sphere"}}})) == std::vector<NodeId>{w.sphere});
  CHECK(w.ids(triples({tag("cube"), tag("blue")})) == std::vector<NodeId>{w.blue});
  CHECK(w.ids(triples({tag("blue"), tag("cube")})) == std::vector<NodeId>{w.blue});
  CHECK(w.ids(triples({tag("cube"), tag("green")})).empty());
  // has_tag is exact: has_tag does not match has_name.
  CHECK(w.ids(triples({tag("sphere")})).empty());
}

TEMPLATE_TEST_CASE("SELF and SPEAKER", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto all = w.ids(json::object());
  CHECK(std::find(all.begin(), all.end(), w.self) == all.end());
  CHECK(std::find(all.begin(), all.end(), w.alice) != all.end());
  CHECK(w.ids(triples({tag("SELF")})) == std::vector<NodeId>{w.self});
  CHECK(w.ids(triples({tag("SPEAKER")})) == std::vector<NodeId>{w.alice});
  auto q = parse_filters(triples({tag("SELF")}));
  CHECK(q.include_self);
  // A typed query built in C++ asks for SELF the same way.
  Query typed;
  typed.triples.push_back({"has_tag", std::string("SELF"), nullptr, std::nullopt, nullptr});
  CHECK(w.m.execute(typed, w.ctx).ids == std::vector<NodeId>{w.self});
  Query with_self;
  with_self.include_self = true;
  auto everything = w.m.execute(with_self, w.ctx).ids;
  CHECK(std::find(everything.begin(), everything.end(), w.self) != everything.end());
}

TEMPLATE_TEST_CASE("nested obj / subj filters and text subjects", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  w.m.add_triple({0, TripleTerm::of(w.red), "near", TripleTerm::of(w.sphere), 1});
  w.m.add_triple({0, TripleTerm::of(std::string("alice")), "owns", TripleTerm::of(w.blue), 1});
  json nested = triples({{{"pred_text", "near"}, {"obj", {{"filters", triples({{{"pred_text", "has_name"}, {"obj_text", "sphere"}}})}}}}});
  CHECK(w.ids(nested) == std::vector<NodeId>{w.red});
  CHECK(w.ids(triples({{{"pred_text", "owns"}, {"subj_text", "alice"}}})) == std::vector<NodeId>{w.blue});
  json by_subj = triples({{{"pred_text", "near"}, {"subj", triples({tag("red")})}}});
  CHECK(w.ids(by_subj) == std::vector<NodeId>{w.sphere});
}

TEMPLATE_TEST_CASE("output MEMORY, COUNT and attributes", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto r = w.run({{"output", "COUNT"}, {"triples", {tag("cube")}}});
  CHECK(r.count == 2);
  r = w.run({{"output", {{"attribute", "X"}}}, {"triples", {tag("blue")}}});
  REQUIRE(r.values.size() == 1);
  CHECK(r.values[0] == -3.0);
  r = w.run({{"output", {{"attribute", "NAME"}}}, {"triples", {{{"pred_text", "has_name"}, {"obj_text", "sphere"}}}}});
  CHECK(r.values[0] == "sphere");
  r = w.run({{"output", {{"attribute", "TAG"}}}, {"triples", {tag("red")}}});
  CHECK(r.values[0] == json({"cube", "red"}));
  r = w.run({{"output", {{"attribute", "HEIGHT"}}}, {"triples", {{{"pred_text", "has_name"}, {"obj_text", "sphere"}}}}});
  CHECK(r.values[0] == 4.0);
  r = w.run({{"output", {{"attribute", "LOCATION"}}}, {"triples", {tag("red")}}});
  CHECK(r.values[0] == json({2.0, 0.0, 0.0}));
  r = w.run({{"output", "MEMORY"}, {"triples", {tag("red")}}});
  CHECK(r.kinds == std::vector<NodeKind>{NodeKind::kReferenceObject});
  CHECK(w.run({{"output", "COUNT"}, {"triples", {tag("nothing")}}}).count == 0);
}

TEMPLATE_TEST_CASE("memory_type CHAT, PROGRAM, TASKS, ALL", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  w.m.add_chat("alice", "build a house", 1);
  NodeId mine = w.m.add_chat(kAgentSpeaker, "ok", 2);
  ProgramNode p;
  // A named json, not `= {{...}}`: inside a template (this test case is one) clang before 17
  // never destroys the parameter of `operator=(basic_json)` built from a braced list, so the
  // default logical form leaked (LeakSanitizer, llvm-project issue 51037).
  p.logical_form = json{{"dialogue_type", "HUMAN_GIVE_COMMAND"}};
  NodeId pid = w.m.add(p);
  auto r = w.run({{"memory_type", "CHAT"}, {"author", "SPEAKER"}, {"output", {{"attribute", "CHAT"}}}});
  CHECK(r.values == std::vector<json>{"build a house"});
  CHECK(w.ids({{"memory_type", "CHAT"}, {"author", "AGENT"}}) == std::vector<NodeId>{mine});
  CHECK(w.ids({{"memory_type", "PROGRAM"}}) == std::vector<NodeId>{pid});
  r = w.run({{"memory_type", "PROGRAM"}, {"output", {{"attribute", "LOGICAL_FORM"}}}});
  CHECK(r.values[0]["dialogue_type"] == "HUMAN_GIVE_COMMAND");
  auto all = w.set({{"memory_type", "ALL"}});
  CHECK(all.count(pid) == 1);
  CHECK(all.count(w.red) == 1);
  CHECK(all.count(w.self) == 0);

  TaskNode t;
  t.task_id = 3;
  t.name = "build";
  t.status = "running";
  NodeId tn = w.m.upsert_task(t);
  w.m.add_triple({0, TripleTerm::of(tn), "task_reference_object", TripleTerm::of(w.sphere), 1});
  TaskNode done;
  done.task_id = 4;
  done.name = "move";
  done.status = "finished";
  NodeId dn = w.m.upsert_task(done);
  CHECK(w.ids({{"memory_type", "TASKS"}, {"triples", {tag("CURRENTLY_RUNNING")}}}) == std::vector<NodeId>{tn});
  CHECK(w.ids({{"memory_type", "TASKS"}, {"triples", {tag("FINISHED")}}}) == std::vector<NodeId>{dn});
  CHECK(w.ids({{"memory_type", "TASKS"}, {"triples", {{{"pred_text", "has_name"}, {"obj_text", "BUILD"}}}}}) == std::vector<NodeId>{tn});
  r = w.run({{"memory_type", "TASKS"},
             {"triples", {tag("CURRENTLY_RUNNING")}},
             {"output", {{"attribute", {{"task_info", {{"reference_object", "NAME"}}}}}}}});
  CHECK(r.values == std::vector<json>{"sphere"});
  r = w.run({{"memory_type", "TASKS"}, {"triples", {tag("FINISHED")}}, {"output", {{"attribute", "FINISHED_TIME"}}}});
  CHECK(r.values[0].is_number());
}

TEMPLATE_TEST_CASE("selector: random with same, argval with ordinal", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  // json::array, not `= {tag(...)}`: a braced list of one json is an array of it for gcc and a
  // copy of it for clang (CWG 1467), and a copy made every query fail under clang with
  // "filters.triples: expected a list of triples, got an object".
  json cubes = json::array({tag("cube")});
  auto one = w.ids({{"triples", cubes}, {"selector", {{"return_quantity", {{"random", "1"}}}, {"same", "DISALLOWED"}}}});
  REQUIRE(one.size() == 1);
  CHECK((one[0] == w.red || one[0] == w.blue));
  CHECK(w.ids({{"triples", cubes}, {"selector", {{"return_quantity", {{"random", "1"}}}, {"same", "DISALLOWED"}}}}) == one);
  auto five = w.ids({{"triples", cubes}, {"selector", {{"return_quantity", {{"random", "5"}}}, {"same", "DISALLOWED"}}}});
  CHECK(std::set<NodeId>(five.begin(), five.end()) == std::set<NodeId>{w.red, w.blue});
  auto req = w.ids({{"triples", cubes}, {"selector", {{"return_quantity", {{"random", "3"}}}, {"same", "REQUIRED"}}}});
  REQUIRE(req.size() == 3);
  CHECK((req[0] == req[1] && req[1] == req[2]));
  auto allowed = w.ids({{"triples", cubes}, {"selector", {{"return_quantity", {{"random", "4"}}}, {"same", "ALLOWED"}}}});
  CHECK(allowed.size() == 4);
  for (NodeId id : allowed) CHECK((id == w.red || id == w.blue));

  auto argval = [&](const char* pol, const char* ordinal) {
    return w.ids({{"triples", cubes},
                  {"selector", {{"return_quantity", {{"argval", {{"polarity", pol}, {"ordinal", ordinal}, {"quantity", "X"}}}}}}}});
  };
  CHECK(argval("MAX", "FIRST") == std::vector<NodeId>{w.red});
  CHECK(argval("MIN", "FIRST") == std::vector<NodeId>{w.blue});
  CHECK(argval("MAX", "SECOND") == std::vector<NodeId>{w.blue});
  CHECK(argval("MAX", "THIRD").empty());
  CHECK(w.ids({{"triples", cubes}, {"selector", {{"return_quantity", "ALL"}}}}).size() == 2);
}

TEMPLATE_TEST_CASE("selector location: AGENT, SPEAKER, SPEAKER_LOOK, coordinates, filters, directions", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto nearest = [&](const json& ro) {
    return w.ids({{"triples", {tag("cube")}}, {"selector", {{"location", {{"reference_object", ro}}}}}});
  };
  CHECK(nearest({{"special_reference", "AGENT"}}) == std::vector<NodeId>{w.red});
  CHECK(nearest({{"special_reference", "SPEAKER"}}) == std::vector<NodeId>{w.red});
  CHECK(nearest({{"special_reference", "SPEAKER_LOOK"}}) == std::vector<NodeId>{w.blue});
  CHECK(nearest({{"special_reference", {{"coordinates_span", "-3 0 1"}}}}) == std::vector<NodeId>{w.blue});
  CHECK(nearest({{"filters", triples({{{"pred_text", "has_name"}, {"obj_text", "sphere"}}})}}) == std::vector<NodeId>{w.red});

  // Alice faces +x, so her left is -z and her right +z.
  ReferenceObjectNode a;
  a.position = {10, 0, -4};
  NodeId left = w.m.add(a);
  w.m.tag(left, "cube");
  a.position = {10, 0, 4};
  NodeId right = w.m.add(a);
  w.m.tag(right, "cube");
  auto dir = [&](const char* d) {
    return w.ids({{"triples", {tag("cube")}},
                  {"selector", {{"location", {{"reference_object", {{"special_reference", "SPEAKER"}}}, {"relative_direction", d}}}}}});
  };
  CHECK(dir("LEFT") == std::vector<NodeId>{left});
  CHECK(dir("RIGHT") == std::vector<NodeId>{right});
  CHECK(dir("BACK") == std::vector<NodeId>{w.red});
  CHECK(dir("FRONT").empty());
  // steps move the reference point: 12 steps to the agent's left (+x) is closest to alice's cubes.
  // (a location's frame is not in droidlet's DSL: the typed query carries it)
  Query stepped_q = parse_filters({{"triples", {tag("cube")}},
                                   {"selector", {{"location", {{"reference_object", {{"special_reference", "AGENT"}}},
                                                               {"relative_direction", "LEFT"}, {"steps", "10"}}}}}});
  stepped_q.selector->location->frame = Frame::kAgent;
  stepped_q.selector->argval_quantity.source->frame = Frame::kAgent;
  auto stepped = w.m.execute(stepped_q, w.ctx).ids;
  CHECK(stepped == std::vector<NodeId>{left});
  // All cubes to alice's left or right, nearest first.
  auto all_right = w.ids({{"triples", {tag("cube")}},
                          {"selector", {{"return_quantity", "ALL"},
                                        {"location", {{"reference_object", {{"special_reference", "SPEAKER"}}}, {"relative_direction", "RIGHT"}}}}}});
  CHECK(all_right == std::vector<NodeId>{right});
}

TEMPLATE_TEST_CASE("selector location: NEAR, AROUND, INSIDE, OUTSIDE, BETWEEN restrict the candidates", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  ReferenceObjectNode a;
  a.position = {0, 0, 8};  // 2 beyond the sphere's far side
  NodeId by_sphere = w.m.add(a);
  w.m.tag(by_sphere, "cube");
  a.position = {0, 2, 5};  // within the sphere's box
  NodeId in_sphere = w.m.add(a);
  w.m.tag(in_sphere, "cube");
  a.position = {-0.5, 0, 0.5};  // on the way from red to blue
  NodeId middle = w.m.add(a);
  w.m.tag(middle, "cube");
  json sphere = {{"filters", triples({{{"pred_text", "has_name"}, {"obj_text", "sphere"}}})}};
  auto where = [&](const char* d) {
    return w.set({{"triples", {tag("cube")}},
                  {"selector", {{"return_quantity", "ALL"}, {"location", {{"reference_object", sphere}, {"relative_direction", d}}}}}});
  };
  CHECK(where("NEAR") == std::set<NodeId>{by_sphere, in_sphere});
  CHECK(where("AROUND") == where("NEAR"));
  CHECK(where("INSIDE") == std::set<NodeId>{in_sphere});
  CHECK(where("OUTSIDE") == std::set<NodeId>{w.red, w.blue, by_sphere, middle});
  // Without return_quantity, NEAR is the nearest of those near.
  CHECK(w.ids({{"triples", {tag("cube")}}, {"selector", {{"location", {{"reference_object", sphere}, {"relative_direction", "NEAR"}}}}}}) ==
        std::vector<NodeId>{in_sphere});
  json between = {{"relative_direction", "BETWEEN"},
                  {"reference_object_1", {{"filters", triples({tag("red")})}}},
                  {"reference_object_2", {{"filters", triples({tag("blue")})}}}};
  CHECK(w.set({{"triples", {tag("cube")}}, {"selector", {{"return_quantity", "ALL"}, {"location", between}}}}) == std::set<NodeId>{middle});
  CHECK_THROWS_WITH(parse_filters({{"selector", {{"location", {{"relative_direction", "BETWEEN"}}}}}}),
                    Catch::Contains("filters.selector.location: BETWEEN needs reference_object_1 and reference_object_2"));
}

TEMPLATE_TEST_CASE("set_comparison ALL over a list-valued attribute, ANY by default", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto cmp = [&](const char* op, const char* value, const char* set) {
    json c = {{"input_left", {{"value_extractor", {{"attribute", "TAG"}}}}}, {"comparison_type", op}, {"input_right", {{"value_extractor", value}}}};
    if (set) c["set_comparison"] = set;
    return w.set({{"triples", {tag("cube")}}, {"comparator", {c}}});
  };
  CHECK(cmp("EQUAL", "red", nullptr) == std::set<NodeId>{w.red});
  CHECK(cmp("EQUAL", "cube", "ALL").empty());          // red also has the tag "red"
  CHECK(cmp("NOT_EQUAL", "green", "ALL") == std::set<NodeId>{w.red, w.blue});
  CHECK(cmp("NOT_EQUAL", "red", "ALL") == std::set<NodeId>{w.blue});
  CHECK(cmp("NOT_EQUAL", "red", "ANY") == std::set<NodeId>{w.blue});
  CHECK_THROWS_WITH(cmp("EQUAL", "red", "SOME"), Catch::Contains("comparator[0].set_comparison: unknown value \"SOME\""));
}

TEMPLATE_TEST_CASE("attributes wrapped as droidlet writes them: {attribute: ...} in argval.quantity and task_info", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  json closest = {{"return_quantity",
                   {{"argval", {{"polarity", "MIN"}, {"ordinal", "FIRST"},
                                {"quantity", {{"attribute", {{"linear_extent", {{"source", {{"reference_object", {{"special_reference", "AGENT"}}}}}}}}}}}}}}}};
  CHECK(w.ids({{"triples", {tag("cube")}}, {"selector", closest}}) == std::vector<NodeId>{w.red});
  Query q = parse_filters({{"memory_type", "TASKS"},
                           {"output", {{"attribute", {{"task_info", {{"reference_object", {{"attribute", "NAME"}}}}}}}}}});
  REQUIRE(q.output.attribute.kind == Attribute::Kind::kTaskInfo);
  REQUIRE(q.output.attribute.inner);
  CHECK(q.output.attribute.inner->kind == Attribute::Kind::kName);
  // a task node linked to what it acts on answers with that node's attribute
  TaskNode t;
  t.task_id = 1;
  t.name = "build";
  t.status = "running";
  NodeId tn = w.m.upsert_task(t);
  w.m.add_triple({0, TripleTerm::of(tn), "task_reference_object", TripleTerm::of(w.sphere), 1.0});
  auto r = w.m.execute(q, w.ctx);
  REQUIRE(r.values.size() == 1);
  CHECK(r.values[0] == "sphere");
}

TEMPLATE_TEST_CASE("spatial nearest-with-tag agrees with brute force", "", SqliteMemory, InMemoryMemory) {
  TestType m;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-100, 100);
  std::vector<std::pair<NodeId, Eigen::Vector3d>> pts;
  std::map<NodeId, std::set<std::string>> tags;
  m.transaction([&] {
    for (int i = 0; i < 2000; ++i) {
      ReferenceObjectNode a;
      a.position = {u(rng), u(rng), u(rng)};
      NodeId id = m.add(a);
      pts.emplace_back(id, a.position);
      for (int k = 0; k < 2; ++k) {
        std::string t = "t" + std::to_string(rng() % 10);
        m.tag(id, t);
        tags[id].insert(t);
      }
    }
  });
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    std::string t = "t" + std::to_string(trial % 10);
    double best = 1e300;
    NodeId want = 0;
    for (auto& [id, q] : pts)
      if (tags[id].count(t) && (q - p).norm() < best) best = (q - p).norm(), want = id;
    json f = {{"triples", {tag(t)}},
              {"selector", {{"location", {{"reference_object", {{"special_reference", {{"coordinates_span", fmt::format("{} {} {}", p.x(), p.y(), p.z())}}}}}}}}}};
    CHECK(m.execute(parse_filters(f), {}).ids == std::vector<NodeId>{want});
    f["memory_type"] = "ALL";  // forces the general (non-R*Tree) path
    CHECK(m.execute(parse_filters(f), {}).ids == std::vector<NodeId>{want});
  }
}

TEMPLATE_TEST_CASE("comparators: every comparison type, tolerance, modulus, units, nested values", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto cmp = [&](json left, json type, json right, json extra = json::object()) {
    json c = {{"input_left", {{"value_extractor", left}}}, {"input_right", {{"value_extractor", right}}}, {"comparison_type", type}};
    c.update(extra);
    return w.set({{"triples", {tag("cube")}}, {"comparator", c}});
  };
  json x = {{"attribute", "X"}};
  CHECK(cmp(x, "GREATER_THAN", "0") == std::set<NodeId>{w.red});
  CHECK(cmp(x, "LESS_THAN", "0") == std::set<NodeId>{w.blue});
  CHECK(cmp(x, "GREATER_THAN_EQUAL", "2") == std::set<NodeId>{w.red});
  CHECK(cmp(x, "LESS_THAN_EQUAL", "-3") == std::set<NodeId>{w.blue});
  CHECK(cmp(x, "EQUAL", "2") == std::set<NodeId>{w.red});
  CHECK(cmp(x, "NOT_EQUAL", "2") == std::set<NodeId>{w.blue});
  CHECK(cmp(x, {{"close_tolerance", "1"}}, "-2.5") == std::set<NodeId>{w.blue});
  CHECK(cmp(x, {{"close_tolerance", "0.1"}}, "-2.5").empty());
  CHECK(cmp(x, {{"modulus", "2"}}, "0") == std::set<NodeId>{w.red});
  CHECK(cmp(x, {{"modulus", "2"}, {"close_tolerance", "0"}}, "1") == std::set<NodeId>{w.blue});
  CHECK(cmp({{"attribute", "TAG"}}, "EQUAL", "red") == std::set<NodeId>{w.red});
  CHECK(cmp({{"attribute", "TAG"}}, "NOT_EQUAL", "red") == std::set<NodeId>{w.blue});
  // A nested query as a value: the sphere's X is 0.
  json sphere_x = {{"filters", {{"output", {{"attribute", "X"}}}, {"triples", {{{"pred_text", "has_name"}, {"obj_text", "sphere"}}}}}}};
  CHECK(cmp(x, "GREATER_THAN", sphere_x) == std::set<NodeId>{w.red});
  // Units: born before one minute (60 s) vs after.
  w.m.set_time(100);
  ReferenceObjectNode late;
  NodeId l = w.m.add(late);
  w.m.tag(l, "cube");
  CHECK(cmp({{"attribute", "BORN_TIME"}}, "LESS_THAN", "1", {{"comparison_measure", "MINUTES"}}) == std::set<NodeId>{w.red, w.blue});
  CHECK(cmp({{"attribute", "BORN_TIME"}}, "GREATER_THAN", "1", {{"comparison_measure", "MINUTES"}}) == std::set<NodeId>{l});
  CHECK(cmp({{"attribute", "BORN_TIME"}}, "GREATER_THAN", "1", {{"comparison_measure", "SECONDS"}}) == std::set<NodeId>{l});
  // A list of comparators must all hold.
  json both = {{"triples", {tag("cube")}},
               {"comparator", {{{"input_left", {{"value_extractor", x}}}, {"comparison_type", "GREATER_THAN"}, {"input_right", {{"value_extractor", "-10"}}}},
                               {{"input_left", {{"value_extractor", x}}}, {"comparison_type", "LESS_THAN"}, {"input_right", {{"value_extractor", "0"}}}}}}};
  CHECK(w.set(both) == std::set<NodeId>{w.blue});
}

TEMPLATE_TEST_CASE("attributes: linear_extent in frames, num_blocks, times, colour", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto argmax = [&](json quantity, const char* pol = "MAX", json filters = json::array()) {
    if (filters.empty()) filters = json::array({tag("cube")});
    return w.ids({{"triples", filters},
                  {"selector", {{"return_quantity", {{"argval", {{"polarity", pol}, {"ordinal", "FIRST"}, {"quantity", quantity}}}}}}}});
  };
  json right_of_agent = {{"linear_extent", {{"relative_direction", "RIGHT"}, {"frame", "AGENT"}, {"source", {{"reference_object", {{"special_reference", "AGENT"}}}}}}}};
  CHECK(argmax(right_of_agent) == std::vector<NodeId>{w.blue});  // agent faces +z, right is -x
  json left_abs = {{"linear_extent", {{"relative_direction", "LEFT"}, {"frame", "ABSOLUTE"}}}};
  CHECK(argmax(left_abs) == std::vector<NodeId>{w.red});
  // In alice's frame (facing +x) the red cube (x=2) is further BACK than the blue one? No: BACK
  // is -x, so the blue cube at x=-3 is furthest back.
  json back_of_speaker = {{"linear_extent", {{"relative_direction", "BACK"}, {"frame", "SPEAKER"}, {"source", {{"reference_object", {{"special_reference", "SPEAKER"}}}}}}}};
  CHECK(argmax(back_of_speaker) == std::vector<NodeId>{w.blue});
  json away = {{"linear_extent", {{"relative_direction", "AWAY"}, {"source", {{"reference_object", {{"special_reference", "SPEAKER_LOOK"}}}}}}}};
  CHECK(argmax(away, "MIN") == std::vector<NodeId>{w.blue});
  auto r = w.run({{"triples", {tag("red")}}, {"output", {{"attribute", right_of_agent}}}});
  CHECK(r.values[0] == Approx(-2.0));

  VoxelObjectNode h1, h2;
  h1.blocks = {{{0, 0, 0}, "red wool"}, {{1, 0, 0}, "red wool"}, {{2, 0, 0}, "red wool"}, {{3, 0, 0}, "stone"}};
  h2.blocks = {{{10, 0, 0}, "red wool"}};
  for (int i = 0; i < 5; ++i) h2.blocks[{10, i + 1, 0}] = "dirt";
  NodeId a = w.m.add(h1), b = w.m.add(h2);
  w.m.tag(a, "house");
  w.m.tag(b, "house");
  BlockTypeNode dirt;
  dirt.type_name = "dirt";
  NodeId dt = w.m.add(dirt);
  w.m.tag(dt, "brown");
  json houses = json::array({tag("house")});
  CHECK(argmax({{"num_blocks", json::object()}}, "MAX", houses) == std::vector<NodeId>{b});
  CHECK(argmax({{"num_blocks", {{"block_filters", triples({{{"pred_text", "has_colour"}, {"obj_text", "red"}}})}}}}, "MAX", houses) == std::vector<NodeId>{a});
  CHECK(argmax({{"num_blocks", {{"block_filters", triples({{{"pred_text", "has_colour"}, {"obj_text", "brown"}}})}}}}, "MAX", houses) == std::vector<NodeId>{b});
  CHECK(argmax("HEIGHT", "MAX", houses) == std::vector<NodeId>{b});
  CHECK(argmax("WIDTH", "MAX", houses) == std::vector<NodeId>{a});
  // Authored by the agent: voxel objects the agent placed.
  VoxelObjectNode built;
  built.blocks = {{{20, 0, 0}, "stone"}};
  built.agent_placed = true;
  NodeId bid = w.m.add(built);
  w.m.tag(bid, "house");
  CHECK(w.ids({{"triples", houses}, {"author", "AGENT"}}) == std::vector<NodeId>{bid});
  w.m.add_triple({0, TripleTerm::of(a), "has_author", TripleTerm::of(std::string("alice")), 1});
  CHECK(w.ids({{"triples", houses}, {"author", "SPEAKER"}}) == std::vector<NodeId>{a});

  // Visit time follows attend().
  w.m.set_time(30);
  w.m.attend(w.blue);
  CHECK(argmax("VISIT_TIME") == std::vector<NodeId>{w.blue});
  w.m.add_triple({0, TripleTerm::of(w.red), "has_colour", TripleTerm::of(std::string("crimson")), 1});
  r = w.run({{"triples", {tag("red")}}, {"output", {{"attribute", "COLOUR"}}}});
  CHECK(r.values[0] == "crimson");
}

TEMPLATE_TEST_CASE("bad queries name the part that is wrong", "", SqliteMemory, InMemoryMemory) {
  World<TestType> w;
  auto err = [&](const json& f) {
    try {
      w.run(f);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(err({{"colour", "red"}}) == "filters.colour: unknown key");
  CHECK_THAT(err({{"memory_type", "FRIENDS"}}), Catch::StartsWith("filters.memory_type: unknown value \"FRIENDS\""));
  CHECK_THAT(err({{"selector", {{"return_quantity", "SOME"}}}}), Catch::StartsWith("filters.selector.return_quantity: unknown value \"SOME\""));
  CHECK_THAT(err({{"selector", {{"return_quantity", {{"random", "zero"}}}}}}), Catch::StartsWith("filters.selector.return_quantity.random: expected a number"));
  CHECK_THAT(err({{"selector", {{"return_quantity", {{"argval", {{"polarity", "BIG"}, {"quantity", "X"}}}}}}}}),
             Catch::StartsWith("filters.selector.return_quantity.argval.polarity: unknown value \"BIG\""));
  CHECK_THAT(err({{"selector", {{"return_quantity", {{"argval", {{"polarity", "MAX"}}}}}}}}),
             Catch::StartsWith("filters.selector.return_quantity.argval.quantity: required key is missing"));
  CHECK_THAT(err({{"output", {{"attribute", "SMELL"}}}}), Catch::StartsWith("filters.output.attribute: unknown value \"SMELL\""));
  CHECK_THAT(err({{"triples", {{{"pred_text", "has_tag"}}}}}), Catch::StartsWith("filters.triples[0]: a triple needs obj_text or subj_text"));
  CHECK_THAT(err({{"triples", "cube"}}), Catch::StartsWith("filters.triples: expected a list"));
  CHECK_THAT(err({{"selector", {{"location", {{"reference_object", {{"special_reference", {{"coordinates_span", "1 two 3"}}}}}}}}}}),
             Catch::StartsWith("filters.selector.location.reference_object.special_reference.coordinates_span: expected three numbers"));
  CHECK_THAT(err({{"selector", {{"location", {{"reference_object", {{"special_reference", "MOON"}}}}}}}}),
             Catch::StartsWith("filters.selector.location.reference_object.special_reference: unknown value \"MOON\""));
  CHECK_THAT(err({{"comparator", {{"input_left", {{"value_extractor", "1"}}}, {"input_right", {{"value_extractor", "2"}}}, {"comparison_type", "ABOUT"}}}}),
             Catch::StartsWith("filters.comparator.comparison_type: unknown value \"ABOUT\""));
  CHECK_THAT(err({{"comparator", {{"input_left", {{"value_extractor", "1"}}}}}}), Catch::StartsWith("filters.comparator[0].input_right: required key is missing"));
  CHECK_THAT(err({{"triples", {{{"pred_text", "near"}, {"obj", {{"filters", {{"memory_type", "X"}}}}}}}}}),
             Catch::StartsWith("filters.triples[0].obj.filters.memory_type: unknown value \"X\""));
  CHECK_THAT(err({{"comparator", {{"input_left", {{"value_extractor", {{"attribute", "X"}}}}}, {"input_right", {{"value_extractor", "0"}}}, {"comparison_type", {{"modulus", "0"}}}}}}),
             Catch::StartsWith("filters.comparator[0].comparison_type.modulus: modulus must not be 0"));
  // A typed query built in C++ is validated too.
  Query q;
  q.selector = Selector{};
  q.selector->quantity = Selector::Quantity::kRandom;
  q.selector->random_n = 0;
  CHECK_THROWS_WITH(w.m.execute(q, w.ctx), "filters.selector.return_quantity.random: must be at least 1");
  Query t;
  t.triples.push_back(TriplePattern{});
  CHECK_THROWS_WITH(w.m.execute(t, w.ctx), "filters.triples[0]: a triple needs an object or a subject");
  // Nothing matched is not an error.
  CHECK(w.run(triples({tag("unicorn")})).empty());
  // An unknown speaker makes SPEAKER locations match nothing.
  w.ctx.speaker = "nobody";
  CHECK(w.ids({{"triples", {tag("cube")}}, {"selector", {{"location", {{"reference_object", {{"special_reference", "SPEAKER"}}}}}}}}).empty());
}
