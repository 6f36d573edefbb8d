#pragma once
// voxbench::planning path metrics: OMPL's own length and smoothness, and the distance the box
// centre travels in metres (the basis of the normalized length), raw and interpolated.
#include <cstddef>

#include <ompl/geometric/PathGeometric.h>

namespace voxbench::planning {

struct PlanningContext;

/// Metrics of one path. `length` is OMPL's PathGeometric::length() (for SE2 it adds
/// 0.5 x |yaw change| per segment, so it is not metres); `metricLength` is metres travelled.
/// Smoothness depends on the state count, so both the raw and the interpolated values are kept.
struct PathMetrics {
  std::size_t states = 0;
  double length = 0.0;
  double smoothness = 0.0;
  double metricLength = 0.0;
  std::size_t interpolatedStates = 0;
  double interpolatedLength = 0.0;
  double interpolatedSmoothness = 0.0;
  double interpolatedMetricLength = 0.0;
};

/// Metres the box centre travels along `path` (sum of metricDistance over its segments).
[[nodiscard]] double metricLength(const PlanningContext& ctx, const ompl::geometric::PathGeometric& path);

/// All metrics of `path`; the interpolated ones on a copy interpolated to `interpolationStates`
/// states (OMPL's PathGeometric::interpolate(count); a path with more states is left as is).
/// When `interpolated` is given, it receives the interpolated copy.
[[nodiscard]] PathMetrics computeMetrics(const PlanningContext& ctx,
                                         const ompl::geometric::PathGeometric& path,
                                         unsigned int interpolationStates,
                                         ompl::geometric::PathGeometric* interpolated = nullptr);

/// 100 x metres / ground-truth metres; never clamped (a run that beats the ground truth stays below 100).
[[nodiscard]] double normalizedLength(double metres, double groundTruthMetres) noexcept;

}  // namespace voxbench::planning
