// env: a .bt file's occupied leaves decoded straight from its bytes are the tree's own, leaf by
// leaf; a map loaded without its tree has the tree's statistics and elevation; what the loaders
// refuse before reading or building (devices, endless lines, broken promises, memory).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <sys/stat.h>

#include <fstream>
#include <random>

#include "../support/synthetic_map.hpp"
#include "voxbench/env/elevation.hpp"
#include "voxbench/env/leaves.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;

const fs::path kMaps = fs::path(VOXBENCH_ASSETS_DIR) / "maps";

// Occupied and free leaves at every depth: single cells, pruned blocks of 2^3 and 4^3 cells, a free
// region, and scattered cells, with inner nodes left as the updates made them.
octomap::OcTree mixedTree() {
  octomap::OcTree tree(0.25);
  testing::fillBox(tree, 0, 0, 0, 1, 1, 1);            // 4^3 cells: prunes to one leaf
  testing::fillBox(tree, -2, -2, 0, -1.5, -1.5, 0.5);  // 2^3 cells
  const double r = tree.getResolution();
  for (double x = -3 + r / 2; x < 3; x += r)
    for (double y = 2 + r / 2; y < 3; y += r)
      tree.updateNode(octomap::point3d(float(x), float(y), 0.1f), false);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int n = 0; n < 400; ++n) {
    tree.updateNode(octomap::point3d(float(u(rng)), float(u(rng)), float(u(rng) / 3)), n % 3 != 0);
  }
  tree.updateInnerOccupancy();
  tree.prune();
  return tree;
}

void expectSameLeaves(const env::OccupiedLeaves& a, const env::OccupiedLeaves& b) {
  EXPECT_EQ(a.resolution, b.resolution);
  ASSERT_EQ(a.leaves.size(), b.leaves.size());
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    const env::OccupiedLeaf& x = a.leaves[i];
    const env::OccupiedLeaf& y = b.leaves[i];
    ASSERT_TRUE(x.key[0] == y.key[0] && x.key[1] == y.key[1] && x.key[2] == y.key[2] && x.depth == y.depth &&
                x.fclVisible == y.fclVisible)
        << "leaf " << i;
  }
}

// The stream against the tree octomap reads from the same file: leaves, then statistics.
void expectStreamMatchesTree(const fs::path& path) {
  SCOPED_TRACE(path.string());
  auto stream = env::streamBinaryLeaves(path);
  ASSERT_TRUE(stream.ok()) << stream.error().describe();
  auto withTree = env::loadMap(path);
  ASSERT_TRUE(withTree.ok()) << withTree.error().describe();
  expectSameLeaves(stream->occupied, env::collectOccupiedLeaves(withTree->tree()));

  env::LoadOptions leavesOnly;
  leavesOnly.keepTree = false;
  auto without = env::loadMap(path, leavesOnly);
  ASSERT_TRUE(without.ok()) << without.error().describe();
  EXPECT_FALSE(without->hasTree());
  const env::MapStats& a = withTree->stats();
  const env::MapStats& b = without->stats();
  EXPECT_EQ(a.resolution, b.resolution);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.leaves, b.leaves);
  EXPECT_EQ(a.occupiedLeaves, b.occupiedLeaves);
  EXPECT_EQ(a.freeLeaves, b.freeLeaves);
  EXPECT_EQ(a.occupiedVolume, b.occupiedVolume);
  EXPECT_EQ(a.headerId, b.headerId);
  EXPECT_EQ(a.hiddenOccupiedLeaves, b.hiddenOccupiedLeaves);
  EXPECT_EQ(a.bounds.min, b.bounds.min);
  EXPECT_EQ(a.bounds.max, b.bounds.max);
  EXPECT_LT(b.memoryBytes, a.memoryBytes);
  EXPECT_FALSE(b.treeKept);
}

TEST(StreamLeaves, TheBundledMapsDecodeToTheTreesOwnLeavesAndStatistics) {
  for (const char* name : {"forest_gen_forest0.bt", "vox_nav_botanbot_f.bt", "paper_world.bt"}) {
    expectStreamMatchesTree(kMaps / name);
  }
}

TEST(StreamLeaves, ASyntheticMapWithPrunedFreeAndScatteredLeavesDecodesToTheTreesOwn) {
  testing::TempDir dir;
  const octomap::OcTree tree = mixedTree();
  const fs::path path = testing::writeBt(tree, dir / "mixed.bt");
  expectStreamMatchesTree(path);
  auto stream = env::streamBinaryLeaves(path);
  ASSERT_TRUE(stream.ok());
  bool coarse = false;
  for (const auto& l : stream->occupied.leaves) coarse = coarse || l.depth < env::kTreeDepth;
  EXPECT_TRUE(coarse) << "the map has pruned leaves";
  EXPECT_GT(stream->leaves, stream->occupiedLeaves) << "and free ones";
}

