// CenterNet (cv::dnn), colour blobs and the segmentation-channel detector.
#include "droidlet/perception/detectors.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <map>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/zoo.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::perception {

const std::vector<std::string>& coco_labels() {
  static const std::vector<std::string> k = {
      "person", "bicycle", "car", "motorcycle", "airplane", "bus", "train", "truck", "boat", "traffic light",
      "fire hydrant", "stop sign", "parking meter", "bench", "bird", "cat", "dog", "horse", "sheep", "cow",
      "elephant", "bear", "zebra", "giraffe", "backpack", "umbrella", "handbag", "tie", "suitcase", "frisbee",
      "skis", "snowboard", "sports ball", "kite", "baseball bat", "baseball glove", "skateboard", "surfboard",
      "tennis racket", "bottle", "wine glass", "cup", "fork", "knife", "spoon", "bowl", "banana", "apple",
      "sandwich", "orange", "broccoli", "carrot", "hot dog", "pizza", "donut", "cake", "chair", "couch",
      "potted plant", "bed", "dining table", "toilet", "tv", "laptop", "mouse", "remote", "keyboard",
      "cell phone", "microwave", "oven", "toaster", "sink", "refrigerator", "book", "clock", "vase",
      "scissors", "teddy bear", "hair drier", "toothbrush"};
  return k;
}

MaskMethod parse_mask_method(const std::string& name, const std::string& path) {
  if (name == "depth") return MaskMethod::kDepth;
  if (name == "grabcut") return MaskMethod::kGrabCut;
  throw ConfigError(path, "unknown mask method '" + name + "' (known: depth, grabcut)");
}

namespace {

cv::Rect clipped_rect(const Box2& b, int width, int height) {
  cv::Rect r(cv::Point(static_cast<int>(b.x0), static_cast<int>(b.y0)),
             cv::Point(static_cast<int>(std::ceil(b.x1)), static_cast<int>(std::ceil(b.y1))));
  return r & cv::Rect(0, 0, width, height);
}

bool depth_usable(const RgbdFrame& f) {
  return !f.depth.empty() && f.depth.type == PixelType::kF32 && f.depth.channels == 1 && f.intrinsics.fx > 0 &&
         f.depth.width == f.rgb.width && f.depth.height == f.rgb.height;
}

// Box pixels within a band around the box's median depth: the object, not the background
// behind it or the floor in front.
cv::Mat depth_mask(const RgbdFrame& f, const Box2& b, const cv::Rect& r) {
  std::optional<double> z = detail::median_depth(f.depth, b);
  if (!z) return {};
  const double band = std::max(0.1, 0.1 * *z);
  cv::Mat mask = cv::Mat::zeros(r.size(), CV_8U);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* row = f.depth.row<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x)
      if (row[x] > 0 && std::abs(row[x] - *z) <= band) mask.at<std::uint8_t>(y - r.y, x - r.x) = 255;
  }
  return mask;
}

