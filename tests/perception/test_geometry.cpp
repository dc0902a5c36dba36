#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <future>
#include <random>

#include "droidlet/perception/perception.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
// World y up: a camera whose image y (down) maps to world -y and looks along world -z.
Eigen::Isometry3d y_up_pose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.5, 1.2, 0);
  return p;
}

RgbdFrame blank_frame(int w, int h, std::uint32_t seed) {
  RgbdFrame f;
  f.rgb = Image::make(w, h, 3, PixelType::kU8);
  cv::Mat m = perception::detail::as_mat(f.rgb, "test");
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, cv::Scalar(60, 60, 60), cv::Scalar(140, 140, 140));
  cv::GaussianBlur(m, m, {5, 5}, 0);
  f.depth = Image::make(w, h, 1, PixelType::kF32);
  perception::detail::as_mat(f.depth, "test").setTo(2.0f);
  f.intrinsics = {500, 500, w / 2.0, h / 2.0, w, h};
  f.world_from_camera = y_up_pose();
  return f;
}

// A laser dot: white core, red halo fading out, centred at sub-pixel (u, v).
void draw_dot(RgbdFrame& f, double u, double v) {
  cv::Mat m = perception::detail::as_mat(f.rgb, "test");
  for (int y = static_cast<int>(v) - 8; y <= v + 8; ++y)
    for (int x = static_cast<int>(u) - 8; x <= u + 8; ++x) {
      if (x < 0 || y < 0 || x >= m.cols || y >= m.rows) continue;
      double d = std::hypot(x - u, y - v);
      cv::Vec3b& p = m.at<cv::Vec3b>(y, x);
      if (d < 1.8) p = {255, 255, 255};
      else if (d < 3.5) p = {255, 70, 70};
      else if (d < 5) {
        double a = (5 - d) / 1.5;
        p = cv::Vec3b(cv::saturate_cast<uchar>(a * 255 + (1 - a) * p[0]), cv::saturate_cast<uchar>(a * 70 + (1 - a) * p[1]),
                      cv::saturate_cast<uchar>(a * 70 + (1 - a) * p[2]));
      }
    }
}
}  // namespace

