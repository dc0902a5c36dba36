// `droidlet bench perception [--json] [--seconds S]`: ms per frame per perception module at
// 640x480 next to its target and a baseline (copying the frame), then the agent loop rate with
// the slow modules (detector, pose) running asynchronously.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/core/agent.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/testing/fake_mover.hpp"

namespace droidlet::cli {
namespace {

using Clock = std::chrono::steady_clock;
const ComponentArgs no_args;  // default-constructed once: brace-initialising it per use warns

double median_ms(int reps, const std::function<void()>& f) {
  f();  // warm-up (first inference allocates)
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// The bench frame: darknet's dog photo scaled to 640x480 when installed (else a synthetic
// scene), a laser dot, a 2 m depth plane with a box on it, and a segmentation of the box.
RgbdFrame bench_frame() {
  cv::Mat bgr;
  if (std::filesystem::exists("/usr/share/darknet/data/dog.jpg")) bgr = cv::imread("/usr/share/darknet/data/dog.jpg");
  if (bgr.empty()) {
    bgr = cv::Mat(480, 640, CV_8UC3, cv::Scalar(110, 120, 130));
    cv::rectangle(bgr, {100, 200, 120, 90}, cv::Scalar(30, 30, 200), cv::FILLED);
  }
  cv::resize(bgr, bgr, cv::Size(640, 480));
  cv::circle(bgr, {400, 120}, 4, cv::Scalar(60, 60, 255), cv::FILLED);
  cv::circle(bgr, {400, 120}, 2, cv::Scalar(255, 255, 255), cv::FILLED);
  RgbdFrame f;
  f.rgb = Image::make(640, 480, 3, PixelType::kU8);
  cv::cvtColor(bgr, cv::Mat(480, 640, CV_8UC3, f.rgb.data->data()), cv::COLOR_BGR2RGB);
  f.depth = Image::make(640, 480, 1, PixelType::kF32);
  f.segmentation = Image::make(640, 480, 1, PixelType::kI32);
  cv::Mat d(480, 640, CV_32F, f.depth.data->data()), s(480, 640, CV_32S, f.segmentation.data->data());
  d.setTo(2.0f);
  cv::rectangle(d, {250, 250, 120, 60}, cv::Scalar(1.85), cv::FILLED);
  cv::rectangle(s, {250, 250, 120, 60}, cv::Scalar(3), cv::FILLED);
  f.intrinsics = {525, 525, 320, 240, 640, 480};
  return f;
}

// A fake body whose camera returns the bench frame every step.
class CameraMover : public testing::FakeMover {
 public:
  explicit CameraMover(RgbdFrame f) : FakeMover(no_args, FakeMover::Config{}), frame_(std::move(f)) {}

 protected:
  Observation on_observe(AgentContext& ctx) override {
    Observation o = FakeMover::on_observe(ctx);
    o.frame_id = ++frames_;
    o.rgbd = frame_;
    return o;
  }

 private:
  RgbdFrame frame_;
  std::uint64_t frames_ = 0;
};

struct Row {
  std::string name;
  double ms = -1;   // -1: not run
  double target = 0;  // 0: none
  std::string note;
};

}  // namespace

int bench_perception(const std::vector<std::string>& args) {
  bool json = false;
  double seconds = 4;
  double loop_hz_cap = 60;  // a real agent paces its loop; 0 runs it flat out
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--loop-hz" && i + 1 < args.size()) loop_hz_cap = std::stod(args[++i]);
    else if (args[i] == "--seconds" && i + 1 < args.size()) seconds = std::stod(args[++i]);
    else return usage_error("bench perception: unknown argument '" + args[i] + "'");
  }
  using namespace perception;
  cv::setNumThreads(1);  // the agent and the async worker share 2 cores
  RgbdFrame frame = bench_frame();
  Observation obs;
  obs.frame_id = 1;
  obs.rgbd = frame;
  auto zoo = ModelZoo::standard();
  std::vector<Row> rows;