// GrabCut seeded from the box. It needs background samples, so it runs on the box plus a margin
// (the rectangle kept two pixels inside the crop where the frame leaves no margin), downscaled so
// the cost does not grow with the box.
cv::Mat grabcut_mask(const cv::Mat& bgr, const cv::Rect& r, int iterations, int max_side) {
  if (r.width < 4 || r.height < 4) return {};
  const int mx = std::max(4, r.width / 8), my = std::max(4, r.height / 8);
  cv::Rect crop = cv::Rect(r.x - mx, r.y - my, r.width + 2 * mx, r.height + 2 * my) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Rect inner(r.x - crop.x, r.y - crop.y, r.width, r.height);
  // Where the box touches the frame edge, leave a 2-pixel background strip inside the crop.
  int l = inner.x == 0 ? 2 : 0, t = inner.y == 0 ? 2 : 0;
  int rr = inner.x + inner.width >= crop.width ? 2 : 0, bb = inner.y + inner.height >= crop.height ? 2 : 0;
  cv::Rect seed(inner.x + l, inner.y + t, inner.width - l - rr, inner.height - t - bb);
  if (seed.width < 2 || seed.height < 2) return {};
  const double scale = std::min(1.0, static_cast<double>(max_side) / std::max(crop.width, crop.height));
  cv::Mat small;
  cv::Rect sseed = seed;
  if (scale < 1) {
    cv::resize(bgr(crop), small, cv::Size(), scale, scale, cv::INTER_AREA);
    sseed = cv::Rect(cv::Point(static_cast<int>(seed.x * scale), static_cast<int>(seed.y * scale)),
                     cv::Point(static_cast<int>(std::ceil((seed.x + seed.width) * scale)),
                               static_cast<int>(std::ceil((seed.y + seed.height) * scale))));
    sseed &= cv::Rect(1, 1, small.cols - 2, small.rows - 2);
    if (sseed.width < 2 || sseed.height < 2) return {};
  } else {
    small = bgr(crop).clone();
  }
  cv::Mat gc, bgd, fgd;
  cv::RNG saved = cv::theRNG();
  cv::theRNG().state = 0x1234abcdULL;  // GrabCut's GMM initialisation is k-means: same frame, same mask
  try {
    cv::grabCut(small, gc, sseed, bgd, fgd, std::max(1, iterations), cv::GC_INIT_WITH_RECT);
  } catch (const cv::Exception&) {
    cv::theRNG() = saved;
    return {};  // degenerate crops (a single colour) have no GMM: no mask
  }
  cv::theRNG() = saved;
  cv::Mat fg = (gc == cv::GC_FGD) | (gc == cv::GC_PR_FGD);
  cv::Mat full;
  if (scale < 1) {
    cv::resize(fg, full, crop.size(), 0, 0, cv::INTER_LINEAR);
    cv::threshold(full, full, 127, 255, cv::THRESH_BINARY);
  } else {
    full = fg;
  }
  return full(inner).clone();
}

}  // namespace

Image instance_mask(const RgbdFrame& frame, const Box2& box, MaskMethod method, int iterations, int max_side) {
  const int w = frame.rgb.empty() ? frame.depth.width : frame.rgb.width;
  const int h = frame.rgb.empty() ? frame.depth.height : frame.rgb.height;
  cv::Rect r = clipped_rect(box, w, h);
  if (r.area() <= 0) return {};
  cv::Mat m;
  if (method == MaskMethod::kDepth) {
    if (frame.depth.empty() || frame.depth.type != PixelType::kF32 || frame.depth.channels != 1 ||
        frame.depth.width != w || frame.depth.height != h)
      return {};
    m = depth_mask(frame, box, r);
  } else {
    if (frame.rgb.empty()) return {};
    m = grabcut_mask(detail::to_bgr(frame.rgb, "grabcut mask"), r, iterations, max_side);
  }
  if (m.empty()) return {};
  return detail::from_mat(m);
}

