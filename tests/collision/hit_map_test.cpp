// The voxel checker's hit maps: at one cell per unit exactly the cells their definition names, and
// at every unit size sound certificates (kCertain: every point of a set unit reaches an occupied
// cell; kPossible: no point of a clear unit does).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "voxbench/collision/tools/synthetic_map.hpp"
#include "voxbench/env/map.hpp"
#include "voxel/hit_map.hpp"
#include "voxel/voxel_tree.hpp"

namespace voxbench::collision {
namespace {

constexpr double kRes = 0.1;

// Random cells in a 3 x 3 x 1.5 m region, a solid 5^3-cell block and an 8^3-cell pruned leaf.
env::Map randomMap(std::uint64_t seed) {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  auto occupy = [&](int i, int j, int k) {
    tree->setNodeValue(tree->coordToKey((i + 0.5) * kRes, (j + 0.5) * kRes, (k + 0.5) * kRes),
                       tree->getClampingThresMaxLog());
  };
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> xy(0, 29), z(0, 14);
  for (int n = 0; n < 60; ++n) occupy(xy(rng), xy(rng), z(rng));
  for (int i = 10; i < 15; ++i) {
    for (int j = 20; j < 25; ++j) {
      for (int k = 3; k < 8; ++k) occupy(i, j, k);
    }
  }
  setLeaf(*tree, tree->coordToKey(-0.75, -0.75, -0.75), tree->getTreeDepth() - 3,
          tree->getClampingThresMaxLog());
  tree->updateInnerOccupancy();
  return env::Map(std::move(tree), "random", "OcTree");
}

std::vector<std::array<int, 3>> occupiedCells(const VoxelTree& tree) {
  std::vector<std::array<int, 3>> cells;
  tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
    for (; w != 0; w &= w - 1) {
      const int b = std::countr_zero(w);
      cells.push_back({x + (b & 3), y + ((b >> 2) & 3), z + (b >> 4)});
    }
  });
  return cells;
}

// True when the shape centred at p (grid cells), open or closed, meets an occupied cell's closed box.
bool reaches(const std::vector<std::array<int, 3>>& cells, HitMap::Shape shape, double r, double h,
             const double p[3], bool closed = false) {
  auto within = [closed](double d, double limit) { return closed ? d <= limit : d < limit; };
  for (const auto& c : cells) {
    double g[3];
    for (int a = 0; a < 3; ++a) g[a] = std::max({0.0, c[a] - p[a], p[a] - (c[a] + 1)});
    if (shape == HitMap::Shape::kBall ? within(g[0] * g[0] + g[1] * g[1] + g[2] * g[2], r * r)
                                      : within(g[0] * g[0] + g[1] * g[1], r * r) && within(g[2], h)) {
      return true;
    }
  }
  return false;
}

struct ShapeCase {
  HitMap::Shape shape;
  double radius, halfHeight;
};
constexpr ShapeCase kShapes[] = {{HitMap::Shape::kBall, 2.3, 0.0}, {HitMap::Shape::kCylinder, 3.2, 1.4}};

TEST(HitMap, SetsExactlyTheCellsWithinTheShapeOfAnOccupiedCellAtOneCellPerUnit) {
  const env::Map map = randomMap(3);
  const VoxelTree tree = VoxelTree::build(map.tree());
  const auto cells = occupiedCells(tree);
  ASSERT_GT(cells.size(), 600u);
  for (const ShapeCase& s : kShapes) {
    const HitMap hits = HitMap::build(tree, HitMap::Bound::kCertain, s.shape, s.radius, s.halfHeight);
    ASSERT_FALSE(hits.empty());
    ASSERT_EQ(hits.cellsPerUnit(), 1);
    int set = 0;
    for (int z = -3; z < tree.dims()[2] + 3; ++z) {
      for (int y = -4; y < tree.dims()[1] + 4; ++y) {
        for (int x = -4; x < tree.dims()[0] + 4; ++x) {
          // The definition at one cell per unit: an occupied cell whose offset k has
          // |k|^2 < r^2 (ball), or |kx, ky|^2 < r^2 and |kz| < h (cylinder).
          bool expected = false;
          for (const auto& c : cells) {
            const int dx = c[0] - x, dy = c[1] - y, dz = c[2] - z;
            expected = s.shape == HitMap::Shape::kBall
                           ? dx * dx + dy * dy + dz * dz < s.radius * s.radius
                           : dx * dx + dy * dy < s.radius * s.radius && std::abs(dz) < s.halfHeight;
            if (expected) break;
          }
          ASSERT_EQ(hits.unitSet(x, y, z), expected) << x << "," << y << "," << z;
          set += expected ? 1 : 0;
        }
      }
    }
    EXPECT_GT(set, static_cast<int>(cells.size()));  // the dilation grew the occupied set
  }
}

