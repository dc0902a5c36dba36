// `droidlet bench perception [--json] [--seconds S] [--views N]`: ms per frame per perception
// module at 640x480 next to its target and a baseline (copying the frame), then the agent loop
// rate with the slow modules (detector, pose) running asynchronously, then the pipeline into
// memory on rendered photo billboards: frame -> memory latency, N views of 5 objects -> nodes,
// a person re-identified across 10 views (each beside a baseline measured in the same run).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <time.h>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/perception/memory_writer.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/sim/renderer.hpp"
#include "droidlet/sim/robot_world.hpp"
#include "droidlet/testing/fake_mover.hpp"

namespace droidlet::cli {
namespace {

using Clock = std::chrono::steady_clock;
const ComponentArgs no_args;  // default-constructed once: brace-initialising it per use warns

// CPU time of the calling thread: with cv::setNumThreads(1) every module runs on it, so this is
// what an inference costs however loaded the machine is (wall time also counts waiting).
double thread_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall_ms = -1;  // median
  double cpu_ms = -1;   // median
};

Timing median_ms(int reps, const std::function<void()>& f) {
  f();  // warm-up (first inference allocates)
  std::vector<double> t, c;
  for (int i = 0; i < reps; ++i) {
    auto t0 = Clock::now();
    double c0 = thread_cpu_ms();
    f();
    c.push_back(thread_cpu_ms() - c0);
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
  return {t[t.size() / 2], c[c.size() / 2]};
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
    observed_[o.frame_id] = Clock::now();
    return o;
  }

 public:
  /// When frame `id` was observed (the start of its way to memory).
  std::optional<Clock::time_point> observed(std::uint64_t id) const {
    auto it = observed_.find(id);
    return it == observed_.end() ? std::nullopt : std::optional<Clock::time_point>(it->second);
  }

 private:
  RgbdFrame frame_;
  std::uint64_t frames_ = 0;
  std::map<std::uint64_t, Clock::time_point> observed_;
};

// The agent's writer (perception/memory_writer with de-duplication) timed: for every output that
// carries objects, how long after its frame was observed it was in memory.
class TimedWriter : public perception::OutputWriter {
 public:
  explicit TimedWriter(const CameraMover& camera) : camera_(camera), inner_(config()) {}
  std::vector<double> latencies_ms;  // frame observed -> committed, per delivered detector result

 protected:
  void on_commit(AgentContext& ctx, const perception::PerceptionOutput& out) override {
    inner_.commit(ctx, out);
    if (out.objects.empty() || out.frame_id == 0) return;
    if (auto t = camera_.observed(out.frame_id))
      latencies_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - *t).count());
  }

 private:
  static perception::MemoryWriter::Config config() {
    perception::MemoryWriter::Config c;
    c.dedup = true;
    return c;
  }
  const CameraMover& camera_;
  perception::MemoryWriter inner_;
};

struct Row {
  std::string name;
  Timing t;           // ms < 0: not run
  double target = 0;  // 0: none
  std::string note;
};

// The pipeline into memory on photo billboards (the worlds of tests/scenarios/perception).
struct PipelineFigures {
  std::string skipped;            // why it did not run ("" when it did)
  Timing frame_to_memory;         // CenterNet + 3-D lift + writer, per frame
  Timing frame_to_memory_baseline;  // the segmentation channel + the same writer
  int views = 0, objects = 0;
  std::size_t nodes = 0;          // memory nodes after the views (target: objects)
  nlohmann::json node_detail = nlohmann::json::array();  // each node's label and position
  std::size_t baseline_nodes = 0; // nodes without de-duplication: one per detection
  int reid_views = 0, reid_faceres = -1, reid_lbph = -1;  // views after the first named right
};

sim::RobotBillboard billboard(const std::string& photo, Eigen::Vector3d at, Eigen::Vector2d size, double yaw) {
  sim::RobotBillboard b;
  b.photo = photo;
  b.at = at;
  b.size = size;
  b.yaw = yaw;
  b.image = sim::read_photo(sim::photo_dir() / photo);
  return b;
}