TEST(StreamLeaves, ARootWithoutChildrenIsOneOccupiedLeafAsOctomapReadsIt) {
  testing::TempDir dir;
  const fs::path path = dir / "root.bt";
  std::ofstream(path, std::ios::binary) << "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n"
                                        << std::string(2, '\0');
  expectStreamMatchesTree(path);
}

TEST(StreamLeaves, TheElevationMapFromTheLeavesIsTheTreesCellByCell) {
  const fs::path path = kMaps / "paper_world.bt";
  auto withTree = env::loadMap(path);
  env::LoadOptions leavesOnly;
  leavesOnly.keepTree = false;
  auto without = env::loadMap(path, leavesOnly);
  ASSERT_TRUE(withTree.ok() && without.ok());
  const auto a = env::ElevationMap::build(withTree.value(), -99.3, -49.1, 99.7, 49.9);
  const auto b = env::ElevationMap::build(without.value(), -99.3, -49.1, 99.7, 49.9);
  ASSERT_EQ(a.cellsX(), b.cellsX());
  ASSERT_EQ(a.cellsY(), b.cellsY());
  EXPECT_LT(a.holes(), static_cast<std::size_t>(a.cellsX()) * a.cellsY() / 2);
  EXPECT_EQ(a.holes(), b.holes());
  for (int j = 0; j < a.cellsY(); ++j) {
    for (int i = 0; i < a.cellsX(); ++i) {
      const float x = a.at(i, j), y = b.at(i, j);
      ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << i << ", " << j;
    }
  }
}

TEST(StreamLeaves, AnOtMapWithoutItsTreeKeepsItsStaleLeavesOutOfFclsView) {
  testing::TempDir dir;
  octomap::OcTree tree(0.5);
  testing::fillBox(tree, 0.5, 0.5, 0, 2, 2, 0.5);
  tree.updateInnerOccupancy();
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    if (!it.isLeaf()) it->setLogOdds(-2.0f);
  }
  ASSERT_TRUE(tree.write((dir / "stale.ot").string()));
  env::LoadOptions leavesOnly;
  leavesOnly.keepTree = false;
  auto stale = env::loadMap(dir / "stale.ot", leavesOnly);
  ASSERT_TRUE(stale.ok()) << stale.error().describe();
  EXPECT_EQ(stale->stats().hiddenOccupiedLeaves, 9u);
  ASSERT_EQ(stale->heldLeaves()->leaves.size(), 9u);
  for (const auto& l : stale->heldLeaves()->leaves) EXPECT_FALSE(l.fclVisible);
  leavesOnly.updateInnerOccupancy = true;
  auto fixed = env::loadMap(dir / "stale.ot", leavesOnly);
  ASSERT_TRUE(fixed.ok());
  for (const auto& l : fixed->heldLeaves()->leaves) EXPECT_TRUE(l.fclVisible);
}

TEST(LoadBounds, ADeviceOrFifoIsRefusedBeforeAnythingIsRead) {
  for (const bool keepTree : {true, false}) {
    env::LoadOptions o;
    o.keepTree = keepTree;
    auto zero = env::loadMap("/dev/zero", o);
    ASSERT_FALSE(zero.ok());
    EXPECT_EQ(zero.error().message,
              "/dev/zero: not a regular file (a device, FIFO or socket), expected a .bt or .ot map file");
  }
  testing::TempDir dir;
  const fs::path fifo = dir / "pipe.bt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto pipe = env::loadMap(fifo);  // opening it for reading would block
  ASSERT_FALSE(pipe.ok());
  EXPECT_NE(pipe.error().message.find("pipe.bt: not a regular file"), std::string::npos);
}

TEST(LoadBounds, AHeaderLineWithoutEndIsRefusedAfterFourKilobytes) {
  testing::TempDir dir;
  const fs::path path = dir / "long.bt";
  std::ofstream(path, std::ios::binary) << "# Octomap OcTree binary file\n# " << std::string(1 << 20, 'x');
  auto map = env::loadMap(path);
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.error().message,
            path.string() + ": OctoMap header: a word or line longer than 4096 characters");
  std::ofstream(dir / "first.bt", std::ios::binary) << std::string(1 << 20, '#');
  auto first = env::loadMap(dir / "first.bt");
  ASSERT_FALSE(first.ok());
  EXPECT_NE(first.error().message.find("not an OctoMap binary file"), std::string::npos);
}

