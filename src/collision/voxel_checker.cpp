#include "voxbench/collision/voxel_checker.hpp"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <random>
#include <vector>

#include <octomap/OcTree.h>

#include "box_query.hpp"
#include "box_sweep.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {

namespace {

using detail::floorWide;
using detail::kMargin;
using detail::makeQuery;
using detail::Query;

// Memory per hit map: beyond it a map takes coarser units (or is left out). On the largest maps the
// hit maps would otherwise double the checker's memory for little speed: 2-cell units on the
// factory map (375 x 427 m at 0.05 m, 28 MiB for the ball and the cylinder) take 23% fewer
// instructions a query but are 8% slower (their lookups miss the caches).
constexpr std::size_t kHitMapBytes = std::size_t{8} << 20;
// A dense bitmap larger than this is beyond the caches: hit map lookups next to it miss (see
// defaultStrategy()).
constexpr std::size_t kCachedBytes = std::size_t{8} << 20;

enum class Class { kOut, kIn, kMaybe };

// The axis-aligned box with centre m and half sides h against the query box, on the 3 grid axes
// and the 3 box axes: kOut when one separates them, kIn when it lies inside, kMaybe otherwise.
// `depth` is how far the box reaches past the query box's faces relative to their half widths
// (<= 1 inside): undecided boxes with the smaller value are searched first.
inline Class classify(const Query& q, const double m[3], const double h[3], double& depth) noexcept {
  const double d0 = m[0] - q.c[0], d1 = m[1] - q.c[1], d2 = m[2] - q.c[2];
  bool out = (std::abs(d0) > h[0] + q.e[0] + kMargin) | (std::abs(d1) > h[1] + q.e[1] + kMargin) |
             (std::abs(d2) > h[2] + q.e[2] + kMargin);
  bool inside = true;
  depth = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double l = std::abs(q.R[0][k] * d0 + q.R[1][k] * d1 + q.R[2][k] * d2);
    const double r = q.Q[0][k] * h[0] + q.Q[1][k] * h[1] + q.Q[2][k] * h[2];
    out = out | (l > r + q.B[k] + kMargin);
    inside = inside & (l + r < q.B[k] - kMargin);
    depth = std::max(depth, (l + r) * q.invB[k]);
  }
  return out ? Class::kOut : (inside ? Class::kIn : Class::kMaybe);
}

// True when the centre of cell c lies inside the query box (so the cell, if occupied, collides).
inline bool centreInside(const Query& q, const double c[3]) noexcept {
  const double d[3] = {c[0] + 0.5 - q.c[0], c[1] + 0.5 - q.c[1], c[2] + 0.5 - q.c[2]};
  for (int k = 0; k < 3; ++k) {
    if (!(std::abs(q.R[0][k] * d[0] + q.R[1][k] * d[1] + q.R[2][k] * d[2]) < q.B[k] - kMargin)) return false;
  }
  return true;
}

// Undecided children in the order they are searched (ascending depth), by insertion.
template <typename T, int N>
struct Undecided {
  T item[N];
  double key[N];
  int count = 0;
  [[nodiscard]] bool full() const noexcept { return count == N; }
  void add(const T& t, double k) noexcept {
    int i = count++;
    for (; i > 0 && key[i - 1] > k; --i) {
      item[i] = item[i - 1];
      key[i] = key[i - 1];
    }
    item[i] = t;
    key[i] = k;
  }
};

// Tight bounds of the set bits of a block word (VoxelTree::blockBounds()), w != 0, as centre and
// half sides relative to the block's lower corner.
inline void blockBox(std::uint64_t w, double m[3], double h[3]) noexcept {
  int lo[3], hi[3];
  VoxelTree::blockBounds(w, lo, hi);
  for (int a = 0; a < 3; ++a) {
    m[a] = (lo[a] + hi[a] + 1) * 0.5;
    h[a] = (hi[a] + 1 - lo[a]) * 0.5;
  }
}

