// Per-instance statistics of a segmented RGB-D frame.
#include "droidlet/geometry/instances.hpp"

#include <limits>
#include <map>

#include "droidlet/core/error.hpp"
#include "droidlet/geometry/camera.hpp"

namespace droidlet::geometry {

std::vector<SeenInstance> seen_instances(const RgbdFrame& frame, std::size_t min_pixels, int stride) {
  const Image& seg = frame.segmentation;
  const Image& depth = frame.depth;
  if (seg.empty() || depth.empty()) throw ParseError("seen_instances: the frame needs depth and segmentation");
  if (seg.type != PixelType::kI32 || seg.channels != 1 || depth.type != PixelType::kF32 || depth.channels != 1)
    throw ParseError("seen_instances: segmentation must be I32 x 1 and depth F32 x 1");
  if (seg.width != depth.width || seg.height != depth.height)
    throw ParseError("seen_instances: segmentation and depth differ in size");
  const bool has_rgb = !frame.rgb.empty() && frame.rgb.width == seg.width && frame.rgb.height == seg.height &&
                       frame.rgb.channels == 3 && frame.rgb.type == PixelType::kU8;
  if (stride < 1) stride = 1;
  const CameraModel cam(frame.intrinsics, frame.world_from_camera);
  struct Acc {
    SeenInstance s;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), rgb = Eigen::Vector3d::Zero();
  };
  std::map<std::int32_t, Acc> acc;
  for (int v = 0; v < seg.height; v += stride) {
    const std::int32_t* srow = seg.row<std::int32_t>(v);
    const float* drow = depth.row<float>(v);
    for (int u = 0; u < seg.width; u += stride) {
      const std::int32_t id = srow[u];
      const float d = drow[u];
      if (id == 0 || d <= 0) continue;
      auto [it, fresh] = acc.try_emplace(id);
      Acc& a = it->second;
      const Eigen::Vector3d p = cam.pixel_to_world(u + 0.5, v + 0.5, d);
      if (fresh) {
        a.s.id = id;
        a.s.min = a.s.max = p;
        a.s.bbox = {u, v, u, v};
      }
      a.s.min = a.s.min.cwiseMin(p);
      a.s.max = a.s.max.cwiseMax(p);
      a.s.bbox = {std::min(a.s.bbox[0], u), std::min(a.s.bbox[1], v), std::max(a.s.bbox[2], u), std::max(a.s.bbox[3], v)};
      a.sum += p;
      if (has_rgb) {
        const std::uint8_t* c = &frame.rgb.at<std::uint8_t>(u, v, 0);
        a.rgb += Eigen::Vector3d(c[0], c[1], c[2]);
      }
      ++a.s.pixels;
    }
  }
  std::vector<SeenInstance> out;
  for (auto& [id, a] : acc) {
    if (a.s.pixels < min_pixels) continue;
    a.s.centroid = a.sum / static_cast<double>(a.s.pixels);
    a.s.mean_rgb = a.rgb / static_cast<double>(a.s.pixels);
    out.push_back(a.s);
  }
  return out;
}

}  // namespace droidlet::geometry
