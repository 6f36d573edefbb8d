// env: procedural worlds are deterministic by seed, hold every kind of object, and stay within
// their memory estimate.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <sstream>

#include "voxbench/env/elevation.hpp"
#include "voxbench/env/world.hpp"

namespace voxbench {
namespace {

// A small world with enough of everything that each kind appears.
env::WorldSpec smallWorld(std::uint64_t seed) {
  env::WorldSpec s;
  s.seed = seed;
  s.sizeX = 40.0;
  s.sizeY = 40.0;
  s.resolution = 0.2;
  s.density = {20.0, 40.0, 10.0, 40.0, 15.0};
  return s;
}

std::string bytesOf(const env::World& w) {
  std::ostringstream out;
  EXPECT_TRUE(w.tree->writeBinaryConst(out));
  return out.str();
}

int occupiedIn(const octomap::OcTree& tree, const core::Aabb& b) {
  int n = 0;
  const octomap::point3d lo(float(b.min.x), float(b.min.y), float(b.min.z));
  const octomap::point3d hi(float(b.max.x), float(b.max.y), float(b.max.z));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it)
    n += tree.isNodeOccupied(*it) ? 1 : 0;
  return n;
}

TEST(World, TheSameSeedGivesTheSameBytesAndAnotherSeedDiffers) {
  auto a = env::generateWorld(smallWorld(7));
  auto b = env::generateWorld(smallWorld(7));
  auto c = env::generateWorld(smallWorld(8));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  const std::string ba = bytesOf(*a);
  EXPECT_GT(ba.size(), 1000u);
  EXPECT_EQ(ba, bytesOf(*b));
  EXPECT_NE(ba, bytesOf(*c));
}

TEST(World, EveryKindOfObjectAppearsAndStandsInTheMap) {
  auto w = env::generateWorld(smallWorld(3));
  ASSERT_TRUE(w.ok()) << w.error().describe();
  int counts[env::kWorldObjectKinds] = {};
  const auto& tree = *w->tree;
  const auto elev = env::ElevationMap::build(tree, -20, -20, 19.99, 19.99);
  EXPECT_EQ(elev.holes(), 0u) << "the ground covers the whole world";
  for (const auto& o : w->objects) {
    ++counts[static_cast<int>(o.kind)];
    const double cx = (o.bounds.min.x + o.bounds.max.x) / 2, cy = (o.bounds.min.y + o.bounds.max.y) / 2;
    if (o.kind == env::WorldObjectKind::Ramp) {
      // The platform stands above the ground beside it.
      const double w2 = std::min(o.bounds.max.x - o.bounds.min.x, o.bounds.max.y - o.bounds.min.y) / 2;
      const bool alongY = o.bounds.max.y - o.bounds.min.y > o.bounds.max.x - o.bounds.min.x;
      const auto top = elev.heightAt(cx, cy);
      const auto beside = alongY ? elev.heightAt(cx + w2 + 1.0, cy) : elev.heightAt(cx, cy + w2 + 1.0);
      ASSERT_TRUE(top && beside);
      EXPECT_GT(*top - *beside, 0.5) << "ramp at " << cx << ", " << cy;
      continue;
    }
    // Something occupied at least 0.6 m above the ground it stands on.
    core::Aabb above = o.bounds;
    above.min.z += 0.6;
    EXPECT_GT(occupiedIn(tree, above), 0) << env::kindName(o.kind) << " at " << cx << ", " << cy;
  }
  for (int k = 0; k < env::kWorldObjectKinds; ++k)
    EXPECT_GT(counts[k], 0) << env::kindName(static_cast<env::WorldObjectKind>(k));
}

TEST(World, TheEstimateBoundsTheCellsWrittenAndTheTree) {
  const env::WorldSpec spec = smallWorld(5);
  const env::WorldEstimate est = env::estimateWorld(spec);
  auto w = env::generateWorld(spec);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(est.columns, 200u * 200u);
  EXPECT_GE(est.occupiedCells, w->occupiedCells);
  EXPECT_LT(est.occupiedCells, 3 * w->occupiedCells) << "the estimate is not wildly pessimistic";
  EXPECT_GE(static_cast<double>(est.treeBytes), 0.8 * static_cast<double>(w->tree->memoryUsage()));
}

TEST(World, ABadSpecIsAClearError) {
  env::WorldSpec s = smallWorld(1);
  s.resolution = 0;
  auto w = env::generateWorld(s);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("--resolution"), std::string::npos);
  s = smallWorld(1);
  s.sizeX = 20000;
  s.resolution = 0.1;
  w = env::generateWorld(s);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find("65536"), std::string::npos) << w.error().message;
}

}  // namespace
}  // namespace voxbench
