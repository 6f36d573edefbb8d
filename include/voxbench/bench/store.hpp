#pragma once
// voxbench::bench::ResultStore: the SQLite results database.
//
// It holds the tables OMPL's ompl_benchmark_statistics creates (experiments, plannerConfigs,
// runs, progress, enums), so Planner Arena can open it, and voxbench's own tables:
// vb_meta (resolved config, versions, machine), vb_problems (start, goal, seed, ground truth
// with its path), vb_paths (each run's solution states), vb_rejected (candidate problems that
// were discarded, with the reason), vb_bounds (each problem's lower bound, best known path and
// gap). Writes are transactional, run by run, in WAL mode with synchronous=FULL: a killed
// process loses no finished run. Not thread-safe; one per thread.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "voxbench/bench/problem_bounds.hpp"
#include "voxbench/bench/records.hpp"
#include "voxbench/core/error.hpp"

struct sqlite3;

namespace voxbench::bench {

/// One row of `experiments` (one per state space).
struct ExperimentRow {
  std::int64_t id = 0;
  std::string name;  // the state space ("SE2")
  double totalTime = 0.0, timeLimit = 0.0, memoryLimit = 0.0;
  int runCount = 0;
  std::string version, hostname, cpuinfo, date, seed, setup;
};

/// One row of `plannerConfigs`: a planner and its resolved parameters ("name = value" lines).
struct PlannerRow {
  std::int64_t id = 0;
  std::string name;
  std::string settings;
};

/// A stored run with its ids.
struct StoredRun {
  std::int64_t id = 0;
  std::int64_t experimentId = 0;
  std::int64_t plannerId = 0;
  std::int64_t problemId = 0;
  RunRecord record;  // includes progress and path
};

class ResultStore {
 public:
  /// Opens (creating if needed) the database at `path` and its schema.
  [[nodiscard]] static core::Result<ResultStore> open(const std::filesystem::path& path);
  /// Opens an existing database read-only (for export, figures, replay).
  [[nodiscard]] static core::Result<ResultStore> openReadOnly(const std::filesystem::path& path);

  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ~ResultStore();

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

  // --- metadata ---
  [[nodiscard]] core::Result<std::optional<std::string>> meta(const std::string& key);
  [[nodiscard]] core::Status setMeta(const std::string& key, const std::string& value);
  /// Every vb_meta entry, by key.
  [[nodiscard]] core::Result<std::vector<std::pair<std::string, std::string>>> metaEntries();

  // --- writing ---
  /// The experiment named `row.name`, created from `row` if absent. Returns its id.
  [[nodiscard]] core::Result<std::int64_t> ensureExperiment(const ExperimentRow& row);
  /// Empties every table (experiments, planners, problems, runs, meta) in one transaction.
  [[nodiscard]] core::Status clearExperiment();
  [[nodiscard]] core::Status setExperimentTotalTime(std::int64_t experimentId, double seconds);
  /// The plannerConfigs id of (name, settings), created if absent.
  [[nodiscard]] core::Result<std::int64_t> ensurePlanner(const std::string& name,
                                                         const std::string& settings);
  /// Stores a problem with its ground truth; sets and returns problem.id.
  [[nodiscard]] core::Result<std::int64_t> insertProblem(std::int64_t experimentId, Problem& problem);
  [[nodiscard]] core::Status insertRejected(const std::string& space, int index, int attempt,
                                            const std::string& reason);
  /// Stores one run (its row, progress and path) in one transaction.
  [[nodiscard]] core::Result<std::int64_t> insertRun(std::int64_t experimentId, std::int64_t plannerId,
                                                     std::int64_t problemId, const RunRecord& run);

  /// Stores (replaces) a problem's bounds row in vb_bounds, with its gap.
  [[nodiscard]] core::Status putBounds(const ProblemBounds& bounds);

  // --- reading ---
  [[nodiscard]] core::Result<std::vector<ExperimentRow>> experiments();
  /// Every plannerConfigs row, by id.
  [[nodiscard]] core::Result<std::vector<PlannerRow>> planners();
  [[nodiscard]] core::Result<std::optional<Problem>> findProblem(const std::string& space, int index);
  [[nodiscard]] core::Result<std::vector<Problem>> problems();
  [[nodiscard]] core::Result<bool> hasRun(std::int64_t experimentId, std::int64_t plannerId, int problemIndex,
                                          int runIndex);
  /// Every run (optionally of one experiment), with planner names, progress and paths.
  [[nodiscard]] core::Result<std::vector<StoredRun>> runs(
      std::optional<std::int64_t> experimentId = std::nullopt);
  [[nodiscard]] core::Result<std::size_t> runCount();
  /// Every vb_bounds row, by space and index (none for a database from before the bounds).
  [[nodiscard]] core::Result<std::vector<ProblemBounds>> bounds();

  /// Checkpoints the write-ahead log into the database and switches it to journal mode DELETE:
  /// one self-contained file (Planner Arena opens it from a read-only folder). A writer calls
  /// it when it finishes; the next writer's open() switches back to WAL.
  [[nodiscard]] core::Status makeSelfContained();
  /// Writes a consistent copy of the database to `file` (which must not exist), in journal
  /// mode DELETE.
  [[nodiscard]] core::Status snapshotTo(const std::filesystem::path& file);

  /// Executes SQL (no results). For tests and maintenance.
  [[nodiscard]] core::Status exec(const std::string& sql);

 private:
  ResultStore(sqlite3* db, std::filesystem::path path);
  [[nodiscard]] core::Status createSchema();
  [[nodiscard]] bool hasColumn(const std::string& table, const std::string& column);
  [[nodiscard]] core::Error sqlError(const std::string& what) const;
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

}  // namespace voxbench::bench
