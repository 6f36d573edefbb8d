#pragma once
// voxbench::plot figure data: plain records of benchmark runs in, the numbers of each figure out.
// The app converts results-database records into these; plot never sees OMPL or the store.
//
// Index:
//   Outcome          - a run's outcome class as the status figure shows it.
//   outcomeOf()      - OMPL status value (0-9, as in the `runs` table) -> Outcome.
//   RunSample        - the measured values of one run that the figures use.
//   SpaceRuns        - all runs of one state space, with the planners in display order.
//   StatusRow        - one planner's outcome counts.         statusRows()
//   BoxSeries        - one planner's values and box stats.   boxSeries()
//   ProgressCurve    - one planner's best cost over time.    progressCurves()
//   *Csv()           - the plotted numbers as CSV text (header line first).
//
// All functions are pure and thread-safe.
#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "voxbench/plot/stats.hpp"

namespace voxbench::plot {

/// Outcome classes, in stacking order. Unknown/invalid start/goal/out-of-memory count as kAbort.
enum class Outcome { kExact, kApproximate, kNone, kCrash, kAbort };
inline constexpr std::size_t kOutcomeCount = 5;
/// "exact", "approximate", "no solution", "crash", "abort".
[[nodiscard]] const char* outcomeName(Outcome o) noexcept;
/// Maps the `runs.status` value (OMPL PlannerStatus order; 9 = out of memory) to an Outcome.
[[nodiscard]] Outcome outcomeOf(int status) noexcept;

/// One run. NaN where a value does not apply.
struct RunSample {
  std::string planner;
  int problem = 0;
  int run = 0;
  int status = 0;                                   // runs.status
  double normalizedLength = 0.0;                    // 100 = ground truth
  double normalizedToBest = 0.0;                    // 100 = the problem's best known path (NaN: unknown)
  double smoothness = 0.0;                          // OMPL smoothness of the solution path
  double timeToFirstSolution = 0.0;                 // s
  double costReference = 0.0;                       // the problem's ground-truth cost (normalizes progress)
  std::vector<std::pair<double, double>> progress;  // (time s, best cost)
};

/// The runs of one state space.
struct SpaceRuns {
  std::string space;
  double timeLimit = 1.0;             // s, the planner timeout
  std::vector<std::string> planners;  // display order (top to bottom)
  std::vector<RunSample> runs;
};

/// Outcome counts of one planner.
struct StatusRow {
  std::string planner;
  std::array<int, kOutcomeCount> counts{};
  [[nodiscard]] int total() const noexcept;
};
/// One row per planner of `data.planners`.
[[nodiscard]] std::vector<StatusRow> statusRows(const SpaceRuns& data);

/// Which value a box plot shows. Length and smoothness use exact solutions only; time to
/// first solution uses every solved run (exact or approximate).
enum class Metric { kNormalizedLength, kNormalizedToBest, kSmoothness, kTimeToFirstSolution };

/// One planner's values of a metric and their statistics.
struct BoxSeries {
  std::string planner;
  std::vector<double> values;
  BoxStats stats;
};
/// One series per planner of `data.planners` (possibly with no values).
[[nodiscard]] std::vector<BoxSeries> boxSeries(const SpaceRuns& data, Metric metric);

/// One planner's best cost over time, normalized (100 = ground-truth cost), on a time grid.
/// At each time, the statistics are over the runs that have a solution by then.
struct ProgressCurve {
  std::string planner;
  std::vector<double> time, median, q1, q3;  // NaN where no run has a solution yet
  std::vector<double> solvedFraction;        // share of runs with a solution by then
};
/// Curves on `samples` equally spaced times in [0, data.timeLimit] (samples >= 2).
[[nodiscard]] std::vector<ProgressCurve> progressCurves(const SpaceRuns& data, int samples = 101);

/// "planner,exact,approximate,no_solution,crash,abort,total".
[[nodiscard]] std::string statusCsv(const std::vector<StatusRow>& rows);
/// "planner,n,min,whisker_low,q1,median,q3,whisker_high,max,mean,outliers" (outliers ';'-joined).
[[nodiscard]] std::string boxCsv(const std::vector<BoxSeries>& series);
/// "planner,time,median,q1,q3,solved_fraction" (empty cells where NaN).
[[nodiscard]] std::string progressCsv(const std::vector<ProgressCurve>& curves);

}  // namespace voxbench::plot
