#pragma once
// voxbench::collision::FclChecker: the reference checker, an oriented fcl::Box against
// fcl::OcTree, exactly as the paper's implementation does it (with the quaternion right).
#include <memory>

#include "voxbench/collision/checker.hpp"

namespace voxbench::collision {

class FclChecker final : public CollisionChecker {
 public:
  /// Shares the map's octree with FCL. `map` must outlive this checker.
  FclChecker(const env::Map& map, const core::BoxSize& box);
  ~FclChecker() override;
  FclChecker(const FclChecker&) = delete;
  FclChecker& operator=(const FclChecker&) = delete;

  /// Thread-safe: each call builds its own box collision object; the tree object is const.
  [[nodiscard]] bool collides(const core::Pose& pose) const override;
  [[nodiscard]] core::BoxSize box() const noexcept override { return box_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "fcl"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  core::BoxSize box_;
};

}  // namespace voxbench::collision
