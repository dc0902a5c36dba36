#include <catch2/catch.hpp>

#include <set>
#include <tuple>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/shapes.hpp"

using namespace droidlet;
using namespace droidlet::geometry;
using V = Eigen::Vector3i;

namespace {
V extent(const std::vector<ShapeBlock>& b) { return Schematic(b).dims(); }
bool has(const std::vector<ShapeBlock>& b, const V& c) {
  for (const auto& x : b)
    if (x.offset == c) return true;
  return false;
}
bool unique_cells(const std::vector<ShapeBlock>& b) {
  std::set<std::tuple<int, int, int>> s;
  for (const auto& x : b) s.insert({x.offset.x(), x.offset.y(), x.offset.z()});
  return s.size() == b.size();
}
bool starts_at_zero(const std::vector<ShapeBlock>& b) { return Schematic(b).bbox_min() == V::Zero(); }
}  // namespace

TEST_CASE("cube and cuboid: counts, extents, block", "[geometry][shapes]") {
  auto c = cube(3, "Gold");
  REQUIRE(c.size() == 27);
  REQUIRE(extent(c) == V(3, 3, 3));
  REQUIRE(c.front().block == "gold");
  auto r = cuboid(2, 3, 4, "stone");
  REQUIRE(r.size() == 24);
  REQUIRE(extent(r) == V(2, 3, 4));
  REQUIRE(starts_at_zero(r));
  REQUIRE_THROWS_WITH(cube(0, "gold"), Catch::Contains("cuboid: width must be between 1"));
  REQUIRE_THROWS_WITH(cube(2, "rainbow"), Catch::Contains("'rainbow' is not a material"));
}

TEST_CASE("sphere, hollow sphere, dome, ellipsoid", "[geometry][shapes]") {
  auto s1 = sphere(1, "stone");
  REQUIRE(s1.size() == 7);  // centre + 6 faces
  auto s = sphere(3, "stone");
  REQUIRE(extent(s) == V(7, 7, 7));
  REQUIRE(starts_at_zero(s));
  REQUIRE(has(s, {3, 3, 3}));
  REQUIRE_FALSE(has(s, {0, 0, 0}));
  auto h = hollow_sphere(3, 1, "stone");
  REQUIRE(extent(h) == V(7, 7, 7));
  REQUIRE(h.size() < s.size());
  REQUIRE_FALSE(has(h, {3, 3, 3}));  // empty inside
  REQUIRE(has(h, {3, 0, 3}));
  REQUIRE(unique_cells(h));
  auto d = dome(3, 1, "stone");
  REQUIRE(extent(d) == V(7, 4, 7));
  REQUIRE(starts_at_zero(d));
  REQUIRE_FALSE(has(d, {3, 0, 3}));  // open bottom centre
  REQUIRE(has(d, {3, 3, 3}));        // top
  auto e = ellipsoid(3, 1, 2, "stone");
  REQUIRE(extent(e) == V(7, 3, 5));
}

TEST_CASE("hollow cube keeps its walls only", "[geometry][shapes]") {
  REQUIRE(hollow_cube(3, 1, "stone").size() == 26);
  REQUIRE(hollow_cube(5, 1, "stone").size() == 125 - 27);
  REQUIRE(hollow_cube(5, 2, "stone").size() == 125 - 1);
  REQUIRE_FALSE(has(hollow_cube(3, 1, "stone"), {1, 1, 1}));
}

TEST_CASE("flat shapes in each orientation", "[geometry][shapes]") {
  REQUIRE(extent(square(4, Orientation::kXY, "stone")) == V(4, 4, 1));
  REQUIRE(extent(square(4, Orientation::kXZ, "stone")) == V(4, 1, 4));
  REQUIRE(extent(square(4, Orientation::kYZ, "stone")) == V(1, 4, 4));
  REQUIRE(square(4, Orientation::kXY, "stone").size() == 16);
  auto dk = disk(2, Orientation::kXZ, "stone");
  REQUIRE(dk.size() == 13);
  REQUIRE(extent(dk) == V(5, 1, 5));
  auto ring = circle(3, 1, Orientation::kXY, "stone");
  REQUIRE(extent(ring) == V(7, 7, 1));
  REQUIRE_FALSE(has(ring, {3, 3, 0}));  // centre empty
  REQUIRE(ring.size() < disk(3, Orientation::kXY, "stone").size());
  auto t = triangle(5, 1, Orientation::kXY, "stone");
  REQUIRE(t.size() == 5 + 3 + 1);
  REQUIRE(extent(t) == V(5, 3, 1));
  REQUIRE(triangle(5, 2, Orientation::kXY, "stone").size() == 18);
}

TEST_CASE("wall, tower, pyramid, arch", "[geometry][shapes]") {
  auto w = wall(3, 5, 1, Orientation::kXY, "brick");
  REQUIRE(w.size() == 15);
  REQUIRE(extent(w) == V(5, 3, 1));
  REQUIRE(extent(wall(3, 5, 2, Orientation::kYZ, "brick")) == V(2, 3, 5));
  REQUIRE_THROWS_WITH(wall(3, 5, 1, Orientation::kXZ, "brick"), Catch::Contains("stands upright"));
  auto t = tower(6, 1, "stone");
  REQUIRE(t.size() == 6);
  REQUIRE(extent(t) == V(1, 6, 1));
  auto p = pyramid(5, "sand");
  REQUIRE(p.size() == 25 + 9 + 1);
  REQUIRE(extent(p) == V(5, 3, 5));
  auto a = arch(3, 2, Orientation::kXY, "stone");
  REQUIRE(a.size() == 3 * 2 + 4);
  REQUIRE(extent(a) == V(4, 4, 1));
  REQUIRE_FALSE(has(a, {1, 0, 0}));  // the opening
}

