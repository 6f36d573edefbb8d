#include "voxbench/bench/trial.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "solution_path.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/planning/metrics.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench::bench {
namespace ob = ompl::base;
namespace og = ompl::geometric;

std::uint32_t omplSeed(std::uint64_t seed) noexcept {
  return static_cast<std::uint32_t>(seed % 0xFFFFFFFEull) + 1u;
}

bool seedOmpl(std::uint64_t seed) {
  const std::uint32_t s = omplSeed(seed);
  ompl::RNG::setSeed(s);
  return ompl::RNG::getSeed() == s;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunStatus toStatus(ob::PlannerStatus::StatusType s) {
  const int v = static_cast<int>(s);
  if (v >= 0 && v <= static_cast<int>(RunStatus::Abort)) return static_cast<RunStatus>(v);
  return RunStatus::Unknown;
}

// Recorded on the planner's thread(s); read after solve() returns.
struct ProgressLog {
  std::mutex mutex;
  std::chrono::steady_clock::time_point start;
  std::vector<ProgressPoint> points;
};

// Both sources in time order, keeping only points that improve the best cost.
std::vector<ProgressPoint> mergeProgress(const std::vector<ProgressPoint>& a,
                                         const std::vector<ProgressPoint>& b) {
  std::vector<ProgressPoint> all(a);
  all.insert(all.end(), b.begin(), b.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const ProgressPoint& x, const ProgressPoint& y) { return x.time < y.time; });
  std::vector<ProgressPoint> out;
  for (const ProgressPoint& p : all) {
    if (out.empty() || p.bestCost < out.back().bestCost - 1e-12) out.push_back(p);
  }
  return out;
}

