// `voxbench bench planning --config CONFIG [--keep DIR]`: the same problems planned with the FCL
// checker and with the voxel checker; per state space and planner it prints what each reached
// within planner_timeout (iterations, graph states), the exact-solution share and the median
// normalized length, FCL and voxel side by side; then what their motion validators did: the
// step-by-step one with FCL, the fast one with the voxel checker (checks and time per motion), and
// the iteration gain.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

#include "command.hpp"
#include "sample_stats.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/writer_lock.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {
namespace fs = std::filesystem;

namespace {

struct Figures {
  int runs = 0, exact = 0;
  std::vector<double> iterations, graphStates, normalized, checks;
  std::vector<double> checksPerMotion, secondsPerMotion;
};

// space -> planner -> figures
using Table = std::map<std::string, std::map<std::string, Figures>>;

core::Result<Table> collect(bench::ResultStore& store) {
  auto runs = store.runs();
  if (!runs) return runs.error();
  Table t;
  for (const bench::StoredRun& s : runs.value()) {
    const bench::RunRecord& r = s.record;
    Figures& f = t[r.space][r.planner];
    ++f.runs;
    if (r.exact) ++f.exact;
    if (r.iterations >= 0) f.iterations.push_back(static_cast<double>(r.iterations));
    if (r.graphStates >= 0) f.graphStates.push_back(static_cast<double>(r.graphStates));
    if (std::isfinite(r.normalizedLength)) f.normalized.push_back(r.normalizedLength);
    f.checks.push_back(static_cast<double>(r.collisionChecks));
    if (r.motions > 0 && r.motionChecks >= 0) {
      f.checksPerMotion.push_back(static_cast<double>(r.motionChecks) / static_cast<double>(r.motions));
    }
    if (std::isfinite(r.motionSeconds)) f.secondsPerMotion.push_back(r.motionSeconds);
  }
  return t;
}

core::Result<Table> runWith(const config::BenchmarkConfig& base, const std::string& checkerName,
                            const env::Map& map, const fs::path& db,
                            const std::vector<bench::Problem>* problems) {
  config::BenchmarkConfig cfg = base;
  cfg.collisionChecker = checkerName;
  cfg.resultsOutputFile = db;
  auto checker = collision::makeChecker(checkerName, map, cfg.robotBody);
  if (!checker) return checker.error();
  auto lock = bench::WriterLock::acquire(db);
  if (!lock) return lock.error();
  auto store = bench::ResultStore::open(db);
  if (!store) return store.error();
  if (problems) {
    // The same problems and ground truths as the first pass: only the checker differs.
    for (bench::Problem p : *problems) {
      bench::ExperimentRow row;
      row.name = p.space;
      auto exp = store->ensureExperiment(row);
      if (!exp) return exp.error();
      if (auto id = store->insertProblem(exp.value(), p); !id) return id.error();
    }
  }
  std::fprintf(stderr, "bench planning: %s checker\n", checkerName.c_str());
  bench::ExperimentOptions opt;
  auto summary = bench::runExperiment(cfg, map, *checker.value(), store.value(), opt);
  if (!summary) return summary.error();
  return collect(store.value());
}

int benchPlanning(const std::string& configPath, const std::string& keep) {
  auto cfg = config::loadConfig(configPath);
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  auto map = env::loadMap(cfg->octomapFile, {cfg->repairInnerNodes});
  if (!map) {
    printError(map.error().describe());
    return kExitFailure;
  }
  fs::path dir = keep.empty() ? fs::temp_directory_path() /
                                    ("voxbench_bench_planning_" + std::to_string(std::random_device{}()))
                              : fs::path(keep);
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path fclDb = dir / "fcl.db", voxelDb = dir / "voxel.db";
  for (const auto& p : {fclDb, voxelDb}) {
    if (fs::exists(p)) {
      printError(p.string() + ": exists; choose an empty --keep folder");
      return kExitFailure;
    }
  }
  auto fcl = runWith(cfg.value(), "fcl", map.value(), fclDb, nullptr);
  if (!fcl) {
    printError(fcl.error().describe());
    return kExitFailure;
  }
  std::vector<bench::Problem> problems;
  {
    auto store = bench::ResultStore::openReadOnly(fclDb);
    if (!store) {
      printError(store.error().describe());
      return kExitFailure;
    }
    auto p = store->problems();
    if (!p) {
      printError(p.error().describe());
      return kExitFailure;
    }
    problems = std::move(p.value());
  }
  auto voxel = runWith(cfg.value(), "voxel", map.value(), voxelDb, &problems);
  if (!voxel) {
    printError(voxel.error().describe());
    return kExitFailure;
  }

  std::printf("bench planning: %s, %d problems x %d runs per planner, %.2f s per run; medians over runs\n",
              configPath.c_str(), cfg->epochs, cfg->batchSize, cfg->plannerTimeout);
  for (const auto& [space, planners] : fcl.value()) {
    std::printf("\n%s\n", space.c_str());
    std::printf("  %-22s | %10s %10s | %9s %9s | %11s %11s | %6s %6s | %7s %7s\n", "planner", "iter fcl",
                "iter voxel", "graph fcl", "graph vox", "checks fcl", "checks vox", "exact%", "exact%",
                "len fcl", "len vox");
    for (const auto& [name, f] : planners) {
      const Figures& v = voxel.value()[space][name];
      const double ef = f.runs ? 100.0 * f.exact / f.runs : std::nan("");
      const double ev = v.runs ? 100.0 * v.exact / v.runs : std::nan("");
      std::printf("  %-22s | %10s %10s | %9s %9s | %11s %11s | %6s %6s | %7s %7s\n", name.c_str(),
                  formatOrDash(median(f.iterations)).c_str(), formatOrDash(median(v.iterations)).c_str(),
                  formatOrDash(median(f.graphStates)).c_str(), formatOrDash(median(v.graphStates)).c_str(),
                  formatOrDash(median(f.checks)).c_str(), formatOrDash(median(v.checks)).c_str(),
                  formatOrDash(ef).c_str(), formatOrDash(ev).c_str(),
                  formatOrDash(median(f.normalized), "%.1f").c_str(),
                  formatOrDash(median(v.normalized), "%.1f").c_str());
    }
  }
  // No '|' and no bare space name in this part: scripts/bench-report reads the table above by them.
  std::printf("\nmotion validators: step-by-step with fcl, fast with voxel (medians over runs)\n");
  for (const auto& [space, planners] : fcl.value()) {
    std::printf("\n%s motions\n", space.c_str());
    std::printf("  %-22s   %12s %12s   %10s %10s   %8s   %9s\n", "planner", "checks/mot s", "checks/mot f",
                "us/mot s", "us/mot f", "x faster", "iter gain");
    for (const auto& [name, f] : planners) {
      const Figures& v = voxel.value()[space][name];
      const double usF = 1e6 * median(f.secondsPerMotion), usV = 1e6 * median(v.secondsPerMotion);
      std::printf("  %-22s   %12s %12s   %10s %10s   %8s   %9s\n", name.c_str(),
                  formatOrDash(median(f.checksPerMotion), "%.1f").c_str(),
                  formatOrDash(median(v.checksPerMotion), "%.1f").c_str(), formatOrDash(usF, "%.2f").c_str(),
                  formatOrDash(usV, "%.2f").c_str(), formatOrDash(usF / usV, "%.1f").c_str(),
                  formatOrDash(median(v.iterations) / median(f.iterations), "%.1f").c_str());
    }
  }
  std::printf("\nlen = median normalized length (100 = ground truth, exact solutions); databases: %s\n",
              dir.c_str());
  if (keep.empty()) fs::remove_all(dir, ec);
  return kExitOk;
}

}  // namespace

void addBenchPlanningCommand(CLI::App& app, int& exitCode) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "planning",
      "Plan the same problems with the FCL and the voxel checker and compare what planners reach");
  auto configPath = std::make_shared<std::string>();
  auto keep = std::make_shared<std::string>();
  cmd->add_option("--config", *configPath, "Benchmark config (its collision_checker is ignored)")->required();
  cmd->add_option("--keep", *keep, "Folder to keep the two results databases in (default: a temporary one)");
  cmd->callback([configPath, keep, &exitCode] { exitCode = benchPlanning(*configPath, *keep); });
}

}  // namespace voxbench::app