// Children masks (bit = x + 4 y + 16 z) of the children whose coordinate on one axis lies in
// [lo, hi]: kAxisMask[axis][lo][hi].
constexpr auto kAxisMask = [] {
  std::array<std::array<std::array<std::uint64_t, 4>, 4>, 3> t{};
  for (int axis = 0; axis < 3; ++axis) {
    for (int lo = 0; lo < 4; ++lo) {
      for (int hi = lo; hi < 4; ++hi) {
        for (int b = 0; b < 64; ++b) {
          const int v = axis == 0 ? (b & 3) : axis == 1 ? ((b >> 2) & 3) : (b >> 4);
          if (v >= lo && v <= hi) t[axis][lo][hi] |= 1ull << b;
        }
      }
    }
  }
  return t;
}();

// The children of a node with lower corner o and child side cs that the query's axis-aligned
// bounds reach.
inline std::uint64_t reachable(const Query& q, const int o[3], int cs) noexcept {
  std::uint64_t mask = ~0ull;
  const double inv = 1.0 / cs;
  for (int a = 0; a < 3; ++a) {
    const double lo = (q.c[a] - q.e[a] - kMargin - o[a]) * inv, hi = (q.c[a] + q.e[a] + kMargin - o[a]) * inv;
    if (hi < 0.0 || lo >= 4.0) return 0;
    const int l = lo <= 0.0 ? 0 : static_cast<int>(lo), h = hi >= 3.0 ? 3 : static_cast<int>(hi);
    mask &= kAxisMask[static_cast<std::size_t>(a)][static_cast<std::size_t>(l)][static_cast<std::size_t>(h)];
  }
  return mask;
}

// Depth-first walk of the tree for one query.
class Walker {
 public:
  Walker(const VoxelTree& tree, const Query& q, const core::Pose& pose, const core::BoxSize& box)
      : t_(tree), q_(q), exact_(tree, pose, box) {}

  // Non-empty node `n` of level L >= 1 with lower corner o, already undecided.
  bool node(int level, const VoxelTree::Node& n, const int o[3]) {
    if (n.first == VoxelTree::kFull) return fullNode(level, o);
    const int cs = VoxelTree::side(level - 1);
    struct Child {
      std::uint32_t index;
      int b;
    };
    Undecided<Child, 64> undecided;
    const VoxelTree::Node* below = level >= 2 ? t_.nodes(level - 1) : nullptr;
    const std::uint64_t* blocks = t_.blocks();
    const std::uint64_t near = reachable(q_, o, cs);
    // Every reachable child is classified before any is searched.
    for (std::uint64_t bits = n.mask & near; bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const std::uint32_t index = VoxelTree::childIndex(n, b);
      const double co[3] = {static_cast<double>(o[0] + (b & 3) * cs),
                            static_cast<double>(o[1] + ((b >> 2) & 3) * cs),
                            static_cast<double>(o[2] + (b >> 4) * cs)};
      double m[3], h[3];
      if (below == nullptr) {
        blockBox(blocks[index], m, h);
      } else {
        const VoxelTree::Node& c = below[index];
        for (int a = 0; a < 3; ++a) {
          m[a] = (c.lo[a] + c.hi[a] + 1) * 0.5;
          h[a] = (c.hi[a] + 1 - c.lo[a]) * 0.5;
        }
      }
      for (int a = 0; a < 3; ++a) m[a] += co[a];
      double depth;
      const Class k = classify(q_, m, h, depth);
      if (k == Class::kIn) return true;
      if (k == Class::kOut) continue;
      if (below != nullptr) {  // the child's witness cell
        const VoxelTree::Node& c = below[index];
        const double rep[3] = {co[0] + c.rep[0], co[1] + c.rep[1], co[2] + c.rep[2]};
        if (centreInside(q_, rep)) return true;
      }
      undecided.add({index, b}, depth);
    }
    // The children's own children are read next: ask for them all at once.
    if (below != nullptr) {
      for (int u = 0; u < undecided.count; ++u) prefetchChildren(level - 1, below[undecided.item[u].index]);
    }
    for (int u = 0; u < undecided.count; ++u) {
      const auto [i, b] = undecided.item[u];
      const int co[3] = {o[0] + (b & 3) * cs, o[1] + ((b >> 2) & 3) * cs, o[2] + (b >> 4) * cs};
      if (below == nullptr ? block(blocks[i], co) : node(level - 1, below[i], co)) return true;
    }
    return false;
  }

