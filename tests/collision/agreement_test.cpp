// Randomised agreement of the voxel checker with FCL on the bundled maps (small enough for CI).
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <utility>

#include <octomap/OcTree.h>

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/tools/pose_sampler.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {
namespace {

// FCL against the voxel checker with its own strategy (on a slab, the flat forms of both sweeps)
// and with each strategy forced (the walk only, the row sweeps after the upright hit maps, the row
// sweeps alone, the cells by column in place of the walk, the flat sweep for rotated boxes where
// the map is a slab, with the upright sweep in its usual form), and with its own strategy in the
// code for baseline x86-64 (the others take x86-64-v3's where the CPU has it).
void expectAgreement(const env::Map& map, const core::BoxSize& box, std::size_t poses, std::uint64_t seed) {
  const FclChecker fcl(map, box);
  const VoxelChecker voxel(map, box);
  // Code::kX86V3 is what a checker runs where the CPU has it.
  const Code code = x86v3Available() ? Code::kX86V3 : Code::kBaseline;
  const VoxelStrategy walk{.code = code};
  const VoxelStrategy sweep{.yawOnly = YawOnlyPath::kSweep, .rotated = RotatedPath::kSweep, .code = code};
  const VoxelStrategy sweepOnly{.yawOnly = YawOnlyPath::kSweep,
                                .rotated = RotatedPath::kSweep,
                                .uprightMaps = UprightMaps::kSkipped,
                                .code = code};
  const VoxelStrategy columns{.fallback = Fallback::kColumns, .code = code};
  const VoxelStrategy flat{.yawOnly = YawOnlyPath::kSweep, .rotated = RotatedPath::kFlatSweep, .code = code};
  VoxelStrategy baseline = voxel.strategy();
  baseline.code = Code::kBaseline;
  const VoxelChecker forced[6] = {{map, box, walk},    {map, box, sweep}, {map, box, sweepOnly},
                                  {map, box, columns}, {map, box, flat},  {map, box, baseline}};
  const char* names[7] = {"own", "walk", "sweep", "sweepOnly", "columns", "flat", "baseline"};
  std::size_t disagreements = 0, collisions = 0;
  for (const PoseSample& s : samplePoses(map, box, poses, seed)) {
    const bool expected = fcl.collides(s.pose);
    collisions += expected ? 1 : 0;
    const bool answers[7] = {voxel.collides(s.pose),     forced[0].collides(s.pose),
                             forced[1].collides(s.pose), forced[2].collides(s.pose),
                             forced[3].collides(s.pose), forced[4].collides(s.pose),
                             forced[5].collides(s.pose)};
    for (int c = 0; c < 7; ++c) {
      if (answers[c] != expected && ++disagreements <= 5) {
        ADD_FAILURE() << names[c] << ": " << poseKindName(s.kind) << " pose " << s.pose.x << "," << s.pose.y
                      << "," << s.pose.z << "," << s.pose.roll << "," << s.pose.pitch << "," << s.pose.yaw
                      << ": fcl says " << expected;
      }
    }
  }
  EXPECT_EQ(disagreements, 0u);
  EXPECT_GT(collisions, poses / 10);  // the sample exercises both answers
  EXPECT_LT(collisions, poses);
  EXPECT_EQ(forced[2].strategy(), sweepOnly);  // the maps here keep the dense bitmap the sweeps need
  EXPECT_EQ(forced[3].strategy(), columns);
  EXPECT_EQ(forced[4].strategy().rotated == RotatedPath::kFlatSweep, voxel.report().flatColumns);  // a slab's
  EXPECT_EQ(voxel.strategy().code, code);
  EXPECT_EQ(forced[5].strategy().code, Code::kBaseline);
}

void expectAgreement(const std::string& file, const core::BoxSize& box, std::size_t poses,
                     std::uint64_t seed) {
  auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/" + file);
  ASSERT_TRUE(map.ok()) << map.error().describe();
  expectAgreement(map.value(), box, poses, seed);
}

TEST(Agreement, VoxelCheckerAnswersLikeFclOnTwentyThousandForestPoses) {
  expectAgreement("forest_gen_forest0.bt", {1.5, 1.5, 0.5}, 20000, 11);
}

TEST(Agreement, VoxelCheckerAnswersLikeFclForALongThinBoxOnTheBotanbotMap) {
  expectAgreement("vox_nav_botanbot_f.bt", {4.0, 0.4, 0.4}, 10000, 12);
}

TEST(Agreement, VoxelCheckerAnswersLikeFclForABoxThatHoldsWholeBlocksOnTheForestMap) {
  expectAgreement("forest_gen_forest0.bt", {3.0, 2.0, 1.2}, 10000, 13);
}

// 70 cells tall: the forced rotated sweep reads up to 10 brick rows along y and z (the row word
// limits only x), and leaves the rotations wider than that along x to the walk.
TEST(Agreement, VoxelCheckerAnswersLikeFclForATallMastOnTheForestMap) {
  expectAgreement("forest_gen_forest0.bt", {0.4, 0.4, 7.0}, 6000, 15);
}

TEST(Agreement, VoxelCheckerAnswersLikeFclForAThinPoleThatProbesTheForestMap) {
  expectAgreement("forest_gen_forest0.bt", {0.2, 0.2, 2.0}, 10000, 14);
}

// A sparse scan at 5 cm, as a laser scan thinned to 20 cm gives: walls, a floor and posts whose
// cells lie 4 cells apart, at most one in a block of 4^3 (the factory map's kind). The checker
// reads them by column; it answers as FCL does, as every other strategy does.
TEST(Agreement, VoxelCheckerAnswersLikeFclOnASparseScanWhoseCellsItReadsByColumn) {
  auto tree = std::make_shared<octomap::OcTree>(0.05);
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> jitter(0, 3);
  auto occupy = [&](int i, int j, int k) {  // one cell in block (i, j, k), anywhere in it
    const octomap::point3d p(static_cast<float>((4 * i + jitter(rng) + 0.5) * 0.05),
                             static_cast<float>((4 * j + jitter(rng) + 0.5) * 0.05),
                             static_cast<float>((4 * k + jitter(rng) + 0.5) * 0.05));
    tree->updateNode(p, true);
  };
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 40; ++j) occupy(i, j, 0);  // the floor, 12 x 8 m
    for (int k = 1; k < 12; ++k) {
      occupy(i, 0, k);  // two walls, 2.4 m tall
      if (i < 40) occupy(0, i, k);
    }
  }
  for (int post = 0; post < 6; ++post) {
    for (int k = 1; k < 8; ++k) occupy(10 + 8 * post, 20, k);
  }
  const env::Map map(tree, "sparse scan", "OcTree");
  const core::BoxSize box{1.5, 1.5, 0.5};
  const VoxelChecker voxel(map, box);
  const VoxelCheckerReport r = voxel.report();
  // One cell a block, but where the walls meet.
  ASSERT_LT(static_cast<double>(r.occupiedCells), 1.01 * static_cast<double>(r.blocks));
  EXPECT_EQ(voxel.strategy().fallback, Fallback::kColumns);
  EXPECT_GT(r.columnsBytes, 0u);
  // A small map: it keeps the dense bitmap, the row sweeps take the box first, and the upright hit
  // maps stay in cache (the forced strategies below read the columns without them).
  EXPECT_TRUE(r.denseBitmap);
  EXPECT_EQ(voxel.strategy().yawOnly, YawOnlyPath::kSweep);
  EXPECT_EQ(voxel.strategy().uprightMaps, UprightMaps::kAsked);
  expectAgreement(map, box, 20000, 22);
  expectAgreement(map, {3.0, 0.4, 0.4}, 10000, 23);  // a long thin box, across many columns
}