void add_object_properties(std::vector<ObjectPercept>& objects, const RgbdFrame& frame, bool colour, MaskMethod method) {
  cv::Mat bgr;
  if ((colour || method == MaskMethod::kGrabCut) && !frame.rgb.empty()) bgr = detail::to_bgr(frame.rgb, "object properties");
  double img_area = std::max(1, frame.rgb.width * frame.rgb.height);
  const bool depth_ok = depth_usable(frame);
  for (auto& o : objects) {
    if (!o.box) continue;
    const Box2& b = *o.box;
    cv::Rect r = clipped_rect(b, frame.rgb.width, frame.rgb.height);
    if (r.area() <= 0) continue;
    cv::Mat mask;
    if (method == MaskMethod::kGrabCut) {
      if (!bgr.empty()) mask = grabcut_mask(bgr, r, 2, 80);
    } else if (depth_ok) {
      mask = depth_mask(frame, b, r);
    }
    std::string size;
    if (depth_ok && !mask.empty()) {
      // 3-D from the masked pixels near their median depth (GrabCut's silhouette may keep a
      // little background: the band drops it).
      std::vector<float> zs;
      for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x)
          if (mask.at<std::uint8_t>(y, x)) {
            float d = frame.depth.at<float>(x + r.x, y + r.y);
            if (d > 0) zs.push_back(d);
          }
      if (!zs.empty()) {
        std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
        const double z = zs[zs.size() / 2], band = std::max(0.1, 0.1 * z);
        Eigen::AlignedBox3d box;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (int y = 0; y < r.height; ++y)
          for (int x = 0; x < r.width; ++x) {
            if (!mask.at<std::uint8_t>(y, x)) continue;
            float d = frame.depth.at<float>(x + r.x, y + r.y);
            if (d <= 0 || std::abs(d - z) > band) continue;
            Eigen::Vector3d p = detail::back_project(frame, x + r.x + 0.5, y + r.y + 0.5, d);
            box.extend(p);
            sum += p;
            ++n;
          }
        if (n > 0) {
          Eigen::Vector3d c = sum / n;
          o.position = Eigen::Vector3d(c.x(), box.min().y(), c.z());  // bottom centre, world y up
          o.bounds = box;
          double extent = box.sizes().maxCoeff();
          size = extent < 0.15 ? "small" : extent > 0.6 ? "large" : "medium";
        }
      }
    }
    if (colour && !bgr.empty() && o.colour.empty()) {
      if (!mask.empty() && cv::countNonZero(mask) > 0) {
        o.colour = detail::dominant_colour(bgr(r), mask);
      } else {
        // No mask: the inner 60% of the box is mostly object, little background.
        double mx = 0.2 * b.width(), my = 0.2 * b.height();
        cv::Rect inner(cv::Point(static_cast<int>(b.x0 + mx), static_cast<int>(b.y0 + my)),
                       cv::Point(static_cast<int>(b.x1 - mx), static_cast<int>(b.y1 - my)));
        inner &= cv::Rect(0, 0, bgr.cols, bgr.rows);
        if (inner.area() > 0) o.colour = detail::dominant_colour(bgr(inner), cv::Mat());
      }
    }
    if (size.empty()) {
      double frac = b.width() * b.height() / img_area;
      size = frac < 0.02 ? "small" : frac > 0.2 ? "large" : "medium";
    }
    if (std::find(o.properties.begin(), o.properties.end(), size) == o.properties.end()) o.properties.push_back(size);
  }
}

// ---------------------------------------------------------------------------------------------
void CenterNetDetector::Config::load(ConfigReader& r) {
  r.get("every", every).get("model", model).get("model_path", model_path).get("threshold", threshold);
  r.get("max_detections", max_detections).get("properties", properties).get("mask", mask);
  (void)parse_mask_method(mask, json_path(r.path(), "mask"));
  if (threshold <= 0 || threshold >= 1) throw ConfigError(json_path(r.path(), "threshold"), "must be in (0, 1)");
  if (max_detections < 1) throw ConfigError(json_path(r.path(), "max_detections"), "must be at least 1");
}

struct CenterNetDetector::Impl {
  Config config;
  cv::dnn::Net net;
  std::vector<std::string> outputs{"tower_0/Sigmoid", "tower_0/mul"};
  MaskMethod mask = MaskMethod::kDepth;
  cv::Mat blob;  // reused input buffer
};

CenterNetDetector::CenterNetDetector(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "centernet" : args.name, PerceptionModule::Config{config.every}),
      impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  std::string path = config.model_path.empty() ? ModelZoo::standard().path(config.model).string() : config.model_path;
  impl_->net = detail::read_net(path);
  if (impl_->net.empty()) throw NotFoundError("centernet: cannot load " + path);
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  impl_->mask = parse_mask_method(config.mask, json_path(args.json_path, "mask"));
}

CenterNetDetector::~CenterNetDetector() = default;

