#include "voxbench/bench/problem_bounds.hpp"

#include <cstdio>
#include <map>
#include <optional>

#include <ompl/base/ScopedState.h>

#include "voxbench/bench/store.hpp"
#include "voxbench/bounds/lower_bound.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench::bench {
namespace ob = ompl::base;

std::optional<double> validPathMetres(const planning::PlanningContext& ctx, const Problem& problem,
                                      const std::vector<core::Pose>& path, double goalTolerance) {
  if (path.empty()) return std::nullopt;
  const ob::SpaceInformation& si = *ctx.si;
  ob::ScopedState<> a(ctx.space), b(ctx.space), start(ctx.space), goal(ctx.space);
  planning::setPose(ctx, problem.start, start.get());
  planning::setPose(ctx, problem.goal, goal.get());
  planning::setPose(ctx, path.front(), a.get());
  if (si.distance(a.get(), start.get()) > 1e-6 || !si.isValid(a.get())) return std::nullopt;
  double metres = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    planning::setPose(ctx, path[k], b.get());
    if (!si.isValid(b.get()) || !si.checkMotion(a.get(), b.get())) return std::nullopt;
    metres += planning::metricDistance(ctx, a.get(), b.get());
    a = b;
  }
  // 1e-6: the pose round trip (SE3: rotation matrix to angles and back) moves a state by ~1e-8.
  if (si.distance(a.get(), goal.get()) > goalTolerance + 1e-6) return std::nullopt;
  return metres;
}

core::Status updateBounds(ResultStore& store, const config::BenchmarkConfig& config, const env::Map& map,
                          const collision::CollisionChecker& checker, const planning::TerrainModel* terrain,
                          config::SpaceType space, const std::function<void(const std::string&)>& note) {
  const std::string spaceStr(config::spaceName(space));
  auto problems = store.problems();
  if (!problems) return problems.error();
  auto stored = store.bounds();
  if (!stored) return stored.error();
  std::map<int, ProblemBounds> known;
  for (ProblemBounds& b : stored.value()) {
    if (b.space == spaceStr) known[b.index] = std::move(b);
  }
  auto runs = store.runs();
  if (!runs) return runs.error();
  auto ctx = planning::makeContext(space, config, checker, map.resolution(), terrain);
  bounds::LowerBoundOptions options;
  options.motionSlack = ctx->motionResolution / 2;
  std::optional<bounds::Relaxation> relaxation;  // built once, for the first problem without a bound
  for (const Problem& p : problems.value()) {
    if (p.space != spaceStr) continue;
    ProblemBounds b = known.count(p.index) ? known[p.index] : ProblemBounds{};
    b.space = spaceStr;
    b.index = p.index;
    if (!std::isfinite(b.lower)) {
      if (!relaxation) relaxation.emplace(bounds::prepareRelaxation(map, config, space, options));
      const bounds::LowerBound lb = bounds::computeLowerBound(*relaxation, p.start, p.goal);
      b.lower = lb.metres;
      b.lowerMethod = lb.method;
      b.lowerSeconds = lb.seconds + relaxation->seconds();  // what it costs alone
    }
    b.upper = std::numeric_limits<double>::quiet_NaN();
    b.upperSource.clear();
    // The raw path: the motions the ground-truth validator accepted (old databases: the drawn one).
    const std::vector<core::Pose>& gtPath = p.gtRawPath.empty() ? p.gtPath : p.gtRawPath;
    if (auto m = validPathMetres(*ctx, p, gtPath, config.goalTolerance)) {
      b.upper = *m;
      b.upperSource = "ground truth (" + p.gtPlanner + ")";
    }
    for (const StoredRun& r : runs.value()) {
      const RunRecord& rec = r.record;
      if (rec.space != spaceStr || rec.problemIndex != p.index || rec.status != RunStatus::ExactSolution)
        continue;
      if (auto m = validPathMetres(*ctx, p, rec.path, config.goalTolerance); m && !(*m >= b.upper)) {
        b.upper = *m;
        b.upperSource = rec.planner + " run " + std::to_string(rec.runIndex);
      }
    }
    if (auto s = store.putBounds(b); !s) return s.error();
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s problem %d: lower bound %.3f m (%s, %.2f s), best known %.3f m (%s), gap %.2f%%",
                  spaceStr.c_str(), p.index, b.lower, b.lowerMethod.c_str(), b.lowerSeconds, b.upper,
                  b.upperSource.empty() ? "none valid" : b.upperSource.c_str(), 100.0 * b.gap());
    note(line);
  }
  return {};
}

}  // namespace voxbench::bench
