// Randomised agreement of the voxel checker with FCL on the bundled maps (small enough for CI).
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/pose_sampler.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {
namespace {

// FCL against the voxel checker with its own strategy and with each strategy forced (the walk
// only, the row sweeps after the upright hit maps, the row sweeps alone), and with its own strategy
// in the code for baseline x86-64 (the others take x86-64-v3's where the CPU has it).
void expectAgreement(const std::string& file, const core::BoxSize& box, std::size_t poses,
                     std::uint64_t seed) {
  auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/" + file);
  ASSERT_TRUE(map.ok()) << map.error().describe();
  const FclChecker fcl(map.value(), box);
  const VoxelChecker voxel(map.value(), box);
  VoxelChecker::Strategy walk, sweep, sweepOnly, baseline = voxel.strategy();
  sweep.uprightSweep = sweep.rotatedSweep = true;
  sweepOnly = sweep;
  sweepOnly.uprightMaps = false;
  baseline.x86v3 = false;
  const VoxelChecker forced[4] = {{map.value(), box, walk},
                                  {map.value(), box, sweep},
                                  {map.value(), box, sweepOnly},
                                  {map.value(), box, baseline}};
  const char* names[5] = {"own", "walk", "sweep", "sweepOnly", "baseline"};
  std::size_t disagreements = 0, collisions = 0;
  for (const PoseSample& s : samplePoses(map.value(), box, poses, seed)) {
    const bool expected = fcl.collides(s.pose);
    collisions += expected ? 1 : 0;
    const bool answers[5] = {voxel.collides(s.pose), forced[0].collides(s.pose), forced[1].collides(s.pose),
                             forced[2].collides(s.pose), forced[3].collides(s.pose)};
    for (int c = 0; c < 5; ++c) {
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
  EXPECT_EQ(forced[2].strategy(), sweepOnly);  // the bundled maps keep the dense bitmap the sweeps need
  EXPECT_EQ(voxel.strategy().x86v3, x86v3Available());
  EXPECT_FALSE(forced[3].strategy().x86v3);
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
    EXPECT_EQ(a.probes(), b.probes()) << file;
    EXPECT_EQ(a.probes(), expected) << file;
    // The default box's inscribed ball and cylinder decide nearly every hit the probes would find.
    EXPECT_FALSE(VoxelChecker(map.value(), {1.5, 1.5, 0.5}).probes()) << file;
  }
}

// The row sweeps are chosen from the box's size in cells: the quick-config robot on the 0.1 m
// forest map takes both (21.8 cells across), a 6 m box neither (too wide for one x-row word and
// beyond the rotated sweep's 48 cells).
TEST(Agreement, TheRowSweepsAreChosenFromTheBoxSizeInCells) {
  auto map = env::loadMap(std::string(VOXBENCH_ASSETS_DIR) + "/maps/forest_gen_forest0.bt");
  ASSERT_TRUE(map.ok()) << map.error().describe();
  const VoxelChecker robot(map.value(), {1.5, 1.5, 0.5}), big(map.value(), {6.0, 6.0, 1.0});
  EXPECT_TRUE(robot.strategy().uprightSweep);
  EXPECT_TRUE(robot.strategy().uprightMaps);  // a small map: its hit maps stay in cache
  EXPECT_TRUE(robot.strategy().rotatedSweep);
  // 30 x 30 x 5 cells: a bounding diameter of 42.7 cells, within the rotated sweep's 48; 35 x 35 x 5
  // cells (49.8) is beyond it, but the upright sweep still takes it (51.5 cells across < 57).
  const VoxelChecker mid(map.value(), {3.0, 3.0, 0.5}), wide(map.value(), {3.5, 3.5, 0.5});
  EXPECT_TRUE(mid.strategy().rotatedSweep);
  EXPECT_TRUE(wide.strategy().uprightSweep);
  EXPECT_FALSE(wide.strategy().rotatedSweep);
  EXPECT_FALSE(big.strategy().uprightSweep);
  EXPECT_FALSE(big.strategy().rotatedSweep);
}

}  // namespace
}  // namespace voxbench::collision