std::vector<ObjectPercept> CenterNetDetector::detect(const Image& rgb) {
  cv::Mat src = detail::as_mat(rgb, "centernet");
  if (rgb.channels != 3 || rgb.type != PixelType::kU8) throw ParseError("centernet: expected an 8-bit RGB image");
  // The graph's upsampling layers have fixed sizes: the input must be 512 x 512.
  constexpr int kSize = 512, kGrid = 128, kStride = 4;
  // The frame is already RGB, so no channel swap.
  cv::dnn::blobFromImage(src, impl_->blob, 1.0, cv::Size(kSize, kSize), cv::Scalar(), false, false);
  impl_->net.setInput(impl_->blob);
  std::vector<cv::Mat> outs;
  impl_->net.forward(outs, impl_->outputs);
  const cv::Mat& heat = outs[0];  // 1 x 80 x 128 x 128
  const cv::Mat& wh = outs[1];    // 1 x 4 x 128 x 128
  if (heat.dims != 4 || heat.size[1] != 80 || heat.size[2] != kGrid || wh.size[1] != 4)
    throw Error("centernet: unexpected output shapes (is this the CenterNet model?)");
  const float* h = heat.ptr<float>();
  const float* d = wh.ptr<float>();
  const int plane = kGrid * kGrid;
  struct Peak { float score; int c, y, x; };
  std::vector<Peak> peaks;
  float thr = static_cast<float>(impl_->config.threshold);
  for (int c = 0; c < 80; ++c) {
    const float* hp = h + c * plane;
    for (int y = 0; y < kGrid; ++y)
      for (int x = 0; x < kGrid; ++x) {
        float s = hp[y * kGrid + x];
        if (s < thr) continue;
        bool peak = true;  // 3x3 max-pool peak picking replaces NMS
        for (int dy = -1; dy <= 1 && peak; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            int yy = y + dy, xx = x + dx;
            if ((dy || dx) && yy >= 0 && yy < kGrid && xx >= 0 && xx < kGrid && hp[yy * kGrid + xx] > s) { peak = false; break; }
          }
        if (peak) peaks.push_back({s, c, y, x});
      }
  }
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.score > b.score; });
  if (static_cast<int>(peaks.size()) > impl_->config.max_detections) peaks.resize(impl_->config.max_detections);
  double sx = static_cast<double>(rgb.width) / kSize, sy = static_cast<double>(rgb.height) / kSize;
  std::vector<ObjectPercept> out;
  for (const auto& p : peaks) {
    int i = p.y * kGrid + p.x;
    double l = d[i], t = d[plane + i], r = d[2 * plane + i], b = d[3 * plane + i];
    double cx = kStride * p.x, cy = kStride * p.y;
    ObjectPercept o;
    o.label = coco_labels()[p.c];
    o.confidence = p.score;
    o.box = Box2{std::clamp((cx - l) * sx, 0.0, double(rgb.width)), std::clamp((cy - t) * sy, 0.0, double(rgb.height)),
                 std::clamp((cx + r) * sx, 0.0, double(rgb.width)), std::clamp((cy + b) * sy, 0.0, double(rgb.height))};
    o.tags = {"detected", "coco"};
    out.push_back(std::move(o));
  }
  return out;
}

PerceptionOutput CenterNetDetector::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd || ctx.observation.rgbd->rgb.empty()) return out;
  out.objects = detect(ctx.observation.rgbd->rgb);
  if (impl_->config.properties) add_object_properties(out.objects, *ctx.observation.rgbd, true, impl_->mask);
  return out;
}

// ---------------------------------------------------------------------------------------------
void ColourBlobDetector::Config::load(ConfigReader& r) {
  r.get("every", every).get("min_area", min_area).get("min_saturation", min_saturation).get("min_value", min_value);
  r.get("max_blobs", max_blobs);
  if (min_area < 1) throw ConfigError(json_path(r.path(), "min_area"), "must be at least 1");
  if (min_saturation < 0 || min_saturation > 1) throw ConfigError(json_path(r.path(), "min_saturation"), "must be in [0, 1]");
  if (min_value < 0 || min_value > 1) throw ConfigError(json_path(r.path(), "min_value"), "must be in [0, 1]");
}