// Detections of one frame as the robot agents' "models" mode makes them (perception/models).
std::vector<perception::ObjectPercept> lifted(perception::ModelPipeline& models, const RgbdFrame& f) {
  Observation obs;
  obs.frame_id = 1;
  obs.rgbd = f;
  auto out = models.perceive(perception::PerceptionContext{obs, nullptr, 0, 0});
  if (!out) throw Error(out.error().message);
  return std::move(out.value().objects);
}

PipelineFigures bench_pipeline(int views) {
  using namespace perception;
  PipelineFigures p;
  auto zoo = ModelZoo::standard();
  if (!zoo.available("centernet_mobilenetv3")) {
    p.skipped = "not fetched: ./droidlet zoo fetch centernet_mobilenetv3";
    return p;
  }
  try {
    (void)sim::photo_dir();
  } catch (const Error& e) {
    p.skipped = e.what();
    return p;
  }
  ModelPipeline det(no_args, ModelPipeline::Config{});
  sim::Renderer renderer(sim::RenderOptions{640, 480, 1.2, 2, 20});
  constexpr double kPi = 3.14159265358979323846;
  // Frame -> memory: the dog photo 2 m ahead; a fresh memory and writer per frame, so every
  // frame writes its nodes (the latency of a first sighting).
  {
    sim::RobotWorld w;
    w.add_billboard(billboard("dog.jpg", {0, 0, 2}, {2.0, 1.5}, kPi));
    const RgbdFrame f = renderer.render(w);
    auto once = [&](bool model) {
      Agent agent;
      agent.set_memory(std::make_shared<memory::SqliteMemory>());
      MemoryWriter::Config c;
      c.dedup = true;
      MemoryWriter writer(c);
      PerceptionOutput out;
      if (model) {
        out.objects = lifted(det, f);
      } else {
        SegmentationDetector seg(no_args, SegmentationDetector::Config{});
        out.objects = seg.detect(f, nlohmann::json::object());
      }
      writer.commit(agent.context(), out);
    };
    p.frame_to_memory = median_ms(5, [&] { once(true); });
    p.frame_to_memory_baseline = median_ms(5, [&] { once(false); });
  }
  // N views of 5 objects: photos standing round the robot (two dogs, Grace Hopper, a giraffe, an
  // eagle), each at the distance where the detector finds its object, facing the robot, which
  // turns on the spot twice while it shifts by up to 10 cm, as partial views do. Only the five
  // objects' classes count (dog.jpg's bicycle and car, the portrait's tie are other objects).
  {
    sim::RobotWorld w;
    struct Place {
      const char* photo;
      double r, w, h;
    };
    const Place places[5] = {{"dog.jpg", 2.0, 2.0, 1.5},
                             {"grace_hopper_512x512.jpg", 2.0, 1.5, 1.5},
                             {"giraffe.jpg", 2.6, 1.5, 1.5},
                             {"eagle.jpg", 2.0, 2.0, 1.325},
                             {"dog.jpg", 2.0, 2.0, 1.5}};
    for (int k = 0; k < 5; ++k) {
      const double theta = 2 * kPi * k / 5;
      w.add_billboard(billboard(places[k].photo, places[k].r * forward_of(theta), {places[k].w, places[k].h}, theta + kPi));
    }
    const std::set<std::string> classes = {"dog", "person", "giraffe", "bird"};
    p.objects = 5;
    p.views = views;
    Agent agent;
    auto mem = std::make_shared<memory::SqliteMemory>();
    agent.set_memory(mem);
    MemoryWriter::Config c;
    c.dedup = true;
    MemoryWriter writer(c);
    for (int v = 0; v < views; ++v) {
      sim::RobotAgent a;
      a.base.yaw = 4 * kPi * v / views;  // two turns
      a.base.x = 0.1 * std::sin(0.7 * v);
      a.base.z = 0.1 * std::cos(1.3 * v);
      w.set_agent(a);
      PerceptionOutput out;
      for (auto& o : lifted(det, renderer.render(w)))
        if (classes.count(o.label)) out.objects.push_back(std::move(o));
      p.baseline_nodes += out.objects.size();
      writer.commit(agent.context(), out);
    }
    for (auto id : mem->nodes_of_kind(memory::NodeKind::kDetectedObject)) {
      auto n = mem->get_node(id);
      if (!n || !n->position) continue;
      ++p.nodes;
      nlohmann::json size = nullptr;
      if (n->bounds) size = {n->bounds->sizes().x(), n->bounds->sizes().y(), n->bounds->sizes().z()};
      p.node_detail.push_back({{"label", n->name}, {"at", {n->position->x(), n->position->y(), n->position->z()}}, {"size", size}});
    }
  }
  // A person re-identified: Grace Hopper's portrait from 10 places (1.6 ... 2.6 m, up to 0.5 m
  // aside, the robot turned to face it); enrolled from the first view, named in the others.
  {
    sim::RobotWorld w;
    w.add_billboard(billboard("grace_hopper_512x512.jpg", {0, 0, 2.5}, {1.5, 1.5}, kPi));
    p.reid_views = 10;
    for (const std::string backend : {"faceres", "lbph"}) {
      if (backend == "faceres" && (!zoo.available("faceres") || !zoo.available("blazeface_front"))) continue;
      FaceRecognizer::Config fc;
      fc.backend = backend;
      FaceRecognizer rec(no_args, fc);
      int named = 0;
      for (int v = 0; v < p.reid_views; ++v) {
        sim::RobotAgent a;
        a.base.x = 0.5 * std::sin(1.9 * v);
        a.base.z = -0.1 * (v % 5) + 0.4 * (v % 2) - 0.1;
        a.base.yaw = std::atan2(0.0 - a.base.x, 2.5 - a.base.z);
        a.tilt = 0.35;  // the portrait's face is above the camera
        w.set_agent(a);
        const RgbdFrame f = renderer.render(w);
        const auto faces = rec.detector().detect(f.rgb);
        if (faces.empty()) continue;
        const Image crop = crop_face(f.rgb, faces.front().box);
        if (v == 0) {
          rec.enroll("grace", crop);
          continue;
        }
        if (auto id = rec.identify(crop); id && id.value().first == "grace") ++named;
      }
      (backend == "faceres" ? p.reid_faceres : p.reid_lbph) = named;
    }
  }
  return p;
}

}  // namespace

