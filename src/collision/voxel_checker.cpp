#include "voxbench/collision/voxel_checker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include <octomap/OcTree.h>

#include "voxel/box_query.hpp"
#include "voxel/box_sweep.hpp"
#include "voxel/isa.hpp"
#include "voxel/tree_walk.hpp"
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
// The ball map keeps every brick (one load a lookup instead of two: HitMap's "Layout") where they
// take at most this much: a full-3D query reads it up to 9 times (the centre and its core lattice).
// `bench collision --voxel-only` against the table, in turns in one process: forest0 and geb079
// 0.93 of the time, big_forest0 0.95, nav2 0.94-0.96, freiburg 0.98. botanbot, whose ball map
// would grow from 0.4 to 3.7 MiB, gained nothing in alternate runs and keeps the table. The upright
// maps, read at most twice a yaw-only query, keep theirs: stored whole too, freiburg's yaw-only
// poses took 1.13 of the time, nav2's 1.02, forest0's and big_forest0's 0.95.
constexpr std::size_t kDenseBallBytes = std::size_t{2} << 20;
// A dense bitmap larger than this is beyond the caches: hit map lookups next to it miss (see
// defaultStrategy()).
constexpr std::size_t kCachedBytes = std::size_t{8} << 20;
// A core's L2 cache. Beyond it, the walk prefetches each node's reachable children, which pays for
// its instructions where the tree's nodes and blocks (walkBytes()) exceed it (factory map, 6.7 MiB:
// 5% faster; freiburg, 0.4 MiB: 2% slower, so not there).
constexpr std::size_t kL2Bytes = std::size_t{1} << 20;
// Beyond this much memory (memoryBytes()), the hit maps' brick tables are prefetched before the
// clearance bit is read: freiburg 6% (7.3 MiB) and botanbot 4% (5.1 MiB) faster, the factory map
// 9% (10 MiB) when it kept hit maps; no faster on big_forest0 (2.8 MiB) and geb079 (1.9 MiB); nav2
// (1.05 MiB) 2% and forest0 (0.4 MiB) 4% slower (sizes before the ball map kept every brick).
constexpr std::size_t kMapsPrefetchBytes = std::size_t{4} << 20;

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

bool x86v3Available() noexcept {
  return detail::x86v3Supported();
}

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
    walkUncached_ = tree_.walkBytes() > kL2Bytes;
    strategy_ = strategy != nullptr ? *strategy : defaultStrategy();
    if (!tree_.denseBitmap()) strategy_.uprightSweep = strategy_.rotatedSweep = false;
    strategy_.flatSweep = strategy_.flatSweep && strategy_.rotatedSweep && tree_.flatColumns();
    strategy_.flatUpright = strategy_.flatUpright && strategy_.uprightSweep && tree_.flatColumns();
    strategy_.x86v3 = strategy_.x86v3 && x86v3Available();
    if (strategy_.columns) {
      columns_ = CellColumns::build(tree_);
      strategy_.columns = !columns_.empty();
    }
    // The walk reads the upright maps in any case (coreHits()).
    if (!strategy_.uprightSweep && !strategy_.columns) strategy_.uprightMaps = true;
    const double ball = std::min(B[0], std::min(B[1], B[2])), disc = std::min(B[0], B[1]);
    hitBall_ = HitMap::build(tree_, HitMap::Bound::kCertain, HitMap::Shape::kBall, ball - kMargin, 0.0,
                             kHitMapBytes, HitMap::kDefaultWork, HitMap::Index::kAuto, kDenseBallBytes);
    // The upright maps, unless yaw-only poses go from the clearance field straight to the sweep
    // (which takes every box the strategy gives it).
    if (strategy_.uprightMaps) {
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
    // A yaw-only box that the walk takes (no upright sweep) also asks the ball map at the core
    // points whose ball reaches more than a cell beyond the upright cylinder: a square box's
    // corners, which no cylinder inside it reaches (freiburg, whose box is too wide for the sweeps:
    // 0.976 of the time, in turns in one process; the yaw-only hits left to the walk took 2,100-2,300
    // TSC ticks each, twice a full-3D pose's).
    if (!hitBall_.empty() && !hitUpright_.empty()) {
      for (int i = 0; i < ballCoreCount_; ++i) {
        const auto& d = ballCore_[static_cast<std::size_t>(i)];
        if (std::sqrt(d[0] * d[0] + d[1] * d[1]) + ball > disc + 1.0 && d[2] == 0.0)
          uprightBallCore_[static_cast<std::size_t>(uprightBallCoreCount_++)] = d;
      }
    }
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
      if (centreHits<false>(upright, u) || coreHits<false>(upright, u, q.R))
        continue;  // decided before the probes
      ++reached;
      hits += detail::probesHit(tree_, q) ? 1 : 0;
    }
    probes_ = reached > 0 && static_cast<double>(hits) >= 0.3 * static_cast<double>(reached);
  }
  mapsUncached_ = memoryBytes() > kMapsPrefetchBytes &&
                  !(hitBall_.empty() && hitUpright_.empty() && nearUpright_.empty());
  reachLo_ = -radius_ * invRes_ - 1.0;
  for (std::size_t a = 0; a < 3; ++a) reachHi_[a] = tree_.dims()[a] + radius_ * invRes_ + 1.0;
  buildTime_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
}

