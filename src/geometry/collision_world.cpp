// CollisionWorld on FCL: boxes and BVH meshes against a vertical cylinder footprint. A bounding
// box pre-check skips the narrow phase for far bodies (worlds hold tens of bodies, so no
// broad-phase structure is needed).
#include "droidlet/geometry/collision_world.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <map>

#include "droidlet/core/error.hpp"

namespace droidlet::geometry {

namespace {
struct Body {
  std::shared_ptr<fcl::CollisionObjectd> object;
  Aabb bounds;
  bool enabled = true;
};
}  // namespace

struct CollisionWorld::Impl {
  std::map<std::int64_t, Body> bodies;
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::set_box(std::int64_t id, const Aabb& box) {
  const Eigen::Vector3d size = box.max - box.min;
  if (size.minCoeff() <= 0) throw LogicError("CollisionWorld::set_box: empty box");
  auto shape = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = 0.5 * (box.min + box.max);
  const bool enabled = impl_->bodies.count(id) ? impl_->bodies[id].enabled : true;
  impl_->bodies[id] = Body{std::make_shared<fcl::CollisionObjectd>(shape, tf), box, enabled};
}

void CollisionWorld::set_mesh(std::int64_t id, const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw LogicError("CollisionWorld::set_mesh: empty mesh");
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.cast<double>());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  model->beginModel();
  model->addSubModel(points, tris);
  model->endModel();
  auto [lo, hi] = mesh.bounds();
  impl_->bodies[id] = Body{std::make_shared<fcl::CollisionObjectd>(model, fcl::Transform3d::Identity()),
                           Aabb{lo.cast<double>(), hi.cast<double>()}, true};
}

void CollisionWorld::remove(std::int64_t id) { impl_->bodies.erase(id); }

void CollisionWorld::set_enabled(std::int64_t id, bool enabled) {
  auto it = impl_->bodies.find(id);
  if (it != impl_->bodies.end()) it->second.enabled = enabled;
}

std::size_t CollisionWorld::size() const noexcept { return impl_->bodies.size(); }

std::optional<std::int64_t> CollisionWorld::disc_collision(double x, double z, double radius) const {
  const double h = kFootprintTop - kFootprintBottom;
  // FCL cylinders stand along their local z axis; rotate it onto world y.
  auto shape = std::make_shared<fcl::Cylinderd>(radius, h);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  tf.translation() = Eigen::Vector3d(x, kFootprintBottom + 0.5 * h, z);
  fcl::CollisionObjectd disc(shape, tf);
  for (const auto& [id, body] : impl_->bodies) {
    if (!body.enabled) continue;
    const Aabb& b = body.bounds;
    if (x + radius < b.min.x() || x - radius > b.max.x() || z + radius < b.min.z() ||
        z - radius > b.max.z() || b.max.y() < kFootprintBottom || b.min.y() > kFootprintTop)
      continue;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&disc, body.object.get(), request, result);
    if (result.isCollision()) return id;
  }
  return std::nullopt;
}

}  // namespace droidlet::geometry
