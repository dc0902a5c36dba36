// The interpreter's small parsers: numbers in words, units, relative directions.
#include <catch2/catch.hpp>

#include <cmath>

#include "droidlet/interpreter/interpreter.hpp"

using namespace droidlet::interpreter;

namespace {
constexpr double kPi = 3.14159265358979323846;
bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-9; }
}  // namespace

TEST_CASE("parse_number reads digits and number words", "[interpreter][units]") {
  REQUIRE(parse_number("3") == 3.0);
  REQUIRE(parse_number(" -2.5 ") == -2.5);
  REQUIRE(parse_number("three") == 3.0);
  REQUIRE(parse_number("Twenty five") == 25.0);
  REQUIRE(parse_number("a dozen") == 12.0);
  REQUIRE(parse_number("two hundred") == 200.0);
  REQUIRE(parse_number("three times") == 3.0);
  REQUIRE(parse_number("twice") == 2.0);
  REQUIRE_FALSE(parse_number(""));
  REQUIRE_FALSE(parse_number("far"));
  REQUIRE_FALSE(parse_number("3 cubes"));
}

TEST_CASE("unit_in_metres converts lengths and marks cells as world units", "[interpreter][units]") {
  REQUIRE(unit_in_metres("m") == 1.0);
  REQUIRE(unit_in_metres("Meters") == 1.0);
  REQUIRE(unit_in_metres("cm") == Approx(0.01));
  REQUIRE(*unit_in_metres("feet") == Approx(0.3048));
  REQUIRE(*unit_in_metres("inches") == Approx(0.0254));
  REQUIRE(*unit_in_metres("yards") == Approx(0.9144));
  REQUIRE(unit_in_metres("steps") == -1.0);  // world units, not metres
  REQUIRE(unit_in_metres("blocks") == -1.0);
  REQUIRE_FALSE(unit_in_metres("parsecs"));
}

TEST_CASE("direction_vector follows the frame: yaw 0 faces +z, left is +x", "[interpreter][units]") {
  REQUIRE(near(*direction_vector("FRONT", 0), {0, 0, 1}));
  REQUIRE(near(*direction_vector("LEFT", 0), {1, 0, 0}));
  REQUIRE(near(*direction_vector("RIGHT", 0), {-1, 0, 0}));
  REQUIRE(near(*direction_vector("BACK", 0), {0, 0, -1}));
  REQUIRE(near(*direction_vector("UP", 1.0), {0, 1, 0}));
  REQUIRE(near(*direction_vector("DOWN", 1.0), {0, -1, 0}));
  // Facing -z (yaw pi): left is -x.
  REQUIRE((*direction_vector("LEFT", kPi) - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-9);
  REQUIRE((*direction_vector("FRONT", kPi / 2) - Eigen::Vector3d(1, 0, 0)).norm() < 1e-9);
  REQUIRE_FALSE(direction_vector("AROUND", 0));
  REQUIRE_FALSE(direction_vector("left", 0));
}
