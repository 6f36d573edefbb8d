#include "occupied_boxes.hpp"

#include <octomap/OcTree.h>

namespace voxbench::bounds {
namespace {

struct Walk {
  const octomap::OcTree& tree;
  const core::Aabb& region;
  std::vector<Box>& out;
  unsigned maxVal;  // the root's key: 2^(depth - 1)

  void visit(const octomap::OcTreeNode* node, const octomap::OcTreeKey& key, unsigned depth) {
    // FCL prunes free and uncertain nodes without looking at their children.
    if (!tree.isNodeOccupied(node)) return;
    const double half = tree.getNodeSize(depth) / 2;
    const octomap::point3d c = tree.keyToCoord(key, depth);
    const Box b{c.x() - half, c.y() - half, c.z() - half, c.x() + half, c.y() + half, c.z() + half};
    if (b.x1 < region.min.x || b.x0 > region.max.x || b.y1 < region.min.y || b.y0 > region.max.y ||
        b.z1 < region.min.z || b.z0 > region.max.z) {
      return;
    }
    if (!tree.nodeHasChildren(node)) {
      out.push_back(b);
      return;
    }
    const auto offset = static_cast<octomap::key_type>(maxVal >> (depth + 1));
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(node, i)) continue;
      octomap::OcTreeKey child;
      octomap::computeChildKey(i, offset, key, child);
      visit(tree.getNodeChild(node, i), child, depth + 1);
    }
  }
};

}  // namespace

std::vector<Box> occupiedBoxes(const octomap::OcTree& tree, const core::Aabb& region) {
  std::vector<Box> out;
  const octomap::OcTreeNode* root = tree.getRoot();
  if (root == nullptr) return out;
  const unsigned maxVal = 1u << (tree.getTreeDepth() - 1);
  const auto k = static_cast<octomap::key_type>(maxVal);
  Walk{tree, region, out, maxVal}.visit(root, octomap::OcTreeKey(k, k, k), 0);
  return out;
}

std::vector<Box> occupiedBoxes(const env::OccupiedLeaves& leaves, const core::Aabb& region) {
  std::vector<Box> out;
  const octomap::OcTree scratch(leaves.resolution);  // no nodes: its key arithmetic only
  for (const env::OccupiedLeaf& l : leaves.leaves) {
    if (!l.fclVisible) continue;
    // The walk above reaches the leaf when the cube of every node on its way intersects the region.
    bool reached = true;
    Box b;
    for (unsigned depth = 0; depth <= l.depth && reached; ++depth) {
      const double half = scratch.getNodeSize(depth) / 2;
      const octomap::point3d c(static_cast<float>(scratch.keyToCoord(l.key[0], depth)),
                               static_cast<float>(scratch.keyToCoord(l.key[1], depth)),
                               static_cast<float>(scratch.keyToCoord(l.key[2], depth)));
      b = {c.x() - half, c.y() - half, c.z() - half, c.x() + half, c.y() + half, c.z() + half};
      reached = !(b.x1 < region.min.x || b.x0 > region.max.x || b.y1 < region.min.y || b.y0 > region.max.y ||
                  b.z1 < region.min.z || b.z0 > region.max.z);
    }
    if (reached) out.push_back(b);
  }
  return out;
}

}  // namespace voxbench::bounds
