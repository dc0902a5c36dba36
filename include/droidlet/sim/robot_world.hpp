#pragma once
/// @file The robot floor world of the scenario spec (locobot, and habitat with a static mesh
/// scene): obstacles, objects, humans, the agent's base, pan/tilt camera and gripper, with the
/// spec's kinematic limits, collision of the base and grasping.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/observation.hpp"
#include "droidlet/core/result.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/geometry/collision_world.hpp"
#include "droidlet/geometry/mesh.hpp"

namespace droidlet::sim {

/// Largest base translation per world step, metres (spec).
inline constexpr double kMaxStepDistance = 0.25;
/// Largest base rotation per world step, radians (spec).
inline constexpr double kMaxStepTurn = 0.5;
/// Radius of the base footprint, metres (spec).
inline constexpr double kBaseRadius = 0.2;
/// Reach of the arm from the base centre, metres (spec).
inline constexpr double kArmReach = 0.6;
/// Largest pan magnitude of the camera head, radians (look_at turns the base beyond it).
inline constexpr double kMaxPan = 2.7;
/// Largest tilt magnitude, radians.
inline constexpr double kMaxTilt = 1.4;

/// A box standing on the floor.
struct RobotObstacle {
  std::int32_t id = 0;  ///< instance id (segmentation)
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< (x, z) corner
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    ///< opposite (x, z) corner
  double height = 1.0;  ///< metres
  /// The box.
  geometry::Aabb box() const;
};

/// A named object (chair, toy, ...).
struct RobotObject {
  std::int32_t id = 0;  ///< instance id (segmentation)
  std::string name;     ///< unique name
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  ///< centre of the bottom face
  Eigen::Vector3d size{0.3, 0.3, 0.3};           ///< extent along x, y, z
  std::string colour;   ///< colour name, "" for none
  std::vector<std::string> tags;  ///< tags
  bool graspable = false;  ///< whether the gripper can pick it up
  /// The box it occupies.
  geometry::Aabb box() const;
};

/// A person.
struct RobotHuman {
  std::int32_t id = 0;  ///< instance id (segmentation)
  std::string name;     ///< name
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  ///< feet position
  double yaw = 0;       ///< body yaw
  std::optional<Eigen::Vector3d> look_at;  ///< the point the person looks at
  /// The box the renderer draws for the person: 0.5 x 1.7 x 0.3 m, axis-aligned (yaw is not drawn).
  geometry::Aabb box() const;
};

/// A photo billboard: an upright rectangle textured with a real photo, so that learned detectors
/// find a dog or a person in rendered frames where boxes would give them nothing to recognise.
struct RobotBillboard {
  std::int32_t id = 0;  ///< instance id (segmentation)
  std::string photo;    ///< file name relative to the photo folder (photo_dir())
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  ///< centre of the bottom edge
  Eigen::Vector2d size{1.0, 1.0};  ///< width and height, metres
  double yaw = 0;  ///< the direction the picture faces, as for humans (0 faces +z)
  Image image;     ///< the photo, RGB U8 x 3, top row first
  /// The box the billboard occupies for collision: its footprint's bounding box, 4 cm deep.
  geometry::Aabb box() const;
};

/// The photo folder billboards name their photos in: $DROIDLET_PHOTO_DIR (the launcher sets it to
/// a folder holding the darknet and facedetect photos). Throws ConfigError naming the variable
/// when it is unset.
std::filesystem::path photo_dir();

/// Reads a photo (JPEG, PNG, ...) as RGB U8 x 3; throws NotFoundError naming the file when it is
/// missing or not an image.
Image read_photo(const std::filesystem::path& file);

/// The agent's body.
struct RobotAgent {
  Pose2 base;      ///< base pose
  double pan = 0;  ///< camera pan relative to the base
  double tilt = 0; ///< camera tilt, positive up
  std::optional<std::int32_t> holding;  ///< id of the held object
  std::optional<Eigen::Vector3d> pointing;  ///< where the arm points, if it does
};

/// How the agent's memory is filled.
enum class PerceptionMode {
  kGroundTruth,  ///< "ground_truth": every object as the simulator knows it
  kCamera,       ///< "camera": the segmentation channel of rendered frames, labelled by the world
  kModels,       ///< "models": the learned detectors on rendered RGB-D frames, nothing else
};

/// Outcome of one step of base motion.
struct BaseStepResult {
  double moved = 0;    ///< metres actually translated
  double turned = 0;   ///< radians actually turned
  bool blocked = false;  ///< the translation was cut short by a collision
  std::string blocker;   ///< name of what blocked it ("wall", "chair", "scene", "the world's edge")
};

/// The floor world.
class RobotWorld {
 public:
  /// An empty 20 x 20 m world (bounds [-10, 10] in x and z) with the agent at the origin.
  RobotWorld();
  ~RobotWorld();
  /// Moves the world.
  RobotWorld(RobotWorld&&) noexcept;
  /// Moves the world.
  RobotWorld& operator=(RobotWorld&&) noexcept;

  /// Reads the spec's `world` object strictly; `path` is its JSON path for errors ("world"),
  /// `base_dir` the directory that relative `scene` paths refer to. `allow_scene` is true for
  /// the habitat agent (the key is unknown otherwise). Throws ConfigError naming the JSON path.
  static RobotWorld from_json(const nlohmann::json& world, const std::string& path = "world",
                              const std::filesystem::path& base_dir = {}, bool allow_scene = true);

