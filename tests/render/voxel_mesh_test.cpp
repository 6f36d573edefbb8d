#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>

#include "voxbench/render/scene.hpp"
#include "voxbench/render/voxel_mesh.hpp"

namespace voxbench::render {
namespace {

// Marks the finest cell containing (x, y, z) occupied.
void occupy(octomap::OcTree& tree, double x, double y, double z) {
  tree.updateNode(x, y, z, true);
}

// Fills an n^3 block of cells starting at cell-aligned corner c (cells of size res).
void occupyBlock(octomap::OcTree& tree, octomap::point3d c, int n) {
  const double r = tree.getResolution();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        occupy(tree, c.x() + (i + 0.5) * r, c.y() + (j + 0.5) * r, c.z() + (k + 0.5) * r);
}

TEST(VoxelMesh, AnEmptyTreeGivesAnEmptyMesh) {
  octomap::OcTree tree(0.1);
  auto mesh = buildVoxelMesh(tree);
  ASSERT_TRUE(mesh);
  EXPECT_TRUE(mesh->empty());
}

TEST(VoxelMesh, OneVoxelHasSixFacesAndTwelveTriangles) {
  octomap::OcTree tree(0.1);
  occupy(tree, 0.05, 0.05, 0.05);
  auto mesh = buildVoxelMesh(tree);
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->exposedFaces, 6u);
  EXPECT_EQ(mesh->triangleCount(), 12u);
  EXPECT_NEAR(mesh->bounds.min.x, 0.0, 1e-9);
  EXPECT_NEAR(mesh->bounds.max.z, 0.1, 1e-9);
}

TEST(VoxelMesh, TwoNeighboursShareNoInternalFace) {
  octomap::OcTree tree(0.1);
  occupy(tree, 0.05, 0.05, 0.05);
  occupy(tree, 0.15, 0.05, 0.05);
  VoxelMeshOptions noMerge;
  noMerge.mergeFaces = false;
  auto culled = buildVoxelMesh(tree, noMerge);
  ASSERT_TRUE(culled);
  EXPECT_EQ(culled->exposedFaces, 10u);
  EXPECT_EQ(culled->quadCount(), 10u);
  auto merged = buildVoxelMesh(tree);
  EXPECT_EQ(merged->quadCount(), 6u);  // the four long sides merge
}

TEST(VoxelMesh, NeighboursAcrossBlockBordersAreCulled) {
  octomap::OcTree tree(0.1);
  // Cells at x = -0.05 and 0.05 straddle the key origin, which is a 16-cell block border.
  occupy(tree, -0.05, 0.05, 0.05);
  occupy(tree, 0.05, 0.05, 0.05);
  VoxelMeshOptions noMerge;
  noMerge.mergeFaces = false;
  EXPECT_EQ(buildVoxelMesh(tree, noMerge)->exposedFaces, 10u);
}

TEST(VoxelMesh, NormalsPointOutwardsAndWindingIsCounterClockwise) {
  octomap::OcTree tree(0.1);
  occupy(tree, 0.05, 0.05, 0.05);
  auto mesh = buildVoxelMesh(tree);
  ASSERT_EQ(mesh->quadCount(), 6u);
  std::array<int, kFaceDirections> seen{};
  for (const VoxelQuad& q : mesh->quads) {
    ++seen[q.direction()];
    const auto c = quadCorners(*mesh, q);
    const core::Vec3 n = faceNormal(q.direction());
    for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      const core::Vec3 &a = c[tri[0]], &b = c[tri[1]], &d = c[tri[2]];
      const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
      const double vx = d.x - a.x, vy = d.y - a.y, vz = d.z - a.z;
      const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      EXPECT_NEAR(nx * n.x + ny * n.y + nz * n.z, 0.01, 1e-9) << "direction " << q.direction();
    }
    // Outward: the face lies on the side of the voxel its normal points to.
    for (const core::Vec3& p : c) {
      EXPECT_NEAR((p.x - 0.05) * n.x + (p.y - 0.05) * n.y + (p.z - 0.05) * n.z, 0.05, 1e-9);
    }
  }
  EXPECT_EQ(seen, (std::array<int, kFaceDirections>{1, 1, 1, 1, 1, 1}));
}