// The budget walks below force coarser units with the superbricks' tables (whose memory falls with
// the unit); SparseBricksAnswerWhatTheDenseDilationAnswersInsideAndOutsideTheMap tests both indexes.
constexpr std::size_t kWork = std::size_t{64} << 20;
constexpr HitMap::Index kTables = HitMap::Index::kSuperbricks;

TEST(HitMap, EveryPointOfASetUnitReachesAnOccupiedCellAtEveryUnitSize) {
  const env::Map map = randomMap(4);
  const VoxelTree tree = VoxelTree::build(map.tree());
  const auto cells = occupiedCells(tree);
  std::mt19937_64 rng(5);
  for (const ShapeCase& base : kShapes) {
    // Larger shapes so that coarse units still show hits; the budget forces the unit size.
    const ShapeCase s{base.shape, base.radius * 3, base.halfHeight * 3};
    std::size_t budget = std::size_t{1} << 30;
    for (int wanted : {1, 2, 4}) {
      HitMap hits = HitMap::build(tree, HitMap::Bound::kCertain, s.shape, s.radius, s.halfHeight, budget,
                                  kWork, kTables);
      while (!hits.empty() && hits.cellsPerUnit() < wanted) {
        budget = hits.memoryBytes() - 1;
        hits = HitMap::build(tree, HitMap::Bound::kCertain, s.shape, s.radius, s.halfHeight, budget, kWork,
                             kTables);
      }
      ASSERT_FALSE(hits.empty());
      ASSERT_EQ(hits.cellsPerUnit(), wanted);
      std::uniform_real_distribution<double> xy(-12.0, tree.dims()[0] + 12.0), z(-6.0, tree.dims()[2] + 6.0);
      int certain = 0;
      for (int n = 0; n < 20000; ++n) {
        double p[3] = {xy(rng), xy(rng), z(rng)};
        if (n % 4 == 0) {
          for (double& v : p) v = std::round(v * wanted) / wanted;  // unit corners and faces
        }
        // Rounding down by floor() (the x86-64-v3 code's round instruction) lands on the same unit,
        // on unit faces and corners too.
        ASSERT_EQ(hits.contains<true>(p[0], p[1], p[2]), hits.contains(p[0], p[1], p[2]));
        if (!hits.contains(p[0], p[1], p[2])) continue;
        ++certain;
        ASSERT_TRUE(reaches(cells, s.shape, s.radius, s.halfHeight, p))
            << "unit " << wanted << " at " << p[0] << "," << p[1] << "," << p[2];
      }
      EXPECT_GT(certain, 200) << "unit " << wanted;
    }
  }
}

TEST(HitMap, IsEmptyWhenTheShapeReachesNoCellBeyondItsOwn) {
  const env::Map map = randomMap(6);
  const VoxelTree tree = VoxelTree::build(map.tree());
  EXPECT_TRUE(HitMap::build(tree, HitMap::Bound::kCertain, HitMap::Shape::kBall, 0.99, 0.0).empty());
  EXPECT_TRUE(HitMap::build(tree, HitMap::Bound::kCertain, HitMap::Shape::kCylinder, 3.0, 0.0).empty());
  EXPECT_FALSE(HitMap::build(tree, HitMap::Bound::kCertain, HitMap::Shape::kBall, 1.01, 0.0).empty());
  // A possible-hit map always has the occupied cells themselves.
  EXPECT_FALSE(HitMap::build(tree, HitMap::Bound::kPossible, HitMap::Shape::kBall, 0.5, 0.0).empty());
}

TEST(HitMap, PossibleSetsExactlyTheCellsWithinTheClosedShapeOfAnOccupiedCellAtOneCellPerUnit) {
  const env::Map map = randomMap(7);
  const VoxelTree tree = VoxelTree::build(map.tree());
  const auto cells = occupiedCells(tree);
  for (const ShapeCase& s : kShapes) {
    const HitMap near = HitMap::build(tree, HitMap::Bound::kPossible, s.shape, s.radius, s.halfHeight);
    ASSERT_FALSE(near.empty());
    ASSERT_EQ(near.cellsPerUnit(), 1);
    int clear = 0;
    for (int z = -5; z < tree.dims()[2] + 5; ++z) {
      for (int y = -5; y < tree.dims()[1] + 5; ++y) {
        for (int x = -5; x < tree.dims()[0] + 5; ++x) {
          // Some point of cell (x, y, z) lies within the closed shape of an occupied cell's box:
          // per axis max(|k| - 1, 0) cells apart at least.
          bool expected = false;
          for (const auto& c : cells) {
            auto gap = [](int k) { return std::max(std::abs(k) - 1, 0); };
            const int dx = gap(c[0] - x), dy = gap(c[1] - y), dz = gap(c[2] - z);
            expected = s.shape == HitMap::Shape::kBall
                           ? dx * dx + dy * dy + dz * dz <= s.radius * s.radius
                           : dx * dx + dy * dy <= s.radius * s.radius && dz <= s.halfHeight;
            if (expected) break;
          }
          ASSERT_EQ(near.unitSet(x, y, z), expected) << x << "," << y << "," << z;
          clear += expected ? 0 : 1;
        }
      }
    }
    EXPECT_GT(clear, 1000);
  }
}

