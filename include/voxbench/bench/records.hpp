#pragma once
// voxbench::bench records: the plain data of a benchmark, as stored in the results database.
// No OMPL types: the renderer and the exporters read these.
//
// Index:
//   RunStatus          - OMPL's PlannerStatus values, plus voxbench's out-of-memory.
//   ProgressPoint      - best cost at a time during a run.
//   Problem            - a start/goal pair with its seed and ground truth.
//   RunRecord          - everything measured in one planner run.
//   toJson()/fromJson() - the wire format between a run's child process and the parent.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::bench {

/// Values 0-8 are OMPL's ompl::base::PlannerStatus::StatusType, in its order; 9 is voxbench's.
enum class RunStatus : int {
  Unknown = 0,
  InvalidStart = 1,
  InvalidGoal = 2,
  UnrecognizedGoalType = 3,
  Timeout = 4,
  ApproximateSolution = 5,
  ExactSolution = 6,
  Crash = 7,
  Abort = 8,
  OutOfMemory = 9,
};
inline constexpr int kRunStatusCount = 10;

/// The description stored in the `enums` table ("Exact solution", "Crash", ...).
[[nodiscard]] std::string_view statusName(RunStatus s) noexcept;

struct ProgressPoint {
  double time = 0.0;      // s since the run started
  double bestCost = 0.0;  // the objective's cost (OMPL length) of the best solution so far
};

/// A planning problem of one state space.
struct Problem {
  std::int64_t id = 0;     // database id (0 until stored)
  std::string space;       // "SE2", ...
  int index = 0;           // 0-based within its space
  std::uint64_t seed = 0;  // the seed its sampling used
  core::Pose start{}, goal{};
  int attempts = 0;  // candidate pairs tried before this one was accepted
  // Ground truth (set after its run)
  std::string gtPlanner;
  double gtTime = 0.0;
  RunStatus gtStatus = RunStatus::Unknown;
  double gtLength = 0.0;        // OMPL length
  double gtMetricLength = 0.0;  // metres: the basis of the normalized length
  double gtSmoothness = 0.0;
  std::vector<core::Pose> gtPath;  // interpolated, for drawing
  /// The ground-truth planner's own path (its vertices): the motions its validator accepted. The
  /// upper bound re-checks these; re-checking `gtPath` would test other motions. Empty for old
  /// databases.
  std::vector<core::Pose> gtRawPath;
  /// The ground-truth run failed (crashed on every retry, or found no exact solution): the
  /// reference is the solvability path, and normalized lengths against it are weaker.
  bool gtDegraded = false;
  /// How the reference was found: a ground_truth.method ("planner", "shortcut"), or
  /// "solvability_check" when it is the solvability path. Empty for old databases.
  std::string gtMethod;
  double gtSeconds = 0.0;           // s the ground-truth search took (NaN for old databases)
  double solvabilitySeconds = 0.0;  // s the accepted candidate's solvability check took (NaN: old)
};

/// Everything measured in one run. NaN where a value does not apply (no solution).
struct RunRecord {
  std::string planner;
  std::string space;
  int problemIndex = 0;
  int runIndex = 0;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::Unknown;
  bool solved = false;
  bool exact = false;
  double time = 0.0;          // s spent in solve()
  double wallTime = 0.0;      // s including setup (and the child process, if isolated)
  double memoryMb = 0.0;      // peak resident memory growth of the run, MB
  double length = 0.0;        // OMPL PathGeometric::length()
  double smoothness = 0.0;    // OMPL PathGeometric::smoothness()
  double metricLength = 0.0;  // metres travelled
  double interpolatedLength = 0.0;
  double interpolatedSmoothness = 0.0;
  double interpolatedMetricLength = 0.0;
  double normalizedLength = 0.0;  // 100 x metricLength / ground truth metricLength (exact solutions only)
  double goalDistance = 0.0;      // OMPL's solution difference (0 for exact)
  double timeToFirstSolution = 0.0;
  double bestCost = 0.0;
  long long pathStates = 0;
  long long interpolatedStates = 0;
  long long graphStates = -1;  // planner data vertices (-1: not reported)
  long long graphMotions = -1;
  long long iterations = -1;  // from the planner's "iterations" progress property
  std::uint64_t collisionChecks = 0;
  long long motions = -1;       // motions the motion validator checked (-1: not recorded)
  long long motionChecks = -1;  // collision checks it made for them
  double motionSeconds = 0.0;   // its mean time per motion (sampled), s; NaN: not recorded
  std::string failure;          // one line: "SIGABRT: File.cpp:107 assertion", abort reason, error text
  std::string stderrText;       // what the run's child wrote to stderr (runs.vb_stderr), bounded
  std::string cores;            // the CPUs the run's child was pinned to ("0,1"); empty when not pinned
  std::vector<ProgressPoint> progress;
  std::vector<core::Pose> path;  // the solution's states (box-centre poses)
  /// The solution interpolated to interpolation_parameter states along the space's own motions
  /// (arcs for DUBINS/REEDS): what a renderer draws. Empty for old databases.
  std::vector<core::Pose> interpolatedPath;
};

[[nodiscard]] std::string toJson(const RunRecord& r);
[[nodiscard]] core::Result<RunRecord> runFromJson(std::string_view json);
[[nodiscard]] std::string posesToJson(const std::vector<core::Pose>& poses);
[[nodiscard]] core::Result<std::vector<core::Pose>> posesFromJson(std::string_view json);

}  // namespace voxbench::bench