VoxelChecker::Strategy VoxelChecker::defaultStrategy() const noexcept {
  Strategy s;
  // Cells far apart (fewer than 2 a block of 4^3): the columns read a few runs of cells where the
  // walk would descend four levels to blocks of one cell each (factory map, 482k cells in as many
  // blocks: 21x FCL's speed with the walk, 50x with the columns; its upright hit maps then cost more
  // misses than they save, and 7 MiB).
  if (static_cast<double>(tree_.occupiedCells()) < 2.0 * static_cast<double>(tree_.blockCount())) {
    s.columns = true;
    s.uprightMaps = false;
  }
  if (!tree_.denseBitmap()) return s;
  // Measured with `voxbench bench collision` on the maps of ../shared/data/octomaps (README):
  //   - the upright sweep beats the walk on every map whose box it takes (up to 57 cells across);
  //   - the upright hit maps cost three dependent loads each; on a map whose dense bitmap is beyond
  //     the caches (ROSExamples: 27 MiB) those miss, and the sweep alone is faster;
  //   - the rotated sweep visits the rows of the box's y-z bounds that hold a bit: it beats the walk
  //     while the box's bounding diameter is up to about 48 cells (`bench collision --strategies`:
  //     geb079, 27 cells: +6%; nav2, 44 cells: +8% since the sweep skips empty bricks and cells
  //     beyond the rows' reach, -3% before). It finds hits sooner, the walk proves free poses
  //     sooner (its nodes' tight bounds).
  const double across = 2.0 * std::sqrt(half_[0] * half_[0] + half_[1] * half_[1]) + 2.0;
  s.uprightSweep = across < detail::kSweepWidth;
  s.uprightMaps = !denseUncached_;
  s.rotatedSweep = 2.0 * radius_ * invRes_ <= 48.0;
  //   - on a map no higher than two bricks (a slab: VoxelTree::flatColumns()), the flat sweep
  //     takes its layers as one (nav2, 10 layers: 15% faster; on maps 5 to 28 bricks high, had they
  //     kept the flat columns, it was 12-36% slower than the rotated sweep, which visits each
  //     layer: geb079 alike).
  s.flatSweep = s.rotatedSweep && tree_.flatColumns();
  //   - and so does the upright sweep (nav2: 2.3% faster; yaw-only poses, 0.88 of the time on
  //     uniform ones): one word per column of bricks instead of a brick per layer of bricks.
  s.flatUpright = s.uprightSweep && tree_.flatColumns();
  return s;
}

template <bool X86V3>
VOXBENCH_ALWAYS_INLINE bool VoxelChecker::centreHits(bool upright, const double u[3]) const noexcept {
  if (upright) return hitUpright_.contains<X86V3>(u[0], u[1], u[2]);
  if (ballIsCell_) return tree_.occupied(floorWide(u[0]), floorWide(u[1]), floorWide(u[2]));
  return hitBall_.contains<X86V3>(u[0], u[1], u[2]);
}

template <bool X86V3>
VOXBENCH_ALWAYS_INLINE bool VoxelChecker::coreHits(bool upright, const double u[3],
                                                   const double R[3][3]) const noexcept {
  // R is a rotation about z when upright: the cylinder stays upright, and the offsets (z = 0) keep
  // u[2] bit for bit.
  if (upright)
    return hitUpright_.containsAny<X86V3>(u, R, uprightCore_.data(), uprightCoreCount_) ||
           (uprightBallCoreCount_ > 0 &&
            hitBall_.containsAny<X86V3>(u, R, uprightBallCore_.data(), uprightBallCoreCount_));
  if (!ballIsCell_)
    return !hitBall_.empty() && hitBall_.containsAny<X86V3>(u, R, ballCore_.data(), ballCoreCount_);
  for (int i = 0; i < ballCoreCount_; ++i) {
    const auto& d = ballCore_[static_cast<std::size_t>(i)];
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = u[a] + R[a][0] * d[0] + R[a][1] * d[1] + R[a][2] * d[2];
    if (tree_.occupied(floorWide(p[0]), floorWide(p[1]), floorWide(p[2]))) return true;
  }
  return false;
}

