// dsl::parse_attribute and dsl::parse_location: the parts of FILTERS read on their own, as
// memory's JSON front-end reads them, with the same forms and errors as inside a query.
#include <catch2/catch.hpp>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/filters_parts.hpp"

using namespace droidlet;
using nlohmann::json;

TEST_CASE("parse_attribute: a name, droidlet's {attribute: ...} wrapper, computed attributes",
          "[dsl][filters_parts]") {
  auto height = dsl::parse_attribute(json("HEIGHT"), "a");
  CHECK(height.kind == dsl::Attribute::Kind::kName);
  CHECK(height.name == "HEIGHT");
  CHECK(dsl::parse_attribute(json("colour"), "a").name == "COLOUR");  // names fold case
  auto wrapped = dsl::parse_attribute(json{{"attribute", "NAME"}}, "a");
  CHECK(wrapped.name == "NAME");
  auto le = dsl::parse_attribute(
      json{{"linear_extent",
            {{"relative_direction", "LEFT"},
             {"frame", "AGENT"},
             {"source", {{"reference_object", {{"special_reference", "SPEAKER"}}}}}}}},
      "a");
  REQUIRE(le.kind == dsl::Attribute::Kind::kLinearExtent);
  REQUIRE(le.linear_extent);
  CHECK(*le.linear_extent->relative_direction == "LEFT");
  CHECK(le.linear_extent->frame->text == "AGENT");
  REQUIRE(le.linear_extent->source);
  CHECK(le.linear_extent->source->special_reference->text == "SPEAKER");
  auto nb = dsl::parse_attribute(
      json{{"num_blocks",
            {{"block_filters",
              {{"triples", {{{"pred_text", "has_colour"}, {"obj_text", "red"}}}}}}}}},
      "a");
  REQUIRE(nb.kind == dsl::Attribute::Kind::kNumBlocks);
  CHECK(nb.block_filters->triples.size() == 1);
  auto ti = dsl::parse_attribute(
      json{{"task_info", {{"reference_object", {{"attribute", "NAME"}}}}}}, "a");
  REQUIRE(ti.kind == dsl::Attribute::Kind::kTaskInfo);
  CHECK(ti.task_info->name == "NAME");
  CHECK_THROWS_WITH(dsl::parse_attribute(json("SMELL"), "q.attr"),
                    "q.attr: unknown value \"SMELL\"");
  CHECK_THROWS_WITH(
      dsl::parse_attribute(json{{"attribute", {{"linear_extent", {{"frame", "UPSIDE"}}}}}}, "q"),
      Catch::StartsWith("q.attribute.linear_extent.frame: unknown value \"UPSIDE\""));
}

TEST_CASE("parse_location: references, BETWEEN, steps, OTHER, legacy location_type",
          "[dsl][filters_parts]") {
  auto l = dsl::parse_location(
      json{{"relative_direction", "BETWEEN"},
           {"reference_object_1", {{"special_reference", "AGENT"}}},
           {"reference_object_2",
            {{"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "tree"}}}}}}}},
           {"steps", "3"}},
      "loc");
  CHECK(*l.relative_direction == "BETWEEN");
  REQUIRE(l.reference_object_1);
  CHECK(l.reference_object_1->special_reference->text == "AGENT");
  REQUIRE(l.reference_object_2);
  REQUIRE(l.reference_object_2->filters);
  CHECK(l.steps->text == "3");
  CHECK(dsl::parse_location(json("OTHER"), "loc").other);
  auto legacy = dsl::parse_location(json{{"location_type", "SPEAKER_POS"}}, "loc");
  REQUIRE(legacy.reference_object);
  CHECK(legacy.reference_object->special_reference->text == "SPEAKER");
  CHECK_THROWS_WITH(dsl::parse_location(json{{"relative_direction", "SIDEWAYS"}}, "loc"),
                    Catch::StartsWith("loc.relative_direction: unknown value \"SIDEWAYS\""));
  CHECK_THROWS_WITH(dsl::parse_location(json{{"colour", "red"}}, "loc"), "loc.colour: unknown key");
}
