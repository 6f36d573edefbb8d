#include "voxbench/planning/metrics.hpp"

#include <cmath>
#include <limits>

#include "voxbench/planning/space.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::planning {

double metricLength(const PlanningContext& ctx, const ompl::geometric::PathGeometric& path) {
  double sum = 0.0;
  for (std::size_t i = 1; i < path.getStateCount(); ++i)
    sum += ctx.terrain ? groundDistance(ctx, path.getState(i - 1), path.getState(i))
                       : metricDistance(ctx, path.getState(i - 1), path.getState(i));
  return sum;
}

PathMetrics computeMetrics(const PlanningContext& ctx, const ompl::geometric::PathGeometric& path,
                           unsigned int interpolationStates, ompl::geometric::PathGeometric* interpolated) {
  PathMetrics m;
  m.states = path.getStateCount();
  m.length = path.length();
  m.smoothness = path.smoothness();
  m.metricLength = metricLength(ctx, path);
  ompl::geometric::PathGeometric dense(path);
  if (dense.getStateCount() >= 2 && interpolationStates > dense.getStateCount())
    dense.interpolate(interpolationStates);
  m.interpolatedStates = dense.getStateCount();
  m.interpolatedLength = dense.length();
  m.interpolatedSmoothness = dense.smoothness();
  m.interpolatedMetricLength = metricLength(ctx, dense);
  if (interpolated) *interpolated = std::move(dense);
  return m;
}

double normalizedLength(double metres, double groundTruthMetres) noexcept {
  if (!(groundTruthMetres > 0.0) || !std::isfinite(metres)) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * metres / groundTruthMetres;
}

}  // namespace voxbench::planning
