#include <catch2/catch.hpp>

#include "droidlet/core/config.hpp"

using namespace droidlet;

namespace {
struct Demo {
  int count = 2;
  double rate = 0.5;
  std::string label = "x";
  std::vector<int> sizes{1, 2};
  void load(ConfigReader& r) { r.get("count", count).get("rate", rate).require("label", label).get("sizes", sizes); }
};
}  // namespace

TEST_CASE("strict config reading: defaults, types, unknown and missing keys", "[core][config]") {
  auto d = load_config<Demo>(nlohmann::json::parse(R"({"label": "y", "rate": 2})"), "demo");
  REQUIRE(d.count == 2);
  REQUIRE(d.rate == 2.0);
  REQUIRE(d.label == "y");
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "y", "cont": 1})"), "demo"),
                      Catch::Contains("demo.cont: unknown key; known keys:"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({})"), "demo"),
                      Catch::Contains("demo.label: required key is missing"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": 3})"), "demo"),
                      Catch::Contains("demo.label: expected string, got integer"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": 1.5})"), "demo"),
                      Catch::Contains("demo.count: expected integer, got number"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "sizes": [1, "b"]})"), "demo"),
                      Catch::Contains("demo.sizes[1]: expected integer, got string"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"([1])"), "demo"),
                      Catch::Contains("demo: expected object, got array"));
}

TEST_CASE("describe_config returns the defaults", "[core][config]") {
  auto j = describe_config<Demo>();
  REQUIRE(j["count"] == 2);
  REQUIRE(j["label"] == "x");
  REQUIRE(j["sizes"] == nlohmann::json::array({1, 2}));
}

TEST_CASE("an integer outside its field's type is refused with the path, never wrapped", "[core][config]") {
  // 2^31 in an int field used to become -2147483648 (and 1e300 was an undefined cast).
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": 2147483648})"), "demo"),
                      Catch::Contains("demo.count: integer 2147483648 is outside [-2147483648, 2147483647]"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": -2147483649})"), "demo"),
                      Catch::Contains("demo.count: integer -2147483649 is outside"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": 18446744073709551615})"), "demo"),
                      Catch::Contains("demo.count: integer 18446744073709551615 is outside"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": 1e300})"), "demo"),
                      Catch::Contains("demo.count: integer 1e+300 is outside"));
  REQUIRE_THROWS_WITH(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "sizes": [1, 4294967296]})"), "demo"),
                      Catch::Contains("demo.sizes[1]: integer 4294967296 is outside"));
  // The edges themselves, and whole floats, still read.
  REQUIRE(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": 2147483647})"), "demo").count == 2147483647);
  REQUIRE(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": -2147483648})"), "demo").count == -2147483647 - 1);
  REQUIRE(load_config<Demo>(nlohmann::json::parse(R"({"label": "a", "count": 3.0})"), "demo").count == 3);
  struct Unsigned {
    unsigned n = 0;
    void load(ConfigReader& r) { r.get("n", n); }
  };
  REQUIRE_THROWS_WITH(load_config<Unsigned>(nlohmann::json::parse(R"({"n": -1})"), "u"), Catch::Contains("u.n: integer -1 is outside [0, 4294967295]"));
  REQUIRE(load_config<Unsigned>(nlohmann::json::parse(R"({"n": 4294967295})"), "u").n == 4294967295u);
}
