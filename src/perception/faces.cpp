// BlazeFace (ONNX) / LBP-cascade face detection and faceres / LBPH recognition.
#include "droidlet/perception/faces.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/face.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/zoo.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::perception {
namespace fs = std::filesystem;

namespace {

std::string find_cascade() {
  // opencv-data's folders (Debian) and the usual prefixes of other installs.
  for (const char* dir : {"/usr/share/opencv4/lbpcascades/", "/usr/local/share/opencv4/lbpcascades/", "/usr/share/opencv/lbpcascades/"}) {
    fs::path p = fs::path(dir) / "lbpcascade_frontalface_improved.xml";
    if (fs::exists(p)) return p.string();
  }
  return "";
}

std::vector<FacePercept> nms(std::vector<FacePercept> faces, double thr) {
  std::sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.confidence > b.confidence; });
  std::vector<FacePercept> out;
  for (auto& f : faces) {
    bool keep = true;
    for (const auto& k : out)
      if (detail::iou(k.box, f.box) > thr) { keep = false; break; }
    if (keep) out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

Image crop_face(const Image& rgb, const Box2& box, double margin) {
  cv::Mat src = detail::as_mat(rgb, "crop_face");
  double side = std::max(box.width(), box.height()) * (1 + 2 * margin);
  double cx = 0.5 * (box.x0 + box.x1), cy = 0.5 * (box.y0 + box.y1);
  cv::Rect r(static_cast<int>(cx - side / 2), static_cast<int>(cy - side / 2), static_cast<int>(side), static_cast<int>(side));
  r &= cv::Rect(0, 0, src.cols, src.rows);
  if (r.area() <= 0) throw ParseError("crop_face: the box lies outside the image");
  Image out = Image::make(r.width, r.height, rgb.channels, rgb.type);
  src(r).copyTo(detail::as_mat(out, "crop_face"));
  return out;
}

// ---------------------------------------------------------------------------------------------
void FaceDetector::Config::load(ConfigReader& r) {
  r.get("every", every).get("backend", backend).get("model", model).get("cascade", cascade);
  r.get("threshold", threshold).get("nms", nms);
  if (backend != "auto" && backend != "blazeface" && backend != "cascade")
    throw ConfigError(json_path(r.path(), "backend"), "unknown backend '" + backend + "' (auto, blazeface, cascade)");
  if (threshold <= 0 || threshold >= 1) throw ConfigError(json_path(r.path(), "threshold"), "must be in (0, 1)");
}

struct FaceDetector::Impl {
  Config config;
  std::string backend;
  cv::dnn::Net net;
  cv::CascadeClassifier cascade;
  std::vector<cv::Vec2f> anchors;
};

FaceDetector::FaceDetector(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "faces" : args.name, PerceptionModule::Config{config.every}),
      impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.config = config;
  auto zoo = ModelZoo::standard();
  bool use_net = config.backend == "blazeface" || (config.backend == "auto" && zoo.available(config.model));
  if (use_net) {
    m.backend = "blazeface";
    m.net = detail::read_net(zoo.path(config.model).string());
    // Anchors of the short-range model: 16x16 cells x 2 at stride 8, 8x8 cells x 6 at stride 16.
    for (auto [grid, per] : {std::pair{16, 2}, std::pair{8, 6}})
      for (int y = 0; y < grid; ++y)
        for (int x = 0; x < grid; ++x)
          for (int k = 0; k < per; ++k) m.anchors.emplace_back((x + 0.5f) / grid, (y + 0.5f) / grid);
  } else {
    m.backend = "cascade";
    std::string path = config.cascade.empty() ? find_cascade() : config.cascade;
    if (path.empty() || !m.cascade.load(path))
      throw NotFoundError("faces: cannot load the face cascade '" + path +
                          "' (install opencv-data, or run `./droidlet zoo fetch " + config.model + "` for BlazeFace)");
  }
}

FaceDetector::~FaceDetector() = default;
const std::string& FaceDetector::backend() const noexcept { return impl_->backend; }

