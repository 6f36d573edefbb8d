#pragma once
// The voxel checker's two rotations of a pose, R = Rz(yaw) Ry(pitch) Rx(roll), R[a][m] = grid axis
// a, body axis m. Internal to the collision module.
//   fclRotation()  - bit for bit what FclChecker hands to FCL (for FCL's own box-box test);
//   fastRotation() - from fastSinCos(), to within ~1e-16: for classifications that keep a margin.
#include <Eigen/Geometry>

#include <cmath>

#include "voxbench/core/geometry.hpp"

namespace voxbench::collision::detail {

// FclChecker's rotation: core::quaternion() and Eigen's toRotationMatrix().
inline Eigen::Matrix3d fclRotation(const core::Pose& p) noexcept {
  const core::QuaternionWxyz q = core::quaternion(p);
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

// sin and cos of x to within a few units in the last place (Taylor polynomials on a quarter-period
// reduced argument): the classification's rotation, which only needs to be accurate to far below its
// 1e-6-cell margin.
inline void fastSinCos(double x, double& s, double& c) noexcept {
  if (!(std::abs(x) < 1e4)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kTwoOverPi = 0.63661977236758134308, kHalfPiHi = 1.5707963267948966,
                   kHalfPiLo = 6.123233995736766e-17;
  const double t = x * kTwoOverPi;
  const long k = static_cast<long>(t + (t >= 0 ? 0.5 : -0.5));
  const double r = (x - static_cast<double>(k) * kHalfPiHi) - static_cast<double>(k) * kHalfPiLo;
  const double r2 = r * r;
  // sin r = r (1 - r^2/3! + ... + r^16/17!), cos r = 1 - r^2/2! + ... - r^18/18!: with |r| <= pi/4
  // the first omitted terms are below 1e-19.
  double sp = 1.0 / 355687428096000.0;  // 1/17!
  for (double d : {-1.0 / 1307674368000.0, 1.0 / 6227020800.0, -1.0 / 39916800.0, 1.0 / 362880.0,
                   -1.0 / 5040.0, 1.0 / 120.0, -1.0 / 6.0, 1.0}) {
    sp = sp * r2 + d;
  }
  double cp = -1.0 / 6402373705728000.0;  // -1/18!
  for (double d : {1.0 / 20922789888000.0, -1.0 / 87178291200.0, 1.0 / 479001600.0, -1.0 / 3628800.0,
                   1.0 / 40320.0, -1.0 / 720.0, 1.0 / 24.0, -0.5, 1.0}) {
    cp = cp * r2 + d;
  }
  const double sr = r * sp, cr = cp;
  switch (k & 3) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
      break;
  }
}

// The rotation of pose p from fastSinCos() (yaw-only poses skip two of them).
inline void fastRotation(const core::Pose& p, double R[3][3]) noexcept {
  double sr = 0.0, cr = 1.0, sp = 0.0, cp = 1.0, sy, cy;
  if (p.roll != 0) fastSinCos(p.roll, sr, cr);
  if (p.pitch != 0) fastSinCos(p.pitch, sp, cp);
  fastSinCos(p.yaw, sy, cy);
  const auto m = core::rotationFromSinCos(sr, cr, sp, cp, sy, cy);
  for (int i = 0; i < 9; ++i) R[i / 3][i % 3] = m[static_cast<std::size_t>(i)];
}

}  // namespace voxbench::collision::detail