TEST_CASE("make_shape by name with parameters and defaults", "[geometry][shapes]") {
  ShapeParams p;
  p.size = 2;
  p.block = "red wool";
  auto c = make_shape("Cube", p);
  REQUIRE(c.ok());
  REQUIRE(c->size() == 8);
  REQUIRE(c->blocks()[0].block == "red wool");
  ShapeParams r;
  r.width = 2;
  r.height = 1;
  r.length = 3;
  REQUIRE(make_shape("rectangle", r)->dims() == V(2, 1, 3));
  ShapeParams hs;
  hs.radius = 2;
  REQUIRE(make_shape("hollow_sphere", hs)->dims() == V(5, 5, 5));
  ShapeParams ws;
  ws.height = 2;
  ws.length = 4;
  ws.orientation = "yz";
  REQUIRE(make_shape("wall", ws)->dims() == V(1, 2, 4));
  for (const auto& n : shape_names()) {
    INFO(n);
    REQUIRE(make_shape(n, ShapeParams{})->size() > 0);
  }
  auto bad = make_shape("hexagon", p);
  REQUIRE_FALSE(bad.ok());
  REQUIRE(bad.error().code == ErrorCode::kNotFound);
  REQUIRE_THAT(bad.error().message, Catch::Contains("unknown shape 'hexagon'"));
  ShapeParams neg;
  neg.size = -1;
  REQUIRE_THAT(make_shape("cube", neg).error().message, Catch::Contains("must be between 1"));
  ShapeParams badblock;
  badblock.block = "plaid wool";
  REQUIRE_THAT(make_shape("cube", badblock).error().message, Catch::Contains("'plaid' is not a colour"));
  ShapeParams badorient;
  badorient.orientation = "diagonal";
  REQUIRE_THAT(make_shape("square", badorient).error().message, Catch::Contains("unknown orientation"));
}

TEST_CASE("Schematic: bounding box, translate, placement, recolour, JSON", "[geometry][schematic]") {
  Schematic s(cube(2, "gold"), {10, 63, -4});
  REQUIRE(s.bbox_min() == V(10, 63, -4));
  REQUIRE(s.bbox_max() == V(11, 64, -3));
  REQUIRE(s.dims() == V(2, 2, 2));
  auto t = s.translated({1, 0, 1});
  REQUIRE(t.bbox_min() == V(11, 63, -3));
  REQUIRE(s.placed_at({0, 0, 0}).bbox_max() == V(1, 1, 1));
  auto wb = s.world_blocks();
  REQUIRE(wb.size() == 8);
  REQUIRE(wb.front().first.y() == 63);  // bottom layer first
  REQUIRE(wb.back().first.y() == 64);
  REQUIRE(s.with_block("Blue Wool").blocks()[3].block == "blue wool");
  auto back = Schematic::from_json(s.to_json());
  REQUIRE(back.origin() == s.origin());
  REQUIRE(back.size() == 8);
  REQUIRE_THROWS_WITH(Schematic::from_json(nlohmann::json::parse(R"({"blocks": [{"offset": [0, 0], "block": "gold"}]})")),
                      "schematic.blocks[0].offset: expected 3 integers");
  auto cells = Schematic::from_cells({{{5, 63, 5}, "iron"}, {{6, 64, 5}, "iron"}});
  REQUIRE(cells.origin() == V(5, 63, 5));
  REQUIRE(cells.blocks()[1].offset == V(1, 1, 0));
  REQUIRE(Schematic().dims() == V::Zero());
}

TEST_CASE("size words map to ranges, modifiers push them outwards, picks are seeded", "[geometry][size]") {
  auto tiny = size_range("tiny");
  auto small = size_range("small");
  auto medium = size_range("medium");
  auto large = size_range("large");
  auto huge = size_range("huge");
  auto gig = size_range("gigantic");
  REQUIRE(tiny->max <= small->max);
  REQUIRE(small->max <= medium->min);
  REQUIRE(medium->max <= large->min);
  REQUIRE(large->max <= huge->min);
  REQUIRE(huge->max <= gig->min);
  REQUIRE(size_range("big")->min == large->min);
  REQUIRE(size_range("very large")->min >= large->max);
  REQUIRE(size_range("really really huge")->min > huge->max);
  REQUIRE(size_range("extremely small")->max <= small->min);
  REQUIRE(size_range("Very Tiny")->max == 1);
  REQUIRE(size_range("very medium")->min == medium->min);
  REQUIRE_THAT(size_range("purple").error().message, Catch::Contains("'purple' is not a size word"));
  REQUIRE_FALSE(size_range("very").ok());
  REQUIRE_FALSE(size_range("large cube").ok());
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const int v = pick_size(*large, seed);
    REQUIRE(v >= large->min);
    REQUIRE(v <= large->max);
    REQUIRE(v == pick_size(*large, seed));
  }
  std::set<int> seen;
  for (std::uint64_t seed = 0; seed < 50; ++seed) seen.insert(*size_from_words("huge", seed));
  REQUIRE(seen.size() > 1);  // the seed matters
}
