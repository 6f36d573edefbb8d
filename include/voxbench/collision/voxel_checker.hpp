#pragma once
// voxbench::collision::VoxelChecker: the fast checker. It answers what FclChecker answers for the
// same map, box and pose, from a sparse bit grid of the map's occupied cells (VoxelGrid).
//
// How a query works:
//   1. the box's axis-aligned bounds select the chunks and bricks to visit; empty bricks are
//      skipped by per-chunk masks;
//   2. per x-row of cells, two intervals are computed: cells whose centre lies inside the box
//      (certain hits, with a 1e-6-cell margin) and cells that could touch it (the robot's and the
//      grid's face axes, with the same margin); an occupied certain cell answers "collides";
//   3. occupied cells in between get FCL's own box-box separating-axis test (box_box_sat.hpp),
//      so ties (faces that touch exactly) are decided as FCL decides them: touching collides.
#include <chrono>

#include "voxbench/collision/checker.hpp"
#include "voxbench/collision/distance_field.hpp"
#include "voxbench/collision/voxel_grid.hpp"

namespace voxbench::collision {

class VoxelChecker final : public CollisionChecker {
 public:
  /// Builds the grid from `map`'s octree (FCL's occupancy semantics). The map may be destroyed
  /// afterwards: the checker keeps its own copy of what it needs.
  VoxelChecker(const env::Map& map, const core::BoxSize& box);

  /// Thread-safe; allocation-free.
  [[nodiscard]] bool collides(const core::Pose& pose) const override;
  [[nodiscard]] core::BoxSize box() const noexcept override { return box_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "voxel"; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept override {
    return grid_.memoryBytes() + blocks_.memoryBytes() + field_.memoryBytes();
  }

  [[nodiscard]] const VoxelGrid& grid() const noexcept { return grid_; }
  /// The clearance field used for quick free answers.
  [[nodiscard]] const DistanceField& field() const noexcept { return field_; }
  /// Wall time spent building the grid.
  [[nodiscard]] std::chrono::nanoseconds buildTime() const noexcept { return buildTime_; }

 private:
  VoxelGrid grid_;
  VoxelGrid blocks_;  // 4^3-block occupancy of grid_
  DistanceField field_;
  double radius_ = 0.0;     // half the box diagonal, m
  int sub_[3] = {1, 1, 1};  // sphere cover: sub-boxes per robot axis
  double subRadius_ = 0.0;  // half a sub-box diagonal, m
  double slack_ = 0.0;      // clearance margin against rounding, m
  core::BoxSize box_;
  std::chrono::nanoseconds buildTime_{};
};

}  // namespace voxbench::collision
