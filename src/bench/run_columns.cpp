#include "voxbench/bench/run_columns.hpp"

#include <cmath>
#include <limits>

namespace voxbench::bench {

std::string RunColumn::column() const {
  std::string c = omplName;
  for (char& ch : c) {
    if (ch == ' ') ch = '_';
  }
  return c;
}

namespace {
using Opt = std::optional<double>;
Opt finite(double v) {
  return std::isfinite(v) ? Opt(v) : std::nullopt;
}
Opt count(long long v) {
  return v < 0 ? std::nullopt : Opt(static_cast<double>(v));
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
long long asInt(std::optional<double> v, long long missing = -1) {
  return v ? static_cast<long long>(std::llround(*v)) : missing;
}

RunColumn real(const char* name, double RunRecord::*m) {
  return {name, "REAL", [m](const RunRecord& r) { return finite(r.*m); },
          [m](RunRecord& r, Opt v) { r.*m = v.value_or(kNaN); }};
}
RunColumn integer(const char* name, long long RunRecord::*m) {
  return {name, "INTEGER", [m](const RunRecord& r) { return count(r.*m); },
          [m](RunRecord& r, Opt v) { r.*m = asInt(v); }};
}
void ignore(RunRecord&, Opt) {}
}  // namespace

const std::vector<RunColumn>& runColumns() {
  static const std::vector<RunColumn> kColumns = {
      real("time", &RunRecord::time),
      real("memory", &RunRecord::memoryMb),
      {"solved", "BOOLEAN", [](const RunRecord& r) { return Opt(r.solved ? 1.0 : 0.0); },
       [](RunRecord& r, Opt v) { r.solved = asInt(v, 0) != 0; }},
      {"status", "ENUM", [](const RunRecord& r) { return Opt(static_cast<double>(r.status)); },
       [](RunRecord& r, Opt v) {
         r.status = static_cast<RunStatus>(asInt(v, 0));
         r.exact = r.status == RunStatus::ExactSolution;
       }},
      {"approximate solution", "BOOLEAN",
       [](const RunRecord& r) { return Opt(r.solved && !r.exact ? 1.0 : 0.0); }, ignore},
      real("solution difference", &RunRecord::goalDistance),
      real("solution length", &RunRecord::length),
      real("solution smoothness", &RunRecord::smoothness),
      {"solution segments", "INTEGER",
       [](const RunRecord& r) {
         return r.pathStates > 0 ? Opt(static_cast<double>(r.pathStates - 1)) : std::nullopt;
       },
       [](RunRecord& r, Opt v) { r.pathStates = v ? asInt(v) + 1 : 0; }},
      real("solution metres", &RunRecord::metricLength),
      real("normalized length", &RunRecord::normalizedLength),
      real("interpolated length", &RunRecord::interpolatedLength),
      real("interpolated smoothness", &RunRecord::interpolatedSmoothness),
      real("interpolated metres", &RunRecord::interpolatedMetricLength),
      {"interpolated states", "INTEGER",
       [](const RunRecord& r) { return r.solved ? count(r.interpolatedStates) : std::nullopt; },
       [](RunRecord& r, Opt v) { r.interpolatedStates = asInt(v, 0); }},
      real("best cost", &RunRecord::bestCost),
      real("time to first solution", &RunRecord::timeToFirstSolution),
      integer("graph states", &RunRecord::graphStates),
      integer("graph motions", &RunRecord::graphMotions),
      integer("iterations", &RunRecord::iterations),
      {"collision checks", "INTEGER",
       [](const RunRecord& r) { return Opt(static_cast<double>(r.collisionChecks)); },
       [](RunRecord& r, Opt v) { r.collisionChecks = static_cast<std::uint64_t>(asInt(v, 0)); }},
      integer("motions", &RunRecord::motions),
      integer("motion checks", &RunRecord::motionChecks),
      real("time per motion", &RunRecord::motionSeconds),
      real("wall time", &RunRecord::wallTime),
      {"problem", "INTEGER", [](const RunRecord& r) { return Opt(r.problemIndex); },
       [](RunRecord& r, Opt v) { r.problemIndex = static_cast<int>(asInt(v, 0)); }},
      {"run", "INTEGER", [](const RunRecord& r) { return Opt(r.runIndex); },
       [](RunRecord& r, Opt v) { r.runIndex = static_cast<int>(asInt(v, 0)); }},
  };
  return kColumns;
}

}  // namespace voxbench::bench