int bench_perception(const std::vector<std::string>& args) {
  bool json = false;
  double seconds = 4;
  double loop_hz_cap = 60;  // a real agent paces its loop; 0 runs it flat out
  int pose_every = 6;       // pose at 10 Hz of a 60 Hz loop: flat out it takes a core from the detector
  int nice = 0;             // worker niceness (AsyncModule's default is 5)
  // OpenCV threads while the agent loop runs: OpenCV's own default, every core; the async workers'
  // inferences spread over them and the loop thread still gets its share (`--loop-threads 1`
  // shows the cost of keeping each inference on one core).
  int loop_threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int views = 100;  // views of the 5 billboards for the de-duplication figure
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") json = true;
    else if (args[i] == "--loop-hz" && i + 1 < args.size()) loop_hz_cap = std::stod(args[++i]);
    else if (args[i] == "--seconds" && i + 1 < args.size()) seconds = std::stod(args[++i]);
    else if (args[i] == "--pose-every" && i + 1 < args.size()) pose_every = std::stoi(args[++i]);
    else if (args[i] == "--nice" && i + 1 < args.size()) nice = std::stoi(args[++i]);
    else if (args[i] == "--loop-threads" && i + 1 < args.size()) loop_threads = std::stoi(args[++i]);
    else if (args[i] == "--views" && i + 1 < args.size()) views = std::stoi(args[++i]);
    else return usage_error("bench perception: unknown argument '" + args[i] + "'");
  }
  if (pose_every < 1 || nice < 0 || nice > 19 || loop_threads < 1 || views < 1)
    return usage_error("bench perception: --pose-every >= 1, --nice in [0, 19], --loop-threads >= 1, --views >= 1");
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
  // Instance masks of the dog's box (the photo scaled to 640x480): the depth band vs GrabCut.
  const Box2 dog_box{108, 183, 260, 450};
  rows.push_back({"instance mask (depth band)", median_ms(20, [&] { (void)instance_mask(frame, dog_box, MaskMethod::kDepth); }), 0, ""});
  rows.push_back({"instance mask (GrabCut, 80 px, 2 it)", median_ms(20, [&] { (void)instance_mask(frame, dog_box, MaskMethod::kGrabCut); }), 0, ""});
  FaceDetector::Config cascade_cfg;
  cascade_cfg.backend = "cascade";
  FaceDetector cascade(no_args, cascade_cfg);
  rows.push_back({"face detection (LBP cascade)", median_ms(10, [&] { (void)cascade.detect(frame.rgb); }), 10, "fallback"});

  auto model_row = [&](const std::string& name, const std::string& id, double target, int reps,
                       const std::function<std::function<void()>()>& make) {
    if (!zoo.available(id)) {
      rows.push_back({name, Timing{}, target, "not fetched: ./droidlet zoo fetch " + id});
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
  // One thread: what the detector costs beside the agent loop (the pipeline below runs it so).
  model_row("detection (CenterNet), 1 thread", "centernet_mobilenetv3", 0, 5, [&] {
    det = std::make_unique<CenterNetDetector>(no_args, CenterNetDetector::Config{});
    return [&] { (void)det->detect(frame.rgb); };
  });
  // All cores: the "on 2 cores" figure for a detector run on its own. CPU here is the
  // calling thread's share only, so it reads low; wall time is the figure.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (det) {
    cv::setNumThreads(cores);
    rows.push_back({fmt::format("detection (CenterNet), {} threads", cores), median_ms(5, [&] { (void)det->detect(frame.rgb); }), 200,
                    "wall time; CPU = calling thread only"});
    cv::setNumThreads(1);
  }

  // Agent loop with the whole models pipeline: self and laser on the agent thread; CenterNet ->
  // 3-D lift -> face identity (perception/models) and MoveNet asynchronous; the de-duplicating
  // memory writer commits on the agent thread, timed from each frame's observation.
  Agent agent;
  auto camera = std::make_shared<CameraMover>(frame);
  agent.set_mover(camera);
  agent.set_memory(std::make_shared<memory::SqliteMemory>());
  auto timed_writer = std::make_shared<TimedWriter>(*camera);
  agent.set_perception_writer(timed_writer);
  agent.add_perception(std::make_shared<SelfPerception>(no_args, SelfPerception::Config{}));
  agent.add_perception(std::make_shared<LaserPointerDetector>(no_args, LaserPointerDetector::Config{}));
  std::shared_ptr<AsyncModule> async_det, async_pose;
  if (zoo.available("centernet_mobilenetv3")) {
    ComponentArgs a;
    a.name = "models";
    async_det = std::make_shared<AsyncModule>("async models", std::make_unique<ModelPipeline>(a, ModelPipeline::Config{}), 1, nice);
    agent.add_perception(async_det);
  }
  if (zoo.available("movenet_lightning")) {
    async_pose = std::make_shared<AsyncModule>("async pose", std::make_unique<MoveNetPose>(no_args, MoveNetPose::Config{}),
                                               pose_every, nice);
    agent.add_perception(async_pose);
  }
  // Warm the networks up (the first forward pass allocates), as an agent does at start-up.
  for (auto* a : {async_det.get(), async_pose.get()})
    if (a) {
      a->submit(obs);
      a->wait_idle();
      (void)a->poll();
    }
  cv::setNumThreads(loop_threads);
  const AsyncStats det0 = async_det ? async_det->stats() : AsyncStats{};
  const AsyncStats pose0 = async_pose ? async_pose->stats() : AsyncStats{};
  const double loop_cpu0 = thread_cpu_ms();
  timed_writer->latencies_ms.clear();  // the warm-up's result is not the loop's
  std::uint64_t steps = 0;
  auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    agent.step();
    ++steps;
    if (loop_hz_cap > 0) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(steps / loop_hz_cap));
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  const double loop_cpu_ms = (thread_cpu_ms() - loop_cpu0) / std::max<std::uint64_t>(1, steps);
  double loop_hz = steps / elapsed;
  // Per finished inference in the window: wall ms (with waiting for a core) and worker CPU ms.
  struct Rate {
    double hz = 0, wall_ms = -1, cpu_ms = -1;
  };
  auto rate = [&](const std::shared_ptr<AsyncModule>& m, const AsyncStats& s0) {
    Rate r;
    if (!m) return r;
    AsyncStats s = m->stats();
    auto n = s.completed - s0.completed;
    r.hz = n / elapsed;
    if (n > 0) r.wall_ms = 1e3 * (s.wall_seconds - s0.wall_seconds) / n, r.cpu_ms = 1e3 * (s.cpu_seconds - s0.cpu_seconds) / n;
    return r;
  };
  const Rate det_r = rate(async_det, det0), pose_r = rate(async_pose, pose0);
  const double det_hz = det_r.hz, pose_hz = pose_r.hz;
  // Frame -> memory in the loop: median and worst over the detector results committed.
  double f2m_median = -1, f2m_max = -1;
  if (auto l = timed_writer->latencies_ms; !l.empty()) {
    std::sort(l.begin(), l.end());
    f2m_median = l[l.size() / 2], f2m_max = l.back();
  }
  if (async_det) async_det->wait_idle();
  if (async_pose) async_pose->wait_idle();
  auto ms_json = [](double v) { return v < 0 ? nlohmann::json() : nlohmann::json(v); };
  cv::setNumThreads(1);
  const PipelineFigures pipe = bench_pipeline(views);

  if (json) {
    nlohmann::json out = nlohmann::json::object();
    nlohmann::json mods = nlohmann::json::object();
    for (const auto& r : rows) {
      nlohmann::json m = {{"ms", ms_json(r.t.wall_ms)}, {"cpu_ms", ms_json(r.t.cpu_ms)}};
      if (r.target > 0) m["target_ms"] = r.target, m["meets_target"] = r.t.wall_ms >= 0 && r.t.wall_ms <= r.target;
      if (!r.note.empty()) m["note"] = r.note;
      mods[r.name] = m;
    }
    out["modules"] = mods;
    out["agent_loop"] = {{"seconds", elapsed}, {"steps", steps}, {"loop_hz", loop_hz}, {"loop_target_hz", 30},
                         {"loop_pacing_hz", loop_hz_cap},
                         {"loop_cpu_ms_per_step", loop_cpu_ms},
                         {"detector_hz", det_hz}, {"detector_target_hz", 4}, {"detector_wall_ms", ms_json(det_r.wall_ms)}, {"detector_target_ms", 200}, {"detector_cpu_ms", ms_json(det_r.cpu_ms)},
                         {"pose_hz", pose_hz}, {"pose_every", pose_every},
                         {"pose_wall_ms", ms_json(pose_r.wall_ms)}, {"pose_cpu_ms", ms_json(pose_r.cpu_ms)},
                         {"frame_to_memory_ms_median", ms_json(f2m_median)}, {"frame_to_memory_ms_max", ms_json(f2m_max)},
                         {"frame_to_memory_target_ms", 300}, {"frame_to_memory_results", timed_writer->latencies_ms.size()},
                         {"worker_nice", nice}, {"loop_opencv_threads", loop_threads},
                         {"async_modules", (async_det ? 1 : 0) + (async_pose ? 1 : 0)}};
    out["pipeline"] = pipe.skipped.empty()
                          ? nlohmann::json{{"frame_to_memory_ms", pipe.frame_to_memory.wall_ms},
                                           {"frame_to_memory_target_ms", 300},
                                           {"baseline_segmentation_frame_to_memory_ms", pipe.frame_to_memory_baseline.wall_ms},
                                           {"views", pipe.views}, {"objects", pipe.objects}, {"memory_nodes", pipe.nodes},
                                           {"memory_node_detail", pipe.node_detail},
                                           {"baseline_nodes_without_dedup", pipe.baseline_nodes},
                                           {"reid_views", pipe.reid_views}, {"reid_named_faceres", pipe.reid_faceres},
                                           {"reid_named_lbph_baseline", pipe.reid_lbph}}
                          : nlohmann::json{{"skipped", pipe.skipped}};
    out["cores_online"] = std::thread::hardware_concurrency();
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("perception modules at 640x480 (median per frame, cv::setNumThreads(1); CPU = thread CPU time)\n");
    std::printf("  %-38s %10s   %10s   %s\n", "", "wall", "CPU", "");
    for (const auto& r : rows) {
      std::string ms = r.t.wall_ms < 0 ? "-" : fmt::format("{:.2f}", r.t.wall_ms);
      std::string cpu = r.t.cpu_ms < 0 ? "-" : fmt::format("{:.2f}", r.t.cpu_ms);
      std::string tgt = r.target > 0 ? fmt::format("target <= {:g} ms{}", r.target, r.t.wall_ms < 0 ? "" : r.t.wall_ms <= r.target ? "  ok" : "  MISSED") : "";
      std::printf("  %-38s %10s ms %10s ms   %-24s %s\n", r.name.c_str(), ms.c_str(), cpu.c_str(), tgt.c_str(), r.note.c_str());
    }
    std::printf("agent loop, %.1f s, paced at %s: self + laser + memory writer on the agent thread, %s asynchronous\n", elapsed,
                loop_hz_cap > 0 ? fmt::format("{:g} Hz", loop_hz_cap).c_str() : "no limit",
                async_det && async_pose ? "CenterNet pipeline + MoveNet" : async_det ? "CenterNet pipeline" : async_pose ? "MoveNet" : "no model");
    std::printf("  (pose submitted every %d steps, workers at nice %d, OpenCV threads %d, %u cores online)\n", pose_every, nice,
                loop_threads, std::thread::hardware_concurrency());
    auto per = [](const Rate& r) {
      return r.wall_ms < 0 ? std::string() : fmt::format("  {:.1f} ms wall, {:.1f} ms CPU per result", r.wall_ms, r.cpu_ms);
    };
    std::printf("  %-38s %10.1f Hz   target >= 30 Hz%s  (%.2f ms CPU per step)\n", "agent loop", loop_hz,
                loop_hz >= 30 ? "  ok" : "  MISSED", loop_cpu_ms);
    std::printf("  %-38s %10.1f Hz   target >= 4 Hz%s%s%s\n", "detector results (async)", det_hz, det_hz >= 4 ? "  ok" : "  MISSED",
                per(det_r).c_str(), det_r.wall_ms < 0 ? "" : det_r.wall_ms <= 200 ? " (target <= 200 ms: ok)" : " (target <= 200 ms: MISSED)");
    std::printf("  %-38s %10.1f Hz%s\n", "pose results (async)", pose_hz, per(pose_r).c_str());
    if (f2m_median >= 0)
      std::printf("  %-38s %10.1f ms   target <= 300 ms%s  (worst %.1f ms over %zu results)\n", "frame -> memory (in the loop, median)",
                  f2m_median, f2m_median <= 300 ? "  ok" : "  MISSED", f2m_max, timed_writer->latencies_ms.size());
    std::printf("pipeline into memory on rendered photo billboards (CenterNet, 1 thread)\n");
    if (!pipe.skipped.empty()) {
      std::printf("  skipped: %s\n", pipe.skipped.c_str());
    } else {
      std::printf("  %-38s %10.1f ms   target <= 300 ms%s   baseline (segmentation channel) %.1f ms\n", "frame -> memory",
                  pipe.frame_to_memory.wall_ms, pipe.frame_to_memory.wall_ms <= 300 ? "  ok" : "  MISSED",
                  pipe.frame_to_memory_baseline.wall_ms);
      std::printf("  %-38s %10zu      target %d%s   baseline (no de-duplication) %zu nodes\n",
                  fmt::format("{} views of {} objects -> nodes", pipe.views, pipe.objects).c_str(), pipe.nodes, pipe.objects,
                  static_cast<int>(pipe.nodes) == pipe.objects ? "  ok" : "  MISSED", pipe.baseline_nodes);
      auto named = [](int n) { return n < 0 ? std::string("-") : std::to_string(n); };
      std::printf("  %-38s %10s/%d   target %d/%d%s   baseline (LBPH) %s/%d\n", "person re-identified (faceres)",
                  named(pipe.reid_faceres).c_str(), pipe.reid_views - 1, pipe.reid_views - 1, pipe.reid_views - 1,
                  pipe.reid_faceres == pipe.reid_views - 1 ? "  ok" : "  MISSED", named(pipe.reid_lbph).c_str(), pipe.reid_views - 1);
    }
  }
  return 0;
}

}  // namespace droidlet::cli