  // Starts loading the children of node n of level L >= 1.
  void prefetchChildren(int level, const VoxelTree::Node& n) const noexcept {
    if (n.first == VoxelTree::kFull) return;
    if (level == 1) {
      __builtin_prefetch(t_.blocks() + n.first);
    } else {
      __builtin_prefetch(t_.nodes(level - 1) + n.first);
    }
  }

  // A full node of level L >= 1 (every cell occupied) with lower corner o, already undecided.
  bool fullNode(int level, const int o[3]) {
    const int cs = VoxelTree::side(level - 1);
    Undecided<int, 64> undecided;
    const double h[3] = {cs * 0.5, cs * 0.5, cs * 0.5};
    for (std::uint64_t bits = reachable(q_, o, cs); bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const double m[3] = {o[0] + ((b & 3) + 0.5) * cs, o[1] + (((b >> 2) & 3) + 0.5) * cs,
                           o[2] + ((b >> 4) + 0.5) * cs};
      double depth;
      const Class k = classify(q_, m, h, depth);
      if (k == Class::kIn) return true;
      if (k == Class::kMaybe) undecided.add(b, depth);
    }
    for (int u = 0; u < undecided.count; ++u) {
      const int b = undecided.item[u];
      const int co[3] = {o[0] + (b & 3) * cs, o[1] + ((b >> 2) & 3) * cs, o[2] + (b >> 4) * cs};
      if (level >= 2 ? fullNode(level - 1, co) : block(~0ull, co)) return true;
    }
    return false;
  }

  // The occupied cells of block word w with lower corner o, already undecided: classified without
  // branching on the outcome, then a cell whose centre is inside collides; the others that may
  // touch the box wait for FCL's test.
  bool block(std::uint64_t w, const int o[3]) {
    if (!cellTable_) {
      // Body-axis offsets of the cells of a block from its first cell, per grid axis and coordinate.
      for (int k = 0; k < 3; ++k) {
        for (int v = 0; v < 4; ++v) {
          for (int a = 0; a < 3; ++a) step_[k][a][v] = q_.R[a][k] * v;
        }
        touch_[k] = q_.B[k] + q_.q[k] + kMargin;
        in_[k] = q_.B[k] - kMargin;
        reach_[k] = 0.5 + q_.e[k] + kMargin;
      }
      cellTable_ = true;
    }
    const double base[3] = {o[0] + 0.5 - q_.c[0], o[1] + 0.5 - q_.c[1], o[2] + 0.5 - q_.c[2]};
    double l0[3];
    for (int k = 0; k < 3; ++k) l0[k] = q_.R[0][k] * base[0] + q_.R[1][k] * base[1] + q_.R[2][k] * base[2];
    // Cells beyond the box's axis-aligned bounds, by coordinate within the block.
    std::uint64_t reachable = ~0ull;
    for (int a = 0; a < 3; ++a) {
      for (int v = 0; v < 4; ++v) {
        if (std::abs(base[a] + v) > reach_[a])
          reachable &= ~kAxisMask[static_cast<std::size_t>(a)][static_cast<std::size_t>(v)]
                                 [static_cast<std::size_t>(v)];
      }
    }
    std::uint64_t inside = 0, maybe = 0;
    for (std::uint64_t bits = w & reachable; bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const int x = b & 3, y = (b >> 2) & 3, z = b >> 4;
      const double l0b = std::abs(l0[0] + step_[0][0][x] + step_[0][1][y] + step_[0][2][z]);
      const double l1b = std::abs(l0[1] + step_[1][0][x] + step_[1][1][y] + step_[1][2][z]);
      const double l2b = std::abs(l0[2] + step_[2][0][x] + step_[2][1][y] + step_[2][2][z]);
      const bool out = (l0b > touch_[0]) | (l1b > touch_[1]) | (l2b > touch_[2]);
      const bool centre = (l0b < in_[0]) & (l1b < in_[1]) & (l2b < in_[2]);
      inside |= static_cast<std::uint64_t>(centre) << b;  // the cell holds a point of the box
      maybe |= static_cast<std::uint64_t>(!out & !centre) << b;
    }
    if (inside != 0) return true;
    for (; maybe != 0; maybe &= maybe - 1) {
      const int b = std::countr_zero(maybe);
      const int cell[3] = {o[0] + (b & 3), o[1] + ((b >> 2) & 3), o[2] + (b >> 4)};
      if (pending_ == static_cast<int>(std::size(cells_))) {
        if (exact_(cell)) return true;
      } else {
        cells_[pending_++] = {cell[0], cell[1], cell[2]};
      }
    }
    return false;
  }