ColourBlobDetector::ColourBlobDetector(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "colour_blobs" : args.name, PerceptionModule::Config{config.every}),
      config_(config) {}

std::vector<ObjectPercept> ColourBlobDetector::detect(const Image& rgb) const {
  cv::Mat full = detail::to_bgr(rgb, "colour blobs"), bgr, hsv;
  // Blobs are large by definition: above 320 columns, work at half resolution (4x fewer pixels).
  const double scale = full.cols > 320 ? 2.0 : 1.0;
  if (scale > 1) cv::resize(full, bgr, cv::Size(), 1 / scale, 1 / scale, cv::INTER_AREA);
  else bgr = full;
  const int min_area = std::max(1, static_cast<int>(config_.min_area / (scale * scale)));
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  std::vector<cv::Mat> ch;
  cv::split(hsv, ch);
  cv::Mat mask = (ch[1] >= config_.min_saturation * 255) & (ch[2] >= config_.min_value * 255);
  // Hue bins of 32/256 so two touching objects of different colours stay apart.
  cv::Mat bins;
  ch[0].convertTo(bins, CV_8U, 1.0 / 21.34);  // 12 bins
  std::vector<ObjectPercept> out;
  cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  for (int b = 0; b < 12; ++b) {
    cv::Mat m = mask & (bins == b);
    if (b == 0) m |= mask & (bins == 12);  // red wraps around
    if (cv::countNonZero(m) < min_area) continue;
    cv::morphologyEx(m, m, cv::MORPH_OPEN, kernel);
    cv::Mat labels, stats, centroids;
    int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8);
    for (int i = 1; i < n; ++i) {
      int area = stats.at<int>(i, cv::CC_STAT_AREA);
      if (area < min_area) continue;
      int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
      int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
      cv::Mat comp = labels(cv::Rect(x, y, w, h)) == i;
      ObjectPercept o;
      // One hue bin per blob, so its mean colour names it (k-means is not needed here).
      cv::Scalar mean = cv::mean(bgr(cv::Rect(x, y, w, h)), comp);
      o.colour = detail::colour_name(cv::Vec3b(cv::saturate_cast<std::uint8_t>(mean[0]), cv::saturate_cast<std::uint8_t>(mean[1]),
                                               cv::saturate_cast<std::uint8_t>(mean[2])));
      o.label = o.colour + " blob";
      o.confidence = std::min(1.0, area / (double(w) * h));
      o.box = Box2{x * scale, y * scale, (x + w) * scale, (y + h) * scale};
      o.tags = {"blob"};
      out.push_back(std::move(o));
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.box->width() * a.box->height() > b.box->width() * b.box->height();
  });
  if (static_cast<int>(out.size()) > config_.max_blobs) out.resize(config_.max_blobs);
  return out;
}

PerceptionOutput ColourBlobDetector::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd || ctx.observation.rgbd->rgb.empty()) return out;
  out.objects = detect(ctx.observation.rgbd->rgb);
  add_object_properties(out.objects, *ctx.observation.rgbd, false);
  return out;
}

// ---------------------------------------------------------------------------------------------
void SegmentationDetector::Config::load(ConfigReader& r) {
  r.get("every", every).get("min_pixels", min_pixels).get("labels", labels);
  if (!labels.is_object()) throw ConfigError(json_path(r.path(), "labels"), "expected object, got " + json_type_name(labels));
  for (auto it = labels.begin(); it != labels.end(); ++it)
    if (!it.value().is_string())
      throw ConfigError(json_path(json_path(r.path(), "labels"), it.key()), "expected string, got " + json_type_name(it.value()));
}