  rows.push_back({"baseline: copy 640x480 RGB frame", median_ms(50, [&] {
                    Image c = Image::make(640, 480, 3, PixelType::kU8);
                    std::copy(frame.rgb.data->begin(), frame.rgb.data->end(), c.data->begin());
                  }), 0, ""});
  LaserPointerDetector laser(no_args, LaserPointerDetector::Config{});
  rows.push_back({"laser pointer", median_ms(50, [&] { (void)laser.find(frame); }), 2, ""});
  SortTracker tracker;
  std::vector<Box2> boxes;
  for (int i = 0; i < 20; ++i) boxes.push_back({30.0 * i, 20.0 + i, 30.0 * i + 25, 60.0 + i});
  int tick = 0;
  rows.push_back({"SORT tracker, 20 boxes", median_ms(200, [&] {
                    ++tick;
                    for (auto& b : boxes) b.x0 += 1, b.x1 += 1;
                    (void)tracker.update(boxes);
                  }), 1, ""});
  ColourBlobDetector blobs(no_args, ColourBlobDetector::Config{});
  rows.push_back({"colour blobs", median_ms(20, [&] { (void)blobs.detect(frame.rgb); }), 0, ""});
  SegmentationDetector seg(no_args, SegmentationDetector::Config{});
  rows.push_back({"segmentation channel", median_ms(20, [&] { (void)seg.detect(frame, nlohmann::json::object()); }), 0, ""});
  rows.push_back({"grasp from RGB-D", median_ms(10, [&] { (void)predict_grasp(frame); }), 0, ""});
  FaceDetector::Config cascade_cfg;
  cascade_cfg.backend = "cascade";
  FaceDetector cascade(no_args, cascade_cfg);
  rows.push_back({"face detection (LBP cascade)", median_ms(10, [&] { (void)cascade.detect(frame.rgb); }), 10, "fallback"});

  auto model_row = [&](const std::string& name, const std::string& id, double target, int reps,
                       const std::function<std::function<void()>()>& make) {
    if (!zoo.available(id)) {
      rows.push_back({name, -1, target, "not fetched: ./droidlet zoo fetch " + id});
      return;
    }
    auto run = make();
    rows.push_back({name, median_ms(reps, run), target, ""});
  };
  std::unique_ptr<FaceDetector> blaze;
  model_row("face detection (BlazeFace)", "blazeface_front", 10, 30, [&] {
    FaceDetector::Config c;
    c.backend = "blazeface";
    blaze = std::make_unique<FaceDetector>(no_args, c);
    return [&] { (void)blaze->detect(frame.rgb); };
  });
  std::unique_ptr<FaceRecognizer> rec;
  Image face = crop_face(frame.rgb, Box2{200, 100, 300, 200});
  model_row("face embedding (faceres)", "faceres", 0, 10, [&] {
    FaceRecognizer::Config c;
    c.backend = "faceres";
    c.detector.backend = "cascade";
    rec = std::make_unique<FaceRecognizer>(no_args, c);
    return [&] { (void)rec->embed(face); };
  });
  std::unique_ptr<MoveNetPose> pose;
  model_row("pose (MoveNet Lightning)", "movenet_lightning", 30, 10, [&] {
    pose = std::make_unique<MoveNetPose>(no_args, MoveNetPose::Config{});
    return [&] { (void)pose->estimate(frame.rgb); };
  });
  std::unique_ptr<CenterNetDetector> det;
  model_row("detection (CenterNet)", "centernet_mobilenetv3", 200, 5, [&] {
    det = std::make_unique<CenterNetDetector>(no_args, CenterNetDetector::Config{});
    return [&] { (void)det->detect(frame.rgb); };
  });

