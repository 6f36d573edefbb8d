#pragma once
// voxbench::collision: one interface for "does the robot box at this pose hit the map?", and the
// factory of its two implementations: "fcl" (the reference, fcl_checker.hpp) and "voxel" (fast,
// with the same answers, voxel_checker.hpp; docs/collision.md).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "voxbench/core/counter.hpp"
#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::env {
class Map;
}

namespace voxbench::collision {

/// Tests the oriented robot box against the occupied voxels of a map. Only occupied space
/// collides; free and unknown space do not (FCL's treatment of fcl::OcTree).
/// Implementations are immutable after construction and thread-safe.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;

  /// True when the box of size `box()` centred at `pose` overlaps an occupied voxel.
  /// Thread-safe. Counts one check.
  [[nodiscard]] virtual bool collides(const core::Pose& pose) const = 0;

  /// The box size this checker tests (full extents, metres).
  [[nodiscard]] virtual core::BoxSize box() const noexcept = 0;
  /// "fcl" or "voxel".
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  /// Bytes owned by the checker beyond the map itself.
  [[nodiscard]] virtual std::size_t memoryBytes() const noexcept { return 0; }

  /// A lower bound, in metres, on the distance from the box's bounding sphere at `pose`'s centre to
  /// the nearest occupied cell (0 when unknown or touching). Thread-safe; allocation-free.
  [[nodiscard]] virtual double clearance(const core::Pose& pose) const noexcept {
    (void)pose;
    return 0.0;
  }
  /// For an upright box (roll = pitch = 0): a lower bound, in metres, on the horizontal distance
  /// from the box's footprint circle (radius hypot(box().x, box().y) / 2, at the pose's centre) to
  /// the nearest occupied cell that meets the box's z range at pose.z (0 when unknown or touching).
  /// The box upright at any yaw, centred at the same z within that distance of the pose's centre,
  /// is free. Other poses: clearance(). Thread-safe. The default is clearance() (the sphere's bound
  /// holds as well).
  [[nodiscard]] virtual double planarClearance(const core::Pose& pose) const noexcept {
    return clearance(pose);
  }

  /// Checks made so far by all threads (relaxed counter).
  [[nodiscard]] std::uint64_t checks() const noexcept { return checks_.total(); }

 protected:
  void countCheck() const noexcept { checks_.add(); }

 private:
  mutable core::ShardedCounter checks_;
};

/// Builds the checker called `kind` ("fcl" or "voxel") for `map` and `box`. The map must
/// outlive the checker. Unknown kinds are an error listing the valid names.
[[nodiscard]] core::Result<std::unique_ptr<CollisionChecker>> makeChecker(std::string_view kind,
                                                                          const env::Map& map,
                                                                          const core::BoxSize& box);

/// The checker names makeChecker() accepts.
[[nodiscard]] const char* checkerNames() noexcept;

}  // namespace voxbench::collision