long long propertyValue(const ob::Planner& planner, const std::string& name) {
  const auto& props = planner.getPlannerProgressProperties();
  auto it = props.find(name);
  if (it == props.end()) return -1;
  try {
    return std::stoll(it->second());
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace

void recordSolutionPath(RunRecord& rec, const planning::PlanningContext& ctx, const og::PathGeometric& path,
                        const ob::OptimizationObjectivePtr& objective, const TrialSpec& spec) {
  og::PathGeometric dense(ctx.si);
  const planning::PathMetrics m = planning::computeMetrics(
      ctx, path, static_cast<unsigned int>(spec.config->interpolationParameter), &dense);
  rec.pathStates = static_cast<long long>(m.states);
  rec.length = m.length;
  rec.smoothness = m.smoothness;
  rec.metricLength = m.metricLength;
  rec.interpolatedStates = static_cast<long long>(m.interpolatedStates);
  rec.interpolatedLength = m.interpolatedLength;
  rec.interpolatedSmoothness = m.interpolatedSmoothness;
  rec.interpolatedMetricLength = m.interpolatedMetricLength;
  rec.bestCost = path.cost(objective).value();
  // An approximate path stops short of the goal: its length is not comparable to the ground truth.
  if (spec.groundTruthMetres > 0 && rec.exact) {
    rec.normalizedLength = planning::normalizedLength(m.metricLength, spec.groundTruthMetres);
  }
  rec.path.clear();
  rec.path.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    rec.path.push_back(planning::poseOf(ctx, path.getState(i)));
  rec.interpolatedPath.clear();
  rec.interpolatedPath.reserve(dense.getStateCount());
  for (std::size_t i = 0; i < dense.getStateCount(); ++i) {
    rec.interpolatedPath.push_back(planning::poseOf(ctx, dense.getState(i)));
  }
}

RunRecord emptyRecord(const TrialSpec& spec) {
  RunRecord rec;
  rec.planner = spec.planner;
  rec.space = std::string(config::spaceName(spec.space));
  rec.problemIndex = spec.problemIndex;
  rec.runIndex = spec.runIndex;
  rec.seed = spec.seed;
  rec.length = rec.smoothness = rec.metricLength = kNaN;
  rec.interpolatedLength = rec.interpolatedSmoothness = rec.interpolatedMetricLength = kNaN;
  rec.normalizedLength = rec.goalDistance = rec.timeToFirstSolution = rec.bestCost = kNaN;
  rec.motionSeconds = kNaN;
  return rec;
}

RunRecord runTrial(const TrialSpec& spec) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunRecord rec = emptyRecord(spec);

  auto ctx = planning::makeContext(spec.space, *spec.config, *spec.checker, spec.mapResolution, spec.terrain);
  auto pdef = std::make_shared<ob::ProblemDefinition>(ctx->si);
  ob::ScopedState<> start(ctx->space), goal(ctx->space);
  planning::setPose(*ctx, spec.start, start.get());
  planning::setPose(*ctx, spec.goal, goal.get());
  pdef->setStartAndGoalStates(start, goal, spec.config->goalTolerance);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ctx->si));

  // A problem-making planner gets only its own parameters.
  std::optional<config::BenchmarkConfig> ownParams;
  if (spec.problemMakerParams) {
    ownParams.emplace(*spec.config);
    ownParams->plannerParams.clear();
    if (!spec.problemMakerParams->empty()) ownParams->plannerParams[spec.planner] = *spec.problemMakerParams;
  }
  auto made = planning::makePlanner(spec.planner, ctx->si, ownParams ? *ownParams : *spec.config);
  if (!made) {
    rec.status = RunStatus::Unknown;
    rec.failure = made.error().describe();
    return rec;
  }
  ob::PlannerPtr planner = made.value();
  planner->setProblemDefinition(pdef);
  planner->setup();

  ProgressLog progress;
  progress.points.reserve(1024);
  // Planners report improved exact solutions here while they run (RRT* adds its solution to the
  // problem definition only when solve() returns), which lets stopAtFirstExact stop at the first.
  std::atomic<bool> exactReported{false};
  pdef->setIntermediateSolutionCallback([&progress, &exactReported](const ob::Planner*,
                                                                    const std::vector<const ob::State*>&,
                                                                    const ob::Cost cost) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - progress.start).count();
    exactReported.store(true, std::memory_order_release);
    std::lock_guard lock(progress.mutex);
    progress.points.push_back({t, cost.value()});
  });

  // A watcher thread samples only what is safe to read while the planner runs: the problem
  // definition's solution set, which OMPL guards with a mutex. It catches planners that report
  // no intermediate solutions (PRM*, AIT*, FMT*, ...), with a delay of at most one period.
  // Planner internals (progress properties) are never read from here.
  std::atomic<bool> solving{true};
  std::vector<ProgressPoint> watched;
  watched.reserve(256);
  auto watch = [&] {
    std::size_t seen = 0;
    while (solving.load(std::memory_order_acquire)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const std::size_t count = pdef->getSolutionCount();
      if (count == seen) continue;
      seen = count;
      double best = std::numeric_limits<double>::infinity();
      for (const ob::PlannerSolution& s : pdef->getSolutions()) {
        // Solutions added without an objective (APS, FMT*, addSolutionPath) carry no cost
        // (OMPL leaves it 0): their path length is the cost of the path-length objective.
        if (!s.approximate_) best = std::min(best, s.opt_ ? s.cost_.value() : s.length_);
      }
      if (std::isfinite(best)) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - progress.start).count();
        watched.push_back({t, best});
      }
    }
  };

  const RunMemory memory;
  progress.start = std::chrono::steady_clock::now();
  std::thread watcher(watch);
  const ob::PlannerTerminationCondition timed = ob::timedPlannerTerminationCondition(spec.timeLimit);
  const ob::PlannerTerminationCondition firstExact([&exactReported, &pdef] {
    return exactReported.load(std::memory_order_acquire) || pdef->hasExactSolution();
  });
  const ob::PlannerStatus status =
      planner->solve(spec.stopAtFirstExact ? ob::plannerOrTerminationCondition(timed, firstExact) : timed);
  const auto solved0 = std::chrono::steady_clock::now();
  solving.store(false, std::memory_order_release);
  watcher.join();
  rec.time = std::chrono::duration<double>(solved0 - progress.start).count();
  rec.memoryMb = memory.usedMb();

  rec.status = toStatus(status);
  rec.collisionChecks = ctx->checks();
  {
    const planning::MotionStats ms = ctx->motionStats();
    rec.motions = static_cast<long long>(ms.motions);
    rec.motionChecks = static_cast<long long>(ms.checks);
    rec.motionSeconds = ms.timed ? ms.secondsPerMotion() : kNaN;
  }
  rec.iterations = propertyValue(*planner, "iterations INTEGER");
  {
    ob::PlannerData data(ctx->si);
    planner->getPlannerData(data);
    rec.graphStates = static_cast<long long>(data.numVertices());
    rec.graphMotions = static_cast<long long>(data.numEdges());
  }

  if (pdef->hasSolution()) {
    rec.solved = true;
    rec.exact = pdef->hasExactSolution();
    rec.goalDistance = pdef->getSolutionDifference();
    if (rec.exact && rec.status != RunStatus::ExactSolution) rec.status = RunStatus::ExactSolution;
    if (!rec.exact && rec.status == RunStatus::ExactSolution) rec.status = RunStatus::ApproximateSolution;
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    recordSolutionPath(rec, *ctx, *path, pdef->getOptimizationObjective(), spec);
  }
  {
    std::lock_guard lock(progress.mutex);
    rec.progress = mergeProgress(progress.points, watched);
  }
  if (!rec.progress.empty()) rec.timeToFirstSolution = rec.progress.front().time;
  // The final exact solution is the last point (some planners improve it after their last report).
  if (rec.exact && (rec.progress.empty() || rec.progress.back().bestCost > rec.bestCost + 1e-9)) {
    rec.progress.push_back({rec.time, rec.bestCost});
  }
  rec.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rec;
}

}  // namespace voxbench::bench