TEST(VoxelMesh, QuadsAreGroupedByDirectionAndChunk) {
  octomap::OcTree tree(0.1);
  // Two cells 10 m apart fall into different 32^3-cell chunks.
  occupy(tree, 0.05, 0.05, 0.05);
  occupy(tree, 10.05, 0.05, 0.05);
  auto mesh = buildVoxelMesh(tree);
  ASSERT_EQ(mesh->chunks.size(), 2u);
  std::size_t total = 0;
  for (const VoxelChunk& chunk : mesh->chunks) {
    EXPECT_NEAR(chunk.bounds.size().x, 0.1, 1e-9);
    for (int d = 0; d < kFaceDirections; ++d) {
      ASSERT_EQ(chunk.count[d], 1u);
      const VoxelQuad& q = mesh->quads[chunk.first[d]];
      EXPECT_EQ(q.direction(), d);
      const auto c = quadCorners(*mesh, q);
      EXPECT_TRUE(chunk.bounds.contains(c[0]) && chunk.bounds.contains(c[2]));
      total += chunk.count[d];
    }
  }
  EXPECT_EQ(total, mesh->quadCount());
  // Direction-major: all +x quads come before all -x quads.
  EXPECT_LT(mesh->chunks[1].first[kPosX], mesh->chunks[0].first[kNegX]);
}

TEST(VoxelMesh, APrunedCoarseLeafIsMeshedAsItsFullCube) {
  octomap::OcTree tree(0.1);
  occupyBlock(tree, {0.0f, 0.0f, 0.0f}, 4);  // 4^3 identical cells prune into one depth-14 leaf
  tree.prune();
  std::size_t leaves = 0, coarse = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it, ++leaves) coarse += it.getDepth() < 16;
  ASSERT_EQ(leaves, 1u);
  ASSERT_EQ(coarse, 1u);
  auto mesh = buildVoxelMesh(tree);
  EXPECT_EQ(mesh->cells, 64u);
  EXPECT_EQ(mesh->exposedFaces, 6u * 16u);
  EXPECT_EQ(mesh->quadCount(), 6u);
  EXPECT_NEAR(mesh->bounds.max.x, 0.4, 1e-6);
  EXPECT_NEAR(mesh->bounds.max.z, 0.4, 1e-6);
}

TEST(VoxelMesh, ACoarseLeafCullsTheFaceItSharesWithASmallNeighbour) {
  octomap::OcTree tree(0.1);
  occupyBlock(tree, {0.0f, 0.0f, 0.0f}, 2);
  tree.prune();
  occupy(tree, 0.25, 0.05, 0.05);  // touches the +x face of the 2x2x2 leaf
  VoxelMeshOptions noMerge;
  noMerge.mergeFaces = false;
  auto mesh = buildVoxelMesh(tree, noMerge);
  EXPECT_EQ(mesh->cells, 9u);
  EXPECT_EQ(mesh->exposedFaces, 24u + 6u - 2u);
}

TEST(VoxelMesh, CutAwayHidesCellsAboveTheHeightAndExposesTheCut) {
  octomap::OcTree tree(0.1);
  occupyBlock(tree, {0.0f, 0.0f, 0.0f}, 4);
  VoxelMeshOptions cut;
  cut.cutAboveZ = 0.2;  // keeps cells with centres at 0.05 and 0.15
  auto mesh = buildVoxelMesh(tree, cut);
  EXPECT_EQ(mesh->cells, 32u);
  EXPECT_NEAR(mesh->bounds.max.z, 0.2, 1e-6);
  EXPECT_EQ(mesh->quadCount(), 6u);
}

TEST(VoxelMesh, FreeSpaceIsNotMeshed) {
  octomap::OcTree tree(0.1);
  tree.updateNode(0.05, 0.05, 0.05, false);
  EXPECT_TRUE(buildVoxelMesh(tree)->empty());
}

TEST(VoxelMesh, CoarserLevelsOfDetailMergeCells) {
  octomap::OcTree tree(0.1);
  occupy(tree, 0.05, 0.05, 0.05);
  occupy(tree, 0.35, 0.05, 0.05);
  VoxelMeshOptions lod;
  lod.lodLevel = 2;  // 0.4 m cells: both fall into one
  auto mesh = buildVoxelMesh(tree, lod);
  EXPECT_NEAR(mesh->resolution, 0.4, 1e-9);
  EXPECT_EQ(mesh->quadCount(), 6u);
}

