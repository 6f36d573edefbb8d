#pragma once
// The voxel checker's structures and its query (docs/collision.md, "The query"). VoxelChecker is a
// thin public face over one VoxelEngine. Internal to the collision module (and its tests).
#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <vector>

#include "cell_columns.hpp"
#include "distance_field.hpp"
#include "hit_map.hpp"
#include "isa.hpp"
#include "planar_field.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxel_tree.hpp"

namespace voxbench::collision::detail {

class VoxelEngine {
 public:
  /// Builds every structure for `map` and `box`; `strategy`: the one given (valid()), or nullptr
  /// for the one this map and box should take (defaultStrategy()).
  VoxelEngine(const env::Map& map, const core::BoxSize& box, const VoxelStrategy* strategy = nullptr);

  /// The answer for `pose` (what VoxelChecker::collides() returns). Allocation-free.
  [[nodiscard]] bool collides(const core::Pose& pose) const noexcept;
  /// VoxelChecker::clearance().
  [[nodiscard]] double clearance(const core::Pose& pose) const noexcept;
  /// VoxelChecker::planarClearance(): from the planar field of the box's z band at pose.z (built on
  /// the first query at that height, up to kPlanarLayers heights; beyond them, clearance()).
  [[nodiscard]] double planarClearance(const core::Pose& pose) const noexcept;
  /// The planar field of the box at centre height z (built when not yet), or nullptr beyond
  /// kPlanarLayers heights. Thread-safe.
  [[nodiscard]] const PlanarField* planarLayer(double z) const;
  static constexpr std::size_t kPlanarLayers = 8;
  /// Bytes of the planar fields built so far.
  [[nodiscard]] std::size_t planarBytes() const;

  [[nodiscard]] std::size_t memoryBytes() const noexcept {
    return tree_.memoryBytes() + field_.memoryBytes() + clear_.memoryBytes() + hitBall_.memoryBytes() +
           hitUpright_.memoryBytes() + nearUpright_.memoryBytes() + columns_.memoryBytes();
  }
  [[nodiscard]] VoxelCheckerReport report() const;

  [[nodiscard]] const VoxelTree& tree() const noexcept { return tree_; }
  /// The clearance field, and its blocks whose bound exceeds the box's bounding sphere.
  [[nodiscard]] const DistanceField& field() const noexcept { return field_; }
  [[nodiscard]] const ClearBits& clearBits() const noexcept { return clear_; }
  [[nodiscard]] int clearBlock() const noexcept { return field_.empty() ? 0 : field_.cellsPerBlock(); }
  /// Hit certificates: the box's inscribed ball (any rotation) and upright inscribed cylinder (yaw
  /// only), less the margin; free certificate: the upright circumscribed cylinder, plus the margin.
  [[nodiscard]] const HitMap& hitBall() const noexcept { return hitBall_; }
  [[nodiscard]] const HitMap& hitUpright() const noexcept { return hitUpright_; }
  [[nodiscard]] const HitMap& nearUpright() const noexcept { return nearUpright_; }
  [[nodiscard]] const CellColumns& columns() const noexcept { return columns_; }
  [[nodiscard]] bool probes() const noexcept { return probes_; }
  [[nodiscard]] const VoxelStrategy& strategy() const noexcept { return strategy_; }
  [[nodiscard]] std::chrono::nanoseconds buildTime() const noexcept { return buildTime_; }

 private:
  // The strategy as the query reads it (one flag per branch).
  struct Paths {
    bool uprightSweep = false, flatUpright = false;  // yaw-only poses: a sweep, in its flat form
    bool rotatedSweep = false, flatSweep = false;    // rotated poses: the same
    bool columns = false;                            // the fallback: the cell columns
    bool uprightMaps = true;                         // yaw-only poses ask the upright hit maps
    bool x86v3 = false;                              // the query's x86-64-v3 code
  };

  // Build phases (the constructor runs them in this order).
  void buildClearance(double radius);
  void chooseStrategy(const VoxelStrategy* given);
  void buildHitMaps();
  void chooseProbes();

