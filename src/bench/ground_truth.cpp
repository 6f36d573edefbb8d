#include "voxbench/bench/ground_truth.hpp"

#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include "solution_path.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/planning/metrics.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::bench {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Shortens `path` in place until a round gains nothing three times running or `ptc` fires. Every
// change OMPL's simplifier makes goes through the space information's motion validator.
void shortcut(og::PathSimplifier& simplifier, og::PathGeometric& path,
              const ob::OptimizationObjectivePtr& objective, const ob::PlannerTerminationCondition& ptc) {
  double cost = path.cost(objective).value();
  for (int idle = 0; idle < 3 && !ptc;) {
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    simplifier.collapseCloseVertices(path);
    const double now = path.cost(objective).value();
    if (now < cost * (1.0 - 1e-9)) {
      cost = now;
      idle = 0;
    } else {
      ++idle;
    }
  }
}

RunRecord runShortcut(const TrialSpec& spec) {
  const config::GroundTruth& gt = *spec.groundTruth;
  const auto wall0 = Clock::now();
  RunRecord rec = emptyRecord(spec);
  auto ctx = planning::makeContext(spec.space, *spec.config, *spec.checker, spec.mapResolution, spec.terrain);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(ctx->si);
  config::BenchmarkConfig own = *spec.config;  // the ground-truth planner gets only its own parameters
  own.plannerParams.clear();
  if (!gt.params.empty()) own.plannerParams[spec.planner] = gt.params;

  const double share = spec.timeLimit / gt.runs;
  std::optional<og::PathGeometric> best;
  double bestMetres = std::numeric_limits<double>::infinity();
  RunStatus last = RunStatus::Timeout;
  const RunMemory memory;
  const auto t0 = Clock::now();
  for (int k = 0; k < gt.runs; ++k) {
    const auto runStart = Clock::now();
    auto pdef = std::make_shared<ob::ProblemDefinition>(ctx->si);
    ob::ScopedState<> start(ctx->space), goal(ctx->space);
    planning::setPose(*ctx, spec.start, start.get());
    planning::setPose(*ctx, spec.goal, goal.get());
    pdef->setStartAndGoalStates(start, goal, spec.config->goalTolerance);
    pdef->setOptimizationObjective(objective);
    auto made = planning::makePlanner(spec.planner, ctx->si, own);
    if (!made) {
      rec.status = RunStatus::Unknown;
      rec.failure = made.error().describe();
      return rec;
    }
    ob::PlannerPtr planner = made.value();
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus status =
        planner->solve(ob::timedPlannerTerminationCondition(share * kShortcutPlanShare));
    if (!pdef->hasExactSolution()) {
      last = static_cast<RunStatus>(static_cast<int>(status.operator ob::PlannerStatus::StatusType()));
      continue;
    }
    const og::PathGeometric found(*pdef->getSolutionPath()->as<og::PathGeometric>());
    og::PathGeometric path(found);
    og::PathSimplifier simplifier(ctx->si, ob::GoalPtr(), objective);
    const double left = std::max(0.0, share - secondsSince(runStart));
    shortcut(simplifier, path, objective, ob::timedPlannerTerminationCondition(left));
    if (!path.check()) path = found;  // never keep a shortcut the validators refuse
    if (!path.check()) continue;
    const double metres = planning::metricLength(*ctx, path);
    if (metres < bestMetres) {
      bestMetres = metres;
      best.emplace(path);
      rec.progress.push_back({secondsSince(t0), path.cost(objective).value()});
    }
  }
  rec.time = secondsSince(t0);
  rec.memoryMb = memory.usedMb();
  rec.collisionChecks = ctx->checks();
  {
    const planning::MotionStats ms = ctx->motionStats();
    rec.motions = static_cast<long long>(ms.motions);
    rec.motionChecks = static_cast<long long>(ms.checks);
    rec.motionSeconds = ms.timed ? ms.secondsPerMotion() : std::numeric_limits<double>::quiet_NaN();
  }
  if (best) {
    rec.status = RunStatus::ExactSolution;
    rec.solved = rec.exact = true;
    rec.goalDistance = 0.0;
    recordSolutionPath(rec, *ctx, *best, objective, spec);
    rec.timeToFirstSolution = rec.progress.front().time;
  } else {
    rec.status = last == RunStatus::ApproximateSolution || last == RunStatus::ExactSolution
                     ? RunStatus::Timeout
                     : last;
  }
  rec.wallTime = secondsSince(wall0);
  return rec;
}

}  // namespace

bool validPath(const TrialSpec& spec, const std::vector<core::Pose>& path) {
  if (path.empty()) return false;
  auto ctx = planning::makeContext(spec.space, *spec.config, *spec.checker, spec.mapResolution, spec.terrain);
  og::PathGeometric states(ctx->si);
  ob::ScopedState<> s(ctx->space);
  for (const core::Pose& p : path) {
    planning::setPose(*ctx, p, s.get());
    states.append(s.get());
  }
  for (std::size_t i = 0; i < states.getStateCount(); ++i) {
    if (!ctx->si->isValid(states.getState(i))) return false;
    if (i > 0 && !ctx->si->checkMotion(states.getState(i - 1), states.getState(i))) return false;
  }
  return true;
}

RunRecord runGroundTruth(const TrialSpec& spec) {
  assert(spec.groundTruth);
  if (spec.groundTruth->method == config::GroundTruthMethod::Planner) return runTrial(spec);
  return runShortcut(spec);
}

}  // namespace voxbench::bench
