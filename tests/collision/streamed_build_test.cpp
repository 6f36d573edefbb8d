// The voxel checker built from a .bt file's leaves alone (LoadOptions::keepTree false, no OcTree)
// is the checker built from the tree: the same cells, the same structures, the same answers, and
// FCL's.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <random>

#include "../support/synthetic_map.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/tools/pose_sampler.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"
#include "voxel/voxel_tree.hpp"

namespace voxbench::collision {
namespace {
namespace fs = std::filesystem;

const fs::path kMaps = fs::path(VOXBENCH_ASSETS_DIR) / "maps";

env::Map load(const fs::path& path, bool keepTree) {
  env::LoadOptions o;
  o.keepTree = keepTree;
  auto map = env::loadMap(path, o);
  EXPECT_TRUE(map.ok()) << map.error().describe();
  return std::move(map.value());
}

void expectSameChecker(const fs::path& path, const core::BoxSize& box, std::size_t poses) {
  SCOPED_TRACE(path.string());
  const env::Map tree = load(path, true);
  const env::Map leaves = load(path, false);
  ASSERT_FALSE(leaves.hasTree());

  // Cell by cell.
  const VoxelTree a = VoxelTree::build(tree.tree());
  const VoxelTree b = VoxelTree::build(*leaves.heldLeaves());
  ASSERT_EQ(a.dims(), b.dims());
  ASSERT_EQ(a.keyOrigin(), b.keyOrigin());
  EXPECT_EQ(a.occupiedCells(), b.occupiedCells());
  EXPECT_EQ(a.memoryBytes(), b.memoryBytes());
  std::size_t occupied = 0;
  for (int k = 0; k < a.dims()[2]; ++k) {
    for (int j = 0; j < a.dims()[1]; ++j) {
      for (int i = 0; i < a.dims()[0]; ++i) {
        const bool x = a.occupied(i, j, k);
        ASSERT_EQ(x, b.occupied(i, j, k)) << i << ", " << j << ", " << k;
        occupied += x ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(occupied, a.occupiedCells());
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i <= a.dims()[static_cast<std::size_t>(axis)]; ++i) {
      ASSERT_EQ(a.boundary(axis, i), b.boundary(axis, i)) << "axis " << axis << " face " << i;
    }
  }

  // Pose by pose, with FCL on the tree.
  const VoxelChecker fromTree(tree, box);
  const VoxelChecker fromLeaves(leaves, box);
  EXPECT_EQ(fromTree.strategy(), fromLeaves.strategy());
  EXPECT_EQ(fromTree.memoryBytes(), fromLeaves.memoryBytes());
  const FclChecker fcl(tree, box);
  std::size_t differ = 0, disagree = 0, hits = 0;
  for (const PoseSample& s : samplePoses(tree, box, poses, 11)) {
    const bool t = fromTree.collides(s.pose), l = fromLeaves.collides(s.pose);
    differ += t != l ? 1 : 0;
    disagree += l != fcl.collides(s.pose) ? 1 : 0;
    hits += l ? 1 : 0;
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(disagree, 0u);
  EXPECT_GT(hits, poses / 20);
  EXPECT_LT(hits, poses);
}

TEST(StreamedBuild, TheBundledMapsGiveTheSameCheckerWithoutTheirTree) {
  expectSameChecker(kMaps / "forest_gen_forest0.bt", {1.5, 1.5, 0.5}, 4000);
  expectSameChecker(kMaps / "vox_nav_botanbot_f.bt", {0.9, 0.6, 0.4}, 4000);
  expectSameChecker(kMaps / "paper_world.bt", {1.5, 1.5, 0.5}, 4000);
}

TEST(StreamedBuild, ASyntheticMapWithPrunedAndScatteredLeavesGivesTheSameChecker) {
  testing::TempDir dir;
  octomap::OcTree tree(0.1);
  testing::fillBox(tree, 0, 0, 0, 1.6, 1.6, 0.8);   // pruned into coarse leaves
  testing::fillBox(tree, -2, -1, 0, -1.9, 1, 1.5);  // a thin wall
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 3000; ++n) {
    tree.updateNode(octomap::point3d(float(u(rng)), float(u(rng)), float(u(rng) / 2 + 1)), n % 4 != 0);
  }
  tree.updateInnerOccupancy();
  tree.prune();
  expectSameChecker(testing::writeBt(tree, dir / "mixed.bt"), {0.6, 0.4, 0.3}, 4000);
}

TEST(StreamedBuild, TheFclCheckerOnAMapWithoutItsTreeIsAClearError) {
  const env::Map leaves = load(kMaps / "forest_gen_forest0.bt", false);
  auto fcl = makeChecker("fcl", leaves, {1, 1, 1});
  ASSERT_FALSE(fcl.ok());
  EXPECT_NE(fcl.error().message.find("forest_gen_forest0.bt: the fcl checker needs the map's OcTree"),
            std::string::npos)
      << fcl.error().message;
  EXPECT_TRUE(makeChecker("voxel", leaves, {1, 1, 1}).ok());
}

TEST(VoxelBuildBounds, ABoxOfTooManyCellsOrABuildBeyondTheMemoryLimitIsRefusedBeforeBuilding) {
  const env::Map map = load(kMaps / "forest_gen_forest0.bt", false);  // 0.1 m cells
  EXPECT_TRUE(checkVoxelBuild(map, {1.5, 1.5, 0.5}).ok());
  const auto wide = checkVoxelBuild(map, {150, 150, 1});
  ASSERT_FALSE(wide.ok());
  EXPECT_NE(wide.error().message.find("spans 2121.34 cells of 0.1 m across its diagonal, more than 2048"),
            std::string::npos)
      << wide.error().message;
  auto viaFactory = makeChecker("voxel", map, {150, 150, 1});
  ASSERT_FALSE(viaFactory.ok());
  EXPECT_NE(viaFactory.error().message.find("more than 2048"), std::string::npos);

  const auto memory = checkVoxelBuild(map, {1, 1, 1}, std::size_t{32} << 20);
  ASSERT_FALSE(memory.ok());
  EXPECT_NE(memory.error().message.find("the voxel checker for its 79378 occupied leaves needs about 65 MiB, "
                                        "more than the 32 MiB allowed"),
            std::string::npos)
      << memory.error().message;
}

}  // namespace
}  // namespace voxbench::collision
