#pragma once
// The row sweeps: exact box queries on the tree's dense bitmap (or a slab's flat columns), one
// x-row of cells at a time, each axis's separating test an interval of the row's cells
// (docs/collision.md, "The row sweeps").
#include "box_query.hpp"
#include "isa.hpp"

namespace voxbench::collision::detail {

enum class Sweep { kHit, kFree, kUndecided };

/// Widest axis-aligned bounds (cells, along x) a sweep takes.
inline constexpr int kSweepWidth = 57;

// Each in the code of instruction set I (isa.hpp).
/// A yaw-only pose's box (q.R a rotation about z). Needs tree.denseBitmap().
template <Isa I>
[[nodiscard]] Sweep sweepUpright(const VoxelTree& tree, const Query& q, ExactCellTest& exact) noexcept;
/// Any pose's box. Needs tree.denseBitmap().
template <Isa I>
[[nodiscard]] Sweep sweepRotated(const VoxelTree& tree, const Query& q, ExactCellTest& exact) noexcept;
/// Any pose's box, from the flat columns (VoxelTree::flatColumn()) and the occupied cells of the
/// tall cells it may touch. Needs tree.flatColumns().
template <Isa I>
[[nodiscard]] Sweep sweepFlat(const VoxelTree& tree, const Query& q, ExactCellTest& exact) noexcept;
/// A yaw-only pose's box, from the flat columns and the occupied layers of the columns it may touch.
/// Needs tree.flatColumns().
template <Isa I>
[[nodiscard]] Sweep sweepUprightFlat(const VoxelTree& tree, const Query& q, ExactCellTest& exact) noexcept;

#define VOXBENCH_SWEEP_PARAMS (const VoxelTree& tree, const Query& q, ExactCellTest& exact)
VOXBENCH_ISA_DECLARE(Sweep, sweepUpright, VOXBENCH_SWEEP_PARAMS)
VOXBENCH_ISA_DECLARE(Sweep, sweepRotated, VOXBENCH_SWEEP_PARAMS)
VOXBENCH_ISA_DECLARE(Sweep, sweepFlat, VOXBENCH_SWEEP_PARAMS)
VOXBENCH_ISA_DECLARE(Sweep, sweepUprightFlat, VOXBENCH_SWEEP_PARAMS)
#undef VOXBENCH_SWEEP_PARAMS

}  // namespace voxbench::collision::detail
