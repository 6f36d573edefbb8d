#pragma once
// voxbench::collision::VoxelChecker: the fast checker. It answers what FclChecker answers for the
// same map, box and pose, from a compact 64-ary tree of the map's occupied cells (VoxelTree).
//
// How a query works (every step exact; ties go to FCL's own arithmetic):
//   1. rotation-free: a conservative clearance field (DistanceField) at the centre beyond the
//      box's bounding sphere means free (one bit of ClearBits);
//   2. rotation-free: the box's inscribed ball (any rotation) or, for yaw-only poses, its upright
//      inscribed cylinder (every yaw), shrunk by the margin, reaching an occupied cell from the
//      centre means a hit: one bit of a HitMap (the dilation of the occupied cells by the shape);
//   3. for yaw-only poses, no occupied cell near the upright circumscribed cylinder (one bit of a
//      kPossible HitMap) means free;
//   4. the same shape moved within the box (the corners, edges and faces of the box shrunk by its
//      radius) hitting, from the rotated centres, means a hit;
//   5. where the strategy takes it (Strategy, on the dense bitmap), the row sweep (box_sweep.hpp;
//      on a slab map, its flat form for rotated boxes) decides exactly, and steps 6-8 are skipped;
//      on a map whose cells lie far apart (most blocks of 4^3 hold one cell), the cells of the
//      columns under the box (CellColumns) are classified on every separating axis instead of
//      steps 6-8; otherwise no top-level node whose tight bounds reach the bounding sphere means
//      free;
//   6. probes: points inside the box whose cell is occupied mean a hit (a 3 x 3 x 3 lattice on the
//      tree's dense bitmap; two points through the tree on large maps with dense blocks), where
//      they find hits often enough after step 4 on this map to pay (probes());
//   7. a depth-first walk of the VoxelTree: each reachable child's tight bounds (after its whole
//      cube, where children are no wider than the box is thin) are classified
//      against the oriented box on the 3 grid axes and the 3 box axes (with a 1e-6-cell margin):
//      separated (skip), inside (collides: it holds an occupied cell) or neither (descend, after
//      testing the child's witness cell); all children of a node are classified before any is
//      descended, the most inside first, so hits are found at the coarsest level that shows them;
//   8. occupied cells of undecided blocks: separated, centre inside the box (collides), or kept for
//      FCL's box-box separating-axis test (box_box_sat.hpp), run last, on the cell or on the pruned
//      leaf it belongs to, with FCL's rotation bit for bit, so that faces touching exactly are
//      decided as FCL decides them. Steps 4-7 use a fast rotation whose error (~1e-15) is far below
//      the margin.
#include <chrono>

#include "voxel/cell_columns.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxel/distance_field.hpp"
#include "voxel/hit_map.hpp"
#include "voxel/voxel_tree.hpp"

namespace voxbench::collision {

/// True when this CPU runs the query's code for x86-64-v3 (AVX2, BMI2: VoxelChecker::Strategy).
[[nodiscard]] bool x86v3Available() noexcept;

class VoxelChecker final : public CollisionChecker {
 public:
  /// The paths a query takes after the rotation-free tests. Every choice gives the same answers;
  /// only the speed differs, with the map's cell size against the box and the map's memory.
  struct Strategy {
    bool uprightSweep = false;  // yaw-only poses: the row sweep (box_sweep.hpp) rather than the walk
    bool uprightMaps = true;    // yaw-only poses: the upright hit maps first (always without the sweep)
    bool rotatedSweep = false;  // other poses: the row sweep rather than the probes and the walk
    // The query (its first steps, the row sweeps, the cell columns and the walk) as compiled for
    // x86-64-v3 rather than for baseline x86-64 (geb079: 10% faster); only where the CPU has it
    // (x86v3Available()).
    bool x86v3 = x86v3Available();
    // Where no sweep decides: the occupied cells by column (CellColumns) rather than the probes
    // and the walk.
    bool columns = false;
    // Other poses, on a map no higher than two bricks (VoxelTree::flatColumns()): the flat sweep
    // (box_sweep.hpp, all layers as one) in place of the rotated sweep; only with rotatedSweep.
    bool flatSweep = false;
    // Yaw-only poses, on such a map: the upright sweep's flat form (box_sweep.hpp: the flat columns
    // and each column's occupied layers); only with uprightSweep.
    bool flatUpright = false;
    friend bool operator==(const Strategy&, const Strategy&) = default;
  };

  /// Builds the tree from `map`'s octree (FCL's occupancy semantics). The map may be destroyed
  /// afterwards: the checker keeps its own copy of what it needs. The strategy follows from the map's
  /// cell size against the box and from the size of the map (defaultStrategy()).
  VoxelChecker(const env::Map& map, const core::BoxSize& box);
  /// The same with a given strategy (for tests; the sweeps need the tree's dense bitmap and are
  /// turned off without it).
  VoxelChecker(const env::Map& map, const core::BoxSize& box, const Strategy& strategy);