  // Agent loop: laser + tracked colour blobs on the agent thread, detector and pose async.
  Agent agent;
  agent.set_mover(std::make_shared<CameraMover>(frame));
  agent.add_perception(std::make_shared<LaserPointerDetector>(no_args, LaserPointerDetector::Config{}));
  std::shared_ptr<AsyncModule> async_det, async_pose;
  if (zoo.available("centernet_mobilenetv3")) {
    ComponentArgs a;
    a.name = "centernet";
    async_det = std::make_shared<AsyncModule>("async centernet", std::make_unique<CenterNetDetector>(a, CenterNetDetector::Config{}));
    agent.add_perception(async_det);
  }
  if (zoo.available("movenet_lightning")) {
    async_pose = std::make_shared<AsyncModule>("async pose", std::make_unique<MoveNetPose>(no_args, MoveNetPose::Config{}));
    agent.add_perception(async_pose);
  }
  // Warm the networks up (the first forward pass allocates), as an agent does at start-up.
  for (auto* a : {async_det.get(), async_pose.get()})
    if (a) {
      a->submit(obs);
      a->wait_idle();
      (void)a->poll();
    }
  std::uint64_t base_completed_det = async_det ? async_det->completed() : 0;
  std::uint64_t base_completed_pose = async_pose ? async_pose->completed() : 0;
  std::uint64_t steps = 0;
  auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    agent.step();
    ++steps;
    if (loop_hz_cap > 0) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(steps / loop_hz_cap));
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  double loop_hz = steps / elapsed;
  double det_hz = async_det ? (async_det->completed() - base_completed_det) / elapsed : 0;
  double pose_hz = async_pose ? (async_pose->completed() - base_completed_pose) / elapsed : 0;
  if (async_det) async_det->wait_idle();
  if (async_pose) async_pose->wait_idle();

  if (json) {
    nlohmann::json out = nlohmann::json::object();
    nlohmann::json mods = nlohmann::json::object();
    for (const auto& r : rows) {
      nlohmann::json m = {{"ms", r.ms < 0 ? nlohmann::json() : nlohmann::json(r.ms)}};
      if (r.target > 0) m["target_ms"] = r.target, m["meets_target"] = r.ms >= 0 && r.ms <= r.target;
      if (!r.note.empty()) m["note"] = r.note;
      mods[r.name] = m;
    }
    out["modules"] = mods;
    out["agent_loop"] = {{"seconds", elapsed}, {"steps", steps}, {"loop_hz", loop_hz}, {"loop_target_hz", 30},
                         {"loop_pacing_hz", loop_hz_cap},
                         {"detector_hz", det_hz}, {"detector_target_hz", 4}, {"pose_hz", pose_hz},
                         {"async_modules", (async_det ? 1 : 0) + (async_pose ? 1 : 0)}};
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("perception modules at 640x480 (median ms per frame, cv::setNumThreads(1))\n");
    for (const auto& r : rows) {
      std::string ms = r.ms < 0 ? "-" : fmt::format("{:.2f}", r.ms);
      std::string tgt = r.target > 0 ? fmt::format("target <= {:g} ms{}", r.target, r.ms < 0 ? "" : r.ms <= r.target ? "  ok" : "  MISSED") : "";
      std::printf("  %-34s %10s ms   %-24s %s\n", r.name.c_str(), ms.c_str(), tgt.c_str(), r.note.c_str());
    }
    std::printf("agent loop, %.1f s, paced at %s: laser on the agent thread, %s asynchronous\n", elapsed,
                loop_hz_cap > 0 ? fmt::format("{:g} Hz", loop_hz_cap).c_str() : "no limit",
                async_det && async_pose ? "CenterNet + MoveNet" : async_det ? "CenterNet" : async_pose ? "MoveNet" : "no model");
    std::printf("  %-34s %10.1f Hz   target >= 30 Hz%s\n", "agent loop", loop_hz, loop_hz >= 30 ? "  ok" : "  MISSED");
    std::printf("  %-34s %10.1f Hz   target >= 4 Hz%s\n", "detector results (async)", det_hz, det_hz >= 4 ? "  ok" : "  MISSED");
    std::printf("  %-34s %10.1f Hz\n", "pose results (async)", pose_hz);
  }
  return 0;
}

}  // namespace droidlet::cli