  // The strategy this map and box should take (docs/collision.md, "Strategy").
  [[nodiscard]] VoxelStrategy defaultStrategy() const noexcept;
  // What of `s` the tree and the CPU allow (the sweeps, their flat forms, the code).
  [[nodiscard]] VoxelStrategy allowed(VoxelStrategy s) const noexcept;

  // The pose's centre in grid cells (cell i spans [i, i + 1]).
  void toGrid(const core::Pose& pose, double u[3]) const noexcept {
    u[0] = (pose.x - tree_.boundary(0, 0)) * invRes_;
    u[1] = (pose.y - tree_.boundary(1, 0)) * invRes_;
    u[2] = (pose.z - tree_.boundary(2, 0)) * invRes_;
  }
  // The inscribed ball (or, for an upright pose, cylinder) at the centre u (grid cells) reaches an
  // occupied cell.
  template <Isa I>
  [[nodiscard]] bool centreHits(bool upright, const double u[3]) const noexcept;
  // The same shape moved within the box (R: the pose's rotation, grid from body axes).
  template <Isa I>
  [[nodiscard]] bool coreHits(bool upright, const double u[3], const double R[3][3]) const noexcept;
  // The query, in the code of instruction set I (isa.hpp).
  template <Isa I>
  [[nodiscard]] bool decide(const core::Pose& pose) const noexcept;
  template <Isa I>
  [[nodiscard]] bool decideBody(const core::Pose& pose) const noexcept;

  VoxelTree tree_;
  DistanceField field_;
  ClearBits clear_;
  HitMap hitBall_, hitUpright_, nearUpright_;
  CellColumns columns_;
  VoxelStrategy strategy_;
  Paths paths_;
  bool ballIsCell_ = false;  // the inscribed ball reaches no other cell: probe tree_.occupied() instead
  // Centres, in body coordinates (cells), of the inscribed ball (cylinder) translated within the
  // box: probed after the box's centre, with the rotation; uprightBallCore_: those of the ball's
  // that reach beyond the cylinder, probed for yaw-only boxes too.
  std::array<std::array<double, 3>, 26> ballCore_{}, uprightCore_{}, uprightBallCore_{};
  int ballCoreCount_ = 0, uprightCoreCount_ = 0, uprightBallCoreCount_ = 0;
  double radius_ = 0.0;                     // half the box diagonal, m
  double slack_ = 0.0;                      // clearance margin against rounding, m
  double invRes_ = 0.0;                     // cells per metre
  double clearInvBlock_ = 0.0;              // 1 / clearBlock()
  double reachLo_ = 0.0, reachHi_[3] = {};  // grid range of centres whose bounding sphere meets the grid
  double half_[3] = {};                     // the box's half sides, in cells
  double invHalf_[3] = {};                  // 1 / half_
  bool probes_ = false;                     // probe inside the box before walking (chosen per map and box)
  bool walkUncached_ = false;   // the tree's nodes and blocks are beyond a core's L2: the walk prefetches
  bool mapsUncached_ = false;   // the whole checker is well beyond L2: queries prefetch the hit maps
  bool denseUncached_ = false;  // the dense bitmap is beyond the caches: no upright maps, prefetch
  core::BoxSize box_;
  std::chrono::nanoseconds buildTime_{};
  // The planar fields by height, built on demand; the last one used is read without the lock.
  mutable std::mutex planarMutex_;
  mutable std::vector<std::unique_ptr<const PlanarField>> planar_;
  mutable std::atomic<const PlanarField*> planarLast_{nullptr};
  double footprintRadius_ = 0.0;  // half the footprint's diagonal, m
};

VOXBENCH_ISA_DECLARE(bool, VoxelEngine::decide, (const core::Pose& pose) const)

inline bool VoxelEngine::collides(const core::Pose& pose) const noexcept {
  return paths_.x86v3 ? decide<Isa::kX86V3>(pose) : decide<Isa::kBaseline>(pose);
}

}  // namespace voxbench::collision::detail
