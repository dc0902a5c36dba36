#pragma once
/// @file Data zoo: annotated images (detections and keypoints) to and from COCO JSON, so
/// annotations can fine-tune heuristics or serve as ground truth for the detectors' tests.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "droidlet/perception/perception_output.hpp"

namespace droidlet::perception {

/// One image with its annotations (objects with boxes, human poses).
struct AnnotatedImage {
  std::string file_name;  ///< image file, relative to the data set
  int width = 0;          ///< pixels
  int height = 0;         ///< pixels
  std::vector<ObjectPercept> objects;  ///< boxes with labels (and confidences)
  std::vector<HumanPosePercept> poses;  ///< COCO-17 keypoints (label "person")
};

/// COCO JSON ("images", "annotations", "categories"; person keypoints with visibility 2 for
/// scores >= 0.2, else 0). Category ids follow first appearance.
nlohmann::json to_coco(const std::vector<AnnotatedImage>& images);

/// Reads COCO JSON back; ParseError naming the offending element on malformed input. With
/// `skipped`, a bad record (image, category, annotation) is reported there (`annotations[3]:
/// unknown image_id 9`) and left out instead, and the rest is read; a document without the three
/// arrays still throws.
std::vector<AnnotatedImage> from_coco(const nlohmann::json& coco, std::vector<std::string>* skipped = nullptr);

}  // namespace droidlet::perception
