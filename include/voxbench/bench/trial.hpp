#pragma once
// voxbench::bench trials: one planner run on one problem, measured. runTrial() does the work in
// the calling process; the experiment runs it inside an isolated child (see isolate.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "voxbench/bench/records.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"

namespace voxbench::planning {
class TerrainModel;
}

namespace voxbench::bench {

/// What to run. Pointers are borrowed for the duration of runTrial().
struct TrialSpec {
  const config::BenchmarkConfig* config = nullptr;
  const collision::CollisionChecker* checker = nullptr;
  double mapResolution = 0.1;
  const planning::TerrainModel* terrain = nullptr;  // ground_model: terrain (borrowed), else null
  config::SpaceType space = config::SpaceType::SE2;
  std::string planner;     // canonical name
  double timeLimit = 1.0;  // s
  core::Pose start{}, goal{};
  int problemIndex = 0;
  int runIndex = 0;
  std::uint64_t seed = 0;          // recorded; the caller seeds OMPL's RNG (see seedOmpl())
  double groundTruthMetres = 0.0;  // > 0: fill normalizedLength
  /// The planner's parameters when it makes problems (solvability_check.params,
  /// ground_truth.params), in place of config->plannerParams; nullptr for a benchmarked run.
  const std::vector<config::ParamOverride>* problemMakerParams = nullptr;
  /// Stop at the first exact solution instead of at the time limit (the solvability check).
  bool stopAtFirstExact = false;
  /// Set: the run is this ground-truth search (runGroundTruth() in ground_truth.hpp), not one
  /// plain planner run. Borrowed.
  const config::GroundTruth* groundTruth = nullptr;
};

/// Builds the space, problem and planner, solves within the time limit and measures the run.
/// Progress (best cost over time) is recorded race-free: through the problem definition's
/// intermediate-solution callback, on the planner's own thread(s), under a lock.
/// Throws only on programmer errors or allocation failure.
[[nodiscard]] RunRecord runTrial(const TrialSpec& spec);

/// A record for `spec` with its identity (planner, space, problem, run, seed) filled in, status
/// Unknown and every measured value NaN (not applicable) until a run sets it.
[[nodiscard]] RunRecord emptyRecord(const TrialSpec& spec);

/// Seeds OMPL's global RNG. OMPL ignores this once any RNG exists, so it must run before the
/// first planner or sampler of the process (a fresh child). Returns false if OMPL ignored it.
bool seedOmpl(std::uint64_t seed);

/// OMPL's seed for a 64-bit voxbench seed (OMPL wants a non-zero 32-bit value).
[[nodiscard]] std::uint32_t omplSeed(std::uint64_t seed) noexcept;

}  // namespace voxbench::bench
