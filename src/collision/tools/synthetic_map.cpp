#include "voxbench/collision/tools/synthetic_map.hpp"

#include <octomap/OcTree.h>

#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

namespace voxbench::collision {

namespace {

// Recursively makes `node` a complete subtree `levels` deep with every leaf at `logOdds`, then
// prunes it back into one leaf (octomap cannot turn an inner node into a leaf otherwise).
void fillAndPrune(octomap::OcTree& tree, octomap::OcTreeNode* node, unsigned levels, float logOdds) {
  if (levels == 0) {
    node->setLogOdds(logOdds);
    return;
  }
  for (unsigned i = 0; i < 8; ++i) {
    octomap::OcTreeNode* child =
        tree.nodeChildExists(node, i) ? tree.getNodeChild(node, i) : tree.createNodeChild(node, i);
    fillAndPrune(tree, child, levels - 1, logOdds);
  }
  tree.pruneNode(node);
}

// An axis-aligned block of occupied cells in key space, [lo, hi) per axis.
struct KeyBox {
  int lo[3], hi[3];
};

// Writes octomap's binary encoding of the node with lowest key `key` and side `size` cells:
// 2 bits per child (00 unknown, 01 occupied leaf, 10 free leaf, 11 inner), then the inner
// children depth-first. `boxes` are the blocks that touch the node.
std::size_t encode(std::ostream& out, const std::array<int, 3>& key, int size, const std::vector<KeyBox>& all,
                   const std::vector<int>& boxes) {
  const int half = size / 2;
  unsigned char bytes[2] = {0, 0};
  std::array<std::vector<int>, 8> inner;
  std::size_t nodes = 0;
  for (unsigned i = 0; i < 8; ++i) {
    const int c[3] = {key[0] + ((i & 1) ? half : 0), key[1] + ((i & 2) ? half : 0),
                      key[2] + ((i & 4) ? half : 0)};
    bool full = false;
    std::vector<int> touching;
    for (int b : boxes) {
      const KeyBox& box = all[static_cast<std::size_t>(b)];
      bool touches = true, contains = true;
      for (int a = 0; a < 3; ++a) {
        touches = touches && box.lo[a] < c[a] + half && c[a] < box.hi[a];
        contains = contains && box.lo[a] <= c[a] && c[a] + half <= box.hi[a];
      }
      if (contains) {
        full = true;
        break;
      }
      if (touches) touching.push_back(b);
    }
    const unsigned bit = (i % 4) * 2;
    if (full) {
      bytes[i / 4] = static_cast<unsigned char>(bytes[i / 4] | (1u << (bit + 1)));  // occupied leaf
      ++nodes;
    } else if (!touching.empty()) {
      bytes[i / 4] = static_cast<unsigned char>(bytes[i / 4] | (3u << bit));  // inner node
      inner[i] = std::move(touching);
      ++nodes;
    }
  }
  out.write(reinterpret_cast<const char*>(bytes), 2);
  for (unsigned i = 0; i < 8; ++i) {
    if (inner[i].empty()) continue;
    const std::array<int, 3> c{key[0] + ((i & 1) ? half : 0), key[1] + ((i & 2) ? half : 0),
                               key[2] + ((i & 4) ? half : 0)};
    nodes += encode(out, c, half, all, inner[i]);
  }
  return nodes;
}

}  // namespace

void setLeaf(octomap::OcTree& tree, const octomap::OcTreeKey& key, unsigned depth, float logOdds) {
  const unsigned treeDepth = tree.getTreeDepth();
  tree.setNodeValue(key, logOdds, true);  // creates the path (and the root) down to the finest level
  octomap::OcTreeNode* node = tree.getRoot();
  for (unsigned d = 0; d < depth; ++d) {
    node = tree.getNodeChild(node, octomap::computeChildIdx(key, static_cast<int>(treeDepth - 1 - d)));
  }
  fillAndPrune(tree, node, treeDepth - depth, logOdds);
}

std::shared_ptr<octomap::OcTree> makeSyntheticTree(double sizeX, double sizeY, double resolution,
                                                   std::size_t pillars, std::uint64_t seed) {
  auto tree = std::make_shared<octomap::OcTree>(resolution);
  const int depth = static_cast<int>(tree->getTreeDepth());
  const int origin = 1 << (depth - 1);  // the key of coordinate 0
  const int nx = static_cast<int>(std::ceil(sizeX / resolution));
  const int ny = static_cast<int>(std::ceil(sizeY / resolution));
  std::vector<KeyBox> boxes;
  auto add = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    boxes.push_back({{origin + i0, origin + j0, origin + k0}, {origin + i1, origin + j1, origin + k1}});
  };
  add(0, 0, -8, nx, ny, 0);  // ground, 8 cells thick: whole 8-cell leaves where aligned
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> px(0, nx - 3), py(0, ny - 3);
  std::uniform_real_distribution<double> height(2.0, 8.0);
  for (std::size_t p = 0; p < pillars; ++p) {  // 2 x 2-cell pillars, 2 to 8 m tall
    const int i = px(rng), j = py(rng);
    add(i, j, 0, i + 2, j + 2, static_cast<int>(height(rng) / resolution));
  }
  const int wallLength = static_cast<int>(20.0 / resolution), wallHeight = static_cast<int>(3.0 / resolution);
  std::uniform_int_distribution<int> wx(0, std::max(nx - wallLength - 1, 0)),
      wy(0, std::max(ny - wallLength - 1, 0));
  for (std::size_t w = 0; w < pillars / 25; ++w) {  // one-cell-thick 20 m walls along x or y
    const int i = wx(rng), j = wy(rng);
    if (w % 2 == 0) {
      add(i, j, 0, i + wallLength, j + 1, wallHeight);
    } else {
      add(i, j, 0, i + 1, j + wallLength, wallHeight);
    }
  }
  std::vector<int> all(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) all[b] = static_cast<int>(b);
  std::ostringstream data;
  const std::size_t nodes = 1 + encode(data, {0, 0, 0}, 1 << depth, boxes, all);
  std::stringstream file;
  file << "# Octomap OcTree binary file\nid OcTree\nsize " << nodes << "\nres " << resolution << "\ndata\n"
       << data.str();
  tree->readBinary(file);
  return tree;
}

}  // namespace voxbench::collision
