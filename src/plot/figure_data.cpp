// The numbers of each figure, computed from plain run samples.
#include "voxbench/plot/figure_data.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace voxbench::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t plannerIndex(const SpaceRuns& data, const std::string& planner) {
  const auto it = std::find(data.planners.begin(), data.planners.end(), planner);
  return static_cast<std::size_t>(it - data.planners.begin());
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The best cost of `run` at time `t` (lowest finite cost reported at or before t), or NaN.
double bestCostAt(const RunSample& run, double t) {
  double best = kNaN;
  for (const auto& [time, cost] : run.progress) {
    if (time > t) break;
    if (std::isfinite(cost) && !(cost >= best)) best = cost;
  }
  return best;
}

}  // namespace

const char* outcomeName(Outcome o) noexcept {
  switch (o) {
    case Outcome::kExact:
      return "exact";
    case Outcome::kApproximate:
      return "approximate";
    case Outcome::kNone:
      return "no solution";
    case Outcome::kCrash:
      return "crash";
    case Outcome::kAbort:
      return "abort";
  }
  return "?";
}

Outcome outcomeOf(int status) noexcept {
  switch (status) {
    case 6:
      return Outcome::kExact;
    case 5:
      return Outcome::kApproximate;
    case 4:
      return Outcome::kNone;  // timeout: no solution
    case 7:
      return Outcome::kCrash;
    default:
      return Outcome::kAbort;  // unknown, invalid start/goal, abort, out of memory
  }
}

int StatusRow::total() const noexcept {
  int t = 0;
  for (int c : counts) t += c;
  return t;
}

std::vector<StatusRow> statusRows(const SpaceRuns& data) {
  std::vector<StatusRow> rows;
  for (const auto& p : data.planners) rows.push_back({p, {}});
  for (const auto& r : data.runs) {
    const std::size_t i = plannerIndex(data, r.planner);
    if (i < rows.size()) ++rows[i].counts[static_cast<std::size_t>(outcomeOf(r.status))];
  }
  return rows;
}

std::vector<BoxSeries> boxSeries(const SpaceRuns& data, Metric metric) {
  std::vector<BoxSeries> series;
  for (const auto& p : data.planners) series.push_back({p, {}, {}});
  for (const auto& r : data.runs) {
    const std::size_t i = plannerIndex(data, r.planner);
    if (i >= series.size()) continue;
    const Outcome o = outcomeOf(r.status);
    double v = kNaN;
    switch (metric) {
      case Metric::kNormalizedLength:
        if (o == Outcome::kExact) v = r.normalizedLength;
        break;
      case Metric::kNormalizedToBest:
        if (o == Outcome::kExact) v = r.normalizedToBest;
        break;
      case Metric::kSmoothness:
        if (o == Outcome::kExact) v = r.smoothness;
        break;
      case Metric::kTimeToFirstSolution:
        if (o == Outcome::kExact || o == Outcome::kApproximate) v = r.timeToFirstSolution;
        break;
    }
    if (std::isfinite(v)) series[i].values.push_back(v);
  }
  for (auto& s : series) s.stats = boxStats(s.values);
  return series;
}

std::vector<ProgressCurve> progressCurves(const SpaceRuns& data, int samples) {
  assert(samples >= 2);
  std::vector<std::vector<const RunSample*>> byPlanner(data.planners.size());
  for (const auto& r : data.runs) {
    const std::size_t i = plannerIndex(data, r.planner);
    if (i < byPlanner.size()) byPlanner[i].push_back(&r);
  }
  std::vector<ProgressCurve> curves;
  for (std::size_t p = 0; p < data.planners.size(); ++p) {
    ProgressCurve c;
    c.planner = data.planners[p];
    for (int k = 0; k < samples; ++k) {
      const double t = data.timeLimit * k / (samples - 1);
      std::vector<double> costs;
      for (const RunSample* r : byPlanner[p]) {
        const double cost = bestCostAt(*r, t);
        if (std::isfinite(cost) && r->costReference > 0) costs.push_back(100.0 * cost / r->costReference);
      }
      std::sort(costs.begin(), costs.end());
      c.time.push_back(t);
      c.solvedFraction.push_back(byPlanner[p].empty() ? 0.0
                                                      : static_cast<double>(costs.size()) /
                                                            static_cast<double>(byPlanner[p].size()));
      if (costs.empty()) {
        c.median.push_back(kNaN), c.q1.push_back(kNaN), c.q3.push_back(kNaN);
      } else {
        c.median.push_back(quantile(costs, 0.5));
        c.q1.push_back(quantile(costs, 0.25));
        c.q3.push_back(quantile(costs, 0.75));
      }
    }
    curves.push_back(std::move(c));
  }
  return curves;
}

std::string statusCsv(const std::vector<StatusRow>& rows) {
  std::string out = "planner,exact,approximate,no_solution,crash,abort,total\n";
  for (const auto& r : rows) {
    out += r.planner;
    for (int c : r.counts) {
      out += ',';
      out += std::to_string(c);
    }
    out += ',';
    out += std::to_string(r.total());
    out += '\n';
  }
  return out;
}

std::string boxCsv(const std::vector<BoxSeries>& series) {
  std::string out = "planner,n,min,whisker_low,q1,median,q3,whisker_high,max,mean,outliers\n";
  for (const auto& s : series) {
    const BoxStats& b = s.stats;
    out += s.planner;
    out += ',';
    out += std::to_string(b.n);
    if (b.n == 0) {
      out += ",,,,,,,,,,\n";
      continue;
    }
    for (double v : {b.min, b.whiskerLow, b.q1, b.median, b.q3, b.whiskerHigh, b.max, b.mean}) {
      out += ',';
      out += num(v);
    }
    out += ',';
    for (std::size_t i = 0; i < b.outliers.size(); ++i) {
      if (i) out += ';';
      out += num(b.outliers[i]);
    }
    out += "\n";
  }
  return out;
}

std::string progressCsv(const std::vector<ProgressCurve>& curves) {
  std::string out = "planner,time,median,q1,q3,solved_fraction\n";
  for (const auto& c : curves) {
    for (std::size_t i = 0; i < c.time.size(); ++i) {
      out += c.planner + "," + num(c.time[i]) + "," + num(c.median[i]) + "," + num(c.q1[i]) + "," +
             num(c.q3[i]) + "," + num(c.solvedFraction[i]) + "\n";
    }
  }
  return out;
}

}  // namespace voxbench::plot
