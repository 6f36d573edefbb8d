// CollisionChecker::clearance(): the voxel checker's is a true lower bound on the distance from the
// box's bounding sphere to the nearest occupied cell; FCL's checker gives the default 0.
// planarClearance(): for an upright box, a lower bound on the horizontal distance from the
// footprint's circle to the cells in the box's z band (ground below it and cells above do not
// count), close to the exact distance, and 0 wherever FCL finds the box colliding at some yaw.
#include <gtest/gtest.h>

#include <algorithm>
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

// Leaves as axis-aligned boxes, for brute force.
std::vector<Leaf> occupiedLeaves(const octomap::OcTree& tree) {
  std::vector<Leaf> leaves;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    leaves.push_back({{c.x() - h, c.y() - h, c.z() - h}, {c.x() + h, c.y() + h, c.z() + h}});
  }
  return leaves;
}

void fill(octomap::OcTree& t, double x0, double y0, double z0, double x1, double y1, double z1) {
  for (double x = x0 + 0.05; x < x1; x += 0.1)
    for (double y = y0 + 0.05; y < y1; y += 0.1)
      for (double z = z0 + 0.05; z < z1; z += 0.1)
        t.updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)),
                     true);
}

// Ground (z 0..0.1) everywhere, a wall x 2.0..2.1 up to 1 m, a canopy at z 1.5..1.6 over x -3..-1, a
// post x -5.1..-5.0, y 4.0..4.1 in the band, at 0.1 m; the box 1.0 x 0.6 x 0.4 at z 0.45 spans
// z 0.25..0.65.
TEST(PlanarClearance, PositiveInTheOpenZeroNextToAWallInTheBandAndTheGroundBelowDoesNotCount) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  fill(*tree, -6, -6, 0, 6, 6, 0.1);
  fill(*tree, 2.0, -6, 0.1, 2.1, 6, 1.0);
  fill(*tree, -3, -2, 1.5, -1, 2, 1.6);
  fill(*tree, -5.1, 4.0, 0.1, -5.0, 4.1, 0.8);
  tree->updateInnerOccupancy();
  const env::Map map(tree, "ground-wall", "OcTree");
  const core::BoxSize box{1.0, 0.6, 0.4};
  const VoxelChecker voxel(map, box);
  const FclChecker fcl(map, box);
  const double footprint = 0.5 * std::hypot(1.0, 0.6);
  // In the open, 4 m from the wall's face (x 2.0), under the canopy: the exact horizontal
  // distance less the footprint's radius, within the field's rounding (a bin's diagonal, 0.07 m).
  const core::Pose open{-2.0, 0.0, 0.45, 0.0, 0.0, 0.3};
  ASSERT_FALSE(fcl.collides(open));
  EXPECT_LE(voxel.planarClearance(open), 4.0 - footprint);
  EXPECT_GE(voxel.planarClearance(open), 4.0 - footprint - 0.075);
  // The bounding sphere (radius 0.62) reaches the ground 0.35 m below the centre: no sphere clearance.
  EXPECT_EQ(voxel.clearance(open), 0.0);
  // Towards the wall the clearance shrinks with the distance, and is 0 where the footprint's circle
  // reaches the wall.
  const double near = voxel.planarClearance({1.2, 0.0, 0.45, 0.0, 0.0, 0.0});
  EXPECT_GT(near, 0.0);
  EXPECT_LE(near, 0.8 - footprint);
  EXPECT_EQ(voxel.planarClearance({1.5, 0.0, 0.45, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_EQ(voxel.planarClearance({2.05, 0.0, 0.45, 0.0, 0.0, 0.0}), 0.0);
  // The post counts (it reaches into the band) and the canopy does not.
  EXPECT_LE(voxel.planarClearance({-5.05, 2.05, 0.45, 0.0, 0.0, 0.0}), 1.95 - footprint);
  EXPECT_GT(voxel.planarClearance({-5.05, 2.05, 0.45, 0.0, 0.0, 0.0}), 1.95 - footprint - 0.075);
  EXPECT_EQ(voxel.planarClearance({-5.05, 3.5, 0.45, 0.0, 0.0, 0.0}), 0.0);
  // A tilted box gets the sphere's bound; FCL's checker gives the sphere's default for both.
  const core::Pose tilted{-2.0, 0.0, 0.45, 0.1, 0.0, 0.0};
  EXPECT_EQ(voxel.planarClearance(tilted), voxel.clearance(tilted));
  EXPECT_EQ(fcl.planarClearance(open), 0.0);
  // Beyond the map the distance to the occupied rectangle (x, y -6..6) bounds it.
  EXPECT_GE(voxel.planarClearance({-20.0, 0.0, 0.45, 0.0, 0.0, 0.0}), 14.0 - footprint - 1e-3);
  EXPECT_EQ(voxel.planarClearance({std::nan(""), 0.0, 0.45, 0.0, 0.0, 0.0}), 0.0);

  // Lowered until the box's bottom meets the ground (z 0.3: bottom 0.1), the ground is in the band.
  EXPECT_EQ(voxel.planarClearance({-2.0, 0.0, 0.3, 0.0, 0.0, 0.0}), 0.0);
  EXPECT_TRUE(fcl.collides({-2.0, 0.0, 0.3, 0.0, 0.0, 0.0}));
  EXPECT_GT(voxel.planarClearance({-2.0, 0.0, 0.301, 0.0, 0.0, 0.0}), 3.0);

  // Sound against brute force and FCL: at heights around the ground's and the band's edges, a
  // positive clearance c means every band cell is at least c + the footprint's radius away
  // horizontally, and the box at any yaw, centred within c, is free.
  const std::vector<Leaf> leaves = occupiedLeaves(*tree);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-7.0, 7.0), angle(-M_PI, M_PI), unit(0.0, 1.0);
  const double heights[] = {0.3, 0.3 + 1e-9, 0.30001, 0.45, 0.9, 1.25, 1.3};
  int positive = 0, zero = 0;
  for (int i = 0; i < 3000; ++i) {
    const double z = heights[i % 7];
    const core::Pose p{xy(rng), xy(rng), z, 0.0, 0.0, angle(rng)};
    const double c = voxel.planarClearance(p);
    ASSERT_GE(c, 0.0);
    if (c == 0.0) {
      ++zero;
      continue;
    }
    ++positive;
    double nearest = std::numeric_limits<double>::infinity();
    for (const Leaf& leaf : leaves) {
      if (leaf.hi[2] < z - 0.2 || leaf.lo[2] > z + 0.2) continue;
      const double q[3] = {p.x, p.y, std::clamp(z, leaf.lo[2], leaf.hi[2])};
      nearest = std::min(nearest, distanceTo(leaf, q));
    }
    ASSERT_GE(nearest, c + footprint) << p.x << "," << p.y << "," << z << ": planar clearance " << c;
    const double r = c * unit(rng), a = angle(rng);
    const core::Pose moved{p.x + r * std::cos(a), p.y + r * std::sin(a), z, 0.0, 0.0, angle(rng)};
    ASSERT_FALSE(fcl.collides(moved)) << moved.x << "," << moved.y << "," << z << " within " << c;
  }
  EXPECT_GT(positive, 1000);
  EXPECT_GT(zero, 300);
  EXPECT_GT(voxel.report().planarBytes, 0u);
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
