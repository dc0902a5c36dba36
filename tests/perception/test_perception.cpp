#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
// A body whose camera sees a red square; frame ids count observations.
class RedSquareMover : public testing::FakeMover {
 public:
  RedSquareMover() : FakeMover(test_support::no_args(), FakeMover::Config{}) {}

 protected:
  Observation on_observe(AgentContext& ctx) override {
    Observation o = FakeMover::on_observe(ctx);
    o.frame_id = ++frames_;
    RgbdFrame f;
    f.rgb = Image::make(160, 120, 3, PixelType::kU8);
    cv::Mat m = perception::detail::as_mat(f.rgb, "t");
    m.setTo(cv::Scalar(120, 120, 120));
    cv::rectangle(m, {40 + 2 * static_cast<int>(frames_), 30, 30, 30}, cv::Scalar(230, 20, 20), cv::FILLED);
    f.intrinsics = {200, 200, 80, 60, 160, 120};
    o.rgbd = f;
    return o;
  }

 private:
  std::uint64_t frames_ = 0;
};

struct Capture : OutputWriter {
  std::vector<PerceptionOutput> outputs;

 protected:
  void on_commit(AgentContext&, const PerceptionOutput& out) override { outputs.push_back(out); }
};
}  // namespace

TEST_CASE("an agent runs an async detector beside a tracker, results carry their frame ids") {
  auto registry = ComponentRegistry::with_builtins();
  register_components(registry);
  auto& r = registry.of<PerceptionModule>();
  ComponentArgs args;
  args.name = "slow";
  args.registry = &registry;  // composites build their inner parts from it
  auto built = r.create("perception/async", args, {{"inner", {{"type", "perception/colour_blobs"}}}}, "perception[0]");
  std::shared_ptr<AsyncModule> async(dynamic_cast<AsyncModule*>(built.release()));
  REQUIRE(async);
  args.name = "tracked";
  std::shared_ptr<PerceptionModule> tracked = r.create("perception/tracked", args, {{"inner", {{"type", "perception/colour_blobs"}}}}, "perception[1]");
  Agent agent;
  agent.set_mover(std::make_shared<RedSquareMover>());
  agent.add_perception(async);
  agent.add_perception(tracked);
  auto capture = std::make_shared<Capture>();
  agent.set_perception_writer(capture);

  agent.step();  // the async module submits frame 1 and has nothing yet; the tracker reports
  REQUIRE(capture->outputs.size() == 1);
  CHECK(capture->outputs[0].source == "tracked");
  REQUIRE(capture->outputs[0].objects.size() == 1);
  std::int64_t track = capture->outputs[0].objects[0].track_id;
  CHECK(track > 0);
  async->wait_idle();  // tests wait on the module, never sleep
  agent.step();
  REQUIRE(capture->outputs.size() == 3);
  const auto& slow = capture->outputs[1];
  CHECK(slow.frame_id == 1);  // computed from the first frame, committed at the second step
  REQUIRE(slow.objects.size() == 1);
  CHECK(slow.objects[0].colour == "red");
  CHECK(slow.objects[0].box->x0 == 42);  // where the square was in frame 1
  CHECK(capture->outputs[2].source == "tracked");
  CHECK(capture->outputs[2].objects.at(0).track_id == track);  // the moving square keeps its id
  CHECK(capture->outputs[2].objects.at(0).box->x0 == 44);
}

TEST_CASE("a substitution puts a heuristic module in place of a model-backed one") {
  auto registry = ComponentRegistry::with_builtins();
  register_components(registry);
  nlohmann::json top = {{"substitutions", {{"perception/centernet", "perception/colour_blobs"}}},
                        {"perception", {{{"type", "perception/centernet"}, {"config", {{"min_area", 10}}}}}}};
  auto agent = Agent::from_json(registry, top);  // builds without the zoo model
  agent->set_mover(std::make_shared<RedSquareMover>());
  auto capture = std::make_shared<Capture>();
  agent->set_perception_writer(capture);
  agent->step();
  REQUIRE(capture->outputs.size() == 1);
  CHECK(capture->outputs[0].objects.at(0).label == "red blob");
}
