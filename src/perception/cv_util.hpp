#pragma once
// Private OpenCV helpers: views of the core Image type as cv::Mat and back, colour naming,
// back-projection. OpenCV never appears in a public header.
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <Eigen/Core>
#include <optional>
#include <string>

#include "droidlet/core/error.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/perception/perception_output.hpp"

namespace droidlet::perception::detail {

/// A cv::Mat sharing the image's pixels (no copy); throws ParseError on an empty image.
cv::Mat as_mat(const Image& image, const char* what);
/// The RGB image as a BGR cv::Mat (a copy), checking it is U8 x 3.
cv::Mat to_bgr(const Image& rgb, const char* what);
/// A new core Image holding a copy of a BGR or single-channel mat (BGR becomes RGB).
Image from_mat(const cv::Mat& mat);
/// Reads an image file as an RGB core Image; throws NotFoundError when it cannot be read.
Image read_image(const std::string& path);
/// A colour name ("red", "white", ...) for an RGB colour.
std::string colour_name(const cv::Vec3b& bgr);
/// The dominant colour name of the pixels of `bgr` where `mask` (may be empty) is set:
/// k-means (k = 3) over a subsample, largest cluster.
std::string dominant_colour(const cv::Mat& bgr, const cv::Mat& mask, int seed = 1);
/// The 3-D world point of pixel (u, v) at depth `z` (metres along the optical axis).
Eigen::Vector3d back_project(const RgbdFrame& f, double u, double v, double z);
/// Median of the non-zero depth readings inside `box` (nullopt when none).
std::optional<double> median_depth(const Image& depth, const Box2& box);
/// Intersection over union of two boxes.
double iou(const Box2& a, const Box2& b);

/// Registers the cv::dnn layers the zoo's converted models may use ("ChannelScale": a feature
/// map times a per-channel vector, which OpenCV 4.6 runs as a slow broadcasting Eltwise);
/// repeated calls do nothing. read_net calls it.
void register_dnn_layers();

/// Reads a network for cv::dnn (`.onnx` as ONNX, anything else as a frozen TensorFlow graph)
/// after registering the project's layers: every model load goes through here.
cv::dnn::Net read_net(const std::string& path);

}  // namespace droidlet::perception::detail
