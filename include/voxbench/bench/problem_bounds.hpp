#pragma once
// voxbench::bench problem bounds: each problem's certified interval on its optimal path length.
//
// Index:
//   ProblemBounds   - the lower bound (bounds::computeLowerBound), the best valid path known and
//                     its source, and the gap between them (vb_bounds).
//   updateBounds()  - fills them for one space's stored problems and runs.
//   validPathMetres() - a stored path checked again by the validity checker and motion validator.
//   goalRegionPrefix() - a path cut where it first enters the goal region.
//   shortenPath()   - a path shortened by seeded shortcuts between points of it.
// Lengths are metric (metres the box centre travels), the basis of the normalized length.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "voxbench/bench/records.hpp"
#include "voxbench/config/config.hpp"

namespace voxbench::collision {
class CollisionChecker;
}
namespace voxbench::env {
class Map;
}
namespace voxbench::planning {
class TerrainModel;
struct PlanningContext;
}  // namespace voxbench::planning

namespace voxbench::bench {

class ResultStore;

/// One row of vb_bounds. NaN where not known.
struct ProblemBounds {
  std::string space;
  int index = 0;
  double lower = std::numeric_limits<double>::quiet_NaN();  // m: no exact solution is shorter
  std::string lowerMethod;  // bounds::LowerBound::method ("fallback ..." when not the grid search)
  double lowerSeconds = std::numeric_limits<double>::quiet_NaN();  // alone: the space's grid and the search
  double upper = std::numeric_limits<double>::quiet_NaN();         // m: the best valid path known
  /// "ground truth (RRTstar)" or "<planner> run <run>" (the runs.run of that planner's run), then
  /// " shortened" and/or " to the goal region" when it is that path improved (goalRegionPrefix(),
  /// shortenPath()).
  std::string upperSource;
  /// The best known path's states (vb_bounds.upper_bound_path; empty in older databases).
  std::vector<core::Pose> upperPath;
  /// upper / lower - 1: how far the best known path may be from the optimum at most.
  [[nodiscard]] double gap() const noexcept {
    return lower > 0 && std::isfinite(upper) ? upper / lower - 1.0 : std::numeric_limits<double>::quiet_NaN();
  }
};

/// The metric length of `path` when it is an exact solution of `problem` in `ctx`: it starts at
/// the start, ends within `goalTolerance` of the goal (the space's distance), and every state and
/// every motion between consecutive states is valid. nullopt otherwise.
[[nodiscard]] std::optional<double> validPathMetres(const planning::PlanningContext& ctx,
                                                    const Problem& problem,
                                                    const std::vector<core::Pose>& path,
                                                    double goalTolerance);

/// `path` up to the first point where it enters the goal region (the space's distance to the goal
/// at most `goalTolerance`), that point included: the states before it and the point, found along
/// the motions. Empty when the path enters the region only at its last state, or never. The last
/// motion is a new one: check the prefix with validPathMetres() before using it.
[[nodiscard]] std::vector<core::Pose> goalRegionPrefix(const planning::PlanningContext& ctx,
                                                       const Problem& problem,
                                                       const std::vector<core::Pose>& path,
                                                       double goalTolerance);

/// `path` shortened by `attempts` seeded shortcuts: two points of it at random arc lengths are
/// joined directly when that is shorter in metres and the validity checker and motion validator
/// pass the two points and the three motions that replace the part between them. Deterministic for
/// a seed. Check the result with validPathMetres() before using it.
[[nodiscard]] std::vector<core::Pose> shortenPath(const planning::PlanningContext& ctx,
                                                  const std::vector<core::Pose>& path, int attempts,
                                                  std::uint64_t seed);

/// For every stored problem of `space`: computes the lower bound (again, when vb_bounds has one:
/// a database resumed by a newer voxbench gets this one's), and the
/// best valid path among the ground truth's and every exact run's (each validated again, and each
/// also cut where it enters the goal region: goalRegionPrefix(); the best one shortened, and the
/// best path vb_bounds already has a candidate too), and stores both. `note` receives one line
/// per problem. Runs in the calling process.
[[nodiscard]] core::Status updateBounds(ResultStore& store, const config::BenchmarkConfig& config,
                                        const env::Map& map, const collision::CollisionChecker& checker,
                                        const planning::TerrainModel* terrain, config::SpaceType space,
                                        const std::function<void(const std::string&)>& note);

}  // namespace voxbench::bench
