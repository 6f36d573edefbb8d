// The voxel checker's tree: every cell, bound and representative checked against brute force on a
// random map with pruned leaves, and the checker against FCL on that map with boxes of every size.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/tools/synthetic_map.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"
#include "voxel/engine.hpp"
#include "voxel/voxel_tree.hpp"

namespace voxbench::collision {
namespace {

constexpr double kRes = 0.1;
using Cell = std::array<int, 3>;  // cell index in metres / kRes (octree frame, not the tree's)

void occupy(octomap::OcTree& tree, int i, int j, int k) {
  tree.setNodeValue(tree.coordToKey((i + 0.5) * kRes, (j + 0.5) * kRes, (k + 0.5) * kRes),
                    tree.getClampingThresMaxLog());
}

// Random cells in a 6 x 6 x 2 m region, a solid 6^3-cell block, an 8^3-cell pruned leaf and a
// 32^3-cell pruned leaf (whole 16^3 nodes: "full" nodes of the tree).
env::Map randomMap(std::uint64_t seed, std::set<Cell>& cells) {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> xy(0, 59), z(0, 19);
  for (int n = 0; n < 400; ++n) {
    const Cell c{xy(rng), xy(rng), z(rng)};
    occupy(*tree, c[0], c[1], c[2]);
    cells.insert(c);
  }
  for (int i = 20; i < 26; ++i) {
    for (int j = 4; j < 10; ++j) {
      for (int k = 2; k < 8; ++k) {
        occupy(*tree, i, j, k);
        cells.insert({i, j, k});
      }
    }
  }
  auto leaf = [&](double at, unsigned levelsUp, int side) {
    setLeaf(*tree, tree->coordToKey(at, at, at), tree->getTreeDepth() - levelsUp,
            tree->getClampingThresMaxLog());
    const int cell = static_cast<int>(std::floor(at / kRes));
    const int first = (cell >= 0 ? cell / side : -((-cell + side - 1) / side)) * side;
    for (int i = first; i < first + side; ++i) {
      for (int j = first; j < first + side; ++j) {
        for (int k = first; k < first + side; ++k) cells.insert({i, j, k});
      }
    }
  };
  leaf(-0.75, 3, 8);   // cells [-8, -1]^3
  leaf(-2.45, 5, 32);  // cells [-32, -1]^3, which take in the 8^3 leaf
  tree->updateInnerOccupancy();
  return env::Map(std::move(tree), "random", "OcTree");
}

// The tree's cell index of an octree-frame cell.
Cell toTree(const VoxelTree& t, const octomap::OcTree& tree, const Cell& c) {
  const octomap::OcTreeKey key =
      tree.coordToKey((c[0] + 0.5) * kRes, (c[1] + 0.5) * kRes, (c[2] + 0.5) * kRes);
  return {key[0] - t.keyOrigin()[0], key[1] - t.keyOrigin()[1], key[2] - t.keyOrigin()[2]};
}

TEST(VoxelTree, HoldsExactlyTheOccupiedCellsWithTightBoundsAtEveryLevel) {
  std::set<Cell> cells;
  const env::Map map = randomMap(5, cells);
  for (int minTop : {1, 64, 256}) {  // top level 16^3, 64^3 and 256^3 cells
    const VoxelTree t = VoxelTree::build(map.tree(), minTop);
    EXPECT_EQ(t.occupiedCells(), cells.size());
    EXPECT_GE(VoxelTree::side(t.top()), minTop);
    EXPECT_TRUE(t.hasCoarseLeaves());
    std::set<Cell> inTree;
    for (const Cell& c : cells) inTree.insert(toTree(t, map.tree(), c));
    // Every cell of the occupied cells' bounds, plus a margin, through both lookups.
    Cell lo{1 << 30, 1 << 30, 1 << 30}, hi{-(1 << 30), -(1 << 30), -(1 << 30)};
    for (const Cell& c : inTree) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    }
    std::size_t checked = 0;
    for (int i = lo[0] - 2; i <= hi[0] + 2; ++i) {
      for (int j = lo[1] - 2; j <= hi[1] + 2; ++j) {
        for (int k = lo[2] - 2; k <= hi[2] + 2; ++k) {
          const bool truth = inTree.count({i, j, k}) != 0;
          ASSERT_EQ(t.occupied(i, j, k), truth) << i << "," << j << "," << k;
          ASSERT_EQ(t.occupiedInTree(i, j, k), truth) << i << "," << j << "," << k;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 100000u);
    // Each top-level node: its bounds are those of the cells inside, its representative one of them.
    const int s = VoxelTree::side(t.top());
    std::size_t tops = 0;
    for (int z = 0; z < t.rootDims()[2]; ++z) {
      for (int y = 0; y < t.rootDims()[1]; ++y) {
        for (int x = 0; x < t.rootDims()[0]; ++x) {
          const std::uint32_t id = t.root(x, y, z);
          ASSERT_EQ(id != 0, t.rootOccupied(x, y, z));
          if (id == 0) continue;
          ++tops;
          const VoxelTree::Node& n = t.nodes(t.top())[id - 1];
          const Cell o{x * s, y * s, z * s};
          Cell nlo{s, s, s}, nhi{-1, -1, -1};
          for (const Cell& c : inTree) {
            if (c[0] < o[0] || c[1] < o[1] || c[2] < o[2] || c[0] >= o[0] + s || c[1] >= o[1] + s ||
                c[2] >= o[2] + s) {
              continue;
            }
            for (int a = 0; a < 3; ++a) {
              nlo[a] = std::min(nlo[a], c[a] - o[a]);
              nhi[a] = std::max(nhi[a], c[a] - o[a]);
            }
          }
          for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(n.lo[a], nlo[a]);
            EXPECT_EQ(n.hi[a], nhi[a]);
          }
          EXPECT_EQ(inTree.count({o[0] + n.rep[0], o[1] + n.rep[1], o[2] + n.rep[2]}), 1u);
        }
      }
    }
    EXPECT_GT(tops, 0u);
    // walkBytes(): the blocks and the nodes of every level, part of the whole.
    std::size_t walk = t.blockCount() * sizeof(std::uint64_t);
    for (int level = 1; level <= t.top(); ++level) walk += t.nodeCount(level) * sizeof(VoxelTree::Node);
    EXPECT_EQ(t.walkBytes(), walk);
    EXPECT_LT(t.walkBytes(), t.memoryBytes());
    // forEachBlock visits every occupied cell once.
    std::size_t visited = 0;
    t.forEachBlock(
        [&](int, int, int, std::uint64_t w) { visited += static_cast<std::size_t>(std::popcount(w)); });
    EXPECT_EQ(visited, cells.size());
  }
}

// occupiedBricks() against the dense bitmap's cells (the bricks' summary and each layer's), for
// every run of 1-8 bricks along x: on the
// random map, and on a map 900 cells long (over 100 bricks along x: two summary words per row of
// bricks, and runs that straddle them).
TEST(VoxelTree, OccupiedBricksMarksTheBricksThatHoldACell) {
  std::set<Cell> cells;
  const env::Map random = randomMap(9, cells);
  auto line = std::make_shared<octomap::OcTree>(kRes);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> x(0, 899), yz(0, 9);
  for (int n = 0; n < 60; ++n) occupy(*line, x(rng), yz(rng), yz(rng));
  line->updateInnerOccupancy();
  const env::Map longMap(std::move(line), "line", "OcTree");
  for (const env::Map* map : {&random, &longMap}) {
    const VoxelTree t = VoxelTree::build(map->tree());
    ASSERT_TRUE(t.denseBitmap());
    const auto& nb = t.denseBricks();
    if (map == &longMap) {
      EXPECT_GT(nb[0], 64u);
    }
    std::size_t occupiedBricks = 0, runs = 0, layers = 0;  // layers: runs whose layer differs from the brick
    for (unsigned bz = 0; bz < nb[2]; ++bz) {
      for (unsigned by = 0; by < nb[1]; ++by) {
        std::vector<bool> holds(nb[0]);
        for (unsigned bx = 0; bx < nb[0]; ++bx) {
          const std::uint64_t* w = t.denseBrick(bx, by, bz);
          for (int i = 0; i < 8; ++i) holds[bx] = holds[bx] || w[i] != 0;
          occupiedBricks += holds[bx] ? 1 : 0;
        }
        for (unsigned bx = 0; bx < nb[0]; ++bx) {
          for (int n = 1; n <= 8 && bx + static_cast<unsigned>(n) <= nb[0]; ++n) {
            unsigned want = 0;
            for (int i = 0; i < n; ++i) want |= holds[bx + static_cast<unsigned>(i)] ? 1u << i : 0u;
            ASSERT_EQ(t.occupiedBricks(bx, n, by, bz), want) << bx << "," << by << "," << bz << " n " << n;
            ++runs;
            // Per layer of cells.
            for (unsigned k = bz * 8; k < bz * 8 + 8; ++k) {
              unsigned layer = 0;
              for (int i = 0; i < n; ++i)
                layer |= t.denseBrick(bx + static_cast<unsigned>(i), by, bz)[k % 8] != 0 ? 1u << i : 0u;
              ASSERT_EQ(VoxelTree::occupiedBricks(t.layerSummaryRow(by, k), bx, n), layer)
                  << bx << "," << by << ", layer " << k << " n " << n;
              EXPECT_EQ(layer & ~want, 0u);
              layers += layer != want ? 1 : 0;
            }
          }
        }
      }
    }
    EXPECT_GT(occupiedBricks, 10u);
    EXPECT_GT(runs, 1000u);
    EXPECT_GT(layers, 100u);
  }
}

TEST(VoxelTree, FlatLayersHoldEveryColumnsOccupiedLayersOnASlab) {
  // 15 layers (two bricks): random cells, and a solid block whose columns hold many layers each.
  auto slab = std::make_shared<octomap::OcTree>(kRes);
  std::set<Cell> cells;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> xy(0, 69), z(0, 14);
  for (int n = 0; n < 900; ++n) cells.insert({xy(rng), xy(rng), z(rng)});
  for (int i = 30; i < 36; ++i) {
    for (int j = 40; j < 43; ++j) {
      for (int k = 3; k < 13; ++k) cells.insert({i, j, k});
    }
  }
  cells.insert({0, 0, 0});
  cells.insert({69, 69, 14});
  for (const Cell& c : cells) occupy(*slab, c[0], c[1], c[2]);
  slab->updateInnerOccupancy();
  const env::Map map(slab, "slab", "OcTree");
  const VoxelTree t = VoxelTree::build(map.tree());
  ASSERT_TRUE(t.flatColumns());
  ASSERT_EQ(t.denseLayers(), 15);
  // Each column's layers from the cells themselves.
  const unsigned nx = t.denseBricks()[0] * 8, ny = t.denseBricks()[1] * 8;  // the bricks' columns
  std::vector<std::uint32_t> want(std::size_t{nx} * ny, 0);
  for (const Cell& c : cells) {
    const Cell u = toTree(t, *slab, c);
    const int i = u[0] - t.denseOrigin()[0], j = u[1] - t.denseOrigin()[1], k = u[2] - t.denseOrigin()[2];
    ASSERT_TRUE(i >= 0 && j >= 0 && k >= 0 && k < 15);
    want[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>(i)] |= 1u << k;
  }
  std::size_t tall = 0;
  for (unsigned j = 0; j < ny; ++j) {
    for (unsigned i = 0; i < nx; ++i) {
      const std::uint32_t w = want[std::size_t{j} * nx + i];
      ASSERT_EQ(t.flatLayers(i, j), w) << "column " << i << "," << j;
      tall += std::popcount(w) >= 10 ? 1 : 0;
    }
  }
  EXPECT_EQ(tall, 18u);  // the block's 6 x 3 columns
}

TEST(VoxelTree, CoarseLeafReturnsThePrunedCubeOfItsCells) {
  std::set<Cell> cells;
  const env::Map map = randomMap(6, cells);
  const VoxelTree t = VoxelTree::build(map.tree());
  int lo[3], hi[3];
  const Cell inside = toTree(t, map.tree(), {-5, -20, -31});
  ASSERT_TRUE(t.coarseLeaf(inside[0], inside[1], inside[2], lo, hi));
  const Cell first = toTree(t, map.tree(), {-32, -32, -32});
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(lo[a], first[a]);
    EXPECT_EQ(hi[a], first[a] + 31);
  }
  // The solid 6^3 block was pruned by octomap into 2^3 and 4^3 leaves where they align.
  const Cell pruned = toTree(t, map.tree(), {22, 6, 4});
  ASSERT_TRUE(t.coarseLeaf(pruned[0], pruned[1], pruned[2], lo, hi));
  const Cell cube = toTree(t, map.tree(), {20, 4, 4});
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(lo[a], cube[a]);
    EXPECT_EQ(hi[a], cube[a] + 3);
  }
  const Cell single =
      toTree(t, map.tree(), {20, 4, 2});  // in the block's 2^3 leaf [20, 21] x [4, 5] x [2, 3]
  ASSERT_TRUE(t.coarseLeaf(single[0], single[1], single[2], lo, hi));
  EXPECT_EQ(hi[0] - lo[0], 1);
  bool isolated = false;  // a random cell with no occupied sibling is a leaf of its own
  for (const Cell& c : cells) {
    if (c[0] < 30 || c[0] > 59) continue;
    int siblings = 0;
    for (int b = 0; b < 8; ++b) {
      const Cell s2{(c[0] & ~1) + (b & 1), (c[1] & ~1) + ((b >> 1) & 1), (c[2] & ~1) + (b >> 2)};
      siblings += cells.count(s2) != 0 ? 1 : 0;
    }
    if (siblings != 1) continue;
    const Cell tc = toTree(t, map.tree(), c);
    EXPECT_FALSE(t.coarseLeaf(tc[0], tc[1], tc[2], lo, hi));
    isolated = true;
    break;
  }
  EXPECT_TRUE(isolated);
}

