#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <future>
#include <random>

#include "droidlet/perception/perception.hpp"
#include "frames.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;
using namespace test_support;

TEST_CASE("self-perception reports the body state and where the camera looks") {
  Observation obs;
  obs.self = SelfState{{2, 0, 3}, 1.0, 0.0, 0.3, -0.2, ""};
  obs.rgbd = blank_frame(32, 24, 1);
  SelfPerception self(test_support::no_args(), SelfPerception::Config{});
  auto out = self.perceive({obs});
  REQUIRE(out.ok());
  REQUIRE(out.value().self);
  CHECK(out.value().self->position.z() == 3);
  CHECK(out.value().self->pan == 0.3);
  const auto& cam = out.value().extra["camera"];
  CHECK(cam["position"][1].get<double>() == Approx(1.2));
  CHECK(cam["forward"][2].get<double>() == Approx(-1));  // the y-up pose looks along world -z
}
