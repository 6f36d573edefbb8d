// The voxel checker's distance field: a true lower bound on the clearance, checked against brute
// force on a small random map and against FCL; and its bits against one clearance (ClearBits).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/tools/pose_sampler.hpp"
#include "voxbench/collision/tools/synthetic_map.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"
#include "voxel/distance_field.hpp"
#include "voxel/engine.hpp"
#include "voxel/voxel_tree.hpp"

namespace voxbench::collision {
namespace {

constexpr double kRes = 0.1;

void occupy(octomap::OcTree& tree, int i, int j, int k) {
  tree.setNodeValue(tree.coordToKey((i + 0.5) * kRes, (j + 0.5) * kRes, (k + 0.5) * kRes),
                    tree.getClampingThresMaxLog());
}

// Random cells in a 4 x 4 x 2 m region, a solid 6^3-cell block (interior blocks) and a coarse leaf.
env::Map randomMap(std::uint64_t seed, std::vector<std::array<int, 3>>& cells) {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> xy(0, 39), z(0, 19);
  for (int n = 0; n < 150; ++n) {
    cells.push_back({xy(rng), xy(rng), z(rng)});
    occupy(*tree, cells.back()[0], cells.back()[1], cells.back()[2]);
  }
  for (int i = 20; i < 26; ++i) {
    for (int j = 4; j < 10; ++j) {
      for (int k = 2; k < 8; ++k) {
        occupy(*tree, i, j, k);
        cells.push_back({i, j, k});
      }
    }
  }
  // An 8^3-cell pruned leaf at cells [-8, -1]^3.
  setLeaf(*tree, tree->coordToKey(-0.75, -0.75, -0.75), tree->getTreeDepth() - 3,
          tree->getClampingThresMaxLog());
  for (int i = -8; i < 0; ++i) {
    for (int j = -8; j < 0; ++j) {
      for (int k = -8; k < 0; ++k) cells.push_back({i, j, k});
    }
  }
  tree->updateInnerOccupancy();
  return env::Map(std::move(tree), "random", "OcTree");
}

// Euclidean distance from p to the nearest occupied cell (as a closed cube), brute force.
double trueClearance(const std::vector<std::array<int, 3>>& cells, const double p[3]) {
  double best = 1e300;
  for (const auto& c : cells) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = c[a] * kRes, hi = (c[a] + 1) * kRes;
      const double g = p[a] < lo ? lo - p[a] : (p[a] > hi ? p[a] - hi : 0.0);
      d2 += g * g;
    }
    best = std::min(best, d2);
  }
  return std::sqrt(best);
}

TEST(DistanceField, NeverExceedsTheTrueClearanceOnRandomPoints) {
  std::vector<std::array<int, 3>> cells;
  const env::Map map = randomMap(5, cells);
  const VoxelTree grid = VoxelTree::build(map.tree());
  ASSERT_GT(grid.occupiedCells(), 700u);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> ux(-2.5, 6.5), uz(-2.5, 4.5);
  for (double minBlock : {0.1, 0.2, 0.4}) {
    const DistanceField df = DistanceField::build(grid, 1.2, minBlock);
    ASSERT_FALSE(df.empty());
    const int k = df.cellsPerBlock();
    EXPECT_NEAR(k * kRes, minBlock, 1e-9);
    int positive = 0, saturated = 0;
    for (int n = 0; n < 4000; ++n) {
      const double p[3] = {ux(rng), ux(rng), uz(rng)};
      int b[3];
      for (int a = 0; a < 3; ++a)
        b[a] = static_cast<int>(std::floor((p[a] - grid.boundary(a, 0)) / kRes / k));
      const double bound = df.lowerBound(b[0], b[1], b[2]);
      const double truth = trueClearance(cells, p);
      ASSERT_LE(bound, truth + 1e-12) << "k " << k << " at " << p[0] << "," << p[1] << "," << p[2];
      positive += bound > 0 ? 1 : 0;
      saturated += df.at(b[0], b[1], b[2]) == 255 ? 1 : 0;
      if (truth < df.saturation() - 3.5 * k * kRes) {
        EXPECT_LT(df.at(b[0], b[1], b[2]), 255);
      }
    }
    EXPECT_GT(positive, 1000);  // the bound is useful, not just 0
    EXPECT_GT(saturated, 10);
    EXPECT_GE(df.saturation(), 1.2);
  }
  // Inside the solid block and the coarse leaf the bound is 0.
  const DistanceField df = DistanceField::build(grid, 1.2, 0.1);
  const int o[3] = {static_cast<int>(std::lround(-grid.boundary(0, 0) / kRes)),
                    static_cast<int>(std::lround(-grid.boundary(1, 0) / kRes)),
                    static_cast<int>(std::lround(-grid.boundary(2, 0) / kRes))};
  EXPECT_EQ(df.at(22 + o[0], 6 + o[1], 4 + o[2]), 0);
  EXPECT_EQ(df.at(-4 + o[0], -4 + o[1], -4 + o[2]), 0);
}

