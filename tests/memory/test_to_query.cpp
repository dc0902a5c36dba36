// memory::to_query: every FILTERS feature written as a typed dsl::Filters lowers to the same
// Query as its JSON (memory::parse_filters), and the lowering's own semantics (defaults, the
// nearest-to selector, counts) run against a memory.
#include <catch2/catch.hpp>
#include <sstream>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/memory/in_memory_memory.hpp"
#include "droidlet/memory/to_query.hpp"

using namespace droidlet;
using namespace droidlet::memory;
using nlohmann::json;

namespace {

std::string describe(const Query& q);

std::string describe(const LocationRef& r) {
  std::ostringstream o;
  o << "loc(" << static_cast<int>(r.kind) << "," << r.coordinates.transpose() << ","
    << (r.filters ? describe(*r.filters) : "-") << "," << r.relative_direction << "," << r.steps
    << "," << static_cast<int>(r.frame) << "," << (r.second ? describe(*r.second) : "-") << ")";
  return o.str();
}

std::string describe(const Attribute& a) {
  std::ostringstream o;
  o << "attr(" << static_cast<int>(a.kind) << "," << a.relative_direction << ","
    << static_cast<int>(a.frame) << "," << (a.source ? describe(*a.source) : "-") << ",[";
  for (const auto& b : a.block_names) o << b << ";";
  o << "]," << (a.inner ? describe(*a.inner) : "-") << ")";
  return o.str();
}

std::string describe(const ValueExpr& v) {
  std::ostringstream o;
  o << "val(" << static_cast<int>(v.kind) << "," << v.number << "," << v.text << ","
    << describe(v.attribute) << "," << (v.query ? describe(*v.query) : "-") << ")";
  return o.str();
}

std::string describe(const Query& q) {
  std::ostringstream o;
  o << "q(mt=" << static_cast<int>(q.memory_type) << ",out=" << static_cast<int>(q.output.kind)
    << ":" << describe(q.output.attribute) << ",triples=[";
  for (const auto& t : q.triples)
    o << t.pred_text << "|" << t.obj_text.value_or("-") << "|" << (t.obj ? describe(*t.obj) : "-")
      << "|" << t.subj_text.value_or("-") << "|" << (t.subj ? describe(*t.subj) : "-") << ";";
  o << "],cmp=[";
  for (const auto& c : q.comparators)
    o << describe(c.left) << static_cast<int>(c.op) << describe(c.right) << ","
      << c.close_tolerance.value_or(-1) << "," << c.modulus.value_or(-1) << "," << c.measure << ","
      << c.set_all << ";";
  o << "],sel=";
  if (q.selector) {
    const Selector& s = *q.selector;
    o << static_cast<int>(s.quantity) << "," << s.random_n << "," << static_cast<int>(s.same) << ","
      << s.polarity_max << "," << s.ordinal << "," << describe(s.argval_quantity) << ","
      << (s.location ? describe(*s.location) : "-");
  } else {
    o << "-";
  }
  o << ",author=" << q.author.value_or("-") << ",coref=" << q.contains_coreference
    << ",self=" << q.include_self << ")";
  return o.str();
}

dsl::Leaf text(const std::string& t) { return dsl::Leaf::of_text(t); }
dsl::Leaf fixed(const std::string& t) { return dsl::Leaf::of_fixed(t); }
dsl::Triple triple(const std::string& pred, const std::string& obj) {
  dsl::Triple t;
  t.pred_text = pred;
  t.obj_text = text(obj);
  return t;
}
dsl::Filters tagged(const std::string& tag) {
  dsl::Filters f;
  f.triples.push_back(triple("has_tag", tag));
  return f;
}
dsl::Attribute named(const std::string& name) {
  dsl::Attribute a;
  a.name = name;
  return a;
}
dsl::ReferenceObject special(const std::string& who) {
  dsl::ReferenceObject r;
  r.special_reference = fixed(who);
  return r;
}
dsl::ReferenceObject of_filters(dsl::Filters f) {
  dsl::ReferenceObject r;
  r.filters = std::move(f);
  return r;
}
dsl::ComparatorInput value(const std::string& v) {
  dsl::ComparatorInput in;
  in.value.leaf = text(v);
  return in;
}
dsl::ComparatorInput attribute_input(dsl::Attribute a) {
  dsl::ComparatorInput in;
  in.value.attribute = std::move(a);
  return in;
}

// The typed form and the JSON form lower to the same query.
void same(const dsl::Filters& typed, const json& j) {
  INFO(j.dump());
  CHECK(describe(to_query(typed)) == describe(parse_filters(j)));
}

json tag_json(const std::string& t) { return {{"pred_text", "has_tag"}, {"obj_text", t}}; }

}  // namespace

