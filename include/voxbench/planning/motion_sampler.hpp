#pragma once
// voxbench::planning random motions for the motion validators' benchmark and agreement tests.
//
// Index:
//   MotionKind      - straight (same orientation) or rotating, in the open or near surfaces.
//   MotionSample    - two box-centre poses.
//   sampleMotions() - seeded motions for one planning context (its space decides the curve).
//   nearSurfaceZ()  - a box-centre height at which a planar box meets the map's surfaces.
#include <cstdint>
#include <vector>

#include "voxbench/core/geometry.hpp"

namespace voxbench::env {
class Map;
}
namespace voxbench::collision {
class CollisionChecker;
}

namespace voxbench::planning {

struct PlanningContext;

enum class MotionKind : std::uint8_t { kOpenStraight, kOpenRotating, kNearStraight, kNearRotating };

struct MotionSample {
  core::Pose from, to;
  MotionKind kind;
};

/// `count` motions, a quarter of each kind in turn, deterministic in `seed`: the start uniform in
/// the context's bounds (open) or within the box's half diagonal of an occupied leaf (near), the
/// end within `maxLength` metres of it (a tenth of them: in place), kept in the bounds. Planar
/// spaces take x, y and yaw (z = the context's robot_z); straight motions keep the orientation.
/// Not timed; allocates.
[[nodiscard]] std::vector<MotionSample> sampleMotions(const PlanningContext& ctx, const env::Map& map,
                                                      std::size_t count, double maxLength,
                                                      std::uint64_t seed);

/// A box-centre height for planar spaces at which `checker`'s box, yaw-only at uniform x, y in the
/// map's bounds, collides closest to a third of the time (of 24 heights across the map).
[[nodiscard]] double nearSurfaceZ(const env::Map& map, const collision::CollisionChecker& checker,
                                  std::uint64_t seed);

/// "open-straight", "open-rotating", "near-straight", "near-rotating".
[[nodiscard]] const char* motionKindName(MotionKind kind) noexcept;

}  // namespace voxbench::planning
