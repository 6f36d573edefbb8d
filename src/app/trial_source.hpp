#pragma once
// voxbench::app trial sources: a results database read as plain data for the render side.
// Only the app links both halves; `ui` and `plot` see these records, never the store or OMPL.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "voxbench/bench/problem_bounds.hpp"
#include "voxbench/bench/records.hpp"
#include "voxbench/core/error.hpp"
#include "voxbench/ui/explorer.hpp"

namespace voxbench::app {

/// A problem's references: its ground truth and the certified bounds (NaN where the database has none).
struct ProblemReference {
  double groundTruthMetres = 0.0;
  bool degraded = false;  // the ground truth fell back to the solvability path (vb_problems.gt_degraded)
  bench::ProblemBounds bounds;
};

/// Problems, runs and paths of one database, with what the figures need beside them.
struct TrialSource {
  ui::TrialData data;                                                  // problems, runs, paths
  std::filesystem::path mapPath;                                       // --map or vb_meta.map
  std::vector<bench::RunRecord> runs;                                  // every run, as stored
  std::map<std::string, double> timeLimits;                            // per space, s
  std::map<std::pair<std::string, int>, double> groundTruthCost;       // (space, problem) -> OMPL length
  std::map<std::pair<std::string, int>, ProblemReference> references;  // (space, problem) -> references
};

/// Reads `db` (read-only); `mapOverride` replaces vb_meta.map when non-empty (relative stored
/// paths resolve against the database's folder).
[[nodiscard]] core::Result<TrialSource> loadTrialData(const std::filesystem::path& db,
                                                      const std::filesystem::path& mapOverride);

}  // namespace voxbench::app
