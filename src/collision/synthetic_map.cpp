#include "voxbench/collision/synthetic_map.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <random>

namespace voxbench::collision {

void setLeaf(octomap::OcTree& tree, const octomap::OcTreeKey& key, unsigned depth, float logOdds) {
  const unsigned treeDepth = tree.getTreeDepth();
  tree.setNodeValue(key, logOdds, true);  // creates the path (and the root) down to the finest level
  octomap::OcTreeNode* node = tree.getRoot();
  for (unsigned d = 0; d < depth; ++d) {
    const unsigned child = octomap::computeChildIdx(key, static_cast<int>(treeDepth - 1 - d));
    node = tree.getNodeChild(node, child);
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i)) tree.deleteNodeChild(node, i);
  }
  node->setLogOdds(logOdds);
}

std::shared_ptr<octomap::OcTree> makeSyntheticTree(double sizeX, double sizeY, double resolution,
                                                   std::size_t pillars, std::uint64_t seed) {
  auto tree = std::make_shared<octomap::OcTree>(resolution);
  const float occupied = tree->getClampingThresMaxLog();
  const unsigned depth = tree->getTreeDepth();
  const octomap::OcTreeKey origin = tree->coordToKey(0.0, 0.0, 0.0);
  const int nx = static_cast<int>(std::ceil(sizeX / resolution));
  const int ny = static_cast<int>(std::ceil(sizeY / resolution));
  auto key = [&](int i, int j, int k) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(origin[0] + i), static_cast<octomap::key_type>(origin[1] + j),
                              static_cast<octomap::key_type>(origin[2] + k));
  };
  // Ground: z in [-8 cells, 0), one pruned leaf per 8x8x8 cells (depth - 3).
  for (int j = 0; j < ny; j += 8) {
    for (int i = 0; i < nx; i += 8) setLeaf(*tree, key(i, j, -8), depth - 3, occupied);
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> px(0, nx - 3), py(0, ny - 3);
  std::uniform_real_distribution<double> height(2.0, 8.0);
  for (std::size_t p = 0; p < pillars; ++p) {  // 2x2-cell pillars
    const int i = px(rng), j = py(rng), h = static_cast<int>(height(rng) / resolution);
    for (int k = 0; k < h; ++k) {
      for (int d = 0; d < 4; ++d) tree->setNodeValue(key(i + d % 2, j + d / 2, k), occupied, true);
    }
  }
  const int wallLength = static_cast<int>(20.0 / resolution), wallHeight = static_cast<int>(3.0 / resolution);
  std::uniform_int_distribution<int> wx(0, std::max(nx - wallLength - 1, 0)), wy(0, std::max(ny - wallLength - 1, 0));
  for (std::size_t w = 0; w < pillars / 25; ++w) {  // one-cell-thick walls along x or y
    const int i = wx(rng), j = wy(rng);
    const bool alongX = (w % 2) == 0;
    for (int s = 0; s < wallLength; ++s) {
      for (int k = 0; k < wallHeight; ++k) {
        tree->setNodeValue(alongX ? key(i + s, j, k) : key(i, j + s, k), occupied, true);
      }
    }
  }
  tree->updateInnerOccupancy();
  return tree;
}

}  // namespace voxbench::collision
