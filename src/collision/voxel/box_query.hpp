#pragma once
// The voxel checker's query box in grid units (cell (i, j, k) spans [i, i + 1] x [j, j + 1] x
// [k, k + 1]), FCL's own test of one cell against it, and the cells deferred to that test
// (docs/collision.md, "Exactness").
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

#include "box_box_sat.hpp"
#include "isa.hpp"
#include "rotation.hpp"
#include "voxbench/core/geometry.hpp"
#include "voxel_tree.hpp"

namespace voxbench::collision::detail {

// Classification margin, in cells. Boxes within this distance of a classification boundary are
// left undecided (descended, or handed to FCL's test), so rounding in the fast path (~1e-11 cells)
// never decides.
inline constexpr double kMargin = 1e-6;

// floor() for |x| < 2^30 without a libm call.
inline int floorWide(double x) noexcept {
  return static_cast<int>(x + 1073741824.0) - 1073741824;
}

// The oriented box in grid units.
struct Query {
  double R[3][3];  // world from body: R[a][m] = grid axis a, body axis m
  double Q[3][3];  // |R|
  double c[3];     // centre
  double B[3];     // half sides
  double e[3];     // half extents of the axis-aligned bounds
  double q[3];     // half extent of one cell along body axis m
  double invB[3];  // 1 / B
};

// The query box of `pose` (u: its centre in grid cells) for a box of half sides B (cells), with
// invB = 1 / B (the checker computes both once).
VOXBENCH_ALWAYS_INLINE Query makeQuery(const core::Pose& pose, const double u[3], const double B[3],
                                       const double invB[3]) noexcept {
  Query q;
  fastRotation(pose, q.R);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) q.Q[i][j] = std::abs(q.R[i][j]);
    q.B[i] = B[i];
    q.invB[i] = invB[i];
    q.c[i] = u[i];
  }
  for (int a = 0; a < 3; ++a) {
    q.e[a] = q.Q[a][0] * q.B[0] + q.Q[a][1] * q.B[1] + q.Q[a][2] * q.B[2];
    q.q[a] = 0.5 * (q.Q[0][a] + q.Q[1][a] + q.Q[2][a]);
  }
  return q;
}

// FCL's box-box test of a grid cell (or of the pruned leaf holding it) against the pose's box, with
// the rotation computed exactly as FclChecker hands it to FCL (on first use).
class ExactCellTest {
 public:
  ExactCellTest(const VoxelTree& tree, const core::Pose& pose, const core::BoxSize& box) noexcept
      : t_(tree), pose_(pose), box_(box) {}

  bool operator()(const int cell[3]) {
    if (!ready_) {
      const Eigen::Matrix3d M = fclRotation(pose_);
      const double side[3] = {box_.x, box_.y, box_.z};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          rb_.R[i][j] = M(i, j);
          rb_.Q[i][j] = std::abs(M(i, j));
        }
        rb_.B[i] = side[i] * 0.5;
      }
      rb_.T[0] = pose_.x;
      rb_.T[1] = pose_.y;
      rb_.T[2] = pose_.z;
      rb_.maxB = std::max(rb_.B[0], std::max(rb_.B[1], rb_.B[2]));
      ready_ = true;
    }
    const double* bx = t_.boundaries(0);
    const double* by = t_.boundaries(1);
    const double* bz = t_.boundaries(2);
    int leafLo[3], leafHi[3];
    if (t_.hasCoarseLeaves() && t_.coarseLeaf(cell[0], cell[1], cell[2], leafLo, leafHi)) {
      const double lo[3] = {bx[leafLo[0]], by[leafLo[1]], bz[leafLo[2]]};
      const double hi[3] = {bx[leafHi[0] + 1], by[leafHi[1] + 1], bz[leafHi[2] + 1]};
      return fclBoxBoxIntersect(lo, hi, rb_);
    }
    const double lo[3] = {bx[cell[0]], by[cell[1]], bz[cell[2]]};
    const double hi[3] = {bx[cell[0] + 1], by[cell[1] + 1], bz[cell[2] + 1]};
    return fclBoxBoxIntersect(lo, hi, rb_);
  }

 private:
  const VoxelTree& t_;
  const core::Pose& pose_;
  const core::BoxSize& box_;
  RobotBox rb_;  // set on first use (ready_): most queries never ask, so it is not cleared either
  bool ready_ = false;
};

// Cells left for FCL's test (ExactCellTest), kept until the cheaper tests have seen every cell a hit
// could come from sooner; beyond N, each further cell is tested at once.
template <int N>
class DeferredCells {
 public:
  // Keeps `cell`; true when the list is full and the cell, tested at once, collides.
  bool add(const int cell[3], ExactCellTest& exact) {
    if (count_ == N) return exact(cell);
    cells_[count_++] = {cell[0], cell[1], cell[2]};
    return false;
  }
  // FCL's test on every cell kept: true at the first that collides.
  bool anyHit(ExactCellTest& exact) const {
    for (int i = 0; i < count_; ++i) {
      if (exact(cells_[i].data())) return true;
    }
    return false;
  }

 private:
  std::array<int, 3> cells_[N];  // not cleared: only the first count_ are read
  int count_ = 0;
};

}  // namespace voxbench::collision::detail