TEST_CASE("the laser dot is found within 3 px in rendered frames, with distractors") {
  LaserPointerDetector det(test_support::no_args(), LaserPointerDetector::Config{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(40, 600), uy(40, 440);
  int found = 0;
  for (int i = 0; i < 12; ++i) {
    RgbdFrame f = blank_frame(640, 480, 100 + i);
    cv::Mat m = perception::detail::as_mat(f.rgb, "test");
    cv::rectangle(m, {20, 20, 120, 80}, cv::Scalar(230, 30, 30), cv::FILLED);       // a red box
    cv::circle(m, {560, 400}, 30, cv::Scalar(255, 255, 255), cv::FILLED);           // a lamp
    double u = ux(rng), v = uy(rng);
    if (std::hypot(u - 560, v - 400) < 45 || (u < 150 && v < 110)) u = 320, v = 240;
    draw_dot(f, u, v);
    auto dot = det.find(f);
    INFO("frame " << i << " dot at " << u << "," << v);
    REQUIRE(dot.ok());
    CHECK(std::hypot(dot.value().u - u, dot.value().v - v) <= 3.0);
    REQUIRE(dot.value().world);
    Eigen::Vector3d expect = perception::detail::back_project(f, u, v, 2.0);
    CHECK((*dot.value().world - expect).norm() < 0.02);
    ++found;
  }
  CHECK(found == 12);
  RgbdFrame empty = blank_frame(640, 480, 5);
  CHECK(det.find(empty).error().code == ErrorCode::kNotFound);
}

TEST_CASE("the laser module credits the attention to the configured person") {
  auto c = load_config<LaserPointerDetector::Config>(nlohmann::json{{"who", "alice"}}, "laser");
  LaserPointerDetector det(test_support::no_args(), c);
  Observation obs;
  obs.frame_id = 4;
  obs.rgbd = blank_frame(320, 240, 1);
  draw_dot(*obs.rgbd, 100.3, 80.6);
  auto out = det.perceive({obs});
  REQUIRE(out.ok());
  REQUIRE(out.value().attention.size() == 1);
  CHECK(out.value().attention[0].who == "alice");
  CHECK(out.value().attention[0].how == "laser");
  CHECK_THROWS_WITH(load_config<LaserPointerDetector::Config>(nlohmann::json{{"colour", "blue"}}, "p"), Catch::Contains("p.colour"));
}

TEST_CASE("the segmentation detector lifts instances to 3-D with colour and label") {
  RgbdFrame f = blank_frame(320, 240, 2);
  f.segmentation = Image::make(320, 240, 1, PixelType::kI32);
  cv::Mat seg = perception::detail::as_mat(f.segmentation, "test"), rgb = perception::detail::as_mat(f.rgb, "test");
  cv::Mat depth = perception::detail::as_mat(f.depth, "test");
  cv::rectangle(seg, {100, 100, 40, 60}, cv::Scalar(5), cv::FILLED);
  cv::rectangle(rgb, {100, 100, 40, 60}, cv::Scalar(20, 40, 220), cv::FILLED);  // blue (RGB)
  cv::rectangle(depth, {100, 100, 40, 60}, cv::Scalar(1.5), cv::FILLED);
  cv::rectangle(seg, {200, 50, 10, 10}, cv::Scalar(9), cv::FILLED);
  SegmentationDetector det(test_support::no_args(), load_config<SegmentationDetector::Config>(nlohmann::json{{"labels", {{"5", "cup"}}}}, "s"));
  auto objs = det.detect(f, nlohmann::json{{"5", "cup"}});
  REQUIRE(objs.size() == 2);
  const auto& cup = objs[0].source_id == 5 ? objs[0] : objs[1];
  CHECK(cup.label == "cup");
  CHECK(cup.colour == "blue");
  // Bottom centre: the x/z centre of the points and the lowest world y (image row 159).
  Eigen::Vector3d low = perception::detail::back_project(f, 120, 159.5, 1.5);
  CHECK(cup.position.y() == Approx(low.y()).margin(0.01));
  Eigen::Vector3d mid = perception::detail::back_project(f, 120, 130, 1.5);
  CHECK(cup.position.x() == Approx(mid.x()).margin(0.01));
  CHECK(cup.position.z() == Approx(mid.z()).margin(0.01));
  const auto& other = objs[0].source_id == 9 ? objs[0] : objs[1];
  CHECK(other.label == "object");
}

TEST_CASE("the colour-blob detector finds a red square and a blue disc") {
  Image img = Image::make(320, 240, 3, PixelType::kU8);
  cv::Mat m = perception::detail::as_mat(img, "test");
  m.setTo(cv::Scalar(128, 128, 128));
  cv::rectangle(m, {30, 40, 60, 50}, cv::Scalar(220, 20, 20), cv::FILLED);
  cv::circle(m, {220, 150}, 30, cv::Scalar(20, 30, 210), cv::FILLED);
  ColourBlobDetector det(test_support::no_args(), ColourBlobDetector::Config{});
  auto objs = det.detect(img);
  REQUIRE(objs.size() == 2);
  std::map<std::string, Box2> by;
  for (const auto& o : objs) by[o.colour] = *o.box;
  REQUIRE(by.count("red"));
  REQUIRE(by.count("blue"));
  CHECK(perception::detail::iou(by["red"], Box2{30, 40, 90, 90}) > 0.9);
  CHECK(perception::detail::iou(by["blue"], Box2{190, 120, 251, 181}) > 0.85);
}

TEST_CASE("grasp prediction removes the table, finds the bar and closes across it") {
  // Camera 0.8 m above a table looking straight down; a 0.20 x 0.05 m bar, 0.1 m tall, at 30 degrees.
  const int w = 640, h = 480;
  RgbdFrame f;
  f.intrinsics = {550, 550, 320, 240, w, h};
  f.depth = Image::make(w, h, 1, PixelType::kF32);
  const double th = M_PI / 6, bx = 0.05, by = -0.03;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double z = 0.8;
      double X = (x - 320) * 0.7 / 550, Y = (y - 240) * 0.7 / 550;  // at the bar's top
      double a = (X - bx) * std::cos(th) + (Y - by) * std::sin(th), b = -(X - bx) * std::sin(th) + (Y - by) * std::cos(th);
      if (std::abs(a) < 0.10 && std::abs(b) < 0.025) z = 0.7;
      f.depth.at<float>(x, y) = static_cast<float>(z);
    }
  auto g = predict_grasp(f);
  REQUIRE(g.ok());
  const Grasp& v = g.value();
  CHECK(v.camera_point.x() == Approx(bx).margin(0.01));
  CHECK(v.camera_point.y() == Approx(by).margin(0.01));
  CHECK(v.camera_point.z() == Approx(0.7).margin(0.001));
  CHECK(v.height == Approx(0.1).margin(0.01));
  CHECK(v.width == Approx(0.05).margin(0.01));
  double expect = th + M_PI / 2;  // across the long axis
  double diff = std::abs(std::remainder(v.angle - expect, M_PI));
  CHECK(diff < 0.05);
  RgbdFrame flat = f;
  flat.depth = Image::make(w, h, 1, PixelType::kF32);
  perception::detail::as_mat(flat.depth, "t").setTo(0.8f);
  CHECK(predict_grasp(flat).error().code == ErrorCode::kNotFound);
}

namespace {
// Blocks until released, then labels its one object with the frame id it saw.
class GatedModule : public PerceptionModule {
 public:
  explicit GatedModule(std::shared_future<void> gate) : PerceptionModule("gated"), gate_(std::move(gate)) {}

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override {
    gate_.wait();
    PerceptionOutput out;
    ObjectPercept o;
    o.label = "frame " + std::to_string(ctx.observation.frame_id);
    out.objects.push_back(o);
    return out;
  }

 private:
  std::shared_future<void> gate_;
};
}  // namespace

TEST_CASE("the async wrapper computes on a worker and hands results back by frame id") {
  std::promise<void> release;
  AsyncModule async("async", std::make_unique<GatedModule>(release.get_future().share()));
  Observation a, b;
  a.frame_id = 10;
  b.frame_id = 11;
  auto first = async.perceive({a});  // submits frame 10, nothing ready yet
  REQUIRE(first.ok());
  CHECK(first.value().objects.empty());
  CHECK(async.busy());
  CHECK_FALSE(async.submit(b));  // one frame in flight at a time
  release.set_value();
  async.wait_idle();
  CHECK(async.completed() == 1);
  auto second = async.perceive({b});
  REQUIRE(second.ok());
  REQUIRE(second.value().objects.size() == 1);
  CHECK(second.value().objects[0].label == "frame 10");
  CHECK(second.value().frame_id == 10);
  async.wait_idle();
  auto r = async.poll();
  REQUIRE(r);
  CHECK(r->frame_id == 11);
}

TEST_CASE("wrappers and modules build from the registry; bad inner types name their path") {
  auto reg = ComponentRegistry::with_builtins();
  auto& r = reg.of<PerceptionModule>();
  for (const char* t : {"perception/centernet", "perception/laser", "perception/grasp", "perception/async", "perception/tracked",
                        "perception/faces", "perception/face_recognition", "perception/pose", "perception/segmentation"})
    CHECK(r.contains(t));
  ComponentArgs args;
  args.name = "blobs";
  args.json_path = "perception[0].config";
  nlohmann::json cfg = {{"inner", {{"type", "perception/colour_blobs"}}}};
  auto tracked = r.create("perception/tracked", args, cfg, "perception[0]");
  Observation obs;
  obs.frame_id = 1;
  obs.rgbd = blank_frame(160, 120, 3);
  cv::rectangle(perception::detail::as_mat(obs.rgbd->rgb, "t"), {20, 20, 30, 30}, cv::Scalar(230, 20, 20), cv::FILLED);
  auto out = tracked->perceive({obs});
  REQUIRE(out.ok());
  REQUIRE(out.value().objects.size() == 1);
  CHECK(out.value().objects[0].track_id == 1);
  nlohmann::json bad = {{"inner", {{"type", "perception/nope"}}}};
  CHECK_THROWS_WITH(r.create("perception/async", args, bad, "perception[0]"),
                    Catch::Contains("perception[0].config.inner.type") && Catch::Contains("perception/nope"));
}

TEST_CASE("a missing zoo model names the fetch command; a bad manifest names its path") {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "droidlet_perception_zoo_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string manifest_path = std::string(DROIDLET_SOURCE_DIR) + "/src/perception/zoo/manifest.json";
  ModelZoo empty(manifest_path, dir / "cache");
  CHECK_FALSE(empty.available("centernet_mobilenetv3"));
  CHECK_THROWS_WITH(empty.path("centernet_mobilenetv3"), Catch::Contains("./droidlet zoo fetch centernet_mobilenetv3"));
  CHECK_THROWS_WITH(empty.entry("yolo"), Catch::Contains("unknown model 'yolo'") && Catch::Contains("movenet_lightning"));
  CHECK_FALSE(empty.verify("faceres").ok);
  {
    std::ofstream(dir / "bad.json") << R"({"version": 1, "models": [{"id": "x", "package": "p", "version": "1",
      "integrity": "sha512-AA", "files": ["a"], "converter": "magic", "output": "x.pb"}]})";
  }
  CHECK_THROWS_WITH(ModelZoo(dir / "bad.json", dir), Catch::Contains("models[0].converter") && Catch::Contains("magic"));
  {
    std::ofstream(dir / "hello.txt") << "hello\n";
  }
  // sha512 of "hello\n", base64: checks our integrity computation against a known value.
  CHECK(file_integrity(dir / "hello.txt") ==
        "sha512-58IrmUxZ2c8rSOVJseJGZmNgRZMNPafBrLKZ0cO3+TH5Sq5B7dosKyB6NuEPi8uNRSI+VIePWzFufOO2vAGWKQ==");
  fs::remove_all(dir);
}

