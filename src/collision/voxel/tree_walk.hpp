#pragma once
// The voxel checker's fallback where no sweep decides: the probes inside the box and a depth-first
// walk of the VoxelTree, with FCL's own test on the cells left undecided (docs/collision.md, "The
// query", steps 6-8).
#include "box_query.hpp"

namespace voxbench::collision::detail {

/// Points inside the box (inset by half a cell from its faces) whose cell is occupied: a 3 x 3 x 3
/// lattice on the tree's dense bitmap, its lowest layer first (ground contact); without it (each
/// probe walks the tree) only the centres of the lowest face and of the box. True on a hit.
[[nodiscard]] bool probesHit(const VoxelTree& tree, const Query& q) noexcept;

/// The exact answer for `pose` (q: its query box; radius: the box's bounding radius in cells): no
/// top-level node whose tight bounds reach the bounding sphere is free; then the probes (where
/// `probes`), then the walk and FCL's test. `prefetch`: the tree's nodes and blocks are beyond
/// the caches (VoxelTree::walkBytes()): each node's reachable children are prefetched. In the code
/// of instruction set I (isa.hpp).
template <Isa I>
[[nodiscard]] bool walkTree(const VoxelTree& tree, const Query& q, const core::Pose& pose,
                            const core::BoxSize& box, double radius, bool probes, bool prefetch) noexcept;
VOXBENCH_ISA_DECLARE(bool, walkTree,
                     (const VoxelTree& tree, const Query& q, const core::Pose& pose, const core::BoxSize& box,
                      double radius, bool probes, bool prefetch))

}  // namespace voxbench::collision::detail