TEST(ClearBits, AnswerTheFieldsComparisonOnEveryBlockAndBeyond) {
  std::vector<std::array<int, 3>> cells;
  const env::Map map = randomMap(7, cells);
  const VoxelTree grid = VoxelTree::build(map.tree());
  for (double minBlock : {0.1, 0.2}) {
    const DistanceField df = DistanceField::build(grid, 1.2, minBlock);
    ASSERT_FALSE(df.empty());
    const int k = df.cellsPerBlock();
    // Beyond the field's tiles: saturated, so clear for a clearance below the saturation only.
    for (double clearance : {0.0, 0.35, 0.8, df.saturation() - 1e-9, df.saturation()}) {
      const ClearBits bits(df, clearance);
      ASSERT_FALSE(bits.empty());
      int clear = 0, blocked = 0;
      // The grid's blocks and a margin beyond the field's reach and its last tiles.
      const int margin = static_cast<int>(df.saturation() / (k * kRes)) + 2 * DistanceField::kTile;
      int hi[3];
      for (int a = 0; a < 3; ++a) hi[a] = grid.dims()[a] / k + margin;
      for (int z = -margin; z <= hi[2]; ++z) {
        for (int y = -margin; y <= hi[1]; ++y) {
          for (int x = -margin; x <= hi[0]; ++x) {
            const bool expected = df.lowerBound(x, y, z) > clearance;
            ASSERT_EQ(bits.clear(x, y, z), expected) << "block " << x << "," << y << "," << z << " k " << k;
            (expected ? clear : blocked) += 1;
          }
        }
      }
      EXPECT_GT(blocked, 0);
      if (clearance < df.saturation()) {
        EXPECT_GT(clear, 0);
      }
      EXPECT_EQ(bits.clear(1 << 20, 0, 0), clearance < df.saturation());
      EXPECT_EQ(bits.clear(0, -(1 << 20), 0), clearance < df.saturation());
      // One bit per block and shared uniform tiles: well under the field's bytes.
      EXPECT_LT(bits.memoryBytes() * 4, df.memoryBytes());
      EXPECT_LE(bits.tileCount(), df.tileCount() + 2);  // the two shared tiles and every mixed one
    }
  }
}

TEST(DistanceField, APoseJustBeyondTheBoundIsFreeForFcl) {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  occupy(*tree, 0, 0, 0);
  tree->updateInnerOccupancy();
  const env::Map map(tree, "one", "OcTree");
  const core::BoxSize box{1.5, 1.5, 0.5};
  const FclChecker fcl(map, box);
  const detail::VoxelEngine voxel(map, box);
  const ClearBits& bits = voxel.clearBits();
  ASSERT_FALSE(bits.empty());
  const double radius = 0.5 * std::sqrt(1.5 * 1.5 * 2 + 0.25);
  const int k = voxel.clearBlock();
  // Walk away from the cell along x until the centre's block clears the bounding sphere.
  double firstFree = -1;
  for (double x = 0.05; x < 4.0; x += 0.001) {
    const int b = static_cast<int>(std::floor((x - voxel.tree().boundary(0, 0)) / kRes / k));
    const int b1 = static_cast<int>(std::floor((0.05 - voxel.tree().boundary(1, 0)) / kRes / k));
    const int b2 = static_cast<int>(std::floor((0.05 - voxel.tree().boundary(2, 0)) / kRes / k));
    if (bits.clear(b, b1, b2)) {
      firstFree = x;
      break;
    }
  }
  ASSERT_GT(firstFree, 0.1 + radius);                   // never closer than the sphere allows
  EXPECT_LT(firstFree, 0.1 + radius + 2.5 * k * kRes);  // and not far beyond it
  for (double yaw : {0.0, 0.3, M_PI / 4, 1.2}) {
    for (double roll : {0.0, 0.7}) {
      const core::Pose p{firstFree, 0.05, 0.05, roll, 0.4 * roll, yaw};
      EXPECT_FALSE(fcl.collides(p));
      EXPECT_FALSE(voxel.collides(p));
    }
  }
  // Closer in, some rotation reaches the cell: the bound had to stay below the sphere there.
  EXPECT_TRUE(fcl.collides(core::Pose{0.1 + 0.74, 0.05, 0.05, 0.0, 0.0, 0.0}));
}

class BundledMap : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledMap, FreeAnswersFromTheBoundAgreeWithFcl) {
  auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/" + GetParam());
  ASSERT_TRUE(map.ok()) << map.error().describe();
  const core::BoxSize box{1.5, 1.5, 0.5};
  const FclChecker fcl(map.value(), box);
  const detail::VoxelEngine voxel(map.value(), box);
  const ClearBits& bits = voxel.clearBits();
  const VoxelTree& g = voxel.tree();
  const double k = voxel.clearBlock();
  int cleared = 0;
  for (const PoseSample& s : samplePoses(map.value(), box, 20000, 21)) {
    int b[3];
    const double p[3] = {s.pose.x, s.pose.y, s.pose.z};
    for (int a = 0; a < 3; ++a)
      b[a] = static_cast<int>(std::floor((p[a] - g.boundary(a, 0)) / g.resolution() / k));
    if (!bits.clear(b[0], b[1], b[2])) continue;
    ++cleared;
    ASSERT_FALSE(fcl.collides(s.pose)) << poseKindName(s.kind);
  }
  EXPECT_GT(cleared, 20);
}

INSTANTIATE_TEST_SUITE_P(DistanceField, BundledMap,
                         ::testing::Values("forest_gen_forest0.bt", "vox_nav_botanbot_f.bt"));

}  // namespace
}  // namespace voxbench::collision
