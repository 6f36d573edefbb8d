#pragma once
// voxbench::bench exporters: OMPL's benchmark .log format (which ompl_benchmark_statistics
// parses into a Planner Arena database) and a one-row-per-run CSV for pandas and R.
#include <filesystem>
#include <vector>

#include "voxbench/bench/store.hpp"

namespace voxbench::bench {

/// Writes one OMPL .log file per experiment (state space). With one experiment the file is
/// `path`; with several, the space name goes before the extension (results.SE2.log, ...).
/// Returns the files written. Files are written to a temporary name and renamed.
[[nodiscard]] core::Result<std::vector<std::filesystem::path>> exportOmplLog(
    ResultStore& store, const std::filesystem::path& path);

/// Writes every run as one CSV row (header first): space, planner, problem, run, seed, every
/// run column, failure, the problem's ground-truth metres and whether that reference is degraded,
/// its lower bound, best known path (metres) and gap, and the run's length as % of the best known.
[[nodiscard]] core::Status exportCsv(ResultStore& store, const std::filesystem::path& path);

}  // namespace voxbench::bench
