// Box-plot statistics (linear-interpolation quantiles, Tukey whiskers).
#include "voxbench/plot/stats.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace voxbench::plot {

double quantile(std::span<const double> sorted, double p) {
  assert(!sorted.empty());
  assert(p >= 0.0 && p <= 1.0);
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

BoxStats boxStats(std::span<const double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  BoxStats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.q1 = quantile(v, 0.25);
  s.median = quantile(v, 0.5);
  s.q3 = quantile(v, 0.75);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  const double iqr = s.q3 - s.q1;
  const double lowFence = s.q1 - 1.5 * iqr, highFence = s.q3 + 1.5 * iqr;
  s.whiskerLow = s.q1;
  s.whiskerHigh = s.q3;
  for (double x : v) {
    if (x < lowFence || x > highFence) {
      s.outliers.push_back(x);
    } else {
      s.whiskerLow = std::min(s.whiskerLow, x);
      s.whiskerHigh = std::max(s.whiskerHigh, x);
    }
  }
  return s;
}

}  // namespace voxbench::plot