TEST_CASE("record and replay keep pixels, pose and chats; modules run on the recording") {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "droidlet_perception_rec_test";
  fs::remove_all(dir);
  {
    Recorder rec(dir);
    for (int i = 1; i <= 3; ++i) {
      Observation o;
      o.frame_id = static_cast<std::uint64_t>(i);
      o.time = 0.1 * i;
      o.rgbd = blank_frame(64, 48, i);
      o.rgbd->segmentation = Image::make(64, 48, 1, PixelType::kI32);
      cv::rectangle(perception::detail::as_mat(o.rgbd->segmentation, "t"), {10, 10, 8 + i, 8}, cv::Scalar(3), cv::FILLED);
      o.self = SelfState{{1, 0, 2}, 0.5, 0.1, 0.2, -0.3, "cup"};
      o.entities.push_back({"human", "bob", 42, {3, 0, 1}, 1.0, 0.0, Eigen::Vector3d(1, 0, 1)});
      o.extra["chats"] = {{{"speaker", "bob"}, {"text", "look at the cup"}}};
      rec.write(o);
    }
    CHECK(rec.written() == 3);
  }
  Replayer rp(dir);
  REQUIRE(rp.size() == 3);
  Observation back = rp.read(1);
  CHECK(back.frame_id == 2);
  CHECK(back.time == Approx(0.2));
  REQUIRE(back.rgbd);
  RgbdFrame orig = blank_frame(64, 48, 2);
  CHECK(cv::norm(perception::detail::as_mat(back.rgbd->rgb, "t"), perception::detail::as_mat(orig.rgb, "t"), cv::NORM_INF) == 0);
  CHECK(back.rgbd->depth.at<float>(5, 5) == 2.0f);
  CHECK(back.rgbd->segmentation.at<std::int32_t>(12, 12) == 3);
  CHECK((back.rgbd->world_from_camera.matrix() - y_up_pose().matrix()).norm() < 1e-12);
  CHECK(back.rgbd->intrinsics.fx == 500);
  REQUIRE(back.self);
  CHECK(back.self->holding == "cup");
  CHECK(back.self->tilt == -0.3);
  REQUIRE(back.entities.size() == 1);
  CHECK(back.entities[0].name == "bob");
  REQUIRE(back.entities[0].look_target);
  CHECK(back.extra["chats"][0]["text"] == "look at the cup");
  SegmentationDetector det(test_support::no_args(), SegmentationDetector::Config{});
  std::vector<int> widths;
  rp.run({&det}, [&](const Observation&, const PerceptionOutput& out) {
    REQUIRE(out.objects.size() == 1);
    widths.push_back(static_cast<int>(out.objects[0].box->width()));
  });
  CHECK(widths == std::vector<int>{9, 10, 11});
  CHECK_THROWS_WITH(Replayer(dir / "nowhere"), Catch::Contains("index.jsonl missing"));
  fs::remove_all(dir);
}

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