TEST(LoadBounds, AHeaderThatPromisesMoreNodesThanTheFileCanHoldIsRefused) {
  testing::TempDir dir;
  const fs::path path = dir / "liar.bt";
  std::ofstream(path, std::ios::binary)
      << "# Octomap OcTree binary file\nid OcTree\nsize 4000000000\nres 0.1\ndata\n"
      << std::string(10, '\xff');
  for (const bool keepTree : {true, false}) {
    env::LoadOptions o;
    o.keepTree = keepTree;
    auto map = env::loadMap(path, o);
    ASSERT_FALSE(map.ok());
    EXPECT_NE(map.error().message.find("liar.bt: truncated or corrupt OctoMap data (the header declares "
                                       "4000000000 nodes; its 10 bytes of data hold at most 41)"),
              std::string::npos)
        << map.error().message;
  }
}

// octomap's .ot reader recurses per level without a bound and reads on past the data's end (a
// stack overflow found by fuzz_map): the records are walked before it reads them.
TEST(LoadBounds, AnOtFileNestedBelowDepthSixteenOrCutShortIsRefusedBeforeOctomapReadsIt) {
  testing::TempDir dir;
  const std::string header = "# Octomap OcTree file\nid OcTree\nsize 18\nres 0.1\ndata\n";
  const std::string chain = std::string(4, '\0') + '\x01';  // log-odds 0, one child
  std::ofstream(dir / "deep.ot", std::ios::binary) << header;
  {
    std::ofstream out(dir / "deep.ot", std::ios::binary | std::ios::app);
    for (int d = 0; d < 17; ++d) out << chain;
    out << std::string(4, '\0') << '\0';
  }
  auto deep = env::loadMap(dir / "deep.ot");
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(
      deep.error().message.find("deep.ot: truncated or corrupt OctoMap data (a node below the tree's depth"),
      std::string::npos)
      << deep.error().message;
  std::ofstream(dir / "cut.ot", std::ios::binary) << header << chain << chain << std::string(3, '\0');
  auto cut = env::loadMap(dir / "cut.ot");
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().message.find(
                "cut.ot: truncated or corrupt OctoMap data (the data ends before the last node)"),
            std::string::npos)
      << cut.error().message;
}

TEST(LoadBounds, AResolutionOutsideTheKeySpacesRangeIsRefused) {
  testing::TempDir dir;
  for (const char* res : {"1e-30", "1e30", "0"}) {
    const fs::path path = dir / "res.bt";
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        << "# Octomap OcTree binary file\nid OcTree\nsize 1\nres " << res << "\ndata\n"
        << std::string(2, '\0');
    auto map = env::loadMap(path);
    ASSERT_FALSE(map.ok()) << res;
    EXPECT_NE(map.error().message.find("expected a leaf size from 0.0001 to 1000 m"), std::string::npos)
        << map.error().message;
  }
  const fs::path path = dir / "nan.bt";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << "# Octomap OcTree binary file\nid OcTree\nsize 1\nres nan\ndata\n"
      << std::string(2, '\0');
  auto map = env::loadMap(path);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.error().message.find("'res' is not followed by a number"), std::string::npos)
      << map.error().message;
}

// OctoMap reads its header word by word across lines: "id" at a line's end takes the next line's
// first word, so the data starts after a later "data". The loader must start it there too (a
// fuzzer's file whose two headers let octomap recurse without end past what the loader checked).
TEST(LoadBounds, TheHeaderIsReadWordByWordAsOctomapReadsIt) {
  testing::TempDir dir;
  const fs::path path = dir / "two.ot";
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.5 and more words\nid\ndata\n"
      << std::string(20, '\0') << "\nid OcTree\nsize 1\nres 0.5\ndata\n"
      << std::string(64, '\x03');
  auto map = env::loadMap(path);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.error().message.find("truncated or corrupt OctoMap data"), std::string::npos)
      << map.error().message;
}

TEST(LoadBounds, AMapBeyondTheMemoryLimitIsRefusedWithTheEstimateBeforeBuilding) {
  const fs::path path = kMaps / "forest_gen_forest0.bt";  // 223,453 nodes
  env::LoadOptions o;
  o.memoryLimitBytes = std::size_t{4} << 20;
  auto map = env::loadMap(path, o);
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.error().message,
            path.string() +
                ": loading its 223453 nodes needs about 11 MiB (an OcTree), more than the 4 MiB allowed");
  o.keepTree = false;  // the leaves alone fit
  auto leaves = env::loadMap(path, o);
  ASSERT_TRUE(leaves.ok()) << leaves.error().describe();
  EXPECT_EQ(env::estimateLoadBytes(223453, 1000, false), 1000 + 223453 * sizeof(env::OccupiedLeaf));
}

}  // namespace
}  // namespace voxbench