TEST_CASE("to_query: memory_type and output, typed as JSON", "[to_query]") {
  for (const char* mt : {"REFERENCE_OBJECT", "TASKS", "CHAT", "PROGRAM", "ALL"}) {
    dsl::Filters f;
    f.memory_type = mt;
    same(f, {{"memory_type", mt}});
  }
  dsl::Filters count;
  count.output = dsl::Output{dsl::Output::Kind::kCount, {}};
  same(count, {{"output", "COUNT"}});
  dsl::Filters mem;
  mem.output = dsl::Output{dsl::Output::Kind::kMemory, {}};
  same(mem, {{"output", "MEMORY"}});
  CHECK(to_query(count).output.kind == Output::Kind::kCount);
  for (const char* name : {"X",
                           "Y",
                           "Z",
                           "HEIGHT",
                           "WIDTH",
                           "SIZE",
                           "COLOUR",
                           "NAME",
                           "TAG",
                           "REF_TYPE",
                           "HEAD_PITCH",
                           "HEAD_YAW",
                           "BODY_YAW",
                           "BORN_TIME",
                           "MODIFY_TIME",
                           "VISIT_TIME",
                           "FINISHED_TIME",
                           "SPEAKER",
                           "CHAT",
                           "LOGICAL_FORM",
                           "LOCATION",
                           "RUN_COUNT",
                           "CURRENT_TIME"}) {
    dsl::Filters f;
    f.output = dsl::Output{dsl::Output::Kind::kAttribute, named(name)};
    same(f, {{"output", {{"attribute", name}}}});
  }
}

TEST_CASE("to_query: triples with text, nested queries, subjects and SELF", "[to_query]") {
  same(tagged("cube"), {{"triples", {tag_json("cube")}}});
  dsl::Filters self = tagged("SELF");
  CHECK(to_query(self).include_self);
  same(self, {{"triples", {tag_json("SELF")}}});
  dsl::Filters nested;
  dsl::Triple t;
  t.pred_text = "has_colour";
  t.obj = tagged("red");
  nested.triples.push_back(t);
  same(nested,
       {{"triples", {{{"pred_text", "has_colour"}, {"obj", {{"triples", {tag_json("red")}}}}}}}});
  dsl::Filters subj;
  dsl::Triple s;
  s.pred_text = "lives_in";
  s.subj_text = text("bob");
  subj.triples.push_back(s);
  dsl::Triple s2;
  s2.pred_text = "owns";
  s2.subj = tagged("player");
  subj.triples.push_back(s2);
  same(subj, {{"triples",
               {{{"pred_text", "lives_in"}, {"subj_text", "bob"}},
                {{"pred_text", "owns"}, {"subj", {{"triples", {tag_json("player")}}}}}}}});
  // legacy has_* keys on the query are triples too
  same(tagged("cube"), {{"has_tag", "cube"}});
}

