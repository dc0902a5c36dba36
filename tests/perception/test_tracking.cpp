#include <catch2/catch.hpp>

#include <random>

#include "droidlet/perception/dedup.hpp"
#include "droidlet/perception/tracking.hpp"

using namespace droidlet;
using namespace droidlet::perception;

TEST_CASE("the Hungarian solver finds the minimum-cost assignment") {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3, 2, 0, 5, 3, 2, 2;
  auto a = assign_min_cost(c);
  CHECK(a == std::vector<int>{1, 0, 2});  // 1 + 2 + 2 = 5, the optimum
  Eigen::MatrixXd r(3, 2);  // more rows than columns: one row stays unassigned
  r << 1, 9, 9, 1, 5, 6;
  auto b = assign_min_cost(r);
  CHECK(std::count(b.begin(), b.end(), -1) == 1);
  CHECK(b[0] == 0);
  CHECK(b[1] == 1);
}

TEST_CASE("SORT keeps ids through two crossing objects") {
  SortTracker tracker;
  std::vector<std::int64_t> ida, idb;
  for (int t = 0; t < 50; ++t) {
    double xa = 50 + 10 * t, xb = 550 - 10 * t;
    std::vector<Box2> dets = {{xa, 200, xa + 40, 240}, {xb, 212, xb + 40, 252}};
    if (t % 2) std::swap(dets[0], dets[1]);  // detection order carries no identity
    auto ids = tracker.update(dets);
    ida.push_back(t % 2 ? ids[1] : ids[0]);
    idb.push_back(t % 2 ? ids[0] : ids[1]);
  }
  int switches = 0;
  for (std::size_t i = 1; i < ida.size(); ++i) switches += (ida[i] != ida[i - 1]) + (idb[i] != idb[i - 1]);
  CHECK(switches <= 1);
  CHECK(ida.front() != idb.front());
  CHECK(ida.back() != idb.back());
}

TEST_CASE("SORT gives 20 static boxes 20 stable ids and drops lost tracks") {
  SortTracker::Config c;
  c.max_age = 2;
  SortTracker tracker(c);
  std::vector<Box2> dets;
  for (int i = 0; i < 20; ++i) dets.push_back({30.0 * i, 10, 30.0 * i + 20, 40});
  auto first = tracker.update(dets);
  for (int t = 0; t < 5; ++t) CHECK(tracker.update(dets) == first);
  std::set<std::int64_t> distinct(first.begin(), first.end());
  CHECK(distinct.size() == 20);
  for (int t = 0; t < 3; ++t) tracker.update({});
  CHECK(tracker.tracks().empty());
}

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
