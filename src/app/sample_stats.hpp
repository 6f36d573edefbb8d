#pragma once
// voxbench::app: the summary statistics and the number formatting that the `bench` commands print.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace voxbench::app {

/// The median of `v` (the mean of the two middle values for an even count); NaN when empty.
[[nodiscard]] inline double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The nearest-rank q-quantile (q in [0, 1]) of `v`: its element of rank round(q (n - 1)) (for
/// q = 0.5 and an even count the upper middle one, not median()'s mean); NaN when empty.
[[nodiscard]] inline double nearestRankQuantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

/// The largest element of `v`; NaN when empty.
[[nodiscard]] inline double maxOf(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
}

/// `v` printed with the printf format `f` (one double), or "-" when it is not finite.
[[nodiscard]] inline std::string formatOrDash(double v, const char* f = "%.0f") {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace voxbench::app
