// Box-plot statistics against hand-computed quartiles and an independent implementation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "voxbench/plot/charts.hpp"
#include "voxbench/plot/figure_data.hpp"
#include "voxbench/plot/stats.hpp"

namespace voxbench::plot {
namespace {

// Hyndman & Fan type 7 written from its 1-based definition with nth_element (no full sort):
// m = 1 + (n - 1) p, Q = x_(floor m) + frac(m) (x_(floor m + 1) - x_(floor m)).
double type7(std::vector<double> v, double p) {
  const double m = 1.0 + (static_cast<double>(v.size()) - 1.0) * p;
  const auto j = static_cast<std::size_t>(std::floor(m));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(j - 1), v.end());
  const double lo = v[j - 1];
  if (j >= v.size()) return lo;
  const double hi = *std::min_element(v.begin() + static_cast<long>(j), v.end());
  return lo + (m - static_cast<double>(j)) * (hi - lo);
}

TEST(BoxStats, QuartilesOfFourValuesMatchHandComputedNumpyLinear) {
  const std::vector<double> v{4, 1, 3, 2};
  const BoxStats s = boxStats(v);
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.q1, 1.75);  // h = 0.75: 1 + 0.75 * (2 - 1)
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.q3, 3.25);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_TRUE(s.outliers.empty());
  EXPECT_DOUBLE_EQ(s.whiskerLow, 1.0);
  EXPECT_DOUBLE_EQ(s.whiskerHigh, 4.0);
}

TEST(BoxStats, QuartilesOfSixValuesMatchHandComputedNumpyLinear) {
  const std::vector<double> v{7, 15, 36, 39, 40, 41};
  const BoxStats s = boxStats(v);
  EXPECT_DOUBLE_EQ(s.q1, 20.25);  // h = 1.25: 15 + 0.25 * 21
  EXPECT_DOUBLE_EQ(s.median, 37.5);
  EXPECT_DOUBLE_EQ(s.q3, 39.75);  // h = 3.75: 39 + 0.75 * 1
}

TEST(BoxStats, APointBeyondOnePointFiveIqrIsAnOutlierAndTheWhiskerStopsAtTheLastInlier) {
  const std::vector<double> v{1, 2, 3, 4, 100};
  const BoxStats s = boxStats(v);
  EXPECT_DOUBLE_EQ(s.q1, 2.0);
  EXPECT_DOUBLE_EQ(s.q3, 4.0);  // fences -1 and 7
  ASSERT_EQ(s.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.outliers[0], 100.0);
  EXPECT_DOUBLE_EQ(s.whiskerLow, 1.0);
  EXPECT_DOUBLE_EQ(s.whiskerHigh, 4.0);
  EXPECT_DOUBLE_EQ(s.max, 100.0);
}

TEST(BoxStats, NanAndInfinityAreIgnoredAndAnEmptySampleHasNoCount) {
  const std::vector<double> v{NAN, 5.0, INFINITY};
  const BoxStats s = boxStats(v);
  EXPECT_EQ(s.n, 1u);
  EXPECT_DOUBLE_EQ(s.median, 5.0);
  EXPECT_DOUBLE_EQ(s.q1, 5.0);
  EXPECT_EQ(boxStats(std::vector<double>{}).n, 0u);
}

TEST(BoxStats, RandomSamplesAgreeWithAnIndependentTypeSevenQuantile) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> dist(0.0, 0.8);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v(1 + rng() % 40);
    for (double& x : v) x = dist(rng);
    const BoxStats s = boxStats(v);
    EXPECT_NEAR(s.q1, type7(v, 0.25), 1e-12);
    EXPECT_NEAR(s.median, type7(v, 0.5), 1e-12);
    EXPECT_NEAR(s.q3, type7(v, 0.75), 1e-12);
    const double iqr = s.q3 - s.q1;
    std::size_t outliers = 0;
    for (double x : v) outliers += (x < s.q1 - 1.5 * iqr || x > s.q3 + 1.5 * iqr) ? 1 : 0;
    EXPECT_EQ(s.outliers.size(), outliers);
  }
}

TEST(NiceAxis, RangesEndOnNiceStepsThatContainTheData) {
  const Axis a = niceAxis(3.0, 97.0, 6);
  EXPECT_DOUBLE_EQ(a.step, 20.0);
  EXPECT_DOUBLE_EQ(a.min, 0.0);
  EXPECT_DOUBLE_EQ(a.max, 100.0);
  EXPECT_EQ(a.ticks.size(), 6u);
  const Axis b = niceAxis(0.0, 0.5, 8);
  EXPECT_NEAR(b.step, 0.1, 1e-12);
  EXPECT_NEAR(b.max, 0.5, 1e-12);
  const Axis c = niceAxis(5.0, 5.0);
  EXPECT_LT(c.min, 5.0);
  EXPECT_GT(c.max, 5.0);
}

SpaceRuns sample() {
  SpaceRuns d;
  d.space = "SE2";
  d.timeLimit = 1.0;
  d.planners = {"A", "B"};
  auto run = [](std::string p, int status, double len, std::vector<std::pair<double, double>> prog) {
    RunSample r;
    r.planner = std::move(p);
    r.status = status;
    r.normalizedLength = len;
    r.smoothness = len / 100;
    r.timeToFirstSolution = prog.empty() ? NAN : prog.front().first;
    r.costReference = 10.0;
    r.progress = std::move(prog);
    return r;
  };
  d.runs = {run("A", 6, 110, {{0.1, 12.0}, {0.5, 11.0}}),
            run("A", 6, 130, {{0.3, 14.0}}),
            run("A", 5, 500, {{0.2, 50.0}}),
            run("B", 4, NAN, {}),
            run("B", 7, NAN, {}),
            run("B", 8, NAN, {})};
  return d;
}

TEST(FigureData, StatusRowsCountEachOutcomePerPlanner) {
  const auto rows = statusRows(sample());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].counts[0], 2);  // exact
  EXPECT_EQ(rows[0].counts[1], 1);  // approximate
  EXPECT_EQ(rows[1].counts[2], 1);  // timeout = no solution
  EXPECT_EQ(rows[1].counts[3], 1);  // crash
  EXPECT_EQ(rows[1].counts[4], 1);  // abort
  EXPECT_EQ(statusCsv(rows),
            "planner,exact,approximate,no_solution,crash,abort,total\nA,2,1,0,0,0,3\nB,0,0,1,1,1,3\n");
}

TEST(FigureData, LengthBoxesUseExactSolutionsOnly) {
  const auto s = boxSeries(sample(), Metric::kNormalizedLength);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].stats.n, 2u);
  EXPECT_DOUBLE_EQ(s[0].stats.median, 120.0);
  EXPECT_EQ(s[1].stats.n, 0u);
  EXPECT_EQ(boxSeries(sample(), Metric::kTimeToFirstSolution)[0].stats.n, 3u);
}

TEST(FigureData, ProgressIsTheMedianOfTheRunsSolvedByEachTime) {
  const auto c = progressCurves(sample(), 11);  // t = 0, 0.1, ..., 1
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(std::isnan(c[0].median[0]));
  EXPECT_DOUBLE_EQ(c[0].median[1], 120.0);              // only run 1: 12 / 10
  EXPECT_DOUBLE_EQ(c[0].median[2], 0.5 * (120 + 500));  // runs 1 and 3
  EXPECT_DOUBLE_EQ(c[0].median[5], 140.0);              // 110, 140, 500
  EXPECT_NEAR(c[0].solvedFraction[5], 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(c[1].median[10]));
}

}  // namespace
}  // namespace voxbench::plot
