#pragma once
// voxbench::core small geometry types.
//
// Index:
//   Vec3, Aabb   - plain 3-vectors and axis-aligned boxes (metres).
//   BoxSize      - the robot body's full extents (metres).
//   Pose         - box-centre position and ZYX (yaw-pitch-roll) orientation.
//   rotation()   - the rotation matrix R = Rz(yaw) * Ry(pitch) * Rx(roll), row-major
//                  (rotationFromSinCos(): the same from the angles' sines and cosines).
//   quaternion() - the same rotation as a unit quaternion in (w, x, y, z) order.
//   interpolatePose() - the pose at a fraction between two poses (for drawing paths).
#include <array>
#include <cmath>

namespace voxbench::core {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

struct Aabb {
  Vec3 min{}, max{};
  [[nodiscard]] Vec3 size() const noexcept { return {max.x - min.x, max.y - min.y, max.z - min.z}; }
  [[nodiscard]] bool contains(const Vec3& p) const noexcept {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z && p.z <= max.z;
  }
};

/// Full extents of the robot's box along its body axes (x forward, y left, z up).
struct BoxSize {
  double x = 1.5, y = 1.5, z = 0.5;
  friend bool operator==(const BoxSize&, const BoxSize&) = default;
};

/// A box-centre pose. Angles in radians; rotation R = Rz(yaw) * Ry(pitch) * Rx(roll).
struct Pose {
  double x = 0.0, y = 0.0, z = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  friend bool operator==(const Pose&, const Pose&) = default;
};

/// Unit quaternion in (w, x, y, z) order, the order Eigen's and FCL's constructors take.
/// (ROS tf takes (x, y, z, w): never pass this array to tf positionally.)
struct QuaternionWxyz {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

/// Row-major 3x3 rotation R = Rz(yaw) * Ry(pitch) * Rx(roll) from the sines and cosines of the
/// three angles.
[[nodiscard]] inline std::array<double, 9> rotationFromSinCos(double sr, double cr, double sp, double cp,
                                                              double sy, double cy) noexcept {
  return {cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,
          -sp,
          cp * sr,
          cp * cr};
}

/// Row-major 3x3 rotation R = Rz(yaw) * Ry(pitch) * Rx(roll).
[[nodiscard]] inline std::array<double, 9> rotation(const Pose& p) noexcept {
  return rotationFromSinCos(std::sin(p.roll), std::cos(p.roll), std::sin(p.pitch), std::cos(p.pitch),
                            std::sin(p.yaw), std::cos(p.yaw));
}

/// The rotation of `p` as a (w, x, y, z) quaternion.
[[nodiscard]] inline QuaternionWxyz quaternion(const Pose& p) noexcept {
  const double cr = std::cos(p.roll / 2), sr = std::sin(p.roll / 2);
  const double cp = std::cos(p.pitch / 2), sp = std::sin(p.pitch / 2);
  const double cy = std::cos(p.yaw / 2), sy = std::sin(p.yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

/// Roll, pitch, yaw (ZYX) of a (w, x, y, z) unit quaternion.
[[nodiscard]] inline std::array<double, 3> rollPitchYaw(const QuaternionWxyz& q) noexcept {
  const double sinp = 2.0 * (q.w * q.y - q.z * q.x);
  const double roll = std::atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
  const double pitch = std::abs(sinp) >= 1.0 ? std::copysign(M_PI / 2, sinp) : std::asin(sinp);
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {roll, pitch, yaw};
}

/// The pose at fraction `u` from `a` to `b`: position, roll and pitch linearly, yaw along the
/// shorter turn (the poses' own headings: DUBINS and REEDS paths may reverse).
[[nodiscard]] inline Pose interpolatePose(const Pose& a, const Pose& b, double u) noexcept {
  Pose p;
  p.x = a.x + u * (b.x - a.x);
  p.y = a.y + u * (b.y - a.y);
  p.z = a.z + u * (b.z - a.z);
  p.roll = a.roll + u * (b.roll - a.roll);
  p.pitch = a.pitch + u * (b.pitch - a.pitch);
  p.yaw = a.yaw + u * std::remainder(b.yaw - a.yaw, 2 * M_PI);
  return p;
}

}  // namespace voxbench::core