TEST_CASE("object properties use a depth mask: the object's colour and extent, not the box's") {
  RgbdFrame f = blank_frame(320, 240, 9);
  cv::Mat rgb = perception::detail::as_mat(f.rgb, "t"), depth = perception::detail::as_mat(f.depth, "t");
  depth.setTo(3.0f);
  // A green object 1.5 m away fills the left 60% of a loose box; the rest is far grey wall.
  cv::rectangle(rgb, {100, 80, 60, 80}, cv::Scalar(30, 200, 40), cv::FILLED);
  cv::rectangle(depth, {100, 80, 60, 80}, cv::Scalar(1.5), cv::FILLED);
  std::vector<ObjectPercept> objs(1);
  objs[0].box = Box2{100, 80, 200, 160};
  add_object_properties(objs, f);
  CHECK(objs[0].colour == "green");
  REQUIRE(objs[0].bounds);
  CHECK(objs[0].bounds->sizes().x() == Approx(60 * 1.5 / 500).margin(0.01));  // 0.18 m, not the box's 0.30 m
  CHECK(objs[0].bounds->min().z() == Approx(objs[0].bounds->max().z()).margin(0.01));  // all at 1.5 m
  CHECK(objs[0].properties == std::vector<std::string>{"medium"});
}

TEST_CASE("the colour-blob detector keeps full-resolution boxes on large frames") {
  Image img = Image::make(640, 480, 3, PixelType::kU8);
  cv::Mat m = perception::detail::as_mat(img, "test");
  m.setTo(cv::Scalar(128, 128, 128));
  cv::rectangle(m, {101, 61, 120, 80}, cv::Scalar(240, 200, 20), cv::FILLED);  // yellow
  ColourBlobDetector det(test_support::no_args(), ColourBlobDetector::Config{});
  auto objs = det.detect(img);
  REQUIRE(objs.size() == 1);
  CHECK(objs[0].colour == "yellow");
  CHECK(perception::detail::iou(*objs[0].box, Box2{101, 61, 221, 141}) > 0.95);
}
