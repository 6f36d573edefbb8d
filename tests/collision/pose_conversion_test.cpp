// core::quaternion() must be the same rotation as core::rotation(), in (w, x, y, z) order.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "voxbench/core/geometry.hpp"

namespace voxbench::core {
namespace {

// The matrix of a (w, x, y, z) unit quaternion, row-major.
std::array<double, 9> matrixOf(const QuaternionWxyz& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

TEST(PoseConversion, QuaternionAndRotationMatrixAreTheSameRotation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int n = 0; n < 1000; ++n) {
    const Pose p{0, 0, 0, angle(rng), angle(rng) / 2, angle(rng)};
    const auto r = rotation(p);
    const auto m = matrixOf(quaternion(p));
    for (int i = 0; i < 9; ++i) ASSERT_NEAR(r[i], m[i], 1e-12) << "entry " << i;
  }
}

TEST(PoseConversion, YawAloneIsARotationAboutZWithTheScalarFirst) {
  const QuaternionWxyz q = quaternion(Pose{0, 0, 0, 0, 0, M_PI / 2});
  EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.x, 0.0, 1e-12);
  EXPECT_NEAR(q.y, 0.0, 1e-12);
  EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-12);
  const auto r = rotation(Pose{0, 0, 0, 0, 0, M_PI / 2});  // body x -> world y
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[3], 1.0, 1e-12);
}

TEST(PoseConversion, RollAndPitchLandOnTheXAndYComponents) {
  const QuaternionWxyz roll = quaternion(Pose{0, 0, 0, 0.4, 0, 0});
  EXPECT_NEAR(roll.x, std::sin(0.2), 1e-12);
  EXPECT_NEAR(roll.y, 0.0, 1e-12);
  const QuaternionWxyz pitch = quaternion(Pose{0, 0, 0, 0, 0.4, 0});
  EXPECT_NEAR(pitch.y, std::sin(0.2), 1e-12);
  EXPECT_NEAR(pitch.x, 0.0, 1e-12);
}

TEST(PoseConversion, RotationIsYawAfterPitchAfterRoll) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): body x under pitch 90 then yaw 90 points to world -z... then
  // yaw does not move it; body y under roll 90 points to world z.
  const auto r = rotation(Pose{0, 0, 0, M_PI / 2, 0, 0});
  EXPECT_NEAR(r[7], 1.0, 1e-12);  // R(2, 1): body y -> world z
  const auto p = rotation(Pose{0, 0, 0, 0, M_PI / 2, M_PI / 2});
  EXPECT_NEAR(p[6], -1.0, 1e-12);  // R(2, 0): body x -> world -z
}

TEST(PoseConversion, RollPitchYawRoundTripsThroughTheQuaternion) {
  const Pose p{0, 0, 0, 0.3, -0.7, 2.1};
  const auto rpy = rollPitchYaw(quaternion(p));
  EXPECT_NEAR(rpy[0], 0.3, 1e-12);
  EXPECT_NEAR(rpy[1], -0.7, 1e-12);
  EXPECT_NEAR(rpy[2], 2.1, 1e-12);
}

}  // namespace
}  // namespace voxbench::core