  // FCL's test on every cell left undecided.
  bool finish() {
    for (int p = 0; p < pending_; ++p) {
      if (exact_(cells_[p].data())) return true;
    }
    return false;
  }

 private:
  const VoxelTree& t_;
  const Query& q_;
  detail::ExactCellTest exact_;  // FCL's test of the cells left undecided
  bool cellTable_ = false;
  double step_[3][3][4];  // step_[k][a][v]: body coordinate k of v cells along grid axis a
  double touch_[3], in_[3], reach_[3];
  std::array<int, 3> cells_[256];
  int pending_ = 0;
};

// Probes: points inside the box (inset by half a cell from its faces); an occupied cell holding
// one collides. With the tree's dense bitmap (one bit test each) a 3 x 3 x 3 lattice, its lowest
// layer first (ground contact); without it each probe walks the tree, so only the centres of the
// lowest face and of the box.
bool probesHit(const VoxelTree& tree, const Query& q) noexcept {
  double step[3][3];  // step[m]: grid offset of one lattice step along body axis m
  for (int m = 0; m < 3; ++m) {
    const double inset = std::max(q.B[m] - 0.5, 0.5 * q.B[m]);
    for (int a = 0; a < 3; ++a) step[m][a] = q.R[a][m] * inset;
  }
  const bool lattice = tree.denseBitmap();
  const int around = lattice ? 3 : 1;
  static constexpr int kOrder[3] = {0, -1, 1};
  for (int dz : {-1, 0, 1}) {
    if (!lattice && dz == 1) break;
    for (int iy = 0; iy < around; ++iy) {
      for (int ix = 0; ix < around; ++ix) {
        const int dx = kOrder[ix], dy = kOrder[iy];
        const double p0 = q.c[0] + dx * step[0][0] + dy * step[1][0] + dz * step[2][0];
        const double p1 = q.c[1] + dx * step[0][1] + dy * step[1][1] + dz * step[2][1];
        const double p2 = q.c[2] + dx * step[0][2] + dy * step[1][2] + dz * step[2][2];
        if (tree.occupied(floorWide(p0), floorWide(p1), floorWide(p2))) return true;
      }
    }
  }
  return false;
}

