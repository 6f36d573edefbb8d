#include "engine.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <random>
#include <vector>

#include "box_query.hpp"
#include "box_sweep.hpp"
#include "tree_walk.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision::detail {

namespace {

// The memory and cache thresholds of the build's choices (docs/collision.md, "Memory").
// Memory per hit map: beyond it a map takes coarser units (or is left out).
constexpr std::size_t kHitMapBytes = std::size_t{8} << 20;
// The ball map keeps every brick (one load a lookup) where they take at most this much.
constexpr std::size_t kDenseBallBytes = std::size_t{2} << 20;
// A dense bitmap larger than this is beyond the caches: hit map lookups next to it miss.
constexpr std::size_t kCachedBytes = std::size_t{8} << 20;
// A core's L2 cache: beyond it, the walk prefetches each node's reachable children.
constexpr std::size_t kL2Bytes = std::size_t{1} << 20;
// Beyond this much memory, the hit maps' brick tables are prefetched before the clearance bit is read.
constexpr std::size_t kMapsPrefetchBytes = std::size_t{4} << 20;

// Up to 26 centres of a shape inscribed in a box whose half sides exceed the shape's by `core`
// (cells, per body axis): the corners, edge and face midpoints of the core, the centre left out
// (probed first, without the rotation), the farthest from the centre first (a box next to a surface
// reaches it with its ends).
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

VoxelEngine::VoxelEngine(const env::Map& map, const core::BoxSize& box, const VoxelStrategy* strategy)
    : box_(box) {
  const auto start = std::chrono::steady_clock::now();
  const double diagonal = std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z);
  tree_ = VoxelTree::build(*env::occupiedLeaves(map),
                           static_cast<int>(std::min(diagonal / map.resolution(), 256.0)));
  radius_ = 0.5 * diagonal;
  footprintRadius_ = 0.5 * std::hypot(box.x, box.y);
  slack_ = 1e-6 * tree_.resolution() + 1e-9;
  invRes_ = 1.0 / tree_.resolution();
  const double side[3] = {box.x, box.y, box.z};
  for (int a = 0; a < 3; ++a) {
    half_[a] = side[a] * 0.5 * invRes_;
    invHalf_[a] = half_[a] > 0.0 ? 1.0 / half_[a] : 1e300;
  }
  buildClearance(radius_);
  chooseStrategy(strategy);
  buildHitMaps();
  chooseProbes();
  const std::size_t queryBytes = memoryBytes() - field_.memoryBytes();  // what queries read
  mapsUncached_ =
      queryBytes > kMapsPrefetchBytes && !(hitBall_.empty() && hitUpright_.empty() && nearUpright_.empty());
  reachLo_ = -radius_ * invRes_ - 1.0;
  for (std::size_t a = 0; a < 3; ++a) reachHi_[a] = tree_.dims()[a] + radius_ * invRes_ + 1.0;
  buildTime_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
}

void VoxelEngine::buildClearance(double radius) {
  field_ = DistanceField::build(tree_, radius + 0.2, 0.1);
  clear_ = ClearBits(field_, radius + slack_);
  clearInvBlock_ = field_.empty() ? 0.0 : 1.0 / field_.cellsPerBlock();  // a power of two: exact
}