// A 2D scan's map at 5 cm, 10 layers high (nav2's kind): walls of every height from a few cells to
// the whole slab, with gaps, and posts. It is no higher than two bricks, so rotated boxes take the
// flat sweep, which classifies the cells of the tall cells a box may touch; it answers as FCL does,
// as every other strategy does.
TEST(Agreement, VoxelCheckerAnswersLikeFclOnASlabWhoseLayersTheFlatSweepTakesAsOne) {
  auto tree = std::make_shared<octomap::OcTree>(0.05);
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<int> height(3, 10), gap(0, 9);
  auto occupy = [&](int i, int j, int k) {
    tree->updateNode(
        octomap::point3d(static_cast<float>((i + 0.5) * 0.05), static_cast<float>((j + 0.5) * 0.05),
                         static_cast<float>((k + 0.5) * 0.05)),
        true);
  };
  for (int i = 0; i < 160; ++i) {
    const int h = height(rng);
    for (int k = 0; k < h; ++k) {
      if (gap(rng) != 0) occupy(i, 0, k);                 // a wall along x, 8 m, with holes
      if (i < 120 && gap(rng) != 0) occupy(0, i, k);      // and one along y, 6 m
      if (i >= 40 && i < 100) occupy(i, 60 + i / 10, k);  // a slanted one in the middle
    }
  }
  for (int post = 0; post < 8; ++post) {
    for (int k = 0; k < 10; k += 1 + post % 3) occupy(20 + 16 * post, 30 + 7 * (post % 4), k);
  }
  const env::Map map(tree, "slab scan", "OcTree");
  const core::BoxSize box{1.5, 1.5, 0.5};
  const VoxelChecker voxel(map, box);
  const VoxelCheckerReport r = voxel.report();
  ASSERT_TRUE(r.denseBitmap);
  EXPECT_LE(r.denseLayers, 16);
  EXPECT_TRUE(r.flatColumns);
  EXPECT_EQ(voxel.strategy().rotated, RotatedPath::kFlatSweep);
  EXPECT_EQ(voxel.strategy().yawOnly, YawOnlyPath::kFlatSweep);
  expectAgreement(map, box, 20000, 32);
  expectAgreement(map, {3.0, 0.4, 0.4}, 10000, 33);  // a long thin box, through the walls' holes
  expectAgreement(map, {0.6, 0.6, 0.1}, 10000, 34);  // thinner than a layer's pair
}

