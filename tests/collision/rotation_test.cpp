// The voxel checker's fast rotation (src/collision/voxel/rotation.hpp) against libm: the classification
// margin (1e-6 cells) relies on its error bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "voxel/rotation.hpp"

namespace voxbench::collision::detail {
namespace {

void expectWithinBound(double x) {
  double s = 0.0, c = 0.0;
  fastSinCos(x, s, c);
  EXPECT_LE(std::abs(s - std::sin(x)), 5e-16) << "sin at " << x;
  EXPECT_LE(std::abs(c - std::cos(x)), 5e-16) << "cos at " << x;
}

TEST(FastSinCos, StaysWithinItsErrorBoundOnRandomAnglesUpToTenThousandRadians) {
  std::mt19937_64 rng(17);
  for (double range : {M_PI, 100.0, 9999.0}) {
    std::uniform_real_distribution<double> angle(-range, range);
    for (int n = 0; n < 200000; ++n) expectWithinBound(angle(rng));
  }
}

TEST(FastSinCos, StaysWithinItsErrorBoundAtQuadrantBoundariesInEveryQuadrant) {
  for (int k = -6400; k <= 6400; ++k) {
    for (double off : {-1e-9, 0.0, 1e-9}) {
      expectWithinBound(k * (M_PI / 4) + off);  // reduction boundaries (odd k) and axes (even k)
    }
  }
  expectWithinBound(0.0);
  expectWithinBound(-0.0);
  expectWithinBound(1e-300);
}

TEST(FastSinCos, FallsBackToLibmBeyondTenThousandRadiansAndForNaN) {
  for (double x : {1e4, -1e4, 3e7, -1e300}) {
    double s = 0.0, c = 0.0;
    fastSinCos(x, s, c);
    EXPECT_EQ(s, std::sin(x));
    EXPECT_EQ(c, std::cos(x));
  }
  double s = 0.0, c = 0.0;
  fastSinCos(std::nan(""), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

// The three-lane form that full-3D poses take gives fastSinCos()'s results bit for bit, the
// fallback beyond 1e4 radians (for all three lanes when one needs it) and NaN included.
TEST(FastSinCos, ThreeAtOnceGiveTheSameBitsAsOneAtATime) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> angle(-9999.0, 9999.0), small(-M_PI, M_PI);
  auto expectSame = [](const double x[3]) {
    double s[3], c[3];
    fastSinCos3(x, s, c);
    for (int i = 0; i < 3; ++i) {
      double s1 = 0.0, c1 = 0.0;
      fastSinCos(x[i], s1, c1);
      if (std::isnan(s1)) {
        EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i])) << x[i];
        continue;
      }
      EXPECT_EQ(std::signbit(s[i]), std::signbit(s1)) << x[i];
      EXPECT_EQ(s[i], s1) << "sin at " << x[i];
      EXPECT_EQ(c[i], c1) << "cos at " << x[i];
    }
  };
  for (int n = 0; n < 200000; ++n) {
    const double x[3] = {small(rng), n % 3 == 0 ? angle(rng) : small(rng), small(rng)};
    expectSame(x);
  }
  for (int k = -64; k <= 64; ++k) {
    const double x[3] = {k * (M_PI / 4), k * (M_PI / 4) + 1e-9, -k * (M_PI / 4) - 1e-9};
    expectSame(x);
  }
  const double edge[][3] = {
      {0.0, -0.0, 1e-300}, {1e4, 0.5, -0.5}, {0.1, -3e7, 0.2}, {std::nan(""), 1.0, 2.0}};
  for (const auto& x : edge) expectSame(x);
}

TEST(FastRotation, MatchesTheExactRotationOfRandomPosesToWithinTheBound) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int n = 0; n < 20000; ++n) {
    core::Pose p;
    p.yaw = angle(rng);
    if (n % 2 == 1) {
      p.roll = angle(rng);
      p.pitch = angle(rng) / 2;
    }
    double R[3][3];
    fastRotation(p, R);
    const Eigen::Matrix3d exact = fclRotation(p);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) ASSERT_NEAR(R[i][j], exact(i, j), 4e-15) << i << "," << j;
    }
  }
}

}  // namespace
}  // namespace voxbench::collision::detail