SegmentationDetector::SegmentationDetector(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "segmentation" : args.name, PerceptionModule::Config{config.every}),
      config_(std::move(config)) {}

std::vector<ObjectPercept> SegmentationDetector::detect(const RgbdFrame& f, const nlohmann::json& labels) const {
  const Image& seg = f.segmentation;
  if (seg.empty()) return {};
  if (seg.type != PixelType::kI32 || seg.channels != 1) throw ParseError("segmentation detector: segmentation must be I32 x 1");
  bool has_depth = !f.depth.empty();
  if (has_depth && (f.depth.type != PixelType::kF32 || f.depth.width != seg.width || f.depth.height != seg.height))
    throw ParseError("segmentation detector: depth must be F32 x 1 of the segmentation's size");
  bool has_rgb = !f.rgb.empty() && f.rgb.width == seg.width && f.rgb.height == seg.height;
  struct Acc {
    int n = 0;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    Eigen::AlignedBox3d bounds;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n3 = 0;
    double r = 0, g = 0, b = 0;
  };
  std::map<int, Acc> acc;
  for (int y = 0; y < seg.height; ++y) {
    const std::int32_t* row = seg.row<std::int32_t>(y);
    for (int x = 0; x < seg.width; ++x) {
      int id = row[x];
      if (id == 0) continue;
      Acc& a = acc[id];
      ++a.n;
      a.x0 = std::min<double>(a.x0, x), a.y0 = std::min<double>(a.y0, y);
      a.x1 = std::max<double>(a.x1, x + 1), a.y1 = std::max<double>(a.y1, y + 1);
      if (has_depth) {
        float z = f.depth.at<float>(x, y);
        if (z > 0) {
          Eigen::Vector3d p = detail::back_project(f, x + 0.5, y + 0.5, z);
          a.bounds.extend(p);
          a.sum += p;
          ++a.n3;
        }
      }
      if (has_rgb) {
        a.r += f.rgb.at<std::uint8_t>(x, y, 0), a.g += f.rgb.at<std::uint8_t>(x, y, 1), a.b += f.rgb.at<std::uint8_t>(x, y, 2);
      }
    }
  }
  std::vector<ObjectPercept> out;
  for (const auto& [id, a] : acc) {
    if (a.n < config_.min_pixels) continue;
    ObjectPercept o;
    std::string key = std::to_string(id);
    o.label = labels.contains(key) && labels[key].is_string() ? labels[key].get<std::string>() : "object";
    o.source_id = id;
    o.box = Box2{a.x0, a.y0, a.x1, a.y1};
    if (has_rgb)
      o.colour = detail::colour_name(cv::Vec3b(cv::saturate_cast<std::uint8_t>(a.b / a.n), cv::saturate_cast<std::uint8_t>(a.g / a.n),
                                               cv::saturate_cast<std::uint8_t>(a.r / a.n)));
    if (a.n3 > 0) {
      Eigen::Vector3d c = a.sum / a.n3;
      // World y is up: the bottom centre sits at the lowest point under the centroid.
      o.position = Eigen::Vector3d(c.x(), a.bounds.min().y(), c.z());
      o.bounds = a.bounds;
      Eigen::Vector3d ext = a.bounds.sizes();
      double e = ext.maxCoeff();
      o.properties.push_back(e < 0.15 ? "small" : e > 0.6 ? "large" : "medium");
    }
    o.tags = {"segmented"};
    out.push_back(std::move(o));
  }
  return out;
}

PerceptionOutput SegmentationDetector::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  if (!ctx.observation.rgbd) return out;
  nlohmann::json labels = config_.labels;
  if (auto it = ctx.observation.extra.find("segmentation_labels"); it != ctx.observation.extra.end() && it->is_object())
    for (auto l = it->begin(); l != it->end(); ++l) labels[l.key()] = l.value();
  out.objects = detect(*ctx.observation.rgbd, labels);
  return out;
}

}  // namespace droidlet::perception
