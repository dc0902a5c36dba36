// Registration of the perception suite's module types.
#include "droidlet/perception/perception.hpp"

namespace droidlet::perception {

void register_components(ComponentRegistry& registry) {
  auto& r = registry.of<PerceptionModule>("perception module");
  r.add<CenterNetDetector>("perception/centernet", "CenterNet MobileNetV3 COCO-80 detector (cv::dnn, zoo model)", {"learned", "slow"});
  r.add<ColourBlobDetector>("perception/colour_blobs", "Heuristic detector: saturated colour regions", {"heuristic", "fast"});
  r.add<SegmentationDetector>("perception/segmentation", "Simulated worlds: instance ids + depth -> 3-D objects", {"heuristic", "fast"});
}

}  // namespace droidlet::perception
