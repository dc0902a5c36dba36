#pragma once
/// @file Renders what the agent's camera sees in a RobotWorld: RGB, metric depth and an
/// instance-segmentation channel (as Habitat's semantic sensor). Floor, boxes and photo billboards
/// (textured with their photo, nearest texel) are ray cast
/// (each box only on the pixels its projected outline covers, so the image is exactly the
/// brute-force one); scene meshes are rasterised into the same depth buffer; threads share the
/// rows in interleaved blocks.

#include <Eigen/Core>

#include <memory>

#include "droidlet/core/observation.hpp"
#include "droidlet/geometry/camera.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::sim {

/// Options of the renderer.
struct RenderOptions {
  int width = 640;       ///< image columns
  int height = 480;      ///< image rows
  double hfov = 1.2;     ///< horizontal field of view, radians
  int threads = 2;       ///< worker threads (1 = render on the caller's thread)
  double max_depth = 20; ///< nothing is seen beyond this, metres
};

/// RGB colour in [0, 255] of a colour name ("red", "light blue"); grey for unknown names.
Eigen::Vector3f colour_rgb(const std::string& name);

/// The renderer; keeps the prepared triangles of the last scene mesh it saw.
class Renderer {
 public:
  /// A renderer; throws ConfigError for a non-positive size or thread count.
  explicit Renderer(RenderOptions options = {});
  ~Renderer();
  /// Moves the renderer.
  Renderer(Renderer&&) noexcept;
  /// Moves the renderer.
  Renderer& operator=(Renderer&&) noexcept;

  /// Options.
  const RenderOptions& options() const noexcept;
  /// The agent's camera in this world with the renderer's intrinsics.
  geometry::CameraModel agent_camera(const RobotWorld& world) const;
  /// Renders from the agent's camera.
  RgbdFrame render(const RobotWorld& world);
  /// Renders from any camera (its intrinsics must match the options' size).
  RgbdFrame render(const RobotWorld& world, const geometry::CameraModel& camera);
  /// The same image by brute force (every primitive and triangle for every pixel, one thread):
  /// the baseline of `droidlet bench render`, and the reference of tests. Without a scene mesh
  /// it is bit for bit what render() gives; scene triangles are ray cast here and rasterised
  /// there, so pixels on triangle edges may differ.
  RgbdFrame render_naive(const RobotWorld& world, const geometry::CameraModel& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::sim