void VoxelEngine::chooseStrategy(const VoxelStrategy* given) {
  const auto& bricks = tree_.denseBricks();
  denseUncached_ =
      static_cast<double>(bricks[0]) * bricks[1] * bricks[2] * 64.0 > static_cast<double>(kCachedBytes);
  walkUncached_ = tree_.walkBytes() > kL2Bytes;
  assert(given == nullptr || given->valid());
  strategy_ = allowed(given != nullptr ? *given : defaultStrategy());
  if (strategy_.fallback == Fallback::kColumns) {
    columns_ = CellColumns::build(tree_);
    if (columns_.empty()) strategy_.fallback = Fallback::kWalk;  // no cell to read by column
  }
  if (!strategy_.valid()) strategy_.uprightMaps = UprightMaps::kAsked;  // the walk reads them
  paths_.uprightSweep = strategy_.yawOnly != YawOnlyPath::kWalk;
  paths_.flatUpright = strategy_.yawOnly == YawOnlyPath::kFlatSweep;
  paths_.rotatedSweep = strategy_.rotated != RotatedPath::kWalk;
  paths_.flatSweep = strategy_.rotated == RotatedPath::kFlatSweep;
  paths_.columns = strategy_.fallback == Fallback::kColumns;
  paths_.uprightMaps = strategy_.uprightMaps == UprightMaps::kAsked;
  paths_.x86v3 = strategy_.code == Code::kX86V3;
}

VoxelStrategy VoxelEngine::allowed(VoxelStrategy s) const noexcept {
  if (!tree_.denseBitmap()) {
    s.yawOnly = YawOnlyPath::kWalk;
    s.rotated = RotatedPath::kWalk;
  }
  if (!tree_.flatColumns()) {
    if (s.yawOnly == YawOnlyPath::kFlatSweep) s.yawOnly = YawOnlyPath::kSweep;
    if (s.rotated == RotatedPath::kFlatSweep) s.rotated = RotatedPath::kSweep;
  }
  if (!x86v3Supported()) s.code = Code::kBaseline;
  return s;
}

VoxelStrategy VoxelEngine::defaultStrategy() const noexcept {
  VoxelStrategy s;
  // Cells far apart (fewer than 2 a block of 4^3): the columns read a few runs of cells where the
  // walk would descend four levels to blocks of one cell each; the upright maps cost more misses
  // there than they save.
  if (static_cast<double>(tree_.occupiedCells()) < 2.0 * static_cast<double>(tree_.blockCount())) {
    s.fallback = Fallback::kColumns;
    s.uprightMaps = UprightMaps::kSkipped;
  }
  if (!tree_.denseBitmap()) return s;
  // The upright sweep takes boxes up to one row word across; the upright maps are skipped where the
  // dense bitmap is beyond the caches (their lookups miss); the rotated sweep beats the walk up to a
  // bounding diameter of 48 cells; on a slab both sweeps take their flat forms.
  const double across = 2.0 * std::sqrt(half_[0] * half_[0] + half_[1] * half_[1]) + 2.0;
  const bool flat = tree_.flatColumns();
  if (across < kSweepWidth) s.yawOnly = flat ? YawOnlyPath::kFlatSweep : YawOnlyPath::kSweep;
  s.uprightMaps = denseUncached_ ? UprightMaps::kSkipped : UprightMaps::kAsked;
  if (2.0 * radius_ * invRes_ <= 48.0) s.rotated = flat ? RotatedPath::kFlatSweep : RotatedPath::kSweep;
  return s;
}