// The bundled maps are taller than two bricks: they keep no flat columns.
TEST(Agreement, TallMapsKeepNoFlatColumnsAndTheirRotatedBoxesTakeTheRotatedSweep) {
  auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/forest_gen_forest0.bt");
  ASSERT_TRUE(map.ok()) << map.error().describe();
  const VoxelChecker voxel(map.value(), {1.5, 1.5, 0.5});
  EXPECT_GT(voxel.report().denseLayers, 16);
  EXPECT_FALSE(voxel.report().flatColumns);
  EXPECT_EQ(voxel.strategy().rotated, RotatedPath::kSweep);
  EXPECT_EQ(voxel.strategy().yawOnly, YawOnlyPath::kSweep);
}

// The checker decides per map and box whether probing points inside the box pays after the
// inscribed shapes; the decision is the same on every build, and the agreement tests above cover
// both (the pole on the forest map probes, every other case does not).
TEST(Agreement, TheProbeChoiceIsMadeTheSameWayEveryTimeAndDiffersBetweenTheBundledMaps) {
  const core::BoxSize pole{0.2, 0.2, 2.0};
  for (const auto& [file, expected] : {std::pair<std::string, bool>{"forest_gen_forest0.bt", true},
                                       std::pair<std::string, bool>{"vox_nav_botanbot_f.bt", false}}) {
    auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/" + file);
    ASSERT_TRUE(map.ok()) << map.error().describe();
    const VoxelChecker a(map.value(), pole), b(map.value(), pole);
    EXPECT_EQ(a.report().probes, b.report().probes) << file;
    EXPECT_EQ(a.report().probes, expected) << file;
    // The default box's inscribed ball and cylinder decide nearly every hit the probes would find.
    EXPECT_FALSE(VoxelChecker(map.value(), {1.5, 1.5, 0.5}).report().probes) << file;
  }
}

// The row sweeps are chosen from the box's size in cells: the quick-config robot on the 0.1 m
// forest map takes both (21.8 cells across), a 6 m box neither (too wide for one x-row word and
// beyond the rotated sweep's 48 cells).
TEST(Agreement, TheRowSweepsAreChosenFromTheBoxSizeInCells) {
  auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/forest_gen_forest0.bt");
  ASSERT_TRUE(map.ok()) << map.error().describe();
  const VoxelChecker robot(map.value(), {1.5, 1.5, 0.5}), big(map.value(), {6.0, 6.0, 1.0});
  EXPECT_EQ(robot.strategy().yawOnly, YawOnlyPath::kSweep);
  EXPECT_EQ(robot.strategy().uprightMaps, UprightMaps::kAsked);  // a small map: its hit maps stay in cache
  EXPECT_EQ(robot.strategy().rotated, RotatedPath::kSweep);
  // 30 x 30 x 5 cells: a bounding diameter of 42.7 cells, within the rotated sweep's 48; 35 x 35 x 5
  // cells (49.8) is beyond it, but the upright sweep still takes it (51.5 cells across < 57).
  const VoxelChecker mid(map.value(), {3.0, 3.0, 0.5}), wide(map.value(), {3.5, 3.5, 0.5});
  EXPECT_EQ(mid.strategy().rotated, RotatedPath::kSweep);
  EXPECT_EQ(wide.strategy().yawOnly, YawOnlyPath::kSweep);
  EXPECT_EQ(wide.strategy().rotated, RotatedPath::kWalk);
  EXPECT_EQ(big.strategy().yawOnly, YawOnlyPath::kWalk);
  EXPECT_EQ(big.strategy().rotated, RotatedPath::kWalk);
}

}  // namespace
}  // namespace voxbench::collision
