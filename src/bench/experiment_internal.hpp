#pragma once
// voxbench::bench private: what the experiment's files share. experiment.cpp holds the protocol's
// pieces (sampling, seeds, trials in their children, shards, planner settings, the summary),
// experiment_meta.cpp the database's identity check, runner.cpp the scheduler that runs them.
#include <cstdint>
#include <functional>
#include <string>

#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/isolate.hpp"

namespace voxbench::bench {

inline constexpr std::uint64_t kSeedMask = 0x7FFFFFFFFFFFFFFFull;  // seeds fit SQLite's signed integers

/// The work of a trial in its child: a fresh process seeds OMPL first. `spec` must outlive it.
[[nodiscard]] std::function<std::string()> trialWork(const TrialSpec& spec);
/// The record of a finished child: its own record, or one with the status of its failure.
[[nodiscard]] RunRecord recordFromOutcome(const TrialSpec& spec, ChildOutcome out);
/// The time and memory limits of a trial's child.
[[nodiscard]] ChildLimits trialLimits(const TrialSpec& spec);
/// Slots a trial takes: CForest and APS plan in parallel_instances threads, each on its own core.
[[nodiscard]] int trialSlots(const config::BenchmarkConfig& config, const std::string& planner, int jobs);
/// Counts `r` in `s`.
void tally(PlannerSummary& s, const RunRecord& r);

/// The OMPL version, the host's name and CPU, and the UTC time, as the results record them.
[[nodiscard]] std::string omplVersion();
[[nodiscard]] std::string hostName();
[[nodiscard]] std::string cpuInfo();
[[nodiscard]] std::string nowIso();

/// Reproducibility: stores the resolved config `resolved` and the experiment's identity (its
/// meaning, the map's content, the checker) in `store`'s meta, or refuses a database that holds
/// another experiment, another shard, or runs without options.resume.
[[nodiscard]] core::Status checkAndRecordMeta(ResultStore& store, const config::BenchmarkConfig& config,
                                              const env::Map& map, const collision::CollisionChecker& checker,
                                              const ExperimentOptions& options, const std::string& resolved);

}  // namespace voxbench::bench