// Up to 26 centres of a shape inscribed in a box whose half sides exceed the shape's by `core`
// (cells, per body axis): the corners, edge and face midpoints of the core, the centre left out
// (probed first, without the rotation); the farthest from the centre first (a box next to a surface
// reaches it with its ends; 1% fewer instructions a query than lattice order). A finer lattice
// (24 positions for a flat box) costs more lookups than it saves walks (callgrind, 4 maps: 7-10%
// more instructions a query).
int coreLattice(const double core[3], std::array<std::array<double, 3>, 26>& out) noexcept {
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int d[3] = {dx, dy, dz};
        bool degenerate = dx == 0 && dy == 0 && dz == 0;
        for (int a = 0; a < 3; ++a) degenerate = degenerate || (d[a] != 0 && !(core[a] > 0.0));
        if (degenerate) continue;
        out[static_cast<std::size_t>(n++)] = {dx * core[0], dy * core[1], dz * core[2]};
      }
    }
  }
  auto norm = [](const std::array<double, 3>& p) { return p[0] * p[0] + p[1] * p[1] + p[2] * p[2]; };
  std::stable_sort(out.begin(), out.begin() + n,
                   [&](const auto& a, const auto& b) { return norm(a) > norm(b); });
  return n;
}

}  // namespace

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box) : VoxelChecker(map, box, nullptr) {}

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box, const Strategy& strategy)
    : VoxelChecker(map, box, &strategy) {}

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box, const Strategy* strategy)
    : box_(box) {
  const auto start = std::chrono::steady_clock::now();
  const double diameter =
      std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z) / map.tree().getResolution();
  tree_ = VoxelTree::build(map.tree(), static_cast<int>(std::min(diameter, 256.0)));
  radius_ = 0.5 * std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z);
  slack_ = 1e-6 * tree_.resolution() + 1e-9;
  invRes_ = 1.0 / tree_.resolution();
  {
    const DistanceField field = DistanceField::build(tree_, radius_ + 0.2, 0.1);
    clear_ = ClearBits(field, radius_ + slack_);
    clearBlock_ = field.empty() ? 0 : field.cellsPerBlock();
    clearInvBlock_ = field.empty() ? 0.0 : 1.0 / clearBlock_;  // a power of two: exact
  }
  {
    // The inscribed ball and upright cylinder, shrunk by the margin so that any occupied cell they
    // reach overlaps the box by more than rounding (FCL reports it too), and the circumscribed
    // cylinder, grown by it.
    const double side[3] = {box.x, box.y, box.z};
    for (int a = 0; a < 3; ++a) {
      half_[a] = side[a] * 0.5 * invRes_;
      invHalf_[a] = half_[a] > 0.0 ? 1.0 / half_[a] : 1e300;
    }
    const double* B = half_;
    const auto& bricks = tree_.denseBricks();
    denseUncached_ =
        static_cast<double>(bricks[0]) * bricks[1] * bricks[2] * 64.0 > static_cast<double>(kCachedBytes);
    strategy_ = strategy != nullptr ? *strategy : defaultStrategy();
    if (!tree_.denseBitmap()) strategy_.uprightSweep = strategy_.rotatedSweep = false;
    if (!strategy_.uprightSweep) strategy_.uprightMaps = true;  // the walk reads them in any case
    const double ball = std::min(B[0], std::min(B[1], B[2])), disc = std::min(B[0], B[1]);
    hitBall_ = HitMap::build(tree_, HitMap::Bound::kCertain, HitMap::Shape::kBall, ball - kMargin, 0.0,
                             kHitMapBytes);
    // The upright maps, unless yaw-only poses go from the clearance field straight to the sweep
    // (which takes every box the strategy gives it).
    if (!strategy_.uprightSweep || strategy_.uprightMaps) {
      hitUpright_ = HitMap::build(tree_, HitMap::Bound::kCertain, HitMap::Shape::kCylinder, disc - kMargin,
                                  B[2] - kMargin, kHitMapBytes);
      // The upright circumscribed cylinder, grown by the margin: a yaw-only box lies inside it, so
      // where it reaches no occupied cell the box is free. Units coarser than a quarter of its radius
      // (large maps) leave too few poses clear to pay for the map (factory map: none faster).
      const double around = std::sqrt(B[0] * B[0] + B[1] * B[1]);
      nearUpright_ = HitMap::build(tree_, HitMap::Bound::kPossible, HitMap::Shape::kCylinder,
                                   around + kMargin, B[2] + kMargin, kHitMapBytes);
      if (4.0 * nearUpright_.cellsPerUnit() > around) nearUpright_ = HitMap{};
    }
    ballIsCell_ = hitBall_.empty() && tree_.denseBitmap() && ball > kMargin;
    const double ballCore[3] = {B[0] - ball, B[1] - ball, B[2] - ball};
    const double uprightCore[3] = {B[0] - disc, B[1] - disc, 0.0};
    ballCoreCount_ = coreLattice(ballCore, ballCore_);
    uprightCoreCount_ = coreLattice(uprightCore, uprightCore_);
  }
  // Probes cost a few bit tests (or tree walks) on every query that gets that far, and save a walk
  // when they find a hit: they are used where they find one on at least 30% of the poses that the
  // inscribed shapes leave undecided, of 1024 poses next to occupied cells (fixed seed: the same
  // map and box always make the same choice; either choice gives the same answers). Through the
  // tree only where surfaces fill their blocks.
  probes_ = tree_.denseBitmap() ||
            static_cast<double>(tree_.occupiedCells()) >= 8.0 * static_cast<double>(tree_.blockCount());
  if (probes_) {
    std::vector<std::array<int, 3>> cells;
    const std::size_t stride = std::max<std::size_t>(1, tree_.blockCount() / 1024);
    std::size_t n = 0;
    tree_.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
      if (n++ % stride != 0) return;
      const int b = std::countr_zero(w);
      cells.push_back({x + (b & 3), y + ((b >> 2) & 3), z + (b >> 4)});
    });
    std::mt19937_64 rng(0x70726f6265ull);
    std::uniform_real_distribution<double> offset(-radius_, radius_), angle(-M_PI, M_PI);
    std::size_t hits = 0, reached = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      core::Pose p;
      p.x = tree_.boundary(0, 0) + (cells[i][0] + 0.5) * tree_.resolution() + offset(rng);
      p.y = tree_.boundary(1, 0) + (cells[i][1] + 0.5) * tree_.resolution() + offset(rng);
      p.z = tree_.boundary(2, 0) + (cells[i][2] + 0.5) * tree_.resolution() + offset(rng);
      p.yaw = angle(rng);
      if (i % 2 == 1) {
        p.roll = angle(rng);
        p.pitch = angle(rng) / 2;
      }
      double u[3];
      toGrid(p, u);
      const Query q = makeQuery(p, u, half_, invHalf_);
      const bool upright = p.roll == 0.0 && p.pitch == 0.0 && !hitUpright_.empty();
      if (centreHits(upright, u) || coreHits(upright, u, q.R)) continue;  // decided before the probes
      ++reached;
      hits += probesHit(tree_, q) ? 1 : 0;
    }
    probes_ = reached > 0 && static_cast<double>(hits) >= 0.3 * static_cast<double>(reached);
  }
  reachLo_ = -radius_ * invRes_ - 1.0;
  for (std::size_t a = 0; a < 3; ++a) reachHi_[a] = tree_.dims()[a] + radius_ * invRes_ + 1.0;
  buildTime_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
}

