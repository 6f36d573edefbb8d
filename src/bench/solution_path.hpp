#pragma once
// voxbench::bench private: filling a run record from a solution path (shared by plain runs and
// ground-truth searches).
#include <ompl/base/OptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>

#include "voxbench/bench/records.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench::bench {

/// Sets `rec`'s path, its interpolated copy and their metrics (lengths, smoothness, best cost
/// under `objective`, the normalized length when rec.exact and spec.groundTruthMetres > 0).
void recordSolutionPath(RunRecord& rec, const planning::PlanningContext& ctx,
                        const ompl::geometric::PathGeometric& path,
                        const ompl::base::OptimizationObjectivePtr& objective, const TrialSpec& spec);

}  // namespace voxbench::bench
