#include "voxbench/collision/tools/pose_sampler.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <random>

#include "voxbench/env/map.hpp"

namespace voxbench::collision {

namespace {

// A uniformly random rotation (Shoemake's method) as roll, pitch, yaw.
core::Pose randomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u1 = unit(rng), u2 = unit(rng) * 2 * M_PI, u3 = unit(rng) * 2 * M_PI;
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const core::QuaternionWxyz q{b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)};
  const auto rpy = core::rollPitchYaw(q);
  core::Pose p;
  p.roll = rpy[0];
  p.pitch = rpy[1];
  p.yaw = rpy[2];
  return p;
}

}  // namespace

const char* poseKindName(PoseKind kind) noexcept {
  switch (kind) {
    case PoseKind::kUniformYaw:
      return "uniform-yaw";
    case PoseKind::kUniformSe3:
      return "uniform-se3";
    case PoseKind::kNearYaw:
      return "near-yaw";
    case PoseKind::kNearSe3:
      return "near-se3";
  }
  return "?";
}

std::vector<PoseSample> samplePoses(const env::Map& map, const core::BoxSize& box, std::size_t count,
                                    std::uint64_t seed) {
  const octomap::OcTree& tree = map.tree();
  std::vector<core::Vec3> surface;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) surface.push_back({it.getX(), it.getY(), it.getZ()});
  }
  std::mt19937_64 rng(seed);
  const core::Aabb& b = map.bounds();
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y), uz(b.min.z, b.max.z);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  const double reach = 0.5 * std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z) + map.resolution();
  std::uniform_real_distribution<double> offset(-reach, reach);
  std::uniform_int_distribution<std::size_t> pick(0, surface.empty() ? 0 : surface.size() - 1);

  std::vector<PoseSample> out;
  out.reserve(count);
  for (std::size_t n = 0; n < count; ++n) {
    const auto kind = static_cast<PoseKind>(n % 4);
    const bool se3 = kind == PoseKind::kUniformSe3 || kind == PoseKind::kNearSe3;
    const bool near = (kind == PoseKind::kNearYaw || kind == PoseKind::kNearSe3) && !surface.empty();
    core::Pose p;
    if (se3) {
      p = randomRotation(rng);
    } else {
      p.yaw = yaw(rng);
    }
    if (near) {
      const core::Vec3& s = surface[pick(rng)];
      p.x = s.x + offset(rng);
      p.y = s.y + offset(rng);
      p.z = s.z + offset(rng);
    } else {
      p.x = ux(rng);
      p.y = uy(rng);
      p.z = uz(rng);
    }
    out.push_back({p, kind});
  }
  return out;
}

}  // namespace voxbench::collision