TEST(HitMap, NoPointOfAClearUnitOfAPossibleMapReachesAnOccupiedCellAtEveryUnitSize) {
  const env::Map map = randomMap(8);
  const VoxelTree tree = VoxelTree::build(map.tree());
  const auto cells = occupiedCells(tree);
  std::mt19937_64 rng(9);
  for (const ShapeCase& s : kShapes) {
    std::size_t budget = std::size_t{1} << 30;
    for (int wanted : {1, 2, 4}) {
      HitMap near = HitMap::build(tree, HitMap::Bound::kPossible, s.shape, s.radius, s.halfHeight, budget,
                                  kWork, kTables);
      while (!near.empty() && near.cellsPerUnit() < wanted) {
        budget = near.memoryBytes() - 1;
        near = HitMap::build(tree, HitMap::Bound::kPossible, s.shape, s.radius, s.halfHeight, budget, kWork,
                             kTables);
      }
      ASSERT_FALSE(near.empty());
      ASSERT_EQ(near.cellsPerUnit(), wanted);
      std::uniform_real_distribution<double> xy(-12.0, tree.dims()[0] + 12.0), z(-6.0, tree.dims()[2] + 6.0);
      int clear = 0, set = 0;
      for (int n = 0; n < 20000; ++n) {
        double p[3] = {xy(rng), xy(rng), z(rng)};
        if (n % 4 == 0) {
          for (double& v : p) v = std::round(v * wanted) / wanted;  // unit corners and faces
        }
        if (near.contains(p[0], p[1], p[2])) {
          ++set;
          continue;
        }
        ++clear;
        ASSERT_FALSE(reaches(cells, s.shape, s.radius, s.halfHeight, p, true))
            << "unit " << wanted << " at " << p[0] << "," << p[1] << "," << p[2];
      }
      EXPECT_GT(clear, 1000) << "unit " << wanted;
      EXPECT_GT(set, 1000) << "unit " << wanted;
    }
  }
}

// A map whose hit maps at one cell per unit have bricks of all three kinds and whole superbricks
// flagged: a solid 24^3-cell cube (all-set bricks inside its dilation), scattered cells (stored
// bricks) and one far cell that stretches the bounds over empty space (all-clear bricks and
// superbricks).
env::Map brickMap() {
  auto tree = std::make_shared<octomap::OcTree>(kRes);
  auto occupy = [&](int i, int j, int k) {
    tree->setNodeValue(tree->coordToKey((i + 0.5) * kRes, (j + 0.5) * kRes, (k + 0.5) * kRes),
                       tree->getClampingThresMaxLog());
  };
  for (int i = 5; i < 29; ++i) {
    for (int j = 5; j < 29; ++j) {
      for (int k = 3; k < 27; ++k) occupy(i, j, k);
    }
  }
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> xy(0, 59), z(0, 29);
  for (int n = 0; n < 80; ++n) occupy(xy(rng), xy(rng), z(rng));
  occupy(199, 40, 10);
  tree->updateInnerOccupancy();
  return env::Map(std::move(tree), "bricks", "OcTree");
}

