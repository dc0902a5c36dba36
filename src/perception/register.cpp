// Registration of the perception module's components: one line per family of modules.
#include "droidlet/perception/memory_writer.hpp"
#include "droidlet/perception/model_pipeline.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/perception/replay_mover.hpp"
#include "droidlet/perception/voxel_perception.hpp"

namespace droidlet::perception {

void register_components(ComponentRegistry& registry) {
  register_voxel_perception(registry);
  register_memory_writer(registry);
  register_replay_mover(registry);
  auto& r = registry.of<PerceptionModule>("perception module");
  r.add<CenterNetDetector>("perception/centernet", "CenterNet MobileNetV3 COCO-80 detector (cv::dnn, zoo model)", {"learned", "slow"});
  r.add<ColourBlobDetector>("perception/colour_blobs", "Heuristic detector: saturated colour regions", {"heuristic", "fast"});
  r.add<SegmentationDetector>("perception/segmentation", "Simulated worlds: instance ids + depth -> 3-D objects", {"heuristic", "fast"});
  r.add<FaceDetector>("perception/faces", "Face detection: BlazeFace (zoo) or LBP cascade", {"learned", "fast"});
  r.add<FaceRecognizer>("perception/face_recognition", "Faces named against a gallery: faceres embedding or LBPH", {"learned"});
  r.add<MoveNetPose>("perception/pose", "MoveNet Lightning COCO-17 human pose (zoo model)", {"learned"});
  r.add<LaserPointerDetector>("perception/laser", "Laser-pointer dot -> attention point", {"heuristic", "fast"});
  r.add<GraspModule>("perception/grasp", "Analytic grasp from RGB-D: plane removal, thickest point, PCA", {"heuristic"});
  r.add<TrackedModule>("perception/tracked", "SORT track ids for the objects of an inner detector", {"heuristic", "fast"});
  r.add<ModelPipeline>("perception/models", "CenterNet -> 3-D lift -> face identity and MoveNet keypoints on RGB-D frames (wrap in perception/async)", {"learned", "slow"});
  r.add<SelfPerception>("perception/self", "The agent's pose and camera state -> the self node", {"fast"});
  r.add<AsyncModule>("perception/async", "Runs an inner (slow) module on a worker thread", {"wrapper"});
}

}  // namespace droidlet::perception
