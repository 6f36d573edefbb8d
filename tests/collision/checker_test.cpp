// Hand-built octomaps with known answers, run against both checkers (FCL and voxel).
// Resolution 0.5 m keeps every cell face exactly representable, so "touching" is exact.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "voxbench/collision/checker.hpp"
#include "voxbench/collision/tools/synthetic_map.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"
#include "voxel/engine.hpp"
#include "voxel/voxel_tree.hpp"

namespace voxbench::collision {
namespace {

constexpr double kRes = 0.5;

// Tree with 0.5 m cells; cell (i, j, k) spans [i, i + 1] * 0.5 m on each axis.
std::shared_ptr<octomap::OcTree> emptyTree() {
  return std::make_shared<octomap::OcTree>(kRes);
}

octomap::OcTreeKey cellKey(const octomap::OcTree& tree, int i, int j, int k) {
  return tree.coordToKey((i + 0.5) * kRes, (j + 0.5) * kRes, (k + 0.5) * kRes);
}

void occupy(octomap::OcTree& tree, int i, int j, int k) {
  tree.setNodeValue(cellKey(tree, i, j, k), tree.getClampingThresMaxLog());
}

env::Map toMap(std::shared_ptr<octomap::OcTree> tree) {
  tree->updateInnerOccupancy();
  return env::Map(std::move(tree), "test", "OcTree");
}

core::Pose at(double x, double y, double z, double yaw = 0.0, double roll = 0.0, double pitch = 0.0) {
  return core::Pose{x, y, z, roll, pitch, yaw};
}

// "fcl", "voxel" (its own strategy) or the voxel checker with one strategy forced: "walk" (no row
// sweeps), "sweep" (both sweeps, after the upright hit maps), "sweepOnly" (both, no hit maps) and
// "columns" (the cells by column in place of the walk, no upright hit maps) and "flat" (both
// sweeps in their flat forms where the map is no higher than two bricks), each in the
// code for baseline x86-64 ("walk" and "sweepOnly") or, where the CPU has it, for x86-64-v3
// ("voxel", "sweep", "columns" and "flat").
class BothCheckers : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<CollisionChecker> make(const env::Map& map, core::BoxSize box) {
    const std::string name = GetParam();
    if (name == "walk" || name == "sweep" || name == "sweepOnly" || name == "columns" || name == "flat") {
      const bool sweeps = name == "sweep" || name == "sweepOnly" || name == "flat";
      VoxelStrategy s;
      s.yawOnly = name == "flat" ? YawOnlyPath::kFlatSweep
                  : sweeps       ? YawOnlyPath::kSweep
                                 : YawOnlyPath::kWalk;
      s.rotated = name == "flat" ? RotatedPath::kFlatSweep
                  : sweeps       ? RotatedPath::kSweep
                                 : RotatedPath::kWalk;
      s.uprightMaps = name != "sweepOnly" && name != "columns" ? UprightMaps::kAsked : UprightMaps::kSkipped;
      s.fallback = name == "columns" ? Fallback::kColumns : Fallback::kWalk;
      s.code = (name == "sweep" || name == "flat") && x86v3Available() ? Code::kX86V3 : Code::kBaseline;
      auto checker = std::make_unique<VoxelChecker>(map, box, s);
      // The test maps are small: they keep the dense bitmap (unless FCL sees no occupied cell), and
      // the flat columns where they are no higher than two bricks.
      const VoxelCheckerReport r = checker->report();
      if (r.occupiedCells > 0) {
        if (!r.flatColumns && s.yawOnly == YawOnlyPath::kFlatSweep) s.yawOnly = YawOnlyPath::kSweep;
        if (!r.flatColumns && s.rotated == RotatedPath::kFlatSweep) s.rotated = RotatedPath::kSweep;
        EXPECT_EQ(checker->strategy(), s);
      }
      return checker;
    }
    auto checker = makeChecker(name, map, box);
    EXPECT_TRUE(checker.ok());
    return std::move(checker.value());
  }
};

// One occupied cell spanning [0, 0.5]^3.
env::Map singleCell() {
  auto tree = emptyTree();
  occupy(*tree, 0, 0, 0);
  return toMap(tree);
}

TEST_P(BothCheckers, BoxWhoseFaceExactlyTouchesAVoxelFaceCollides) {
  const env::Map map = singleCell();
  auto checker = make(map, {1.0, 1.0, 1.0});
  EXPECT_TRUE(checker->collides(at(1.0, 0.25, 0.25)));   // box x in [0.5, 1.5]
  EXPECT_TRUE(checker->collides(at(0.25, -0.5, 0.25)));  // box y in [-1, 0]
  EXPECT_TRUE(checker->collides(at(0.25, 0.25, 1.0)));   // box z in [0.5, 1.5]
  EXPECT_TRUE(checker->collides(at(1.0, 1.0, 1.0)));     // touching at the corner (0.5, 0.5, 0.5)
}

TEST_P(BothCheckers, BoxJustApartFromAVoxelIsFree) {
  const env::Map map = singleCell();
  auto checker = make(map, {1.0, 1.0, 1.0});
  EXPECT_FALSE(checker->collides(at(1.0 + 1e-9, 0.25, 0.25)));
  EXPECT_FALSE(checker->collides(at(0.25, -0.5 - 1e-9, 0.25)));
  EXPECT_FALSE(checker->collides(at(0.25, 0.25, 1.0 + 1e-9)));
  EXPECT_FALSE(checker->collides(at(1.0 + 1e-9, 1.0, 1.0)));
}

TEST_P(BothCheckers, BoxRotated45DegreesAcrossAVoxelCornerCollidesOnlyWhenItsFaceReachesTheCorner) {
  // A 1 m cube yawed by 45 degrees, moved along the diagonal away from the cell corner (0.5, 0.5):
  // its face is 0.5 m from its centre along the diagonal, so it reaches the corner while
  // d * sqrt(2) <= 0.5, i.e. d <= 0.3536. Its axis-aligned bounds reach the cell until d = 0.707.
  const env::Map map = singleCell();
  auto checker = make(map, {1.0, 1.0, 0.4});
  EXPECT_TRUE(checker->collides(at(0.5 + 0.34, 0.5 + 0.34, 0.25, M_PI / 4)));
  EXPECT_FALSE(checker->collides(at(0.5 + 0.37, 0.5 + 0.37, 0.25, M_PI / 4)));
  EXPECT_FALSE(checker->collides(at(0.5 + 0.6, 0.5 + 0.6, 0.25, M_PI / 4)));
  EXPECT_TRUE(checker->collides(at(0.5 + 0.37, 0.5 + 0.37, 0.25, 0.0)));  // unrotated it overlaps
}

TEST_P(BothCheckers, CellJustOutsideTheInscribedCylinderCollidesOnlyAtTheYawsWhoseCornerReachesIt) {
  // A 2 x 2 x 1 m box: its upright inscribed cylinder has radius 1 m. With the centre 0.75 m from
  // the cell corner (0.5, 0.5) along both x and y (1.06 m away), the cylinder misses the cell at
  // every yaw; unrotated the box's corner quadrant covers it, at 45 degrees its face stays 1 m
  // from the centre. 0.7 m along the diagonal (0.99 m), the cylinder reaches it at every yaw.
  const env::Map map = singleCell();
  auto checker = make(map, {2.0, 2.0, 1.0});
  EXPECT_TRUE(checker->collides(at(0.5 + 0.75, 0.5 + 0.75, 0.25, 0.0)));
  EXPECT_FALSE(checker->collides(at(0.5 + 0.75, 0.5 + 0.75, 0.25, M_PI / 4)));
  EXPECT_FALSE(checker->collides(at(0.5 + 0.75, 0.5 + 0.75, 0.25, -3 * M_PI / 4)));
  for (double yaw : {0.0, 0.4, M_PI / 4, 2.0, -3 * M_PI / 4}) {
    EXPECT_TRUE(checker->collides(at(0.5 + 0.7, 0.5 + 0.7, 0.25, yaw))) << yaw;
  }
  // Pitched upright, the same centre misses: only the inscribed ball (radius 0.5 m) is inside at
  // every rotation, and here the box is 0.5 m deep along the diagonal.
  EXPECT_FALSE(checker->collides(at(0.5 + 0.7, 0.5 + 0.7, 0.25, M_PI / 4, 0.0, M_PI / 2)));
  // Near the circumscribed cylinder (radius 1.414 m), which a yaw-only box never leaves: the
  // unrotated box's corner reaches the cell corner until the centre is 1 m from it along x and y.
  EXPECT_TRUE(checker->collides(at(0.5 + 0.9999, 0.5 + 0.9999, 0.25, 0.0)));
  EXPECT_FALSE(checker->collides(at(0.5 + 1.0001, 0.5 + 0.9999, 0.25, 0.0)));
  EXPECT_FALSE(checker->collides(at(0.5 + 1.0001, 0.5 + 1.0001, 0.25, 0.1)));
  // Above the cylinder's top face (z = 0.5 + 0.5 m) the cell is not reached at any yaw.
  EXPECT_FALSE(checker->collides(at(0.25, 0.25, 1.0 + 1e-9, 0.3)));
  EXPECT_TRUE(checker->collides(at(0.25, 0.25, 1.0 - 1e-9, 0.3)));
}

TEST_P(BothCheckers, BoxLargerThanTheWholeMapCollides) {
  const env::Map map = singleCell();
  auto checker = make(map, {100.0, 100.0, 100.0});
  EXPECT_TRUE(checker->collides(at(3.0, -7.0, 11.0, 0.3, 0.2, 0.1)));
}

TEST_P(BothCheckers, PosesOutsideTheMapBoundsAreFree) {
  const env::Map map = singleCell();
  auto checker = make(map, {1.0, 1.0, 1.0});
  EXPECT_FALSE(checker->collides(at(1000.0, 0.0, 0.0)));
  EXPECT_FALSE(checker->collides(at(0.0, -1000.0, 0.0)));
  EXPECT_FALSE(checker->collides(at(0.0, 0.0, 1e6)));
}

TEST_P(BothCheckers, FreeUnknownAndUncertainSpaceDoesNotCollide) {
  auto tree = emptyTree();
  tree->setOccupancyThres(0.7);  // so that log-odds 0.1 is uncertain, neither free nor occupied
  occupy(*tree, 10, 0, 0);       // far away, occupied
  for (int i = 0; i < 4; ++i)
    tree->setNodeValue(cellKey(*tree, i, 0, 0), tree->getClampingThresMinLog());  // free
  tree->setNodeValue(cellKey(*tree, 0, 2, 0), 0.1f);  // uncertain: 0 < log-odds < threshold
  const env::Map map = toMap(tree);
  auto checker = make(map, {1.0, 1.0, 1.0});
  EXPECT_FALSE(checker->collides(at(1.0, 0.25, 0.25)));   // over free cells
  EXPECT_FALSE(checker->collides(at(0.25, 1.25, 0.25)));  // over the uncertain cell
  EXPECT_FALSE(checker->collides(at(0.25, 0.25, 3.0)));   // unknown space
  EXPECT_TRUE(checker->collides(at(5.25, 0.25, 0.25)));   // the occupied cell
}

TEST_P(BothCheckers, PrunedCoarseLeafCollidesAsOneBigCube) {
  auto tree = emptyTree();
  // A depth-14 leaf: 4 x 4 x 4 cells = the cube [0, 2]^3 m.
  setLeaf(*tree, cellKey(*tree, 0, 0, 0), tree->getTreeDepth() - 2, tree->getClampingThresMaxLog());
  const env::Map map = toMap(tree);
  auto checker = make(map, {0.25, 0.25, 0.25});
  EXPECT_TRUE(checker->collides(at(1.0, 1.0, 1.0)));
  EXPECT_TRUE(checker->collides(at(1.9, 0.1, 1.5)));
  EXPECT_TRUE(checker->collides(at(2.125, 1.0, 1.0)));  // touching the face x = 2
  EXPECT_FALSE(checker->collides(at(2.125 + 1e-9, 1.0, 1.0)));
  EXPECT_FALSE(checker->collides(at(1.0, 1.0, -0.2)));
  // Decimal sizes make "touching" a matter of rounding; the voxel checker rounds like FCL on the
  // big cube, not like its 0.5 m cells: 2.1 - 0.1 rounds onto the face x = 2 for FCL.
  auto decimal = make(map, {0.2, 0.2, 0.2});
  EXPECT_TRUE(decimal->collides(at(2.1, 1.0, 1.0)));
}

TEST_P(BothCheckers, LongThinBoxNextToAWallCollidesAtOneHeadingAndNotTheOther) {
  auto tree = emptyTree();
  for (int j = -10; j < 10; ++j) {  // wall x in [2.0, 2.5], y in [-5, 5], z in [0, 2]
    for (int k = 0; k < 4; ++k) occupy(*tree, 4, j, k);
  }
  const env::Map map = toMap(tree);
  auto checker = make(map, {4.0, 0.4, 0.4});
  EXPECT_TRUE(checker->collides(at(0.2, 0.0, 1.0, 0.0)));                  // along x: reaches x = 2.2
  EXPECT_FALSE(checker->collides(at(0.2, 0.0, 1.0, M_PI / 2)));            // along y: x in [0, 0.4]
  EXPECT_TRUE(checker->collides(at(0.2, 0.0, 1.0, M_PI)));                 // backwards is still along x
  EXPECT_TRUE(checker->collides(at(0.2, 0.0, 1.0, 0.0, M_PI / 2)));        // rolled about x: still along x
  EXPECT_FALSE(checker->collides(at(0.2, 0.0, 1.0, 0.0, 0.0, M_PI / 2)));  // pitched upright: x in [0, 0.4]
}

TEST_P(BothCheckers, OccupiedLeafUnderAnUncertainInnerNodeIsIgnoredAsFclDoes) {
  auto tree = emptyTree();
  tree->setOccupancyThres(0.7);
  occupy(*tree, 0, 0, 0);
  tree->updateInnerOccupancy();
  // Lower every ancestor below the occupancy threshold without touching the leaf.
  octomap::OcTreeNode* node = tree->getRoot();
  const octomap::OcTreeKey key = cellKey(*tree, 0, 0, 0);
  for (unsigned d = 0; d + 1 < tree->getTreeDepth(); ++d) {
    node->setLogOdds(0.1f);
    node = tree->getNodeChild(node,
                              octomap::computeChildIdx(key, static_cast<int>(tree->getTreeDepth() - 1 - d)));
  }
  const env::Map map(tree, "test", "OcTree");
  auto checker = make(map, {1.0, 1.0, 1.0});
  EXPECT_FALSE(checker->collides(at(0.25, 0.25, 0.25)));
}

// Tilted boxes all around one cell, most of them within a few centimetres of touching it: each
// separating axis, the nine edge pairs' included, decides some of them, and every checker must
// answer as FCL does (a cell taken as overlapped 0.5 mm too early on an edge axis fails here).
TEST_P(BothCheckers, TiltedBoxesAroundOneCellAnswerAsFclDoes) {
  const env::Map map = singleCell();
  const core::BoxSize box{1.0, 0.6, 0.3};
  auto checker = make(map, box);
  auto fcl = makeChecker("fcl", map, box);
  ASSERT_TRUE(fcl.ok());
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1.0, 1.0);
  int hits = 0, disagreements = 0;
  for (int n = 0; n < 20000; ++n) {
    // A centre on a random direction from the cell's centre, at a distance around which the box
    // just touches it for that rotation (found by bisection on FCL's answer), moved by up to 2 cm.
    core::Pose p = at(0.0, 0.0, 0.0, angle(rng), angle(rng), angle(rng) / 2);
    double d[3] = {unit(rng), unit(rng), unit(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (len < 1e-3) continue;
    auto place = [&](double r) {
      p.x = 0.25 + r * d[0] / len;
      p.y = 0.25 + r * d[1] / len;
      p.z = 0.25 + r * d[2] / len;
    };
    double lo = 0.0, hi = 1.5;
    for (int i = 0; i < 30; ++i) {
      place(0.5 * (lo + hi));
      (fcl.value()->collides(p) ? lo : hi) = 0.5 * (lo + hi);
    }
    place(lo + 0.02 * unit(rng));
    const bool expected = fcl.value()->collides(p);
    hits += expected ? 1 : 0;
    if (checker->collides(p) != expected && ++disagreements <= 5)
      ADD_FAILURE() << "pose " << p.x << " " << p.y << " " << p.z << " rpy " << p.roll << " " << p.pitch
                    << " " << p.yaw << ": fcl says " << expected;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(hits, 5000);
  EXPECT_LT(hits, 15000);
}

INSTANTIATE_TEST_SUITE_P(Checkers, BothCheckers,
                         ::testing::Values("fcl", "voxel", "walk", "sweep", "sweepOnly", "columns", "flat"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           return std::string(param.param);
                         });

TEST(MakeChecker, KnowsTheVoxelCheckerAndListsValidNamesForUnknownOnes) {
  const env::Map map = singleCell();
  auto voxel = makeChecker("voxel", map, {1.0, 1.0, 1.0});
  ASSERT_TRUE(voxel.ok());
  EXPECT_EQ(voxel.value()->name(), "voxel");
  auto bad = makeChecker("bvh", map, {1.0, 1.0, 1.0});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("fcl, voxel"), std::string::npos);
}

TEST(VoxelChecker, StoresAPrunedLeafAsItsCellsAndReportsItsMemory) {
  auto tree = emptyTree();
  setLeaf(*tree, cellKey(*tree, 0, 0, 0), tree->getTreeDepth() - 2, tree->getClampingThresMaxLog());
  const env::Map map = toMap(tree);
  const detail::VoxelEngine checker(map, {1.0, 1.0, 1.0});
  EXPECT_EQ(checker.tree().occupiedCells(), 64u);
  EXPECT_TRUE(checker.tree().occupied(3, 3, 3));
  EXPECT_FALSE(checker.tree().occupied(4, 3, 3));
  EXPECT_GT(checker.memoryBytes(), 0u);
}

}  // namespace
}  // namespace voxbench::collision