VoxelChecker::Strategy VoxelChecker::defaultStrategy() const noexcept {
  Strategy s;
  if (!tree_.denseBitmap()) return s;
  // Measured with `voxbench bench collision` on the maps of ../shared/data/octomaps (README):
  //   - the upright sweep beats the walk on every map whose box it takes (up to 57 cells across);
  //   - the upright hit maps cost three dependent loads each; on a map whose dense bitmap is beyond
  //     the caches (ROSExamples: 27 MiB) those miss, and the sweep alone is faster;
  //   - the rotated sweep visits the rows of the box's y-z bounds that hold a bit: it beats the walk
  //     while the box's bounding diameter is up to about 36 cells (`bench collision --strategies`:
  //     geb079, 27 cells: +6%; nav2, 44 cells: -3%). It finds hits sooner, the walk proves free
  //     poses sooner (its nodes' tight bounds).
  const double across = 2.0 * std::sqrt(half_[0] * half_[0] + half_[1] * half_[1]) + 2.0;
  s.uprightSweep = across < detail::kSweepWidth;
  s.uprightMaps = !denseUncached_;
  s.rotatedSweep = 2.0 * radius_ * invRes_ <= 36.0;
  return s;
}

bool VoxelChecker::centreHits(bool upright, const double u[3]) const noexcept {
  if (upright) return hitUpright_.contains(u[0], u[1], u[2]);
  if (ballIsCell_) return tree_.occupied(floorWide(u[0]), floorWide(u[1]), floorWide(u[2]));
  return hitBall_.contains(u[0], u[1], u[2]);
}

