#pragma once
// The voxel checker's two rotations of a pose, R = Rz(yaw) Ry(pitch) Rx(roll), R[a][m] = grid axis
// a, body axis m:
//   fclRotation()  - bit for bit what FclChecker hands to FCL (for FCL's own box-box test);
//   fastRotation() - from fastSinCos(), to within ~1e-15: for classifications that keep a margin.
#include <Eigen/Geometry>

#include <cmath>

#include "isa.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::collision::detail {

// FclChecker's rotation: core::quaternion() and Eigen's toRotationMatrix().
inline Eigen::Matrix3d fclRotation(const core::Pose& p) noexcept {
  const core::QuaternionWxyz q = core::quaternion(p);
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

constexpr double kTwoOverPi = 0.6366197723675814, kHalfPiHi = 1.5707963267341256,
                 kHalfPiLo = 6.077100506506192e-11;

// fastSinCos() after the choice of k (T: a double, or a vector of them lane by lane): the reduced
// angle r = x - k pi/2, its polynomials, and the quadrant k mod 4 from odd = k & 1 and the signs
// 1 - (k & 2) and 1 - ((k + 1) & 2).
template <typename T>
VOXBENCH_ALWAYS_INLINE void sinCosKernel(const T& x, const T& k, const T& odd, const T& sinSign,
                                         const T& cosSign, T& s, T& c) noexcept {
  const T r = (x - k * kHalfPiHi) - k * kHalfPiLo;
  // Estrin's scheme (pairs, then pairs of pairs): a chain of 4 multiply-adds instead of Horner's 9
  // (the three angles' chains overlap in any case; the latency is what a query waits for).
  constexpr double s1 = -1.0 / 6.0, s2 = 1.0 / 120.0, s3 = -1.0 / 5040.0, s4 = 1.0 / 362880.0,
                   s5 = -1.0 / 39916800.0, s6 = 1.0 / 6227020800.0, s7 = -1.0 / 1307674368000.0;
  constexpr double c2 = 1.0 / 24.0, c3 = -1.0 / 720.0, c4 = 1.0 / 40320.0, c5 = -1.0 / 3628800.0,
                   c6 = 1.0 / 479001600.0, c7 = -1.0 / 87178291200.0, c8 = 1.0 / 20922789888000.0;
  const T w = r * r, w2 = w * w, w4 = w2 * w2;
  const T sp = ((1.0 + s1 * w) + w2 * (s2 + s3 * w)) + w4 * ((s4 + s5 * w) + w2 * (s6 + s7 * w));
  const T cp = ((1.0 - 0.5 * w) + w2 * (c2 + c3 * w)) + w4 * (((c4 + c5 * w) + w2 * (c6 + c7 * w)) + w4 * c8);
  const T sr = r * sp, cr = cp;
  // Quadrant k mod 4: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr). The selection by
  // multiplying with 0 or 1 and the signs by +-1 are exact.
  const T even = 1.0 - odd;
  s = (even * sr + odd * cr) * sinSign;
  c = (even * cr + odd * sr) * cosSign;
}

// sin and cos of x, |x| < 1e4, to within 5e-16 (std::sin and std::cos beyond): the classification's
// rotation, which needs errors far below its 1e-6-cell margin over the box (even 1e5 cells wide:
// 5e-11 cells). No branch on the quadrant (random angles would mispredict it).
//   - reduction: r = x - k pi/2 with pi/2 = kHalfPiHi + kHalfPiLo, kHalfPiHi of 33 bits so that
//     k kHalfPiHi is exact for |k| < 2^20; |r| <= pi/4, error < 2e-16;
//   - Taylor polynomials of degree 15 (sin) and 16 (cos): the first omitted terms are below 5e-17
//     (pi/4)^17 / 17! and 2e-18.
VOXBENCH_ALWAYS_INLINE void fastSinCos(double x, double& s, double& c) noexcept {
  if (!(std::abs(x) < 1e4)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double t = x * kTwoOverPi;
  const long k = static_cast<long>(t + (t >= 0 ? 0.5 : -0.5));
  const double kd = static_cast<double>(k);
  sinCosKernel(x, kd, static_cast<double>(k & 1), static_cast<double>(1 - (k & 2)),
               static_cast<double>(1 - ((k + 1) & 2)), s, c);
}

// fastSinCos() of three angles at once, lane by lane (GCC's vector types: one AVX register in the
// x86-64-v3 code, two SSE2 ones in the baseline), with the same operations in the same order: the
// same results bit for bit, in about a third of the instructions.
VOXBENCH_ALWAYS_INLINE void fastSinCos3(const double x[3], double s[3], double c[3]) noexcept {
  using V4 = double __attribute__((vector_size(32)));
  using I4 = int __attribute__((vector_size(16)));
  if (!(std::abs(x[0]) < 1e4 && std::abs(x[1]) < 1e4 && std::abs(x[2]) < 1e4)) {
    for (int i = 0; i < 3; ++i) fastSinCos(x[i], s[i], c[i]);
    return;
  }
  const V4 v = {x[0], x[1], x[2], 0.0};
  const V4 t = v * kTwoOverPi;
  const V4 half = t >= 0.0 ? V4{0.5, 0.5, 0.5, 0.5} : V4{-0.5, -0.5, -0.5, -0.5};
  const I4 k = __builtin_convertvector(t + half, I4);  // truncation, as the scalar cast
  V4 sv, cv;
  sinCosKernel<V4>(v, __builtin_convertvector(k, V4), __builtin_convertvector(k & 1, V4),
                   __builtin_convertvector(1 - (k & 2), V4), __builtin_convertvector(1 - ((k + 1) & 2), V4),
                   sv, cv);
  for (int i = 0; i < 3; ++i) {
    s[i] = sv[i];
    c[i] = cv[i];
  }
}

// The rotation of pose p from fastSinCos() (yaw-only poses skip two of them; the others take all
// three at once).
VOXBENCH_ALWAYS_INLINE void fastRotation(const core::Pose& p, double R[3][3]) noexcept {
  double sr = 0.0, cr = 1.0, sp = 0.0, cp = 1.0, sy, cy;
  if (p.roll == 0 && p.pitch == 0) {
    fastSinCos(p.yaw, sy, cy);
  } else {
    const double x[3] = {p.roll, p.pitch, p.yaw};
    double s[3], c[3];
    fastSinCos3(x, s, c);
    sr = s[0], cr = c[0], sp = s[1], cp = c[1], sy = s[2], cy = c[2];
  }
  const auto m = core::rotationFromSinCos(sr, cr, sp, cp, sy, cy);
  for (int i = 0; i < 9; ++i) R[i / 3][i % 3] = m[static_cast<std::size_t>(i)];
}

}  // namespace voxbench::collision::detail
