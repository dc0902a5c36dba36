#pragma once
/// @file Faces: detection (BlazeFace ONNX from the zoo, with an LBP cascade fallback) and
/// recognition against a gallery of named people (faceres embedding, with LBPH as fallback).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Face detector; `backend` "blazeface", "cascade" or "auto" (BlazeFace when fetched).
class FaceDetector : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;                     ///< run every N agent steps
    std::string backend = "auto";      ///< "auto", "blazeface", "cascade"
    std::string model = "blazeface_front";  ///< zoo id of the BlazeFace model
    std::string cascade;               ///< cascade XML; "" searches opencv-data's folders
    double threshold = 0.6;            ///< BlazeFace score threshold
    double nms = 0.3;                  ///< IoU above which the weaker box is dropped
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Loads the chosen backend; a missing model (backend "blazeface") throws NotFoundError.
  FaceDetector(const ComponentArgs& args, Config config);
  ~FaceDetector() override;
  /// Faces in one RGB image.
  std::vector<FacePercept> detect(const Image& rgb);
  /// The backend in use ("blazeface" or "cascade").
  const std::string& backend() const noexcept;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Recognises faces against a gallery of named people; detects faces itself.
class FaceRecognizer : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;                    ///< run every N agent steps
    std::string backend = "auto";     ///< "auto", "faceres", "lbph"
    std::string model = "faceres";    ///< zoo id of the embedding network
    double min_similarity = 0.75;     ///< faceres: cosine to accept a name
    double max_lbph_distance = 95;    ///< lbph: histogram distance to accept a name (calibrated on the Grace Hopper portrait)
    nlohmann::json gallery = nlohmann::json::object();  ///< name -> [image paths (faces or portraits)]
    FaceDetector::Config detector;    ///< the face detector used on frames and gallery photos
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Loads the backend and enrols the gallery (paths relative to args.base_dir).
  FaceRecognizer(const ComponentArgs& args, Config config);
  ~FaceRecognizer() override;
  /// Adds a face crop (RGB) of `name` to the gallery.
  void enroll(const std::string& name, const Image& face);
  /// The best gallery name and its score for a face crop; kNotFound when nobody is close
  /// enough, kInvalidArgument when the gallery is empty.
  Result<std::pair<std::string, double>> identify(const Image& face);
  /// The identity embedding of a face crop (faceres: 1024-d, L2-normalised; lbph: empty).
  std::vector<float> embed(const Image& face);
  /// The backend in use ("faceres" or "lbph").
  const std::string& backend() const noexcept;
  /// The detector used on frames.
  FaceDetector& detector();

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A square crop around `box`, grown by `margin` of its size and clamped to the image.
Image crop_face(const Image& rgb, const Box2& box, double margin = 0.2);

}  // namespace droidlet::perception
