#pragma once
// voxbench::plot statistics: the numbers behind box plots and progress bands. Pure; no GL.
//
// Index:
//   quantile()  - the p-quantile of sorted values by linear interpolation (numpy's default).
//   BoxStats    - median, quartiles, 1.5-IQR whiskers and outliers of a sample.
//   boxStats()  - computes BoxStats, ignoring NaN and infinite values.
//
// Quantile method (numpy.quantile(method="linear"), R type 7, Excel QUARTILE.INC): for n sorted
// values x[0..n-1] and p in [0, 1], h = (n - 1) p and Q(p) = x[floor h] + (h - floor h) *
// (x[floor h + 1] - x[floor h]). Whiskers follow matplotlib/Tukey: they end at the most extreme
// data point within [Q1 - 1.5 IQR, Q3 + 1.5 IQR]; points beyond are outliers.
// All functions are thread-safe.
#include <cstddef>
#include <span>
#include <vector>

namespace voxbench::plot {

/// The p-quantile (p in [0, 1]) of `sorted` (ascending, finite, non-empty; asserts).
[[nodiscard]] double quantile(std::span<const double> sorted, double p);

/// The five-number summary of a box plot, plus mean, count and outliers.
struct BoxStats {
  std::size_t n = 0;  // finite values used
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0, mean = 0.0;
  double whiskerLow = 0.0, whiskerHigh = 0.0;  // most extreme data within 1.5 IQR of the box
  std::vector<double> outliers;                // ascending; values beyond the whiskers
};

/// Box-plot statistics of `values` (NaN/inf dropped). All fields are 0 when n == 0.
[[nodiscard]] BoxStats boxStats(std::span<const double> values);

}  // namespace voxbench::plot