void VoxelEngine::buildHitMaps() {
  // The inscribed ball and upright cylinder, shrunk by the margin so that any occupied cell they
  // reach overlaps the box by more than rounding (FCL reports it too), and the circumscribed
  // cylinder, grown by it.
  const double* B = half_;
  const double ball = std::min(B[0], std::min(B[1], B[2])), disc = std::min(B[0], B[1]);
  hitBall_ = HitMap::build(tree_, HitMap::Bound::kCertain, HitMap::Shape::kBall, ball - kMargin, 0.0,
                           kHitMapBytes, HitMap::kDefaultWork, HitMap::Index::kAuto, kDenseBallBytes);
  // The upright maps, unless yaw-only poses go from the clearance field straight to their path.
  if (paths_.uprightMaps) {
    hitUpright_ = HitMap::build(tree_, HitMap::Bound::kCertain, HitMap::Shape::kCylinder, disc - kMargin,
                                B[2] - kMargin, kHitMapBytes);
    // A yaw-only box lies inside its upright circumscribed cylinder: where that reaches no occupied
    // cell the box is free. Units coarser than a quarter of its radius leave too few poses clear.
    const double around = std::sqrt(B[0] * B[0] + B[1] * B[1]);
    nearUpright_ = HitMap::build(tree_, HitMap::Bound::kPossible, HitMap::Shape::kCylinder, around + kMargin,
                                 B[2] + kMargin, kHitMapBytes);
    if (4.0 * nearUpright_.cellsPerUnit() > around) nearUpright_ = HitMap{};
  }
  ballIsCell_ = hitBall_.empty() && tree_.denseBitmap() && ball > kMargin;
  const double ballCore[3] = {B[0] - ball, B[1] - ball, B[2] - ball};
  const double uprightCore[3] = {B[0] - disc, B[1] - disc, 0.0};
  ballCoreCount_ = coreLattice(ballCore, ballCore_);
  uprightCoreCount_ = coreLattice(uprightCore, uprightCore_);
  // A yaw-only box also asks the ball map at the core points whose ball reaches more than a cell
  // beyond the upright cylinder (a square box's corners, which no cylinder inside it reaches).
  if (!hitBall_.empty() && !hitUpright_.empty()) {
    for (int i = 0; i < ballCoreCount_; ++i) {
      const auto& d = ballCore_[static_cast<std::size_t>(i)];
      if (std::sqrt(d[0] * d[0] + d[1] * d[1]) + ball > disc + 1.0 && d[2] == 0.0)
        uprightBallCore_[static_cast<std::size_t>(uprightBallCoreCount_++)] = d;
    }
  }
}

void VoxelEngine::chooseProbes() {
  // Probes cost a few bit tests (or tree walks) on every query that gets that far, and save a walk
  // when they find a hit: they are used where they find one on at least 30% of the poses that the
  // inscribed shapes leave undecided, of 1024 poses next to occupied cells (a fixed seed: the same
  // map and box always make the same choice). Through the tree only where surfaces fill their blocks.
  probes_ = tree_.denseBitmap() ||
            static_cast<double>(tree_.occupiedCells()) >= 8.0 * static_cast<double>(tree_.blockCount());
  if (!probes_) return;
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
    if (centreHits<Isa::kBaseline>(upright, u) || coreHits<Isa::kBaseline>(upright, u, q.R))
      continue;  // decided before the probes
    ++reached;
    hits += probesHit(tree_, q) ? 1 : 0;
  }
  probes_ = reached > 0 && static_cast<double>(hits) >= 0.3 * static_cast<double>(reached);
}

double VoxelEngine::clearance(const core::Pose& pose) const noexcept {
  if (field_.empty()) return 0.0;
  double u[3];
  toGrid(pose, u);
  // The field's bound holds for every point of the centre's block; a centre within rounding of a
  // block face may be placed in its neighbour, and the slack covers that and the subtraction.
  const double k = clearInvBlock_;
  for (double v : u) {
    if (!(std::abs(v * k) < 1e9)) return 0.0;  // also NaN
  }
  const double bound =
      field_.lowerBound(floorWide(u[0] * k), floorWide(u[1] * k), floorWide(u[2] * k)) - radius_ - slack_;
  return bound > 0.0 ? bound : 0.0;
}

const PlanarField* VoxelEngine::planarLayer(double z) const {
  const double lo = z - 0.5 * box_.z, hi = z + 0.5 * box_.z;
  const PlanarField* last = planarLast_.load(std::memory_order_acquire);
  if (last != nullptr && last->zLo() == lo && last->zHi() == hi) return last;
  std::lock_guard lock(planarMutex_);
  for (const auto& f : planar_) {
    if (f->zLo() == lo && f->zHi() == hi) {
      planarLast_.store(f.get(), std::memory_order_release);
      return f.get();
    }
  }
  if (planar_.size() >= kPlanarLayers || !std::isfinite(lo) || !std::isfinite(hi)) return nullptr;
  // Cells within 1e-6 m of the band count as in it: FCL's test of the box's z faces rounds far less.
  planar_.push_back(std::make_unique<const PlanarField>(PlanarField::build(tree_, lo, hi, 1e-6)));
  planarLast_.store(planar_.back().get(), std::memory_order_release);
  return planar_.back().get();
}