TEST_CASE("to_query: comparators of every kind", "[to_query]") {
  for (const char* op : {"EQUAL", "NOT_EQUAL", "GREATER_THAN", "LESS_THAN", "GREATER_THAN_EQUAL",
                         "LESS_THAN_EQUAL"}) {
    dsl::Filters f;
    dsl::Comparator c;
    c.input_left = attribute_input(named("HEIGHT"));
    c.input_right = value("3");
    c.comparison_type = op;
    f.comparator.push_back(c);
    same(f, {{"comparator",
              {{{"input_left", {{"value_extractor", {{"attribute", "HEIGHT"}}}}},
                {"comparison_type", op},
                {"input_right", {{"value_extractor", "3"}}}}}}});
  }
  // CLOSE_TO / MOD_EQUAL / MOD_CLOSE with DEFAULT and given values; measure; set_comparison
  dsl::Filters f;
  dsl::Comparator c;
  c.input_left = attribute_input(named("BORN_TIME"));
  c.input_right = value("60");
  c.comparison_type = "MOD_CLOSE";
  c.close_tolerance = fixed("DEFAULT");
  c.modulus = text("7");
  c.comparison_measure = text("minutes");
  c.set_comparison = "ALL";
  f.comparator.push_back(c);
  json j = {
      {"comparator",
       {{{"input_left", {{"value_extractor", {{"attribute", "BORN_TIME"}}}}},
         {"comparison_type", {{"close_tolerance", {{"fixed_value", "DEFAULT"}}}, {"modulus", "7"}}},
         {"comparison_measure", "minutes"},
         {"set_comparison", "ALL"},
         {"input_right", {{"value_extractor", "60"}}}}}}};
  same(f, j);
  Query q = to_query(f);
  REQUIRE(q.comparators.size() == 1);
  CHECK(*q.comparators[0].close_tolerance == 1.0);  // DEFAULT tolerance
  CHECK(*q.comparators[0].modulus == 7.0);
  CHECK(q.comparators[0].measure == "MINUTES");
  CHECK(q.comparators[0].set_all);
  c.modulus = fixed("DEFAULT");
  f.comparator = {c};
  CHECK(*to_query(f).comparators[0].modulus == 2.0);  // DEFAULT modulus
  // a query as a value; a text value
  dsl::Filters g;
  dsl::Comparator d;
  d.input_left = attribute_input(named("NAME"));
  d.input_right = value("sphere");
  dsl::ComparatorInput qin;
  qin.form = dsl::ComparatorInput::Form::kFilters;
  qin.value.filters = tagged("cube");
  dsl::Comparator e;
  e.input_left = attribute_input(named("HEIGHT"));
  e.input_right = qin;
  e.comparison_type = "GREATER_THAN";
  g.comparator = {d, e};
  same(g, {{"comparator",
            {{{"input_left", {{"value_extractor", {{"attribute", "NAME"}}}}},
              {"input_right", {{"value_extractor", "sphere"}}}},
             {{"input_left", {{"value_extractor", {{"attribute", "HEIGHT"}}}}},
              {"comparison_type", "GREATER_THAN"},
              {"input_right", {{"filters", {{"triples", {tag_json("cube")}}}}}}}}}});
  CHECK(to_query(g).comparators[0].right.kind == ValueExpr::Kind::kText);
  CHECK(to_query(g).comparators[1].right.kind == ValueExpr::Kind::kQuery);
}

TEST_CASE("to_query: author, coreference, selectors", "[to_query]") {
  for (const char* who : {"AGENT", "SPEAKER"}) {
    dsl::Filters f;
    f.author = fixed(who);
    same(f, {{"author", who}});
  }
  dsl::Filters named_author;
  named_author.author = text("alice");
  same(named_author, {{"author", "alice"}});
  dsl::Filters coref = tagged("cube");
  coref.contains_coreference = "yes";
  same(coref, {{"triples", {tag_json("cube")}}, {"contains_coreference", "yes"}});
  CHECK(to_query(coref).contains_coreference);

  dsl::Filters all = tagged("cube");
  all.selector.emplace().all = true;
  same(all, {{"triples", {tag_json("cube")}}, {"selector", {{"return_quantity", "ALL"}}}});

  dsl::Filters random = tagged("cube");
  random.selector.emplace().random = text("three");
  random.selector->same = "ALLOWED";
  same(random, {{"triples", {tag_json("cube")}},
                {"selector", {{"return_quantity", {{"random", "three"}}}, {"same", "ALLOWED"}}}});
  CHECK(to_query(random).selector->random_n == 3);
  CHECK(to_query(random).selector->same == Selector::Same::kAllowed);

  // argval over a linear_extent from a source, in a frame, with an ordinal
  for (const char* frame : {"SPEAKER", "AGENT", "ABSOLUTE"}) {
    dsl::Filters f = tagged("cube");
    dsl::Argval av;
    av.polarity = "MIN";
    av.ordinal = text("2");
    dsl::Attribute le;
    le.kind = dsl::Attribute::Kind::kLinearExtent;
    le.linear_extent.emplace().relative_direction = "LEFT";
    le.linear_extent->frame = fixed(frame);
    le.linear_extent->source = special("SPEAKER");
    av.quantity = le;
    f.selector.emplace().argval = av;
    json jle = {{"linear_extent",
                 {{"relative_direction", "LEFT"},
                  {"frame", frame},
                  {"source", {{"reference_object", {{"special_reference", "SPEAKER"}}}}}}}};
    same(f,
         {{"triples", {tag_json("cube")}},
          {"selector",
           {{"return_quantity",
             {{"argval",
               {{"polarity", "MIN"}, {"ordinal", "2"}, {"quantity", {{"attribute", jle}}}}}}}}}});
    Query q = to_query(f);
    CHECK(q.selector->ordinal == 2);
    CHECK_FALSE(q.selector->polarity_max);
  }
  // a frame given by a player's name is read in the speaker's frame
  dsl::Attribute pf;
  pf.kind = dsl::Attribute::Kind::kLinearExtent;
  pf.linear_extent.emplace().frame = text("bob");
  dsl::Filters pff;
  pff.output = dsl::Output{dsl::Output::Kind::kAttribute, pf};
  CHECK(to_query(pff).output.attribute.frame == Frame::kSpeaker);
  same(pff,
       {{"output", {{"attribute", {{"linear_extent", {{"frame", {{"player_span", "bob"}}}}}}}}}});
}

