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