  /// Thread-safe; allocation-free.
  [[nodiscard]] bool collides(const core::Pose& pose) const override;
  [[nodiscard]] core::BoxSize box() const noexcept override { return box_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "voxel"; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept override {
    return tree_.memoryBytes() + clear_.memoryBytes() + hitBall_.memoryBytes() + hitUpright_.memoryBytes() +
           nearUpright_.memoryBytes() + columns_.memoryBytes();
  }

  [[nodiscard]] const VoxelTree& tree() const noexcept { return tree_; }
  /// The quick free answers: the blocks of the clearance field (DistanceField) whose bound exceeds
  /// the box's bounding sphere, `clearBlock()` cells a side (0 when there is none).
  [[nodiscard]] const ClearBits& clearBits() const noexcept { return clear_; }
  [[nodiscard]] int clearBlock() const noexcept { return clearBlock_; }
  /// Hit certificates: the box's inscribed ball (any rotation) and, for yaw-only poses, its upright
  /// inscribed cylinder, in grid cells less the classification margin.
  [[nodiscard]] const HitMap& hitBall() const noexcept { return hitBall_; }
  [[nodiscard]] const HitMap& hitUpright() const noexcept { return hitUpright_; }
  /// Free certificate for yaw-only poses: where the upright circumscribed cylinder (plus the
  /// margin) may reach an occupied cell.
  [[nodiscard]] const HitMap& nearUpright() const noexcept { return nearUpright_; }
  /// The occupied cells by column, read in place of the walk (Strategy::columns; empty otherwise).
  [[nodiscard]] const CellColumns& columns() const noexcept { return columns_; }
  /// True when queries probe points inside the box before walking the tree (chosen at build).
  [[nodiscard]] bool probes() const noexcept { return probes_; }
  [[nodiscard]] const Strategy& strategy() const noexcept { return strategy_; }
  /// Wall time spent building the tree.
  [[nodiscard]] std::chrono::nanoseconds buildTime() const noexcept { return buildTime_; }

 private:
  // The pose's centre in grid cells (cell i spans [i, i + 1]).
  void toGrid(const core::Pose& pose, double u[3]) const noexcept {
    u[0] = (pose.x - tree_.boundary(0, 0)) * invRes_;
    u[1] = (pose.y - tree_.boundary(1, 0)) * invRes_;
    u[2] = (pose.z - tree_.boundary(2, 0)) * invRes_;
  }
  // The inscribed ball (or, for an upright pose, cylinder) at the centre u (grid cells) reaches an
  // occupied cell.
  // X86V3: in code compiled for x86-64-v3 (decideWith()).
  template <bool X86V3>
  [[nodiscard]] bool centreHits(bool upright, const double u[3]) const noexcept;
  // The same shape moved within the box (R: the pose's rotation, grid from body axes).
  template <bool X86V3>
  [[nodiscard]] bool coreHits(bool upright, const double u[3], const double R[3][3]) const noexcept;
  // collides() without counting the check: decideWith<strategy_.x86v3>, through one of the two
  // functions below (the same code compiled for baseline x86-64 and for x86-64-v3).
  [[nodiscard]] bool decide(const core::Pose& pose) const noexcept;
  template <bool X86V3>
  [[nodiscard]] bool decideWith(const core::Pose& pose) const noexcept;
  [[nodiscard]] bool decideBaseline(const core::Pose& pose) const noexcept;
  [[nodiscard]] bool decideX86V3(const core::Pose& pose) const noexcept;
  // `strategy`: the one given, or nullptr for defaultStrategy().
  VoxelChecker(const env::Map& map, const core::BoxSize& box, const Strategy* strategy);
  // The strategy for this map and box (from the measurements quoted in the definition).
  [[nodiscard]] Strategy defaultStrategy() const noexcept;

  VoxelTree tree_;
  ClearBits clear_;
  int clearBlock_ = 0;
  HitMap hitBall_, hitUpright_, nearUpright_;
  CellColumns columns_;
  bool ballIsCell_ = false;  // the inscribed ball reaches no other cell: probe tree_.occupied() instead
  // Centres, in body coordinates (cells), of the inscribed ball (cylinder) translated within the
  // box: probed after the box's centre, with the rotation; uprightBallCore_: those of the ball's
  // that reach beyond the cylinder, probed for yaw-only boxes too.
  std::array<std::array<double, 3>, 26> ballCore_{}, uprightCore_{}, uprightBallCore_{};
  int ballCoreCount_ = 0, uprightCoreCount_ = 0, uprightBallCoreCount_ = 0;
  double radius_ = 0.0;                     // half the box diagonal, m
  double slack_ = 0.0;                      // clearance margin against rounding, m
  double invRes_ = 0.0;                     // cells per metre
  double clearInvBlock_ = 0.0;              // 1 / clearBlock_
  double reachLo_ = 0.0, reachHi_[3] = {};  // grid range of centres whose bounding sphere meets the grid
  double half_[3] = {};                     // the box's half sides, in cells
  double invHalf_[3] = {};                  // 1 / half_
  bool probes_ = false;                     // probe inside the box before walking (chosen per map and box)
  Strategy strategy_;
  bool walkUncached_ = false;   // the tree's nodes and blocks are beyond a core's L2: the walk prefetches
  bool mapsUncached_ = false;   // the whole checker is well beyond L2: queries prefetch the hit maps
  bool denseUncached_ = false;  // the dense bitmap is beyond the caches (> 8 MiB): no upright maps, prefetch
  core::BoxSize box_;
  std::chrono::nanoseconds buildTime_{};
};

}  // namespace voxbench::collision