TEST_CASE("to_query: locations in selectors, legacy filters.location, BETWEEN, coordinates",
          "[to_query]") {
  // a location alone selects the nearest
  for (const char* dir : {"NEAR", "AROUND", "INSIDE", "OUTSIDE", "LEFT", "RIGHT", "FRONT", "BACK",
                          "UP", "DOWN", "AWAY"}) {
    dsl::Filters f = tagged("cube");
    dsl::Location loc;
    loc.relative_direction = dir;
    loc.reference_object = of_filters(tagged("sphere"));
    loc.steps = text("2");
    f.selector.emplace().location = loc;
    json jl = {{"relative_direction", dir},
               {"steps", "2"},
               {"reference_object", {{"filters", {{"triples", {tag_json("sphere")}}}}}}};
    same(f, {{"triples", {tag_json("cube")}}, {"selector", {{"location", jl}}}});
    same(f, {{"triples", {tag_json("cube")}}, {"location", jl}});  // legacy form
    Query q = to_query(f);
    CHECK(q.selector->quantity == Selector::Quantity::kArgval);
    CHECK_FALSE(q.selector->polarity_max);
    CHECK(q.selector->location->steps == 2);
    // with return_quantity ALL the location restricts, it does not choose
    f.selector->all = true;
    same(f, {{"triples", {tag_json("cube")}},
             {"selector", {{"return_quantity", "ALL"}, {"location", jl}}}});
    CHECK(to_query(f).selector->quantity == Selector::Quantity::kAll);
  }
  dsl::Filters between = tagged("cube");
  dsl::Location b;
  b.relative_direction = "BETWEEN";
  b.reference_object_1 = of_filters(tagged("red"));
  b.reference_object_2 = special("AGENT");
  between.selector.emplace().all = true;
  between.selector->location = b;
  same(between, {{"triples", {tag_json("cube")}},
                 {"selector",
                  {{"return_quantity", "ALL"},
                   {"location",
                    {{"relative_direction", "BETWEEN"},
                     {"reference_object_1", {{"filters", {{"triples", {tag_json("red")}}}}}},
                     {"reference_object_2", {{"special_reference", "AGENT"}}}}}}}});
  REQUIRE(to_query(between).selector->location->second);
  CHECK(to_query(between).selector->location->second->kind == LocationRef::Kind::kAgent);

  dsl::Filters at_coords = tagged("cube");
  dsl::ReferenceObject c;
  c.coordinates_span = text("(1, -2, 3.5)");
  dsl::Location cl;
  cl.reference_object = c;
  at_coords.selector.emplace().location = cl;
  same(at_coords, {{"triples", {tag_json("cube")}},
                   {"selector",
                    {{"location",
                      {{"reference_object",
                        {{"special_reference", {{"coordinates_span", "(1, -2, 3.5)"}}}}}}}}}});
  CHECK(to_query(at_coords).selector->location->coordinates == Eigen::Vector3d(1, -2, 3.5));
  for (const char* who : {"SPEAKER", "AGENT", "SPEAKER_LOOK"}) {
    dsl::Filters f = tagged("cube");
    dsl::Location l;
    l.reference_object = special(who);
    f.selector.emplace().location = l;
    same(f, {{"triples", {tag_json("cube")}},
             {"selector", {{"location", {{"reference_object", {{"special_reference", who}}}}}}}});
  }
}

TEST_CASE("to_query: num_blocks and task_info attributes", "[to_query]") {
  dsl::Attribute nb;
  nb.kind = dsl::Attribute::Kind::kNumBlocks;
  dsl::Filters bf;
  bf.triples.push_back(triple("has_colour", "red"));
  nb.block_filters = bf;
  dsl::Filters f;
  f.output = dsl::Output{dsl::Output::Kind::kAttribute, nb};
  same(f, {{"output",
            {{"attribute",
              {{"num_blocks",
                {{"block_filters",
                  {{"triples", {{{"pred_text", "has_colour"}, {"obj_text", "red"}}}}}}}}}}}}});
  CHECK(to_query(f).output.attribute.block_names == std::vector<std::string>{"red"});

  dsl::Attribute ti;
  ti.kind = dsl::Attribute::Kind::kTaskInfo;
  ti.task_info = named("NAME");
  dsl::Filters t;
  t.memory_type = "TASKS";
  t.output = dsl::Output{dsl::Output::Kind::kAttribute, ti};
  same(t, {{"memory_type", "TASKS"},
           {"output",
            {{"attribute", {{"task_info", {{"reference_object", {{"attribute", "NAME"}}}}}}}}}});
  REQUIRE(to_query(t).output.attribute.inner);
  CHECK(to_query(t).output.attribute.inner->kind == Attribute::Kind::kName);
}