  // --- building -------------------------------------------------------------------------
  /// Sets the floor bounds (x, z); throws ConfigError when min >= max.
  void set_bounds(const Eigen::Vector2d& min, const Eigen::Vector2d& max);
  /// Adds an obstacle; returns its id. Throws ConfigError when it leaves the bounds.
  std::int32_t add_obstacle(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double height);
  /// Adds an object; returns its id. Throws ConfigError on a duplicate name or outside point.
  std::int32_t add_object(RobotObject object);
  /// Adds a human; returns its id. Throws ConfigError on a duplicate name or outside point.
  std::int32_t add_human(RobotHuman human);
  /// Adds a billboard (its `image` loaded); returns its id. Throws ConfigError for an empty
  /// image, a size outside 1 mm ... 50 m or a point outside the bounds.
  std::int32_t add_billboard(RobotBillboard billboard);
  /// Sets the static scene mesh (habitat); its triangles block motion and are rendered.
  void set_scene(geometry::TriangleMesh mesh, std::string source = "");
  /// Places the agent (no collision check: the scenario says where it starts).
  void set_agent(const RobotAgent& agent);
  /// Sets the perception mode.
  void set_perception(PerceptionMode mode) noexcept { perception_ = mode; }

  // --- state ----------------------------------------------------------------------------
  /// Lower (x, z) corner.
  const Eigen::Vector2d& bounds_min() const noexcept { return min_; }
  /// Upper (x, z) corner.
  const Eigen::Vector2d& bounds_max() const noexcept { return max_; }
  /// Obstacles.
  const std::vector<RobotObstacle>& obstacles() const noexcept { return obstacles_; }
  /// Objects.
  const std::vector<RobotObject>& objects() const noexcept { return objects_; }
  /// Humans.
  const std::vector<RobotHuman>& humans() const noexcept { return humans_; }
  /// Billboards.
  const std::vector<RobotBillboard>& billboards() const noexcept { return billboards_; }
  /// The agent.
  const RobotAgent& agent() const noexcept { return agent_; }
  /// The scene mesh, or nullptr.
  const geometry::TriangleMesh* scene() const noexcept { return scene_ ? &*scene_ : nullptr; }
  /// Instance id of the scene mesh's part `part` (segmentation ids of scene parts).
  std::int32_t scene_part_id(std::int32_t part) const noexcept { return scene_first_id_ + part; }
  /// Perception mode.
  PerceptionMode perception() const noexcept { return perception_; }
  /// World steps taken.
  std::uint64_t steps() const noexcept { return steps_; }
  /// The object called `name`, or nullptr.
  const RobotObject* object(const std::string& name) const;
  /// The human called `name`, or nullptr.
  const RobotHuman* human(const std::string& name) const;
  /// Moves a human (scenario `move_to`, feet on the floor); throws NotFoundError for an unknown name.
  void move_human(const std::string& name, const Eigen::Vector3d& at);
  /// Turns a human to look at a point (scenario `look_at`); throws NotFoundError.
  void set_human_look(const std::string& name, const Eigen::Vector3d& target);
  /// What an instance id is: "obstacle", "object", "human", "billboard", "scene" or "" for none.
  std::string kind_of(std::int32_t id) const;
  /// Name of an instance id (object/human name, "obstacle N", a billboard's photo, scene part name).
  std::string name_of(std::int32_t id) const;
  /// Collision bodies of obstacles, objects not held, and the scene.
  const geometry::CollisionWorld& collision() const;

  // --- acting ---------------------------------------------------------------------------
  /// True when the base footprint at (x, z) touches nothing and stays inside the bounds.
  bool base_free(double x, double z) const;
  /// What blocks the footprint at (x, z), "" when it is free.
  std::string blocker_at(double x, double z) const;
  /// One step of base motion: turns by `dyaw` then translates by (forward, left) in the turned
  /// frame, each clamped to the per-step limits; translation stops at the last free point.
  BaseStepResult step_base(double forward, double left, double dyaw);
  /// Sets pan and tilt (clamped to the head's range).
  void set_pan_tilt(double pan, double tilt);
  /// Points the arm at a world point (nullopt to lower it).
  void set_pointing(std::optional<Eigen::Vector3d> target) { agent_.pointing = std::move(target); }
  /// Horizontal distance from the base centre to the nearest point of an object's footprint.
  double reach_distance(const RobotObject& object) const;
  /// Grasps the object nearest to `target` (within 0.5 m of it): kOutOfReach beyond the arm's
  /// reach, kInvalidArgument when it is not graspable, kBusy when already holding, kNotFound
  /// when nothing is there.
  Result<std::string> grasp(const Eigen::Vector3d& target);
  /// Puts the held object on the floor in front of the base; kNotFound when holding nothing,
  /// kOutOfReach when there is no room there. Returns the object's name.
  Result<std::string> drop();
  /// Moves a human (scenario events); throws NotFoundError for an unknown name.
  void move_human(const std::string& name, const std::optional<Eigen::Vector3d>& at,
                  const std::optional<Eigen::Vector3d>& look_at);
  /// Advances one world step (the held object follows the gripper).
  void step();

  /// The report's robot `world` object: agent at/yaw/pan/tilt/holding, humans, objects.
  nlohmann::json report_json() const;

 private:
  void attach_held();
  void check_inside(const Eigen::Vector2d& p, const std::string& path) const;
  std::int32_t next_id_ = 1;
  std::int32_t scene_first_id_ = 0;
  Eigen::Vector2d min_{-10, -10}, max_{10, 10};
  std::vector<RobotObstacle> obstacles_;
  std::vector<RobotObject> objects_;
  std::vector<RobotHuman> humans_;
  std::vector<RobotBillboard> billboards_;
  RobotAgent agent_;
  std::optional<geometry::TriangleMesh> scene_;
  std::string scene_source_;
  PerceptionMode perception_ = PerceptionMode::kGroundTruth;
  std::uint64_t steps_ = 0;
  std::unique_ptr<geometry::CollisionWorld> collision_;
};

}  // namespace droidlet::sim
