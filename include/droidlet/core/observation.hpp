#pragma once
/// @file What the body senses in one step: images, voxel changes, entities, the agent's own
/// state. Own value types (no OpenCV), so modules can be tested on canned observations.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace droidlet {

/// Element type of an image.
enum class PixelType { kU8, kU16, kI32, kF32 };

/// Size in bytes of one element of a pixel type.
std::size_t pixel_type_size(PixelType type) noexcept;

/// A row-major, interleaved image whose pixels are shared (copying an Image is cheap; mutate
/// only an image you created).
struct Image {
  int width = 0;     ///< columns
  int height = 0;    ///< rows
  int channels = 0;  ///< values per pixel (3 = RGB, 1 = depth)
  PixelType type = PixelType::kU8;  ///< element type
  std::shared_ptr<std::vector<std::uint8_t>> data;  ///< width*height*channels elements

  /// A zero-filled image.
  static Image make(int width, int height, int channels, PixelType type);
  /// True when the image has no pixels.
  bool empty() const noexcept { return !data || width == 0 || height == 0; }
  /// Bytes per row.
  std::size_t stride() const noexcept {
    return static_cast<std::size_t>(width) * channels * pixel_type_size(type);
  }
  /// Typed pointer to the first element of row `y`.
  template <class T>
  T* row(int y) {
    return reinterpret_cast<T*>(data->data() + static_cast<std::size_t>(y) * stride());
  }
  /// Typed pointer to the first element of row `y`.
  template <class T>
  const T* row(int y) const {
    return reinterpret_cast<const T*>(data->data() + static_cast<std::size_t>(y) * stride());
  }
  /// Element (x, y, channel c).
  template <class T>
  T& at(int x, int y, int c = 0) {
    return row<T>(y)[static_cast<std::size_t>(x) * channels + c];
  }
  /// Element (x, y, channel c).
  template <class T>
  const T& at(int x, int y, int c = 0) const {
    return row<T>(y)[static_cast<std::size_t>(x) * channels + c];
  }
};

/// Pinhole intrinsics in pixels.
struct CameraIntrinsics {
  double fx = 0, fy = 0;  ///< focal lengths
  double cx = 0, cy = 0;  ///< principal point
  int width = 0, height = 0;  ///< image size
};

/// One RGB-D frame from a camera: colour, metric depth, and (in simulation, like Habitat's
/// semantic sensor) an instance id per pixel.
struct RgbdFrame {
  Image rgb;           ///< U8 x 3
  Image depth;         ///< F32 x 1, metres along the optical axis, 0 = no reading
  Image segmentation;  ///< I32 x 1 instance ids, 0 = background; empty on real cameras
  CameraIntrinsics intrinsics;  ///< of all three images
  /// Camera pose in the world: camera frame x right, y down, z forward (OpenCV convention).
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
};

/// One voxel that changed since the last observation.
struct VoxelChange {
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();  ///< the cell
  std::string before;  ///< block name before ("air" for none)
  std::string after;   ///< block name after
  std::string cause;   ///< "agent", a player name, or "" when unknown
};

/// A mover or person the body can see: players, humans, mobs.
struct EntityState {
  std::string kind;   ///< "player", "human", "mob"
  std::string name;   ///< player/human name, or mob type
  std::int64_t eid = 0;  ///< id stable across steps
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< feet position
  double yaw = 0;    ///< body yaw
  double pitch = 0;  ///< head pitch, positive up
  std::optional<Eigen::Vector3d> look_target;  ///< the point it looks at, when known
};

/// The agent's own body state.
struct SelfState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< feet / base centre
  double yaw = 0;    ///< body yaw
  double pitch = 0;  ///< head pitch
  double pan = 0;    ///< camera pan relative to the body (robots)
  double tilt = 0;   ///< camera tilt (robots)
  std::string holding;  ///< held item/object name, "" for nothing
};

/// Read-only block lookup into a voxel world, shared (not copied) with perception and tasks.
/// Implemented by the world itself; valid while the observation that carries it is alive.
class VoxelView {
 public:
  virtual ~VoxelView() = default;
  /// The canonical block name at `cell` ("air" when empty or outside the bounds).
  virtual std::string block_at(const Eigen::Vector3i& cell) const = 0;
  /// True when `cell` holds a non-air block; override for an O(1) check without strings.
  virtual bool solid(const Eigen::Vector3i& cell) const { return block_at(cell) != "air"; }
  /// Lowest corner of the world, inclusive.
  virtual Eigen::Vector3i bounds_min() const = 0;
  /// Highest corner of the world, inclusive.
  virtual Eigen::Vector3i bounds_max() const = 0;
  /// The y of the ground's top layer (cells with y <= this were filled at the start).
  virtual int ground_top() const = 0;
  /// The first solid cell a ray from `from` along `direction` crosses within `max_distance`
  /// (cells cover [c, c+1) on each axis), or nullopt. Used for lines of sight.
  std::optional<Eigen::Vector3i> first_solid_on_ray(const Eigen::Vector3d& from, const Eigen::Vector3d& direction,
                                                    double max_distance) const;
  /// True when `cell` lies inside the bounds.
  bool in_bounds(const Eigen::Vector3i& cell) const {
    const Eigen::Vector3i lo = bounds_min(), hi = bounds_max();
    return (cell.array() >= lo.array()).all() && (cell.array() <= hi.array()).all();
  }
};

/// Everything sensed in one step. Fields a body does not have stay empty.
struct Observation {
  std::uint64_t frame_id = 0;  ///< increases with every observation
  double time = 0;             ///< agent time of capture
  std::optional<RgbdFrame> rgbd;           ///< camera frame (robots)
  std::vector<VoxelChange> voxel_changes;  ///< block changes (voxel worlds)
  std::vector<EntityState> entities;       ///< visible movers and people
  std::optional<SelfState> self;           ///< own pose
  std::shared_ptr<const VoxelView> voxels;  ///< the voxel world's blocks (voxel bodies)
  nlohmann::json extra = nlohmann::json::object();  ///< backend-specific data
};

}  // namespace droidlet
