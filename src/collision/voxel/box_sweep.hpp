#pragma once
// Exact box queries on the tree's dense bitmap, one x-row of cells at a time. Internal to the
// collision module.
//
// For the cells i of one x-row (j, k fixed), the separating-axis test against the box is, axis by
// axis, an interval of i: on a unit axis L, cell i and the box overlap along L iff
// |L . (centre of cell i - box centre)| <= r_L (the box's half width along L plus the cell's), and
// the left side is linear in i. The intersection over the 15 axes of two boxes (3 grid axes, 3 box
// axes, 9 edge-edge cross products) is the run of cells the box overlaps. Shrunk by the margin it
// gives the cells the box overlaps by more than rounding could undo (an occupied one is a hit that
// FCL reports too); grown by it, the cells it may touch. Occupied cells between the two (exact
// touching, within 1e-6 cells) get FCL's own test. An upright box (yaw only) is a prism: the 2D
// test of its footprint (grid x and y, its two horizontal axes) and its z range decide, so the rows
// of all its z layers are ORed into one first.
//
// The rows' bits come from the dense bitmap's 8^3-cell bricks (one cache line each), a handful per
// query; a row of bricks none of which holds a cell (VoxelTree::occupiedBricks()) is not read (for
// the rotated sweep: none of whose words for the layer does, VoxelTree::layerSummaryRow()), and
// the rotated sweep skips a layer of bricks (8 layers of cells) none of whose bricks in the box's
// bounds holds one without visiting its layers (botanbot: 8% fewer instructions a query). Only
// rows that hold a bit are visited: per brick row (and layer), the OR of its words gives them at
// once (next to a surface most rows hold none; botanbot: 51 rows a query, 2 with bits), and where
// many do, the OR of their cells that the brick row's rows may reach. Boxes whose bounds are wider than
// kSweepWidth cells along x (one row word), and rotations with an edge within 1e-6 of a grid axis (a
// degenerate cross product), are left to the tree walk.
//
// The flat sweep, for maps no higher than two bricks, takes the layers within the box's reach as
// one layer of tall cells (the rows' intervals of a cell grown along z: TallLayer), whose bits are
// the OR of their columns' layers (VoxelTree::flatColumn()), and classifies the occupied cells of
// the tall cells the box may touch one by one, on every axis. Its upright form reads the same
// words for a yaw-only box, and places each column its footprint may touch by the column's
// occupied layers against the box's z range.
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
