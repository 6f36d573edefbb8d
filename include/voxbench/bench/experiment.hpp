#pragma once
// voxbench::bench experiment: the paper's protocol, end to end.
//
// For each state space: `epochs` problems, each a seeded random start/goal pair that is valid,
// far enough apart and solvable (the solvability planner finds an exact solution in its time);
// a long ground-truth run per problem; then every planner `batch_size` times per problem.
// Every planner run happens in its own child process (config `isolation: process`), seeded from
// the recorded seed, so that a crash is recorded and the benchmark goes on. Each finished run is
// committed to the results database at once; `resume` skips what is already stored.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "voxbench/bench/records.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::bench {

/// Samples a start/goal candidate: both valid (in bounds, box collision-free) and at least
/// min_euclidean_dist_start_to_goal apart. Planar spaces put the box centre at robot_z; SE3
/// samples z within the bounds; orientations are yaw-only. Deterministic for a given `rng`.
/// Fails with a message that says which pose could not be sampled and why it may be.
/// With `terrain`, planar poses stand on the ground (TerrainModel::place()) and SE3 poses sample
/// their underside's height within ground_band of the ground.
[[nodiscard]] core::Result<std::pair<core::Pose, core::Pose>> sampleCandidate(
    const config::BenchmarkConfig& config, const collision::CollisionChecker& checker,
    config::SpaceType space, std::mt19937_64& rng, const planning::TerrainModel* terrain = nullptr);

/// Runs one trial the way the config says (`isolation: process`: in a child seeded with
/// spec.seed, under the time and memory limits) and returns its record; a crashed, hung or
/// out-of-memory child becomes a record with that status. The process must be single-threaded.
[[nodiscard]] RunRecord executeTrial(const TrialSpec& spec);

/// The seed of problem `index` of `space`.
[[nodiscard]] std::uint64_t problemSeed(const config::BenchmarkConfig& config, config::SpaceType space,
                                        int index);
/// The seed of run `run` of `planner` on problem `index` of `space`.
[[nodiscard]] std::uint64_t runSeed(const config::BenchmarkConfig& config, config::SpaceType space, int index,
                                    const std::string& planner, int run);

/// Each planner's resolved OMPL parameters, as (name, value) pairs.
using PlannerSettings = std::map<std::string, std::vector<std::pair<std::string, std::string>>>;

/// The resolved config without what leaves the problem set alone (the planners, their time and
/// runs, the output file): equal for every run that may share one problems database.
[[nodiscard]] std::string problemSetYaml(const config::BenchmarkConfig& config);
/// The resolved config without its output file: equal for the shards of one benchmark.
[[nodiscard]] std::string benchmarkYaml(const config::BenchmarkConfig& config);

/// One planner run of the benchmark, by its key in the results database.
struct TrialKey {
  config::SpaceType space = config::SpaceType::SE2;
  int problem = 0, run = 0;
  std::string planner;
  friend bool operator==(const TrialKey&, const TrialKey&) = default;
};
/// Every trial of the config, in the order the benchmark runs them.
[[nodiscard]] std::vector<TrialKey> allTrials(const config::BenchmarkConfig& config);
/// The shard (1..count) of each trial of allTrials(): a deterministic split that balances the
/// shards' expected core-seconds (planner time x the cores a trial takes), not their counts.
[[nodiscard]] std::vector<int> assignShards(const config::BenchmarkConfig& config, int count);

/// The shard (1..count) of problem `problem` (numbered across the config's spaces in order: space
/// s's problem i is s * epochs + i) when `run --problems-only --shard K/N` splits problem making.
/// Every problem costs the same budget (solvability and ground truth), so the split is round-robin.
[[nodiscard]] int problemShard(int problem, int count);

/// Shard `index` of `count` (1-based); count 0 means the whole benchmark.
struct Shard {
  int index = 0, count = 0;
};

struct ExperimentOptions {
  bool resume = false;  // skip runs already in the database
  /// Trials at once, each child pinned to its own core(s) (needs isolation: process).
  int jobs = 1;
  /// Make the problems and their ground truths only, no planner runs (`--problems-only`).
  bool problemsOnly = false;
  /// Take every problem from this database (`--problems`) instead of generating any; its
  /// problem-set config must equal this one's (problemSetYaml()).
  std::filesystem::path problemsFrom;
  /// Run only this shard's trials (`--shard K/N`); with problemsOnly, make only its problems.
  Shard shard;
  std::FILE* progress = stderr;  // nullptr: silent
  /// Settings from resolvePlannerSettings(), if the caller already has them (it validates the
  /// config's planner_params before creating a database); computed here otherwise.
  std::optional<PlannerSettings> plannerSettings;
};

/// Counts per planner after the experiment.
struct PlannerSummary {
  int runs = 0, exact = 0, approximate = 0, none = 0, crash = 0, abort = 0, outOfMemory = 0;
  std::map<std::string, int> failures;  // "SIGSEGV" -> count
};

struct ExperimentSummary {
  int runsDone = 0;     // run in this invocation
  int runsSkipped = 0;  // already stored (resume)
  int problemsGenerated = 0;
  double wallSeconds = 0.0;
  std::map<std::string, std::map<std::string, PlannerSummary>> bySpace;  // space -> planner -> counts
};

/// Runs the configured benchmark into `store`. `map` and `checker` must outlive the call.
/// Errors (an unsamplable start, a database failure) stop it; finished runs stay stored.
[[nodiscard]] core::Result<ExperimentSummary> runExperiment(const config::BenchmarkConfig& config,
                                                            const env::Map& map,
                                                            const collision::CollisionChecker& checker,
                                                            ResultStore& store,
                                                            const ExperimentOptions& options);

/// The planners' resolved OMPL parameters (after planner_params), per planner, as
/// "name = value" lines; computed in a child process so that this process creates no OMPL
/// RNG. Errors list every unknown parameter or bad value.
[[nodiscard]] core::Result<PlannerSettings> resolvePlannerSettings(
    const config::BenchmarkConfig& config, const env::Map& map, const collision::CollisionChecker& checker);

/// A multi-line summary table of `summary` (for the terminal).
[[nodiscard]] std::string formatSummary(const ExperimentSummary& summary);

}  // namespace voxbench::bench
