#pragma once
// voxbench::planning terrain ground model (`ground_model: terrain`): planar states stand on the
// map's ground, tilted with its slope; SE3 states keep close to it.
//
// Index:
//   GroundVerdict           - why a pose is not allowed on the ground (or Ok).
//   GroundPose              - a planar state placed on the ground: pose, slope, step, verdict.
//   TerrainModel            - the elevation map and the limits; places and judges poses.
//   makeTerrain()           - builds one for a map and config (error when no ground under the bounds).
//   TerrainValidityChecker  - OMPL validity through the terrain model and a collision checker.
//   groundDistance()        - metres the box centre travels along the ground between two states.
#include <memory>
#include <string_view>

#include <ompl/base/StateValidityChecker.h>

#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/core/counter.hpp"
#include "voxbench/core/error.hpp"
#include "voxbench/env/elevation.hpp"

namespace voxbench::env {
class Map;
}

namespace voxbench::planning {

struct PlanningContext;

enum class GroundVerdict { Ok, NoGround, TooSteep, Step, OutOfBand, Tilted };
/// "ok", "no ground", "too steep", "step", "out of the ground band", "tilted".
[[nodiscard]] std::string_view verdictName(GroundVerdict v) noexcept;

/// A planar state (x, y, yaw) placed on the ground.
struct GroundPose {
  core::Pose pose{};   // box centre above (x, y), clearance + half its height from the fitted plane
  double slope = 0.0;  // radians, of the plane fitted under the footprint
  double step = 0.0;   // m, the largest step between neighbouring columns beyond what the plane explains
  GroundVerdict verdict = GroundVerdict::Ok;
};

/// The terrain model of one map and config. Immutable; thread-safe.
class TerrainModel {
 public:
  TerrainModel(env::ElevationMap elevation, const config::TerrainSettings& settings, core::BoxSize box);

  /// Fits a plane to the ground under the box's footprint at (x, y, yaw) (one sample per map
  /// column across it), and places the box on it: z from the plane, roll and pitch from its normal.
  /// The verdict says NoGround (a column without ground), TooSteep (slope > max_slope) or Step
  /// (a step > max_step); collisions are left to the caller.
  [[nodiscard]] GroundPose place(double x, double y, double yaw) const;

  /// SE3: Ok when the box's lowest corner is within ground_band of the ground under that corner
  /// (NoGround where there is none) and the box tilts at most max_slope (collisions left to the
  /// caller).
  [[nodiscard]] GroundVerdict judge(const core::Pose& pose) const;

  [[nodiscard]] const env::ElevationMap& elevation() const noexcept { return elevation_; }
  [[nodiscard]] const config::TerrainSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] const core::BoxSize& box() const noexcept { return box_; }
  /// max_slope in radians.
  [[nodiscard]] double maxSlopeRadians() const noexcept { return maxSlope_; }

 private:
  env::ElevationMap elevation_;
  config::TerrainSettings settings_;
  core::BoxSize box_;
  double maxSlope_;  // radians
};

/// The terrain model for `map` under the config's bounds (plus the box's half diagonal around
/// them). An error, naming the map and the bounds, when no column there has ground.
[[nodiscard]] core::Result<std::unique_ptr<TerrainModel>> makeTerrain(const env::Map& map,
                                                                      const config::BenchmarkConfig& config);

/// A state is valid when in bounds, allowed on the ground (TerrainModel::place() for planar
/// spaces, judge() for SE3), and the box at its ground pose does not collide. Thread-safe.
class TerrainValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  /// Everything is borrowed and must outlive this object.
  TerrainValidityChecker(const ompl::base::SpaceInformationPtr& si, const PlanningContext& ctx,
                         const TerrainModel& terrain, const collision::CollisionChecker& checker);

  [[nodiscard]] bool isValid(const ompl::base::State* state) const override;
  /// Collision checks made through this checker.
  [[nodiscard]] std::uint64_t checks() const noexcept { return checks_.total(); }

 private:
  const PlanningContext& ctx_;
  const TerrainModel& terrain_;
  const collision::CollisionChecker& checker_;
  mutable core::ShardedCounter checks_;
};

/// Metres the box centre travels on the ground from `a` to `b` of a planar space: the 3D
/// distances between ground poses every motion-check resolution along the interpolation.
[[nodiscard]] double groundDistance(const PlanningContext& ctx, const ompl::base::State* a,
                                    const ompl::base::State* b);

}  // namespace voxbench::planning