TEST(HitMap, EveryLayoutAnswersWhatTheDenseDilationAnswersInsideAndOutsideTheMap) {
  const env::Map map = brickMap();
  const VoxelTree tree = VoxelTree::build(map.tree());
  const auto cells = occupiedCells(tree);
  const int pad = 6;
  const std::array<int, 3> lo{-pad, -pad, -pad};
  const std::array<int, 3> size{tree.dims()[0] + 2 * pad, tree.dims()[1] + 2 * pad, tree.dims()[2] + 2 * pad};
  struct Case {
    HitMap::Bound bound;
    ShapeCase s;
  };
  std::vector<std::pair<Case, HitMap::Index>> cases;
  for (const HitMap::Index index :
       {HitMap::Index::kSuperbricks, HitMap::Index::kDirect, HitMap::Index::kDense}) {
    for (const Case& c :
         {Case{HitMap::Bound::kCertain, kShapes[0]}, Case{HitMap::Bound::kCertain, kShapes[1]},
          Case{HitMap::Bound::kPossible, kShapes[0]}, Case{HitMap::Bound::kPossible, kShapes[1]}})
      cases.emplace_back(c, index);
  }
  for (const auto& [c, index] : cases) {
    SCOPED_TRACE(index == HitMap::Index::kDirect  ? "direct table"
                 : index == HitMap::Index::kDense ? "every brick"
                                                  : "superbrick tables");
    const bool certain = c.bound == HitMap::Bound::kCertain;
    const HitMap hits = HitMap::build(tree, c.bound, c.s.shape, c.s.radius, c.s.halfHeight,
                                      std::size_t{16} << 20, std::size_t{64} << 20, index);
    ASSERT_FALSE(hits.empty());
    EXPECT_EQ(hits.layout().direct, index == HitMap::Index::kDirect);
    EXPECT_EQ(hits.layout().dense, index == HitMap::Index::kDense);
    ASSERT_EQ(hits.cellsPerUnit(), 1);
    // The brute-force dilation on a dense grid: every occupied cell stamps the offsets k within
    // the shape (kCertain: |k| < r; kPossible: per axis max(|k| - 1, 0) apart, <= r).
    std::vector<char> expected(static_cast<std::size_t>(size[0]) * size[1] * size[2], 0);
    auto at = [&](int x, int y, int z) -> char& {
      return expected[(static_cast<std::size_t>(z - lo[2]) * size[1] + (y - lo[1])) * size[0] + (x - lo[0])];
    };
    auto gap = [certain](int k) { return certain ? std::abs(k) : std::max(std::abs(k) - 1, 0); };
    auto inside = [&](int dx, int dy, int dz) {
      const double r2 = c.s.radius * c.s.radius, gx = gap(dx), gy = gap(dy), gz = gap(dz);
      const double d2 = gx * gx + gy * gy + (c.s.shape == HitMap::Shape::kBall ? gz * gz : 0.0);
      const bool inR = certain ? d2 < r2 : d2 <= r2;
      const bool inH =
          c.s.shape == HitMap::Shape::kBall || (certain ? gz < c.s.halfHeight : gz <= c.s.halfHeight);
      return inR && inH;
    };
    for (const auto& cell : cells) {
      for (int dz = -5; dz <= 5; ++dz) {
        for (int dy = -5; dy <= 5; ++dy) {
          for (int dx = -5; dx <= 5; ++dx) {
            if (inside(dx, dy, dz)) at(cell[0] + dx, cell[1] + dy, cell[2] + dz) = 1;
          }
        }
      }
    }
    std::size_t mismatches = 0, set = 0;
    for (int z = lo[2]; z < lo[2] + size[2]; ++z) {
      for (int y = lo[1]; y < lo[1] + size[1]; ++y) {
        for (int x = lo[0]; x < lo[0] + size[0]; ++x) {
          const bool e = at(x, y, z) != 0;
          set += e ? 1 : 0;
          if (hits.unitSet(x, y, z) != e) {
            if (++mismatches < 5) ADD_FAILURE() << x << "," << y << "," << z << " expected " << e;
          }
          const double p[3] = {x + 0.5, y + 0.5, z + 0.5};
          if (hits.contains(p[0], p[1], p[2]) != e) ++mismatches;
          // containsAny() with one offset, rotated, lands on the same unit.
          const double R[3][3] = {{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
          const std::array<double, 3> d{{-0.25, 0.125, 0.0}};  // R d = (-0.125, -0.25, 0)
          const double c0[3] = {p[0] + 0.125, p[1] + 0.25, p[2]};
          if (hits.containsAny(c0, R, &d, 1) != e) ++mismatches;
          if (hits.containsAny<true>(c0, R, &d, 1) != e) ++mismatches;
        }
      }
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(set, 24u * 24u * 24u);
    // Far outside the map, on every side.
    for (const double far : {-1e8, -1000.0, 1000.0, 1e8}) {
      EXPECT_FALSE(hits.contains(far, 20.0, 10.0));
      EXPECT_FALSE(hits.contains(20.0, far, 10.0));
      EXPECT_FALSE(hits.contains(20.0, 20.0, far));
    }
    // All three kinds of brick, and superbricks stored as one flag.
    const HitMap::Layout layout = hits.layout();
    EXPECT_GT(layout.setBricks, 0u);
    EXPECT_GT(layout.clearBricks, 0u);
    EXPECT_GT(layout.storedBricks, 0u);
    EXPECT_GT(layout.tables, 0u);
    EXPECT_GT(layout.flaggedSuperbricks, 0u);
    // Sparse: far less than the dense bitmap of the same units.
    EXPECT_LT(hits.memoryBytes(), expected.size() / 8);
  }
}

}  // namespace
}  // namespace voxbench::collision