std::vector<FacePercept> FaceDetector::detect(const Image& rgb) {
  if (rgb.type != PixelType::kU8 || rgb.channels != 3) throw ParseError("faces: expected an 8-bit RGB image");
  cv::Mat src = detail::as_mat(rgb, "faces");
  auto& m = *impl_;
  std::vector<FacePercept> faces;
  if (m.backend == "cascade") {
    cv::Mat grey;
    cv::cvtColor(src, grey, cv::COLOR_RGB2GRAY);
    cv::equalizeHist(grey, grey);
    std::vector<cv::Rect> rects;
    std::vector<int> levels;
    std::vector<double> weights;
    m.cascade.detectMultiScale(grey, rects, levels, weights, 1.1, 4, 0, cv::Size(24, 24), cv::Size(), true);
    for (std::size_t i = 0; i < rects.size(); ++i) {
      const auto& r = rects[i];
      double w = i < weights.size() ? weights[i] : 1.0;
      faces.push_back({Box2{double(r.x), double(r.y), double(r.x + r.width), double(r.y + r.height)}, "",
                       1.0 / (1.0 + std::exp(-w)), {}});
    }
    return nms(std::move(faces), m.config.nms);
  }
  // Letterbox to a square so faces keep their aspect ratio.
  int side = std::max(src.cols, src.rows);
  cv::Mat square(side, side, CV_8UC3, cv::Scalar(0, 0, 0));
  src.copyTo(square(cv::Rect(0, 0, src.cols, src.rows)));
  cv::Mat nchw = cv::dnn::blobFromImage(square, 1.0 / 127.5, cv::Size(128, 128), cv::Scalar(127.5, 127.5, 127.5), false, false);
  cv::Mat nhwc;
  cv::transposeND(nchw, {0, 2, 3, 1}, nhwc);  // this ONNX graph really wants NHWC
  m.net.setInput(nhwc);
  std::vector<cv::Mat> outs;
  std::vector<std::string> names = m.net.getUnconnectedOutLayersNames();
  m.net.forward(outs, names);
  const cv::Mat *s512 = nullptr, *s384 = nullptr, *b512 = nullptr, *b384 = nullptr;
  for (const auto& o : outs) {
    int n = o.size[1], c = o.dims > 2 ? o.size[2] : 1;
    if (n == 512) (c == 1 ? s512 : b512) = &o;
    if (n == 384) (c == 1 ? s384 : b384) = &o;
  }
  if (!s512 || !s384 || !b512 || !b384) throw Error("faces: unexpected BlazeFace outputs");
  double scale = static_cast<double>(side);
  auto decode = [&](const cv::Mat& scores, const cv::Mat& boxes, int offset) {
    const float* sp = scores.ptr<float>();
    const float* bp = boxes.ptr<float>();
    for (int i = 0; i < scores.size[1]; ++i) {
      double score = 1.0 / (1.0 + std::exp(-sp[i]));
      if (score < m.config.threshold) continue;
      const float* b = bp + 16 * i;
      cv::Vec2f a = m.anchors[offset + i];
      double cx = a[0] + b[0] / 128.0, cy = a[1] + b[1] / 128.0, w = b[2] / 128.0, h = b[3] / 128.0;
      Box2 box{std::max(0.0, (cx - w / 2) * scale), std::max(0.0, (cy - h / 2) * scale),
               std::min<double>(src.cols, (cx + w / 2) * scale), std::min<double>(src.rows, (cy + h / 2) * scale)};
      if (box.width() > 1 && box.height() > 1) faces.push_back({box, "", score, {}});
    }
  };
  decode(*s512, *b512, 0);
  decode(*s384, *b384, 512);
  return nms(std::move(faces), m.config.nms);
}

PerceptionOutput FaceDetector::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (ctx.observation.rgbd && !ctx.observation.rgbd->rgb.empty()) out.faces = detect(ctx.observation.rgbd->rgb);
  return out;
}

// ---------------------------------------------------------------------------------------------
void FaceRecognizer::Config::load(ConfigReader& r) {
  r.get("every", every).get("backend", backend).get("model", model).get("min_similarity", min_similarity);
  r.get("max_lbph_distance", max_lbph_distance).get("gallery", gallery);
  if (backend != "auto" && backend != "faceres" && backend != "lbph")
    throw ConfigError(json_path(r.path(), "backend"), "unknown backend '" + backend + "' (auto, faceres, lbph)");
  if (!gallery.is_object()) throw ConfigError(json_path(r.path(), "gallery"), "expected object, got " + json_type_name(gallery));
  for (auto it = gallery.begin(); it != gallery.end(); ++it)
    (void)ConfigReader::convert<std::vector<std::string>>(it.value(), json_path(json_path(r.path(), "gallery"), it.key()));
  if (const auto* d = r.raw("detector")) detector = load_config<FaceDetector::Config>(*d, json_path(r.path(), "detector"));
}

struct FaceRecognizer::Impl {
  Config config;
  std::string backend;
  cv::dnn::Net net;
  std::string embed_layer;
  cv::Ptr<cv::face::LBPHFaceRecognizer> lbph;
  std::vector<std::string> names;  // label -> name
  std::vector<std::pair<int, std::vector<float>>> gallery;  // label, embedding
  std::vector<cv::Mat> lbph_faces;
  std::vector<int> lbph_labels;
  std::unique_ptr<FaceDetector> detector;
};