bool VoxelChecker::coreHits(bool upright, const double u[3], const double R[3][3]) const noexcept {
  if (upright) {  // R is a rotation about z: the cylinder stays upright
    for (int i = 0; i < uprightCoreCount_; ++i) {
      const auto& d = uprightCore_[static_cast<std::size_t>(i)];
      if (hitUpright_.contains(u[0] + R[0][0] * d[0] + R[0][1] * d[1], u[1] + R[1][0] * d[0] + R[1][1] * d[1],
                               u[2]))
        return true;
    }
    return false;
  }
  if (!ballIsCell_ && hitBall_.empty()) return false;
  for (int i = 0; i < ballCoreCount_; ++i) {
    const auto& d = ballCore_[static_cast<std::size_t>(i)];
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = u[a] + R[a][0] * d[0] + R[a][1] * d[1] + R[a][2] * d[2];
    if (ballIsCell_ ? tree_.occupied(floorWide(p[0]), floorWide(p[1]), floorWide(p[2]))
                    : hitBall_.contains(p[0], p[1], p[2]))
      return true;
  }
  return false;
}

bool VoxelChecker::collides(const core::Pose& pose) const {
  countCheck();
  return decide(pose);
}

bool VoxelChecker::decide(const core::Pose& pose) const noexcept {
  if (tree_.empty()) return false;

  double u[3];
  toGrid(pose, u);
  // 1. Rotation-free: the box's bounding sphere outside the grid, or within the clearance of the
  // centre's block, is free.
  const double radius = radius_ * invRes_;
  if (!((u[0] >= reachLo_) & (u[1] >= reachLo_) & (u[2] >= reachLo_) & (u[0] <= reachHi_[0]) &
        (u[1] <= reachHi_[1]) & (u[2] <= reachHi_[2])))
    return false;  // also NaN
  if (!clear_.empty()) {
    const double invK = clearInvBlock_;
    if (clear_.clear(floorWide(u[0] * invK), floorWide(u[1] * invK), floorWide(u[2] * invK))) return false;
  }
  // 2. Rotation-free hits: the inscribed ball (or, yaw only, the upright cylinder) at the centre.
  const bool yawOnly = pose.roll == 0.0 && pose.pitch == 0.0;
  const bool upright = yawOnly && !hitUpright_.empty();
  const bool maps = !yawOnly || !strategy_.uprightSweep || strategy_.uprightMaps;
  if (maps && centreHits(upright, u)) return true;
  // 3. Rotation-free: no occupied cell near the upright circumscribed cylinder (yaw only) is free.
  if (yawOnly && maps && !nearUpright_.empty() && !nearUpright_.contains(u[0], u[1], u[2])) return false;

  // The sweep reads the dense bitmap's bricks around the centre: on a bitmap beyond the caches,
  // start loading them (those under the bounding sphere's bounds, at most 3 per axis) while the
  // rotation is computed (ROSExamples: 10% faster; botanbot, whose bitmap is 3.5 MiB: 4% slower).
  const bool sweep = yawOnly ? strategy_.uprightSweep : strategy_.rotatedSweep;
  if (denseUncached_ && sweep) {
    const auto& o = tree_.denseOrigin();
    const auto& nb = tree_.denseBricks();
    unsigned lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const int l = floorWide(u[a] - radius) - o[static_cast<std::size_t>(a)];
      const int h = floorWide(u[a] + radius) - o[static_cast<std::size_t>(a)];
      const int last = static_cast<int>(nb[static_cast<std::size_t>(a)]) - 1;
      lo[a] = static_cast<unsigned>(std::clamp(l >> 3, 0, last));
      hi[a] = static_cast<unsigned>(std::clamp(h >> 3, 0, last));
    }
    for (unsigned z = lo[2]; z <= std::min(hi[2], lo[2] + 2); ++z) {
      for (unsigned y = lo[1]; y <= std::min(hi[1], lo[1] + 2); ++y) {
        for (unsigned x = lo[0]; x <= std::min(hi[0], lo[0] + 2); ++x)
          __builtin_prefetch(tree_.denseBrick(x, y, z));
      }
    }
  }

  // The classification's rotation (the exact one is computed only for FCL's test).
  const Query q = makeQuery(pose, u, half_, invHalf_);

  // 4. The inscribed shape moved within the box (before the walk's first step below, no top-level
  // node reaching the bounding sphere: it decides more poses than that step's free answers).
  if ((!yawOnly || !sweep) && coreHits(upright, u, q.R)) return true;

  // 5. The row sweep (box_sweep.hpp), where the strategy takes it.
  if (sweep) {
    detail::ExactCellTest exact(tree_, pose, box_);
    const detail::Sweep s =
        yawOnly ? detail::sweepUpright(tree_, q, exact) : detail::sweepRotated(tree_, q, exact);
    if (s != detail::Sweep::kUndecided) return s == detail::Sweep::kHit;
  }

  const int top = tree_.top(), ts = VoxelTree::side(top);
  const double invTs = 1.0 / ts;  // a power of two
  int r0[3], r1[3];
  for (int a = 0; a < 3; ++a) {
    r0[a] = std::max(floorWide((u[a] - radius - 1.0) * invTs), 0);
    r1[a] = std::min(floorWide((u[a] + radius + 1.0) * invTs), tree_.rootDims()[a] - 1);
  }
  const VoxelTree::Node* tops = tree_.nodes(top);
  const double reach2 = (radius + kMargin) * (radius + kMargin);
  struct TopNode {
    std::uint32_t index;
    int o[3];
  };
  TopNode near[64];
  int nearCount = 0;
  bool overflow = false;  // more than 64 (a box far larger than the top level's nodes): scan again
  for (int z = r0[2]; z <= r1[2]; ++z) {
    for (int y = r0[1]; y <= r1[1]; ++y) {
      for (int x = r0[0]; x <= r1[0]; ++x) {
        if (!tree_.rootOccupied(x, y, z)) continue;
        const TopNode t{tree_.root(x, y, z) - 1, {x * ts, y * ts, z * ts}};
        const VoxelTree::Node& n = tops[t.index];
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double lo = t.o[a] + n.lo[a], hi = t.o[a] + n.hi[a] + 1.0;
          const double g = u[a] < lo ? lo - u[a] : (u[a] > hi ? u[a] - hi : 0.0);
          d2 += g * g;
        }
        if (d2 > reach2) continue;
        if (nearCount < static_cast<int>(std::size(near))) {
          near[nearCount++] = t;
        } else {
          overflow = true;
        }
      }
    }
  }
  if (nearCount == 0) return false;

  // 6. Probes (probesHit()), where they pay off on this map (see the constructor).
  if (probes_ && probesHit(tree_, q)) return true;

  // 7. The walk: the top-level nodes, all classified before any is descended.
  Walker walker(tree_, q, pose, box_);
  Undecided<TopNode, 64> undecided;
  auto classifyTop = [&](const TopNode& t) {  // true on a certain hit
    const VoxelTree::Node& n = tops[t.index];
    double m[3], h[3];
    for (int a = 0; a < 3; ++a) {
      m[a] = t.o[a] + (n.lo[a] + n.hi[a] + 1) * 0.5;
      h[a] = (n.hi[a] + 1 - n.lo[a]) * 0.5;
    }
    double depth;
    const Class k = classify(q, m, h, depth);
    if (k == Class::kIn) return true;
    if (k == Class::kOut) return false;
    const double rep[3] = {static_cast<double>(t.o[0] + n.rep[0]), static_cast<double>(t.o[1] + n.rep[1]),
                           static_cast<double>(t.o[2] + n.rep[2])};
    if (centreInside(q, rep)) return true;
    if (!undecided.full()) {
      undecided.add(t, depth);
      return false;
    }
    return walker.node(top, n, t.o);
  };
  if (!overflow) {
    for (int i = 0; i < nearCount; ++i) {
      if (classifyTop(near[i])) return true;
    }
  } else {
    for (int z = r0[2]; z <= r1[2]; ++z) {
      for (int y = r0[1]; y <= r1[1]; ++y) {
        for (int x = r0[0]; x <= r1[0]; ++x) {
          if (tree_.rootOccupied(x, y, z) &&
              classifyTop({tree_.root(x, y, z) - 1, {x * ts, y * ts, z * ts}})) {
            return true;
          }
        }
      }
    }
  }
  for (int i = 0; i < undecided.count; ++i) walker.prefetchChildren(top, tops[undecided.item[i].index]);
  for (int i = 0; i < undecided.count; ++i) {
    if (walker.node(top, tops[undecided.item[i].index], undecided.item[i].o)) return true;
  }
  // 8. FCL's test on the cells left undecided.
  return walker.finish();
}

}  // namespace voxbench::collision