TEST_CASE("to_query: what memory cannot answer is named by JSON path", "[to_query]") {
  dsl::Filters unresolved;
  dsl::Triple t;
  t.pred_text = "has_name";
  t.obj_text = dsl::Leaf::of_span(0, 2, 3);
  unresolved.triples.push_back(t);
  CHECK_THROWS_WITH(to_query(unresolved),
                    Catch::StartsWith("filters.triples[0].obj_text: span [0, [2, 3]] has no text"));

  dsl::Filters dest;
  dsl::Attribute le;
  le.kind = dsl::Attribute::Kind::kLinearExtent;
  le.linear_extent.emplace().destination = special("AGENT");
  dest.output = dsl::Output{dsl::Output::Kind::kAttribute, le};
  CHECK_THROWS_WITH(to_query(dest),
                    Catch::StartsWith("filters.output.attribute.linear_extent.destination:"));

  dsl::Filters this_task;
  this_task.special = fixed("THIS");
  CHECK_THROWS_WITH(to_query(this_task), Catch::StartsWith("filters.special:"));

  dsl::Filters between = tagged("cube");
  dsl::Location b;
  b.relative_direction = "BETWEEN";
  b.reference_object = special("AGENT");
  between.selector.emplace().location = b;
  CHECK_THROWS_WITH(to_query(between),
                    "filters.selector.location: BETWEEN needs reference_object_1 and "
                    "reference_object_2, or a reference_object "
                    "whose filters match both");

  dsl::Filters zero;
  dsl::Comparator c;
  c.input_left = attribute_input(named("X"));
  c.input_right = value("1");
  c.comparison_type = "MOD_EQUAL";
  c.modulus = text("0");
  zero.comparator.push_back(c);
  CHECK_THROWS_WITH(to_query(zero),
                    "filters.comparator[0].comparison_type.modulus: modulus must not be 0");

  dsl::Filters ord = tagged("cube");
  dsl::Argval av;
  av.ordinal = text("zeroth");
  av.quantity = named("HEIGHT");
  ord.selector.emplace().argval = av;
  CHECK_THROWS_WITH(
      to_query(ord),
      Catch::StartsWith("filters.selector.return_quantity.argval.ordinal: expected a number"));

  dsl::Filters block_type;
  block_type.output = dsl::Output{dsl::Output::Kind::kAttribute, named("BLOCK_TYPE")};
  CHECK_THROWS_WITH(
      to_query(block_type),
      "filters.output.attribute: attribute 'BLOCK_TYPE' is not supported by memory queries");

  dsl::Filters both;
  dsl::Triple bt = triple("has_tag", "x");
  bt.subj_text = text("y");
  both.triples.push_back(bt);
  CHECK_THROWS_WITH(to_query(both),
                    "filters.triples[0]: a triple may give an object or a subject, not both");

  dsl::Filters one_side = tagged("cube");
  one_side.comparator.emplace_back();
  CHECK_THROWS_WITH(to_query(one_side),
                    "filters.comparator[0].input_left: required key is missing");
  // the JSON path prefix is the caller's
  CHECK_THROWS_WITH(to_query(one_side, "reference_object.filters"),
                    Catch::StartsWith("reference_object.filters.comparator[0]"));
}

TEST_CASE("to_query runs: the nearest of a bare location, counts, SELF", "[to_query]") {
  InMemoryMemory m;
  ReferenceObjectNode a;
  a.position = {2, 0, 0};
  NodeId near = m.add(a);
  m.tag(near, "cube");
  a.position = {9, 0, 0};
  NodeId far = m.add(a);
  m.tag(far, "cube");
  QueryContext ctx;
  dsl::Filters f = tagged("cube");
  dsl::Location l;
  l.reference_object = special("AGENT");
  f.selector.emplace().location = l;
  CHECK(m.execute(to_query(f), ctx).ids == std::vector<NodeId>{near});
  f.selector->all = true;
  CHECK(m.execute(to_query(f), ctx).ids.size() == 2);
  dsl::Filters count = tagged("cube");
  count.output = dsl::Output{dsl::Output::Kind::kCount, {}};
  CHECK(m.execute(to_query(count), ctx).count == 2);
  dsl::Filters self = tagged("SELF");
  CHECK(m.execute(to_query(self), ctx).ids == std::vector<NodeId>{m.self_id()});
  (void)far;
}
