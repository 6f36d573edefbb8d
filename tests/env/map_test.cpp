// env: loading .bt and .ot OctoMaps, and clear errors for missing, truncated or foreign files.
#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <fstream>

#include "../support/synthetic_map.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;

const fs::path kForest = fs::path(VOXBENCH_ASSETS_DIR) / "maps/forest_gen_forest0.bt";

TEST(LoadMap, TheBundledForestLoadsWithItsKnownStatistics) {
  auto map = env::loadMap(kForest);
  ASSERT_TRUE(map.ok()) << map.error().describe();
  const env::MapStats& s = map->stats();
  // Figures from ../shared/data/octomaps/SOURCES.md (liboctomap 1.9.7).
  EXPECT_DOUBLE_EQ(s.resolution, 0.1);
  EXPECT_EQ(s.nodes, 223453u);
  EXPECT_EQ(s.leaves, 194156u);
  EXPECT_EQ(s.occupiedLeaves, 79378u);
  EXPECT_EQ(s.freeLeaves, 114778u);
  EXPECT_NEAR(s.occupiedVolume, 89.64, 0.01);
  EXPECT_NEAR(s.bounds.min.x, -5.0, 1e-6);
  EXPECT_NEAR(s.bounds.max.z, 5.0, 1e-6);
  EXPECT_EQ(s.headerId, "OcTree");
  EXPECT_GT(s.memoryBytes, 0u);
  const std::string text = env::describe(map.value());
  EXPECT_NE(text.find("occupied leaves: 79378"), std::string::npos) << text;
}

// A hand-made .ot whose inner nodes all say "free" (as some public maps do): FCL descends only
// into occupied inner nodes, so its occupied leaves are invisible until the inner nodes are
// recomputed from their children.
TEST(LoadMap, StaleInnerNodesAreDetectedAndRepairedOnRequest) {
  testing::TempDir dir;
  octomap::OcTree tree(0.5);
  testing::fillBox(tree, 0.5, 0.5, 0, 2, 2, 0.5);  // 3 x 3 x 1 = 9 occupied leaves, none pruned
  tree.updateInnerOccupancy();
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    if (!it.isLeaf()) it->setLogOdds(-2.0f);
  }
  const fs::path path = dir / "stale.ot";
  ASSERT_TRUE(tree.write(path.string()));

  auto stale = env::loadMap(path);
  ASSERT_TRUE(stale.ok()) << stale.error().describe();
  EXPECT_EQ(stale->stats().occupiedLeaves, 9u);
  EXPECT_EQ(stale->stats().hiddenOccupiedLeaves, 9u);
  EXPECT_FALSE(stale->stats().innerRepaired);
  const std::string text = env::describe(stale.value());
  EXPECT_NE(
      text.find("warning: 9 occupied leaves are invisible to FCL because their parents are marked free"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("map_repair: update_inner_occupancy"), std::string::npos) << text;

  env::LoadOptions repair;
  repair.updateInnerOccupancy = true;
  auto fixed = env::loadMap(path, repair);
  ASSERT_TRUE(fixed.ok()) << fixed.error().describe();
  EXPECT_EQ(fixed->stats().hiddenOccupiedLeaves, 0u);
  EXPECT_TRUE(fixed->stats().innerRepaired);
  EXPECT_TRUE(fixed->tree().isNodeOccupied(fixed->tree().getRoot()));
  EXPECT_EQ(env::describe(fixed.value()).find("invisible"), std::string::npos);

  auto healthy = env::loadMap(kForest);
  ASSERT_TRUE(healthy.ok());
  EXPECT_EQ(healthy->stats().hiddenOccupiedLeaves, 0u);
}

TEST(LoadMap, AMissingFileIsAClearError) {
  auto map = env::loadMap("/nonexistent/map.bt");
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.error().message, "/nonexistent/map.bt: map file not found");
}

