#pragma once
// voxbench::planning state spaces.
//
// Index:
//   PlanningContext  - an OMPL SpaceInformation for one space type, with voxbench's validity
//                      checker and metre-resolution motion validator installed.
//   makeContext()    - builds one from the config, the checker and the map resolution.
//   poseOf(), setPose() - conversions between OMPL states and box-centre poses.
#include <memory>

#include <ompl/base/SpaceInformation.h>

#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::planning {

class BoxValidityChecker;
class TerrainModel;
class TerrainValidityChecker;

/// One state space ready for planning. Owns the OMPL objects (shared_ptr, as OMPL wants).
/// Not copyable; the checker it uses is borrowed and must outlive it.
struct PlanningContext {
  config::SpaceType type = config::SpaceType::SE2;
  double robotZ = 0.0;            // box-centre height for planar spaces, m
  double motionResolution = 0.1;  // metres between motion checks
  ompl::base::StateSpacePtr space;
  ompl::base::SpaceInformationPtr si;
  std::shared_ptr<BoxValidityChecker> validity;
  /// `ground_model: terrain`: the borrowed model and the validity checker through it (else null).
  const TerrainModel* terrain = nullptr;
  std::shared_ptr<TerrainValidityChecker> terrainValidity;

  /// Collision checks made through this context so far (validity + motion checks).
  [[nodiscard]] std::uint64_t checks() const noexcept;
};

/// Builds the space `type` bounded by the config, with validity and motion checking through
/// `checker`. `mapResolution` is the default motion-check resolution (m). With `terrain` (borrowed;
/// given when the config's ground_model is terrain), states stand on the ground (terrain.hpp).
[[nodiscard]] std::unique_ptr<PlanningContext> makeContext(config::SpaceType type,
                                                           const config::BenchmarkConfig& config,
                                                           const collision::CollisionChecker& checker,
                                                           double mapResolution,
                                                           const TerrainModel* terrain = nullptr);

/// The box-centre pose of an OMPL state of `ctx`'s space (planar: z = robotZ, roll = pitch = 0;
/// with a terrain model, the pose on the ground, or z = robotZ where there is none).
[[nodiscard]] core::Pose poseOf(const PlanningContext& ctx, const ompl::base::State* state);

/// Writes `pose` into `state` (planar spaces take x, y, yaw; SE3 takes all six).
void setPose(const PlanningContext& ctx, const core::Pose& pose, ompl::base::State* state);

/// Metres the box centre travels from `a` to `b` along the space's interpolation: xy distance for
/// SE2, xyz for SE3, the curve length for DUBINS and REEDS.
[[nodiscard]] double metricDistance(const PlanningContext& ctx, const ompl::base::State* a,
                                    const ompl::base::State* b);

}  // namespace voxbench::planning
