// env: the 2.5D elevation map of a hand-built map, cell by cell, with holes flagged.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "voxbench/env/elevation.hpp"

namespace voxbench {
namespace {

void occupy(octomap::OcTree& t, int i, int j, int k) {
  const double r = t.getResolution();
  t.updateNode(octomap::point3d(float((i + 0.5) * r), float((j + 0.5) * r), float((k + 0.5) * r)), true);
}

TEST(Elevation, AHandBuiltMapIsRightCellByCell) {
  octomap::OcTree tree(0.1);
  // Columns i, j in [0, 6) x [0, 4): the ground's top cell at k = i (a staircase), one cell thick.
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) occupy(tree, i, j, i);
  // Column (2, 1): a tree crown above a gap does not count; a thicker ground does.
  occupy(tree, 2, 1, 6);
  occupy(tree, 2, 1, 7);
  occupy(tree, 3, 2, 4);
  occupy(tree, 3, 2, 5);
  // Column (4, 3): a free cell on top of the ground, not ground.
  tree.updateNode(octomap::point3d(0.45f, 0.35f, 0.55f), false);
  // A full 2 x 2 x 2 block, pruned into one leaf, at columns 6..7 x 0..1, cells 0..1.
  for (int i = 6; i < 8; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) occupy(tree, i, j, k);
  tree.updateInnerOccupancy();
  tree.prune();
  // A hole at (1, 3), and columns (6..7, 2..3) never observed.
  tree.deleteNode(octomap::point3d(0.15f, 0.35f, 0.15f));

  const auto e = env::ElevationMap::build(tree, 0.0, 0.0, 0.79, 0.39);
  ASSERT_EQ(e.cellsX(), 8);
  ASSERT_EQ(e.cellsY(), 4);
  EXPECT_DOUBLE_EQ(e.resolution(), 0.1);
  std::size_t holes = 0;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 8; ++i) {
      double want = (i + 1) * 0.1;
      if (i == 3 && j == 2) want = 0.6;
      if (i >= 6) want = j < 2 ? 0.2 : -1;
      if (i == 1 && j == 3) want = -1;
      if (want < 0) {
        EXPECT_TRUE(std::isnan(e.at(i, j))) << i << ", " << j;
        EXPECT_FALSE(e.heightAt(e.centreX(i), e.centreY(j)));
        ++holes;
      } else {
        EXPECT_NEAR(e.at(i, j), want, 1e-5) << i << ", " << j;
        ASSERT_TRUE(e.heightAt(e.centreX(i), e.centreY(j)));
      }
    }
  }
  EXPECT_EQ(e.holes(), holes);
  EXPECT_FALSE(e.heightAt(-0.05, 0.05)) << "outside the grid";
}

TEST(Elevation, NegativeCoordinatesAlignWithTheTreesColumns) {
  octomap::OcTree tree(0.2);
  occupy(tree, -3, -2, -4);
  const auto e = env::ElevationMap::build(tree, -1.0, -1.0, 0.0, 0.0);
  int i = 0, j = 0;
  ASSERT_TRUE(e.cellOf(-0.5, -0.3, i, j));
  EXPECT_NEAR(e.at(i, j), -0.6, 1e-5);
  EXPECT_EQ(e.holes(), static_cast<std::size_t>(e.cellsX() * e.cellsY() - 1));
}

}  // namespace
}  // namespace voxbench