// Random poses (uniform in the map's bounds and next to occupied cells, yaw-only and full SE3,
// including angles far outside [-pi, pi]) must get FCL's answer for boxes from below a cell to
// larger than the 16^3 nodes.
TEST(VoxelTree, CheckerAgreesWithFclForBoxesOfEverySizeOnTheRandomMap) {
  std::set<Cell> cells;
  const env::Map map = randomMap(7, cells);
  const std::vector<Cell> list(cells.begin(), cells.end());
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), angle(-M_PI, M_PI);
  std::uniform_int_distribution<std::size_t> pick(0, list.size() - 1);
  for (const core::BoxSize box : {core::BoxSize{0.04, 0.07, 0.05}, core::BoxSize{0.3, 0.2, 0.1},
                                  core::BoxSize{1.5, 1.5, 0.5}, core::BoxSize{4.0, 1.0, 1.0}}) {
    const FclChecker fcl(map, box);
    const VoxelChecker voxel(map, box);
    const double reach = 0.5 * std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z) + kRes;
    std::size_t hits = 0, n = 0;
    for (int s = 0; s < 6000; ++s) {
      core::Pose p;
      if (s % 2 == 0) {
        const Cell& c = list[pick(rng)];
        p.x = (c[0] + 0.5) * kRes + reach * unit(rng);
        p.y = (c[1] + 0.5) * kRes + reach * unit(rng);
        p.z = (c[2] + 0.5) * kRes + reach * unit(rng);
      } else {
        p.x = -3.5 + 10.0 * (unit(rng) + 1) / 2;
        p.y = -3.5 + 10.0 * (unit(rng) + 1) / 2;
        p.z = -3.5 + 6.0 * (unit(rng) + 1) / 2;
      }
      p.yaw = angle(rng) * (s % 7 == 0 ? 300.0 : 1.0);
      if (s % 3 == 0) {
        p.roll = angle(rng);
        p.pitch = angle(rng) / 2;
      }
      const bool expected = fcl.collides(p);
      hits += expected ? 1 : 0;
      ++n;
      ASSERT_EQ(voxel.collides(p), expected)
          << "box " << box.x << "x" << box.y << "x" << box.z << " pose " << p.x << "," << p.y << "," << p.z
          << "," << p.roll << "," << p.pitch << "," << p.yaw;
    }
    EXPECT_GT(hits, n / 20);
    EXPECT_LT(hits, n);
  }
}

