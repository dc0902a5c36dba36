#include <catch2/catch.hpp>

#include <random>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/dedup.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
ObjectPercept chair(double x, double y, double z, std::vector<float> feature) {
  ObjectPercept o;
  o.label = "chair";
  o.colour = "red";
  o.position = {x, y, z};
  o.feature = std::move(feature);
  return o;
}
}  // namespace

TEST_CASE("de-duplication turns 10 views of one object into one and two similar objects into two") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.04);
  std::normal_distribution<float> fn(0, 0.05f);
  std::vector<float> base = {0.9f, 0.1f, 0.3f, 0.2f};
  auto noisy = [&] {
    auto f = base;
    for (auto& v : f) v += fn(rng);
    return f;
  };
  SECTION("ten views from around one chair") {
    ObjectStore store;
    for (int v = 0; v < 10; ++v) store.add_frame({chair(1 + n(rng), n(rng) * 0.5, 2 + n(rng), noisy())});
    REQUIRE(store.objects().size() == 1);
    CHECK(store.objects()[0].views == 10);
    CHECK(store.objects()[0].percept.position.x() == Approx(1).margin(0.05));
  }
  SECTION("two similar chairs at the same x and height, 1 m apart in z, seen in turn") {
    // droidlet compared x and height and merged these two.
    ObjectStore store;
    for (int v = 0; v < 10; ++v) {
      store.add_frame({chair(1 + n(rng) * 0.2, 0, 2 + n(rng) * 0.2, noisy())});
      store.add_frame({chair(1 + n(rng) * 0.2, 0, 3 + n(rng) * 0.2, noisy())});
    }
    REQUIRE(store.objects().size() == 2);
    CHECK(store.objects()[0].views == 10);
    CHECK(store.objects()[1].views == 10);
  }
  SECTION("two similar chairs close together in one frame stay two") {
    ObjectStore store;
    for (int v = 0; v < 5; ++v) store.add_frame({chair(1, 0, 2, base), chair(1.2, 0, 2.1, base)});
    CHECK(store.objects().size() == 2);
  }
  SECTION("a different-looking object at the same place is new") {
    ObjectMatcher m;
    std::vector<KnownObject> known = {{7, chair(1, 0, 2, base), 3}};
    CHECK_FALSE(m.match(chair(1.05, 0, 2, base), known).is_new);
    CHECK(m.match(chair(1.05, 0, 2, base), known).id == 7);
    CHECK(m.match(chair(1.05, 0, 2, {0.f, 1.f, 0.f, 0.f}), known).is_new);
    CHECK(m.match(chair(1.05, 1.0, 2, base), known).is_new);  // stacked on top: different height
  }
}

TEST_CASE("matcher thresholds come from config and bad values name their path") {
  nlohmann::json j = {{"max_distance", 1.5}, {"same_colour", true}};
  auto c = load_config<MatchConfig>(j, "dedup");
  CHECK(c.max_distance == 1.5);
  CHECK(c.same_colour);
  CHECK_THROWS_WITH(load_config<MatchConfig>(nlohmann::json{{"max_distance", -1}}, "dedup"), Catch::Contains("dedup.max_distance"));
  CHECK_THROWS_WITH(load_config<MatchConfig>(nlohmann::json{{"max_dist", 1}}, "dedup"), Catch::Contains("max_dist"));
}

namespace {
// A view of an object `width` x `height` x `depth` whose bottom centre is `at`, as a depth-lifted
// partial view reports it: the centroid anywhere on the visible part, bounds of that part.
ObjectPercept partial_view(const std::string& label, const Eigen::Vector3d& at, double width, double depth, double height,
                           std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.4, 0.4), frac(0.5, 1.0), dy(-0.05, 0.05);
  ObjectPercept o;
  o.label = label;
  const double seen_w = width * frac(rng), seen_d = depth * frac(rng);
  o.position = at + Eigen::Vector3d(u(rng) * (width - seen_w + 0.1 * width), dy(rng), u(rng) * (depth - seen_d + 0.1 * depth));
  o.bounds = Eigen::AlignedBox3d(o.position - Eigen::Vector3d(seen_w / 2, 0, seen_d / 2),
                                 o.position + Eigen::Vector3d(seen_w / 2, height, seen_d / 2));
  return o;
}
}  // namespace

TEST_CASE("100 views of 5 objects of different sizes become 5 objects, two small ones side by side stay two") {
  // A sofa 2.2 m wide, a table 1.6 m, a dog, and two chairs 0.9 m apart: partial views of the
  // large ones scatter their centroids by far more than a fixed radius for chair-sized things.
  struct Thing {
    const char* label;
    Eigen::Vector3d at;
    double w, d, h;
  };
  const std::vector<Thing> things = {{"couch", {0, 0, 3}, 2.2, 0.9, 0.8},
                                     {"dining table", {3, 0, 1}, 1.6, 0.9, 0.75},
                                     {"dog", {-2, 0, -1}, 0.7, 0.3, 0.6},
                                     {"chair", {1, 0, -2}, 0.45, 0.45, 0.9},
                                     {"chair", {1.9, 0, -2}, 0.45, 0.45, 0.9}};
  auto run = [&](MatchConfig c) {
    std::mt19937 rng(11);
    ObjectStore store(c);
    for (int v = 0; v < 100; ++v) {
      std::vector<ObjectPercept> frame;
      for (std::size_t t = 0; t < things.size(); ++t)
        if ((v + t) % 3 != 0)  // each frame shows some of them
          frame.push_back(partial_view(things[t].label, things[t].at, things[t].w, things[t].d, things[t].h, rng));
      store.add_frame(frame);
    }
    return store.objects();
  };
  MatchConfig sized;
  sized.max_distance = 0.35;
  const auto objects = run(sized);
  CHECK(objects.size() == 5);
  int chairs = 0;
  for (const auto& o : objects) chairs += o.percept.label == "chair";
  CHECK(chairs == 2);
  // Without the size-relative radius the same views split the sofa and the table into many.
  MatchConfig fixed = sized;
  fixed.size_relative_distance = 0;
  CHECK(run(fixed).size() > 5);
}

TEST_CASE("the match radius grows with the larger of the two bounds and never shrinks below max_distance") {
  MatchConfig c;
  c.max_distance = 0.35;
  c.size_relative_distance = 0.5;
  ObjectPercept small, big;
  CHECK(match_radius(small, big, c) == Approx(0.35));  // no bounds: the fixed radius
  small.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 1, 0.3));
  CHECK(match_radius(small, big, c) == Approx(0.35));
  big.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.0, 1, 0.5));
  CHECK(match_radius(small, big, c) == Approx(1.0));
  CHECK_THROWS_WITH(load_config<MatchConfig>(nlohmann::json{{"size_relative_distance", -1}}, "writer"),
                    Catch::Contains("writer.size_relative_distance"));
}