TEST(ChooseLod, KeepsFinestCellsWhenTheyAreLargeOnScreen) {
  EXPECT_EQ(chooseLodLevel(0.1, 2.0, 40.0, 0.0, 1080), 0);
  // 1080 px over 2 * 100 * tan(20 deg) = 72.8 m: 0.067 m/px; cells up to 2.5 px = 0.17 m: 0.1 m (level 1)
  EXPECT_EQ(chooseLodLevel(0.05, 100.0, 40.0, 0.0, 1080), 1);
  EXPECT_EQ(chooseLodLevel(0.05, 0.0, 0.0, 1000.0, 1000), 5);  // orthographic, 1 m/px: 1.6 m cells
}

TEST(BoxesAlongPath, PlacesBoxesEveryStepWithTheSegmentYaw) {
  const std::vector<core::Vec3> pts{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}};
  const auto boxes = boxesAlongPath(pts, {}, kStartColor, 1.0);
  ASSERT_EQ(boxes.size(), 5u);  // 0, 1, 2 (corner), 3, end
  EXPECT_NEAR(boxes[1].pose.x, 1.0, 1e-9);
  EXPECT_NEAR(boxes[1].pose.yaw, 0.0, 1e-9);
  EXPECT_NEAR(boxes[3].pose.y, 1.0, 1e-9);
  EXPECT_NEAR(boxes[3].pose.yaw, M_PI / 2, 1e-9);
  for (const BoxInstance& b : boxes) {
    EXPECT_EQ(b.pose.pitch, 0.0) << "a flat path keeps its boxes level";
    EXPECT_EQ(b.pose.roll, 0.0);
  }
}

TEST(BoxesAlongPath, AClimbingPathPitchesItsBoxesNoseUp) {
  // Heading -y, rising 1 m per 4 m: pitch = -atan(1/4), as planning/terrain.cpp stores it.
  const std::vector<core::Vec3> pts{{1, 0, 0.5}, {1, -4, 1.5}, {1, -8, 1.5}};
  const auto boxes = boxesAlongPath(pts, {}, kStartColor, 1.0);
  ASSERT_GE(boxes.size(), 9u);
  const double expected = -std::atan(0.25);
  EXPECT_NEAR(boxes[0].pose.pitch, expected, 1e-12);
  EXPECT_NEAR(boxes[2].pose.pitch, expected, 1e-12);
  EXPECT_NEAR(boxes[2].pose.yaw, -M_PI / 2, 1e-12);
  EXPECT_EQ(boxes[2].pose.roll, 0.0);
  EXPECT_NEAR(boxes.back().pose.pitch, 0.0, 1e-12) << "the plateau is level";
  // The box's front (+x body axis, R's first column: z component -sin(pitch)) points up the slope.
  const auto r = core::rotation(boxes[2].pose);
  EXPECT_NEAR(r[6], 1.0 / std::sqrt(17.0), 1e-12);
  EXPECT_NEAR(r[3], -4.0 / std::sqrt(17.0), 1e-12);
  // Descending the same ramp pitches the other way.
  const std::vector<core::Vec3> down{pts[1], pts[0]};
  EXPECT_NEAR(boxesAlongPath(down, {}, kStartColor, 1.0)[1].pose.pitch, -expected, 1e-12);
}

TEST(BoxesAlongPath, PosesKeepTheirRollAndPitch) {
  const std::vector<core::Pose> poses{{0, 0, 1, 0.1, -0.2, 0.0}, {2, 0, 1, 0.3, -0.4, 0.5}};
  const auto boxes = boxesAlongPath(poses, {0.5, 0.5, 0.5}, kStartColor, 1.0);
  ASSERT_EQ(boxes.size(), 3u);  // 0, 1, end
  EXPECT_EQ(boxes[0].pose, poses[0]);
  EXPECT_NEAR(boxes[1].pose.x, 1.0, 1e-12);
  EXPECT_NEAR(boxes[1].pose.roll, 0.2, 1e-12);
  EXPECT_NEAR(boxes[1].pose.pitch, -0.3, 1e-12);
  EXPECT_NEAR(boxes[1].pose.yaw, 0.25, 1e-12) << "the poses' own heading, not the travel's (0)";
  EXPECT_EQ(boxes[2].pose, poses[1]);
  EXPECT_EQ(boxes[2].size.x, 0.5);
}

}  // namespace
}  // namespace voxbench::render
