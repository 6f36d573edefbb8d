#include "voxbench/collision/fcl_checker.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "voxbench/env/map.hpp"

namespace voxbench::collision {

struct FclChecker::Impl {
  std::shared_ptr<fcl::OcTreed> tree;
  std::shared_ptr<fcl::Boxd> boxGeometry;
};

FclChecker::FclChecker(const env::Map& map, const core::BoxSize& box)
    : impl_(std::make_unique<Impl>()), box_(box) {
  impl_->tree = std::make_shared<fcl::OcTreed>(map.sharedTree());
  impl_->boxGeometry = std::make_shared<fcl::Boxd>(box.x, box.y, box.z);
  impl_->boxGeometry->computeLocalAABB();
  impl_->tree->computeLocalAABB();  // as a CollisionObject would; done once, before any query
}

FclChecker::~FclChecker() = default;

bool FclChecker::collides(const core::Pose& pose) const {
  countCheck();
  const core::QuaternionWxyz q = core::quaternion(pose);
  // Eigen's Quaternion constructor takes (w, x, y, z).
  const fcl::Quaterniond rotation(q.w, q.x, q.y, q.z);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = rotation.toRotationMatrix();
  tf.translation() = fcl::Vector3d(pose.x, pose.y, pose.z);
  fcl::CollisionRequestd request;  // one contact is enough to say "collides"
  fcl::CollisionResultd result;
  // The geometry-level overload: no per-call CollisionObject, whose constructor would write the
  // shared box's local AABB from several threads at once (CForest, APS).
  fcl::collide(impl_->boxGeometry.get(), tf, impl_->tree.get(), fcl::Transform3d::Identity(), request,
               result);
  return result.isCollision();
}

}  // namespace voxbench::collision
