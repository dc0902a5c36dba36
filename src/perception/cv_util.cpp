// OpenCV views of the core image types, colour naming and depth back-projection.
#include "perception/cv_util.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/dnn/layer.details.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <mutex>
#include <vector>

namespace droidlet::perception::detail {

namespace {
// y[n, c, ...] = x[n, c, ...] * s[n, c]: squeeze-excite's channel gate. OpenCV's TF importer turns
// a multiply by a [1, C, 1, 1] tensor into a broadcasting Eltwise that costs ~10x this loop
// (14 ms of CenterNet's head alone); the converter writes such multiplies as ChannelScale.
class ChannelScaleLayer final : public cv::dnn::Layer {
 public:
  explicit ChannelScaleLayer(const cv::dnn::LayerParams& params) { setParamsFrom(params); }
  static cv::Ptr<cv::dnn::Layer> create(cv::dnn::LayerParams& params) { return cv::makePtr<ChannelScaleLayer>(params); }
  bool getMemoryShapes(const std::vector<cv::dnn::MatShape>& inputs, const int, std::vector<cv::dnn::MatShape>& outputs,
                       std::vector<cv::dnn::MatShape>&) const override {
    CV_Assert(inputs.size() == 2);
    outputs.assign(1, inputs[0]);
    return false;
  }
  void forward(cv::InputArrayOfArrays inputs_arr, cv::OutputArrayOfArrays outputs_arr, cv::OutputArrayOfArrays) override {
    std::vector<cv::Mat> inputs, outputs;
    inputs_arr.getMatVector(inputs);
    outputs_arr.getMatVector(outputs);
    const cv::Mat& x = inputs[0];
    const cv::Mat& s = inputs[1];
    cv::Mat& y = outputs[0];
    CV_Assert(x.dims >= 2 && x.type() == CV_32F && s.type() == CV_32F && y.total() == x.total());
    const std::size_t planes = static_cast<std::size_t>(x.size[0]) * static_cast<std::size_t>(x.size[1]);
    CV_Assert(s.total() == planes);
    const std::size_t plane = x.total() / planes;
    const float* sp = s.ptr<float>();
    const float* xp = x.ptr<float>();
    float* yp = y.ptr<float>();
    for (std::size_t k = 0; k < planes; ++k) {
      const float g = sp[k];
      const float* a = xp + k * plane;
      float* b = yp + k * plane;
      for (std::size_t i = 0; i < plane; ++i) b[i] = a[i] * g;
    }
  }
};
}  // namespace

void register_dnn_layers() {
  static std::once_flag once;
  std::call_once(once, [] { cv::dnn::LayerFactory::registerLayer("ChannelScale", ChannelScaleLayer::create); });
}

cv::dnn::Net read_net(const std::string& path) {
  register_dnn_layers();
  const bool onnx = path.size() >= 5 && path.compare(path.size() - 5, 5, ".onnx") == 0;
  return onnx ? cv::dnn::readNetFromONNX(path) : cv::dnn::readNetFromTensorflow(path);
}

cv::Mat as_mat(const Image& image, const char* what) {
  if (image.empty()) throw ParseError(std::string(what) + ": the image is empty");
  int depth = image.type == PixelType::kU8    ? CV_8U
              : image.type == PixelType::kU16 ? CV_16U
              : image.type == PixelType::kI32 ? CV_32S
                                              : CV_32F;
  if (image.data->size() < image.stride() * static_cast<std::size_t>(image.height))
    throw ParseError(std::string(what) + ": the pixel buffer is smaller than width x height x channels");
  return cv::Mat(image.height, image.width, CV_MAKETYPE(depth, image.channels), image.data->data(), image.stride());
}

cv::Mat to_bgr(const Image& rgb, const char* what) {
  if (rgb.type != PixelType::kU8 || rgb.channels != 3)
    throw ParseError(std::string(what) + ": expected an 8-bit RGB image (3 channels)");
  cv::Mat bgr;
  cv::cvtColor(as_mat(rgb, what), bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

Image from_mat(const cv::Mat& mat) {
  PixelType t = mat.depth() == CV_8U ? PixelType::kU8 : mat.depth() == CV_16U ? PixelType::kU16
              : mat.depth() == CV_32S ? PixelType::kI32 : PixelType::kF32;
  Image img = Image::make(mat.cols, mat.rows, mat.channels(), t);
  cv::Mat dst = as_mat(img, "from_mat");
  if (mat.channels() == 3) cv::cvtColor(mat, dst, cv::COLOR_BGR2RGB);
  else mat.copyTo(dst);
  return img;
}

Image read_image(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw NotFoundError("cannot read image '" + path + "'");
  return from_mat(m);
}

std::string colour_name(const cv::Vec3b& bgr) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV_FULL);
  cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
  double hue = h[0] * 360.0 / 256.0, s = h[1] / 255.0, v = h[2] / 255.0;
  if (v < 0.2) return "black";
  if (s < 0.18) return v > 0.8 ? "white" : "gray";
  if ((hue < 40 || hue > 345) && v < 0.6 && s > 0.3 && hue < 40 && hue > 10) return "brown";
  if (hue < 15 || hue >= 345) return "red";
  if (hue < 40) return "orange";
  if (hue < 70) return "yellow";
  if (hue < 165) return "green";
  if (hue < 195) return "cyan";
  if (hue < 255) return "blue";
  if (hue < 290) return "purple";
  return "pink";
}

std::string dominant_colour(const cv::Mat& bgr, const cv::Mat& mask, int seed) {
  std::vector<cv::Vec3f> samples;
  int step = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(bgr.total()) / 600.0)));
  for (int y = 0; y < bgr.rows; y += step)
    for (int x = 0; x < bgr.cols; x += step)
      if (mask.empty() || mask.at<std::uint8_t>(y, x)) {
        cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        samples.emplace_back(p[0], p[1], p[2]);
      }
  if (samples.empty()) return "";
  int k = std::min<int>(3, static_cast<int>(samples.size()));
  cv::Mat data(static_cast<int>(samples.size()), 3, CV_32F, samples.data());
  cv::Mat labels, centres;
  cv::theRNG().state = static_cast<std::uint64_t>(seed);
  cv::kmeans(data, k, labels, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 10, 1.0), 2,
             cv::KMEANS_PP_CENTERS, centres);
  std::vector<int> count(k, 0);
  for (int i = 0; i < labels.rows; ++i) ++count[labels.at<int>(i)];
  int best = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  cv::Vec3b c(cv::saturate_cast<std::uint8_t>(centres.at<float>(best, 0)),
              cv::saturate_cast<std::uint8_t>(centres.at<float>(best, 1)),
              cv::saturate_cast<std::uint8_t>(centres.at<float>(best, 2)));
  return colour_name(c);
}

Eigen::Vector3d back_project(const RgbdFrame& f, double u, double v, double z) {
  const auto& k = f.intrinsics;
  if (k.fx <= 0 || k.fy <= 0) throw ParseError("RGB-D frame: intrinsics fx, fy must be positive");
  Eigen::Vector3d cam((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
  return f.world_from_camera * cam;
}

std::optional<double> median_depth(const Image& depth, const Box2& box) {
  if (depth.empty() || depth.type != PixelType::kF32) return std::nullopt;
  int x0 = std::clamp(static_cast<int>(box.x0), 0, depth.width - 1), x1 = std::clamp(static_cast<int>(box.x1), 0, depth.width - 1);
  int y0 = std::clamp(static_cast<int>(box.y0), 0, depth.height - 1), y1 = std::clamp(static_cast<int>(box.y1), 0, depth.height - 1);
  std::vector<float> z;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (float d = depth.at<float>(x, y); d > 0) z.push_back(d);
  if (z.empty()) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

double iou(const Box2& a, const Box2& b) {
  double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (w <= 0 || h <= 0) return 0;
  double inter = w * h;
  return inter / (a.width() * a.height() + b.width() * b.height() - inter);
}

}  // namespace droidlet::perception::detail
