#pragma once
// The separating-axis decision of FCL 0.7's boxBox2() (narrowphase/detail/primitive_shape_algorithm/
// box_box-inl.h), specialised to box 1 = an axis-aligned voxel and box 2 = the oriented robot box,
// with FCL's arithmetic in FCL's order so that near-ties come out the same way:
//   - the 6 face axes separate only when |t| - r > 0 exactly: boxes whose faces touch collide;
//   - the 9 edge-edge axes pad |R| by max(max half side, 1) * 10 * epsilon, so edge contacts
//     within that pad collide too.
#include <algorithm>
#include <cmath>
#include <limits>

namespace voxbench::collision::detail {

/// Robot box data shared by every voxel test of one query. R is row-major (world from body).
struct RobotBox {
  double R[3][3];  // rotation, R[i][j] = row i, column j
  double Q[3][3];  // |R|
  double T[3];     // centre
  double B[3];     // half sides
  double maxB;     // largest half side
};

/// True when FCL's box-box test reports an intersection between the voxel [lo, hi] and `box`.
[[nodiscard]] inline bool fclBoxBoxIntersect(const double lo[3], const double hi[3],
                                             const RobotBox& box) noexcept {
  const double* B = box.B;
  const auto& R = box.R;
  const auto& Q0 = box.Q;
  const double A[3] = {(hi[0] - lo[0]) * 0.5, (hi[1] - lo[1]) * 0.5, (hi[2] - lo[2]) * 0.5};
  const double c[3] = {(lo[0] + hi[0]) * 0.5, (lo[1] + hi[1]) * 0.5, (lo[2] + hi[2]) * 0.5};
  const double p[3] = {box.T[0] - c[0], box.T[1] - c[1], box.T[2] - c[2]};

  // Voxel face axes u1..u3: pp = R1^T p = p.
  for (int i = 0; i < 3; ++i) {
    const double s2 = std::abs(p[i]) - ((Q0[i][0] * B[0] + Q0[i][1] * B[1] + Q0[i][2] * B[2]) + A[i]);
    if (s2 > 0) return false;
  }
  // Robot face axes v1..v3.
  for (int j = 0; j < 3; ++j) {
    const double t = R[0][j] * p[0] + R[1][j] * p[1] + R[2][j] * p[2];
    const double s2 = std::abs(t) - ((Q0[0][j] * A[0] + Q0[1][j] * A[1] + Q0[2][j] * A[2]) + B[j]);
    if (s2 > 0) return false;
  }
  // Edge-edge axes with FCL's padded |R|.
  const double pad = std::max(std::max(std::max(A[0], std::max(A[1], A[2])), box.maxB), 1.0) * 10.0 *
                     std::numeric_limits<double>::epsilon();
  double Q[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Q[i][j] = Q0[i][j] + pad;
  }
  const double* pp = p;
  auto sep = [](double tmp, double r) { return std::abs(tmp) - r > 0; };
  // u1 x v1..v3
  if (sep(pp[2] * R[1][0] - pp[1] * R[2][0],
          A[1] * Q[2][0] + A[2] * Q[1][0] + B[1] * Q[0][2] + B[2] * Q[0][1]))
    return false;
  if (sep(pp[2] * R[1][1] - pp[1] * R[2][1],
          A[1] * Q[2][1] + A[2] * Q[1][1] + B[0] * Q[0][2] + B[2] * Q[0][0]))
    return false;
  if (sep(pp[2] * R[1][2] - pp[1] * R[2][2],
          A[1] * Q[2][2] + A[2] * Q[1][2] + B[0] * Q[0][1] + B[1] * Q[0][0]))
    return false;
  // u2 x v1..v3
  if (sep(pp[0] * R[2][0] - pp[2] * R[0][0],
          A[0] * Q[2][0] + A[2] * Q[0][0] + B[1] * Q[1][2] + B[2] * Q[1][1]))
    return false;
  if (sep(pp[0] * R[2][1] - pp[2] * R[0][1],
          A[0] * Q[2][1] + A[2] * Q[0][1] + B[0] * Q[1][2] + B[2] * Q[1][0]))
    return false;
  if (sep(pp[0] * R[2][2] - pp[2] * R[0][2],
          A[0] * Q[2][2] + A[2] * Q[0][2] + B[0] * Q[1][1] + B[1] * Q[1][0]))
    return false;
  // u3 x v1..v3
  if (sep(pp[1] * R[0][0] - pp[0] * R[1][0],
          A[0] * Q[1][0] + A[1] * Q[0][0] + B[1] * Q[2][2] + B[2] * Q[2][1]))
    return false;
  if (sep(pp[1] * R[0][1] - pp[0] * R[1][1],
          A[0] * Q[1][1] + A[1] * Q[0][1] + B[0] * Q[2][2] + B[2] * Q[2][0]))
    return false;
  if (sep(pp[1] * R[0][2] - pp[0] * R[1][2],
          A[0] * Q[1][2] + A[1] * Q[0][2] + B[0] * Q[2][1] + B[1] * Q[2][0]))
    return false;
  return true;
}

}  // namespace voxbench::collision::detail
