// CollisionChecker::clearance(): the voxel checker's is a true lower bound on the distance from the
// box's bounding sphere to the nearest occupied cell; FCL's checker gives the default 0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <octomap/OcTree.h>

#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {
namespace {

struct Leaf {
  double lo[3], hi[3];
};

// Distance from point p to the closed box of `leaf`.
double distanceTo(const Leaf& leaf, const double p[3]) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double g = p[a] < leaf.lo[a] ? leaf.lo[a] - p[a] : (p[a] > leaf.hi[a] ? p[a] - leaf.hi[a] : 0.0);
    d2 += g * g;
  }
  return std::sqrt(d2);
}

// Scattered cells and a few solid clusters (pruned into coarse leaves) in a 20 x 20 x 4 m region:
// every occupied leaf of the octree, brute force, lies at least clearance + the bounding radius
// from the centre, and FCL finds the box free there whatever its rotation.
TEST(Clearance, IsALowerBoundOnTheDistanceFromTheBoundingSphereToTheNearestOccupiedCell) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> x(0.0, 20.0), z(0.0, 4.0), angle(-M_PI, M_PI);
  for (int i = 0; i < 250; ++i) {
    tree->updateNode(
        octomap::point3d(static_cast<float>(x(rng)), static_cast<float>(x(rng)), static_cast<float>(z(rng))),
        true);
  }
  for (int c = 0; c < 4; ++c) {
    const double cx = x(rng), cy = x(rng);
    for (double dx = 0.05; dx < 0.8; dx += 0.1) {
      for (double dy = 0.05; dy < 0.8; dy += 0.1) {
        for (double dz = 0.05; dz < 0.8; dz += 0.1)
          tree->updateNode(octomap::point3d(static_cast<float>(cx + dx), static_cast<float>(cy + dy),
                                            static_cast<float>(dz)),
                           true);
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  std::vector<Leaf> leaves;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    leaves.push_back({{c.x() - h, c.y() - h, c.z() - h}, {c.x() + h, c.y() + h, c.z() + h}});
  }
  const env::Map map(tree, "scattered", "OcTree");
  const core::BoxSize box{1.0, 0.6, 0.4};
  const VoxelChecker voxel(map, box);
  const FclChecker fcl(map, box);
  const double radius = 0.5 * std::sqrt(1.0 + 0.36 + 0.16);
  std::uniform_real_distribution<double> px(-2.0, 22.0), pz(-1.0, 5.0);
  int positive = 0, zero = 0;
  for (int i = 0; i < 4000; ++i) {
    const core::Pose pose{px(rng), px(rng), pz(rng), angle(rng), angle(rng) / 2, angle(rng)};
    const double c = voxel.clearance(pose);
    ASSERT_GE(c, 0.0);
    if (c == 0.0) {
      ++zero;
      continue;
    }
    ++positive;
    const double p[3] = {pose.x, pose.y, pose.z};
    double nearest = std::numeric_limits<double>::infinity();
    for (const Leaf& leaf : leaves) nearest = std::min(nearest, distanceTo(leaf, p));
    ASSERT_GE(nearest, c + radius) << pose.x << "," << pose.y << "," << pose.z << ": clearance " << c;
    ASSERT_FALSE(fcl.collides(pose));
  }
  EXPECT_GT(positive, 400);  // the bound says something in open space
  EXPECT_GT(zero, 40);       // and nothing next to the cells
  EXPECT_EQ(voxel.clearance(core::Pose{std::nan(""), 1.0, 1.0, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_EQ(fcl.clearance(core::Pose{1.0, 1.0, 1.0, 0.0, 0.0, 0.0}), 0.0);
}

// The clearance field's memory is part of the checker's.
TEST(Clearance, TheFieldIsKeptAndCounted) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  tree->updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  tree->updateInnerOccupancy();
  const env::Map map(tree, "one", "OcTree");
  const VoxelChecker voxel(map, {1.0, 1.0, 1.0});
  const VoxelCheckerReport r = voxel.report();
  EXPECT_GT(r.distanceFieldBytes, 0u);
  EXPECT_GE(voxel.memoryBytes(), r.treeBytes + r.clearBitsBytes + r.distanceFieldBytes);
  EXPECT_GT(voxel.clearance(core::Pose{3.0, 0.05, 0.05, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_EQ(voxel.clearance(core::Pose{0.3, 0.05, 0.05, 0.0, 0.0, 0.0}), 0.0);
}

}  // namespace
}  // namespace voxbench::collision