TEST(LoadMap, ATruncatedFileIsAClearError) {
  testing::TempDir dir;
  std::ifstream in(kForest, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path cut = dir / "cut.bt";
  std::ofstream(cut, std::ios::binary) << data.substr(0, data.size() / 2);
  auto map = env::loadMap(cut);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.error().message.find("cut.bt: truncated or corrupt OctoMap data"), std::string::npos)
      << map.error().message;
  // Cut inside the header.
  std::ofstream(cut, std::ios::binary | std::ios::trunc) << data.substr(0, 40);
  auto header = env::loadMap(cut);
  ASSERT_FALSE(header.ok());
  EXPECT_NE(header.error().message.find("cut.bt: truncated"), std::string::npos) << header.error().message;
}

TEST(LoadMap, AFileThatIsNotAnOctoMapIsAClearError) {
  testing::TempDir dir;
  const fs::path bad = dir / "notes.bt";
  std::ofstream(bad) << "hello\n";
  auto map = env::loadMap(bad);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.error().message.find("not an OctoMap binary file"), std::string::npos);
  auto dirMap = env::loadMap(dir.path());
  ASSERT_FALSE(dirMap.ok());
  EXPECT_NE(dirMap.error().message.find("is a directory"), std::string::npos);
}

TEST(LoadMap, ABinaryFileWithAColorOcTreeHeaderLoadsAsOccupancy) {
  testing::TempDir dir;
  octomap::ColorOcTree color(0.2);
  color.updateNode(octomap::point3d(1.0f, 1.0f, 1.0f), true);
  color.updateNode(octomap::point3d(-1.0f, 0.0f, 0.5f), false);
  const fs::path path = dir / "color.bt";
  ASSERT_TRUE(color.writeBinary(path.string()));
  {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    std::getline(in, line);  // comment lines, then "id ColorOcTree"
    bool sawId = false;
    in.seekg(0);
    while (std::getline(in, line)) {
      if (line == "id ColorOcTree") sawId = true;
      if (line == "data") break;
    }
    ASSERT_TRUE(sawId) << "the test file really has a ColorOcTree header";
  }
  auto map = env::loadMap(path);
  ASSERT_TRUE(map.ok()) << map.error().describe();
  EXPECT_EQ(map->stats().headerId, "ColorOcTree");
  EXPECT_EQ(map->stats().occupiedLeaves, 1u);
  EXPECT_TRUE(map->occupiedAt({1.0, 1.0, 1.0}));
  EXPECT_FALSE(map->occupiedAt({-1.0, 0.0, 0.5}));
  EXPECT_FALSE(map->occupiedAt({5.0, 5.0, 5.0})) << "unknown space is not occupied";
}

TEST(LoadMap, TextOtFilesLoadForOcTreeAndColorOcTree) {
  testing::TempDir dir;
  octomap::OcTree plain(0.1);
  plain.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  ASSERT_TRUE(plain.write((dir / "plain.ot").string()));
  auto a = env::loadMap(dir / "plain.ot");
  ASSERT_TRUE(a.ok()) << a.error().describe();
  EXPECT_EQ(a->stats().occupiedLeaves, 1u);
  EXPECT_EQ(a->stats().headerId, "OcTree");

  octomap::ColorOcTree color(0.1);
  color.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  color.updateNode(octomap::point3d(0.35f, 0.05f, 0.05f), true);
  ASSERT_TRUE(color.write((dir / "color.ot").string()));
  auto b = env::loadMap(dir / "color.ot");
  ASSERT_TRUE(b.ok()) << b.error().describe();
  EXPECT_EQ(b->stats().occupiedLeaves, 2u);
  EXPECT_TRUE(b->occupiedAt({0.35, 0.05, 0.05}));
}

TEST(LoadMap, ATruncatedOtFileIsAClearError) {
  testing::TempDir dir;
  octomap::OcTree plain(0.1);
  testing::fillBox(plain, 0, 0, 0, 2, 2, 2);
  ASSERT_TRUE(plain.write((dir / "full.ot").string()));
  std::ifstream in(dir / "full.ot", std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "cut.ot", std::ios::binary) << data.substr(0, data.size() / 3);
  auto map = env::loadMap(dir / "cut.ot");
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.error().message.find("truncated or corrupt"), std::string::npos) << map.error().message;
}

}  // namespace
}  // namespace voxbench
