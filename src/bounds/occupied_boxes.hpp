#pragma once
// The occupied cubes of an OctoMap as the collision checkers see them (docs/collision.md, "What
// counts as occupied"): an inner node is descended only when it is itself occupied, and a pruned
// leaf is one cube.
#include <vector>

#include "voxbench/core/geometry.hpp"
#include "voxbench/env/leaves.hpp"

namespace octomap {
class OcTree;
}

namespace voxbench::bounds {

/// An axis-aligned cube of occupied space, m.
struct Box {
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
};

/// Every occupied cube (leaf or pruned leaf) that FCL's traversal reaches and that intersects
/// `region`. Reads the tree only.
[[nodiscard]] std::vector<Box> occupiedBoxes(const octomap::OcTree& tree, const core::Aabb& region);
/// The same from a map's occupied leaves (a map loaded without its tree): the same cubes, in the
/// same order.
[[nodiscard]] std::vector<Box> occupiedBoxes(const env::OccupiedLeaves& leaves, const core::Aabb& region);

}  // namespace voxbench::bounds
