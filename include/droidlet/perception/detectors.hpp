#pragma once
/// @file Object detectors: CenterNet MobileNetV3 (COCO-80, through cv::dnn), a heuristic
/// colour-blob detector, and the segmentation-channel detector of simulated robot worlds. All
/// attach colour and size properties, and 3-D positions when the frame has depth.

#include <memory>
#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// The 80 COCO class names in the order detectors trained on COCO use.
const std::vector<std::string>& coco_labels();

/// How an object's pixels are cut out of its detection box.
enum class MaskMethod {
  kDepth,    ///< box pixels within a band around the box's median depth (needs depth; ~free)
  kGrabCut,  ///< cv::grabCut initialised from the box on a downscaled crop (colour; a few ms)
};

/// "depth" or "grabcut"; anything else throws ConfigError at `path` listing both.
MaskMethod parse_mask_method(const std::string& name, const std::string& path);

/// The object's pixels inside `box` (clipped to the frame) as a U8 x 1 image of the clipped
/// box's size, 255 = object. Empty when the box is empty or the method lacks its input (depth
/// for kDepth, RGB for kGrabCut). GrabCut runs at most `max_side` pixels on the crop's longer
/// side, for `iterations` rounds, seeded so that a frame always gives the same mask.
Image instance_mask(const RgbdFrame& frame, const Box2& box, MaskMethod method, int iterations = 2, int max_side = 80);

/// Adds colour ("red") and size ("small"/"medium"/"large") properties to `objects`. An instance
/// mask (instance_mask with `mask`) gives the colour and, with depth, the 3-D bounds and the
/// bottom-centre position (masked pixels near their median depth); without a mask the inner
/// part of the box gives the colour.
void add_object_properties(std::vector<ObjectPercept>& objects, const RgbdFrame& frame, bool colour = true,
                           MaskMethod mask = MaskMethod::kDepth);

/// CenterNet MobileNetV3 from the model zoo (`centernet_mobilenetv3`).
class CenterNetDetector : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;                 ///< run every N agent steps
    std::string model = "centernet_mobilenetv3";  ///< zoo id
    std::string model_path;        ///< explicit model file instead of the zoo
    double threshold = 0.3;        ///< minimum class score
    int max_detections = 50;       ///< strongest peaks kept
    bool properties = true;        ///< compute colour / size / 3-D
    std::string mask = "depth";    ///< instance masks: "depth" or "grabcut" (see MaskMethod)
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// Loads the network; a missing zoo model throws NotFoundError naming the fetch command.
  CenterNetDetector(const ComponentArgs& args, Config config);
  ~CenterNetDetector() override;
  /// Detections in one RGB image (boxes in its pixels), without properties.
  std::vector<ObjectPercept> detect(const Image& rgb);

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Heuristic detector: saturated colour regions become objects labelled by colour.
class ColourBlobDetector : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;               ///< run every N agent steps
    int min_area = 150;          ///< smallest blob in pixels
    double min_saturation = 0.45;  ///< 0..1
    double min_value = 0.25;     ///< 0..1
    int max_blobs = 32;          ///< largest blobs kept
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// A detector with `config`.
  ColourBlobDetector(const ComponentArgs& args, Config config);
  /// Blobs in one RGB image.
  std::vector<ObjectPercept> detect(const Image& rgb) const;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  Config config_;
};

/// Simulated robot worlds: every instance id of RgbdFrame.segmentation becomes one object with
/// its 3-D position from depth and the camera pose and its colour from the RGB.
class SegmentationDetector : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;           ///< run every N agent steps
    int min_pixels = 20;     ///< smaller instances are ignored
    nlohmann::json labels = nlohmann::json::object();  ///< instance id (string) -> label
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// A detector with `config`. Labels also come from observation.extra["segmentation_labels"].
  SegmentationDetector(const ComponentArgs& args, Config config);
  /// Objects in one frame; `labels` maps instance id to label (unlisted ids are "object").
  std::vector<ObjectPercept> detect(const RgbdFrame& frame, const nlohmann::json& labels) const;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  Config config_;
};

}  // namespace droidlet::perception