std::size_t VoxelEngine::planarBytes() const {
  std::lock_guard lock(planarMutex_);
  std::size_t bytes = 0;
  for (const auto& f : planar_) bytes += f->memoryBytes();
  return bytes;
}

double VoxelEngine::planarClearance(const core::Pose& pose) const noexcept {
  // Only an upright box's footprint is a disc of footprintRadius_ at every yaw.
  if (pose.roll != 0.0 || pose.pitch != 0.0 || tree_.empty()) return clearance(pose);
  const PlanarField* f = nullptr;
  try {
    f = planarLayer(pose.z);
  } catch (...) {  // no memory for a new field: the sphere's bound holds as well
    return clearance(pose);
  }
  if (f == nullptr) return clearance(pose);
  // The slack covers FCL's cell faces against the field's bins (rounding, ~1e-14 m) and the box's
  // corners against the footprint circle.
  const double bound = f->distance(pose.x, pose.y) - footprintRadius_ - 1e-6;
  return bound > 0.0 ? bound : 0.0;
}

VoxelCheckerReport VoxelEngine::report() const {
  VoxelCheckerReport r;
  r.resolution = tree_.resolution();
  r.occupiedCells = tree_.occupiedCells();
  r.blocks = tree_.blockCount();
  for (int level = 1; level <= tree_.top(); ++level) {
    r.nodes.push_back(tree_.nodeCount(level));
    r.nodeSides.push_back(VoxelTree::side(level));
  }
  r.rootDims = tree_.rootDims();
  r.denseBitmap = tree_.denseBitmap();
  r.flatColumns = tree_.flatColumns();
  r.denseLayers = tree_.denseLayers();
  r.strategy = strategy_;
  r.probes = probes_;
  r.clearBlock = clearBlock();
  r.clearTiles = clear_.tileCount();
  r.columnSide = columns_.empty() ? 0 : CellColumns::kSide;
  auto hitMap = [](const HitMap& h) {
    VoxelCheckerReport::MapReport m;
    m.present = !h.empty();
    m.cellsPerUnit = h.empty() ? 0 : h.cellsPerUnit();
    m.bytes = h.memoryBytes();
    m.everyBrick = h.layout().dense;
    return m;
  };
  r.ball = hitMap(hitBall_);
  r.upright = hitMap(hitUpright_);
  r.nearUpright = hitMap(nearUpright_);
  r.treeBytes = tree_.memoryBytes();
  r.clearBitsBytes = clear_.memoryBytes();
  r.distanceFieldBytes = field_.memoryBytes();
  r.planarBytes = planarBytes();
  r.columnsBytes = columns_.memoryBytes();
  r.buildTime = buildTime_;
  return r;
}

template <Isa I>
VOXBENCH_ALWAYS_INLINE bool VoxelEngine::centreHits(bool upright, const double u[3]) const noexcept {
  constexpr bool kRound = I == Isa::kX86V3;
  if (upright) return hitUpright_.contains<kRound>(u[0], u[1], u[2]);
  if (ballIsCell_) return tree_.occupied(floorWide(u[0]), floorWide(u[1]), floorWide(u[2]));
  return hitBall_.contains<kRound>(u[0], u[1], u[2]);
}