FaceRecognizer::FaceRecognizer(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "face_recognition" : args.name, PerceptionModule::Config{config.every}),
      impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.config = config;
  auto zoo = ModelZoo::standard();
  bool use_net = config.backend == "faceres" || (config.backend == "auto" && zoo.available(config.model));
  if (use_net) {
    m.backend = "faceres";
    m.net = detail::read_net(zoo.path(config.model).string());
    for (const auto& n : m.net.getLayerNames())
      if (n.rfind("global_pooling/Mean", 0) == 0) m.embed_layer = n;
    if (m.embed_layer.empty()) throw Error("face recognition: the faceres model has no global_pooling/Mean layer");
  } else {
    m.backend = "lbph";
    m.lbph = cv::face::LBPHFaceRecognizer::create(1, 8, 8, 8);
  }
  ComponentArgs dargs;
  dargs.name = name() + ".detector";
  m.detector = std::make_unique<FaceDetector>(dargs, config.detector);
  for (auto it = config.gallery.begin(); it != config.gallery.end(); ++it)
    for (const auto& p : it.value().get<std::vector<std::string>>()) {
      fs::path path = fs::path(p).is_absolute() || args.base_dir.empty() ? fs::path(p) : args.base_dir / p;
      Image img = detail::read_image(path.string());
      auto faces = m.detector->detect(img);
      if (faces.empty())
        throw ConfigError(json_path(json_path(args.json_path, "gallery"), it.key()), "no face found in '" + path.string() + "'");
      enroll(it.key(), crop_face(img, faces.front().box));
    }
}

FaceRecognizer::~FaceRecognizer() = default;
const std::string& FaceRecognizer::backend() const noexcept { return impl_->backend; }
FaceDetector& FaceRecognizer::detector() { return *impl_->detector; }

std::vector<float> FaceRecognizer::embed(const Image& face) {
  auto& m = *impl_;
  if (m.backend != "faceres") return {};
  cv::Mat src = detail::as_mat(face, "face recognition");
  if (face.channels != 3 || face.type != PixelType::kU8) throw ParseError("face recognition: expected an 8-bit RGB crop");
  // Raw 0-255 input: with 0-1 input every output of this network is constant.
  m.net.setInput(cv::dnn::blobFromImage(src, 1.0, cv::Size(224, 224), cv::Scalar(), false, false));
  cv::Mat e = m.net.forward(m.embed_layer).reshape(1, 1).clone();
  double n = cv::norm(e);
  if (n > 0) e /= n;
  return std::vector<float>(e.begin<float>(), e.end<float>());
}

namespace {
cv::Mat lbph_input(const Image& face) {
  cv::Mat grey, out;
  cv::cvtColor(detail::as_mat(face, "face recognition"), grey, cv::COLOR_RGB2GRAY);
  cv::resize(grey, out, cv::Size(100, 100));
  cv::equalizeHist(out, out);
  return out;
}
}  // namespace

void FaceRecognizer::enroll(const std::string& name, const Image& face) {
  auto& m = *impl_;
  if (name.empty()) throw LogicError("face recognition: enroll needs a name");
  auto it = std::find(m.names.begin(), m.names.end(), name);
  int label = static_cast<int>(it - m.names.begin());
  if (it == m.names.end()) m.names.push_back(name);
  if (m.backend == "faceres") {
    m.gallery.emplace_back(label, embed(face));
  } else {
    m.lbph_faces.push_back(lbph_input(face));
    m.lbph_labels.push_back(label);
    m.lbph->train(m.lbph_faces, m.lbph_labels);
  }
}

Result<std::pair<std::string, double>> FaceRecognizer::identify(const Image& face) {
  auto& m = *impl_;
  if (m.names.empty()) return fail(ErrorCode::kInvalidArgument, "the face gallery is empty");
  if (m.backend == "faceres") {
    auto e = embed(face);
    int best = -1;
    double best_sim = -2;
    for (const auto& [label, g] : m.gallery) {
      double s = 0;
      for (std::size_t i = 0; i < e.size(); ++i) s += double(e[i]) * g[i];
      if (s > best_sim) best_sim = s, best = label;
    }
    if (best_sim < m.config.min_similarity)
      return fail(ErrorCode::kNotFound, "no gallery face is similar enough (best " + m.names[best] + " at " + std::to_string(best_sim) + ")");
    return std::pair{m.names[best], best_sim};
  }
  int label = -1;
  double dist = 0;
  m.lbph->predict(lbph_input(face), label, dist);
  if (label < 0 || dist > m.config.max_lbph_distance)
    return fail(ErrorCode::kNotFound, "no gallery face is close enough (distance " + std::to_string(dist) + ")");
  return std::pair{m.names[label], dist};
}

PerceptionOutput FaceRecognizer::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd || ctx.observation.rgbd->rgb.empty()) return out;
  const Image& rgb = ctx.observation.rgbd->rgb;
  for (auto f : impl_->detector->detect(rgb)) {
    Image crop = crop_face(rgb, f.box);
    if (impl_->backend == "faceres") f.embedding = embed(crop);
    if (!impl_->names.empty())
      if (auto id = identify(crop)) f.name = id.value().first;
    out.faces.push_back(std::move(f));
  }
  return out;
}

}  // namespace droidlet::perception
