#pragma once
// voxbench::collision::VoxelChecker: the fast checker. It answers what FclChecker answers for the
// same map, box and pose, from a compact 64-ary tree of the map's occupied cells (VoxelTree).
//
// How a query works (every step exact; ties go to FCL's own arithmetic):
//   1. rotation-free: a conservative clearance field (DistanceField) at the centre beyond the
//      box's bounding sphere, or no top-level node whose tight bounds reach the sphere, means free
//      (most poses in open space end here);
//   2. probes: points inside the box whose cell is occupied mean a hit (a 3 x 3 x 3 lattice on the
//      tree's dense bitmap; two points through the tree on large maps with dense blocks), where
//      they find hits often enough on this map to pay (probes());
//   3. a depth-first walk of the VoxelTree: each reachable child's tight bounds are classified
//      against the oriented box on the 3 grid axes and the 3 box axes (with a 1e-6-cell margin):
//      separated (skip), inside (collides: it holds an occupied cell) or neither (descend, after
//      testing the child's witness cell); all children of a node are classified before any is
//      descended, the most inside first, so hits are found at the coarsest level that shows them;
//   4. occupied cells of undecided blocks: separated, centre inside the box (collides), or kept for
//      FCL's box-box separating-axis test (box_box_sat.hpp), run last, on the cell or on the pruned
//      leaf it belongs to, with FCL's rotation bit for bit, so that faces touching exactly are
//      decided as FCL decides them. Steps 1-3 use a fast rotation whose error (~1e-16) is far below
//      the margin.
#include <chrono>

#include "voxbench/collision/checker.hpp"
#include "voxbench/collision/distance_field.hpp"
#include "voxbench/collision/voxel_tree.hpp"

namespace voxbench::collision {

class VoxelChecker final : public CollisionChecker {
 public:
  /// Builds the tree from `map`'s octree (FCL's occupancy semantics). The map may be destroyed
  /// afterwards: the checker keeps its own copy of what it needs.
  VoxelChecker(const env::Map& map, const core::BoxSize& box);

  /// Thread-safe; allocation-free.
  [[nodiscard]] bool collides(const core::Pose& pose) const override;
  [[nodiscard]] core::BoxSize box() const noexcept override { return box_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "voxel"; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept override {
    return tree_.memoryBytes() + field_.memoryBytes();
  }

  [[nodiscard]] const VoxelTree& tree() const noexcept { return tree_; }
  /// The clearance field used for quick free answers.
  [[nodiscard]] const DistanceField& field() const noexcept { return field_; }
  /// True when queries probe points inside the box before walking the tree (chosen at build).
  [[nodiscard]] bool probes() const noexcept { return probes_; }
  /// Wall time spent building the tree.
  [[nodiscard]] std::chrono::nanoseconds buildTime() const noexcept { return buildTime_; }

 private:
  VoxelTree tree_;
  DistanceField field_;
  double radius_ = 0.0;  // half the box diagonal, m
  double slack_ = 0.0;   // clearance margin against rounding, m
  bool probes_ = false;  // probe inside the box before walking (chosen per map and box)
  core::BoxSize box_;
  std::chrono::nanoseconds buildTime_{};
};

}  // namespace voxbench::collision
