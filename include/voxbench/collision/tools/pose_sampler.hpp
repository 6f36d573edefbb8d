#pragma once
// voxbench::collision pose sampling for checker benchmarks and agreement tests.
//
// Index:
//   PoseSample     - a pose and which population it came from.
//   samplePoses()  - seeded uniform and near-surface poses, planar (yaw only) and full SE(3).
#include <cstdint>
#include <vector>

#include "voxbench/core/geometry.hpp"

namespace voxbench::env {
class Map;
}

namespace voxbench::collision {

/// Where a sampled pose came from.
enum class PoseKind : std::uint8_t {
  kUniformYaw,  // uniform in the map bounds, roll = pitch = 0, any yaw
  kUniformSe3,  // uniform in the map bounds, uniformly random rotation
  kNearYaw,     // near an occupied leaf (within the box's half diagonal), any yaw
  kNearSe3,     // near an occupied leaf, uniformly random rotation
};

struct PoseSample {
  core::Pose pose;
  PoseKind kind;
};

/// `count` poses, a quarter of each kind (in turn), deterministic in `seed`. Near-surface poses
/// fall back to uniform ones on a map without occupied leaves. Not timed; allocates.
[[nodiscard]] std::vector<PoseSample> samplePoses(const env::Map& map, const core::BoxSize& box,
                                                  std::size_t count, std::uint64_t seed);

/// "uniform-yaw", "uniform-se3", "near-yaw", "near-se3".
[[nodiscard]] const char* poseKindName(PoseKind kind) noexcept;

}  // namespace voxbench::collision
