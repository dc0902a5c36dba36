#include <catch2/catch.hpp>

#include <random>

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
