#pragma once
// voxbench::collision synthetic octomaps for tests and the checker's memory benchmark.
//
// Index:
//   setLeaf()             - make the node at a depth a (possibly coarse, pruned) leaf.
//   makeSyntheticTree()   - a large sparse world: coarse-leaf ground slab, pillars and walls.
#include <cstdint>
#include <memory>

namespace octomap {
class OcTree;
class OcTreeKey;
}  // namespace octomap

namespace voxbench::collision {

/// Makes the node at `depth` (0 = root, tree depth = finest) on the path to `key` a leaf with
/// `logOdds` (filling then pruning its subtree; 8^levels node creations, so keep it coarse only by
/// a few levels). Inner nodes above are not updated: call tree.updateInnerOccupancy() when done.
void setLeaf(octomap::OcTree& tree, const octomap::OcTreeKey& key, unsigned depth, float logOdds);

/// A sparse world `sizeX` x `sizeY` m at `resolution` (origin at a corner, ground top at z = 0):
/// an 8-cell-thick ground slab stored as pruned coarse leaves, `pillars` 2x2-cell pillars and
/// `pillars / 25` walls, deterministic in `seed`. Encoded directly in octomap's binary format, so
/// building it takes seconds and the tree stays pruned. Inner nodes hold their children's maximum.
[[nodiscard]] std::shared_ptr<octomap::OcTree> makeSyntheticTree(double sizeX, double sizeY,
                                                                 double resolution, std::size_t pillars,
                                                                 std::uint64_t seed);

}  // namespace voxbench::collision