template <Isa I>
VOXBENCH_ALWAYS_INLINE bool VoxelEngine::coreHits(bool upright, const double u[3],
                                                  const double R[3][3]) const noexcept {
  constexpr bool kRound = I == Isa::kX86V3;
  // R is a rotation about z when upright: the cylinder stays upright, and the offsets (z = 0) keep
  // u[2] bit for bit.
  if (upright)
    return hitUpright_.containsAny<kRound>(u, R, uprightCore_.data(), uprightCoreCount_) ||
           (uprightBallCoreCount_ > 0 &&
            hitBall_.containsAny<kRound>(u, R, uprightBallCore_.data(), uprightBallCoreCount_));
  if (!ballIsCell_)
    return !hitBall_.empty() && hitBall_.containsAny<kRound>(u, R, ballCore_.data(), ballCoreCount_);
  for (int i = 0; i < ballCoreCount_; ++i) {
    const auto& d = ballCore_[static_cast<std::size_t>(i)];
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = u[a] + R[a][0] * d[0] + R[a][1] * d[1] + R[a][2] * d[2];
    if (tree_.occupied(floorWide(p[0]), floorWide(p[1]), floorWide(p[2]))) return true;
  }
  return false;
}

// The query's steps 1-8 (docs/collision.md, "The query").
template <Isa I>
VOXBENCH_ALWAYS_INLINE bool VoxelEngine::decideBody(const core::Pose& pose) const noexcept {
  constexpr bool kRound = I == Isa::kX86V3;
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
      hitUpright_.prefetch<kRound>(u[0], u[1], u[2]);
      nearUpright_.prefetch<kRound>(u[0], u[1], u[2]);
    } else {
      hitBall_.prefetch<kRound>(u[0], u[1], u[2]);
    }
  }
  if (!clear_.empty()) {
    const double invK = clearInvBlock_;
    if (clear_.clear(floorWide(u[0] * invK), floorWide(u[1] * invK), floorWide(u[2] * invK))) return false;
  }
  // 2. Rotation-free hits: the inscribed ball (or, yaw only, the upright cylinder) at the centre.
  const bool upright = yawOnly && !hitUpright_.empty();
  const bool maps = !yawOnly || paths_.uprightMaps;
  if (maps && centreHits<I>(upright, u)) return true;
  // 3. Rotation-free: no occupied cell near the upright circumscribed cylinder (yaw only) is free.
  if (yawOnly && maps && !nearUpright_.empty() && !nearUpright_.contains<kRound>(u[0], u[1], u[2]))
    return false;

  // On a dense bitmap beyond the caches, the sweep's bricks around the centre (those under the
  // bounding sphere's bounds, at most 3 per axis) start loading while the rotation is computed.
  const bool sweep = yawOnly ? paths_.uprightSweep : paths_.rotatedSweep;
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

  // 4. The inscribed shape moved within the box (before the walk's first step: it decides more
  // poses than that step's free answers).
  if ((!yawOnly || !sweep) && coreHits<I>(upright, u, q.R)) return true;

  // 5. The row sweep (box_sweep.hpp), where the strategy takes it.
  if (sweep) {
    ExactCellTest exact(tree_, pose, box_);
    const Sweep s = yawOnly            ? (paths_.flatUpright ? sweepUprightFlat<I>(tree_, q, exact)
                                                             : sweepUpright<I>(tree_, q, exact))
                    : paths_.flatSweep ? sweepFlat<I>(tree_, q, exact)
                                       : sweepRotated<I>(tree_, q, exact);
    if (s != Sweep::kUndecided) return s == Sweep::kHit;
  }

  // 6-8. The cells by column, or the probes and the walk (tree_walk.hpp).
  if (paths_.columns) {
    ExactCellTest exact(tree_, pose, box_);
    return columns_.collides<I>(q, exact);
  }
  return walkTree<I>(tree_, q, pose, box_, radius, probes_, walkUncached_);
}

VOXBENCH_ISA_COPIES(bool, VoxelEngine::decide, VoxelEngine::decideBody, (const core::Pose& pose) const,
                    (pose))

}  // namespace voxbench::collision::detail