// A box far longer than the top level's nodes reaches more top nodes than the checker keeps in its
// first list (64): the second scan must give FCL's answers too. One pruned 16^3-cell leaf per
// 256^3-cell top node, and a 150 m rod.
TEST(VoxelTree, CheckerAgreesWithFclForABoxReachingHundredsOfTopLevelNodes) {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      for (int k = 0; k < 7; ++k) {
        const double c[3] = {(256 * i + 120) * kRes, (256 * j + 120) * kRes, (256 * k + 120) * kRes};
        setLeaf(*tree, tree->coordToKey(c[0], c[1], c[2]), tree->getTreeDepth() - 4,
                tree->getClampingThresMaxLog());
      }
    }
  }
  tree->updateInnerOccupancy();
  const env::Map map(std::move(tree), "lattice", "OcTree");
  const core::BoxSize box{150.0, 0.5, 0.5};  // its bounding sphere holds ~100 of the leaves
  const FclChecker fcl(map, box);
  const detail::VoxelEngine voxel(map, box);
  const VoxelTree& t = voxel.tree();
  ASSERT_EQ(VoxelTree::side(t.top()), 256);
  ASSERT_EQ(t.rootDims()[0] * t.rootDims()[1] * t.rootDims()[2], 343);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> at(0.0, 180.0), angle(-M_PI, M_PI);
  std::size_t hits = 0;
  const int poses = 1500;
  for (int s = 0; s < poses; ++s) {
    const core::Pose p{
        at(rng),   at(rng), at(rng), s % 2 == 0 ? angle(rng) : 0.0, s % 3 == 0 ? angle(rng) / 2 : 0.0,
        angle(rng)};
    const bool expected = fcl.collides(p);
    hits += expected ? 1 : 0;
    ASSERT_EQ(voxel.collides(p), expected)
        << p.x << "," << p.y << "," << p.z << "," << p.roll << "," << p.yaw;
  }
  EXPECT_GT(hits, 15u);
  EXPECT_LT(hits, static_cast<std::size_t>(poses) - 15u);
}

}  // namespace
}  // namespace voxbench::collision