bool VoxelChecker::collides(const core::Pose& pose) const {
  countCheck();
  return decide(pose);
}

template <bool X86V3>
VOXBENCH_ALWAYS_INLINE bool VoxelChecker::decideWith(const core::Pose& pose) const noexcept {
  if (tree_.empty()) return false;

  double u[3];
  toGrid(pose, u);
  // 1. Rotation-free: the box's bounding sphere outside the grid, or within the clearance of the
  // centre's block, is free.
  const double radius = radius_ * invRes_;
  if (!((u[0] >= reachLo_) & (u[1] >= reachLo_) & (u[2] >= reachLo_) & (u[0] <= reachHi_[0]) &
        (u[1] <= reachHi_[1]) & (u[2] <= reachHi_[2])))
    return false;  // also NaN
  // The hit maps read next may miss the caches: their brick tables are asked for now, so that
  // those loads overlap the clearance bit's.
  const bool yawOnly = pose.roll == 0.0 && pose.pitch == 0.0;
  if (mapsUncached_) {
    if (yawOnly) {
      hitUpright_.prefetch<X86V3>(u[0], u[1], u[2]);
      nearUpright_.prefetch<X86V3>(u[0], u[1], u[2]);
    } else {
      hitBall_.prefetch<X86V3>(u[0], u[1], u[2]);
    }
  }
  if (!clear_.empty()) {
    const double invK = clearInvBlock_;
    if (clear_.clear(floorWide(u[0] * invK), floorWide(u[1] * invK), floorWide(u[2] * invK))) return false;
  }
  // 2. Rotation-free hits: the inscribed ball (or, yaw only, the upright cylinder) at the centre.
  const bool upright = yawOnly && !hitUpright_.empty();
  const bool maps = !yawOnly || strategy_.uprightMaps;
  if (maps && centreHits<X86V3>(upright, u)) return true;
  // 3. Rotation-free: no occupied cell near the upright circumscribed cylinder (yaw only) is free.
  if (yawOnly && maps && !nearUpright_.empty() && !nearUpright_.contains<X86V3>(u[0], u[1], u[2]))
    return false;

  // The sweep reads the dense bitmap's bricks around the centre: on a bitmap beyond the caches,
  // start loading them (those under the bounding sphere's bounds, at most 3 per axis) while the
  // rotation is computed (ROSExamples: 10% faster; botanbot, whose bitmap is 3.5 MiB: 4% slower;
  // measured before the sweeps skipped the bricks that hold no cell, which are prefetched too).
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
  if ((!yawOnly || !sweep) && coreHits<X86V3>(upright, u, q.R)) return true;

  // 5. The row sweep (box_sweep.hpp), where the strategy takes it.
  if (sweep) {
    detail::ExactCellTest exact(tree_, pose, box_);
    const detail::Sweep s =
        X86V3 ? (yawOnly ? (strategy_.flatUpright ? detail::sweepUprightFlatX86V3(tree_, q, exact)
                                                  : detail::sweepUprightX86V3(tree_, q, exact))
                 : strategy_.flatSweep ? detail::sweepFlatX86V3(tree_, q, exact)
                                       : detail::sweepRotatedX86V3(tree_, q, exact))
              : (yawOnly               ? (strategy_.flatUpright ? detail::sweepUprightFlat(tree_, q, exact)
                                                                : detail::sweepUpright(tree_, q, exact))
                 : strategy_.flatSweep ? detail::sweepFlat(tree_, q, exact)
                                       : detail::sweepRotated(tree_, q, exact));
    if (s != detail::Sweep::kUndecided) return s == detail::Sweep::kHit;
  }

  // 6-8. The cells by column, or the probes and the walk (tree_walk.hpp).
  if (strategy_.columns) {
    detail::ExactCellTest exact(tree_, pose, box_);
    return X86V3 ? columns_.collidesX86V3(q, exact) : columns_.collides(q, exact);
  }
  return X86V3 ? detail::walkTreeX86V3(tree_, q, pose, box_, radius, probes_, walkUncached_)
               : detail::walkTree(tree_, q, pose, box_, radius, probes_, walkUncached_);
}

bool VoxelChecker::decide(const core::Pose& pose) const noexcept {
  return strategy_.x86v3 ? decideX86V3(pose) : decideBaseline(pose);
}

bool VoxelChecker::decideBaseline(const core::Pose& pose) const noexcept {
  return decideWith<false>(pose);
}

VOXBENCH_X86_V3_TARGET bool VoxelChecker::decideX86V3(const core::Pose& pose) const noexcept {
  return decideWith<true>(pose);
}

}  // namespace voxbench::collision
