// `voxbench bench jobs --config CONFIG --jobs N [--keep DIR]`: the trap in parallel timing,
// measured. One problem set, then the same seeds with 1 job and with N jobs; per state space and
// planner it prints what the time limit let each reach (iterations or graph states, as the ratio
// N / 1), the exact share and the median normalized length, and the two wall times.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <vector>

#include "command.hpp"
#include "sample_stats.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {
namespace fs = std::filesystem;

namespace {

struct Reached {
  int runs = 0, exact = 0;
  std::vector<double> reach, normalized;  // iterations (graph states where none), normalized length
};
using Table = std::map<std::string, std::map<std::string, Reached>>;  // space -> planner

struct Pass {
  Table table;
  double seconds = 0.0;
};

core::Result<Pass> runPass(const config::BenchmarkConfig& base, const env::Map& map,
                           const collision::CollisionChecker& checker, const fs::path& db,
                           const bench::ExperimentOptions& options) {
  config::BenchmarkConfig cfg = base;
  cfg.resultsOutputFile = db;
  auto store = bench::ResultStore::open(db);
  if (!store) return store.error();
  const auto t0 = std::chrono::steady_clock::now();
  auto summary = bench::runExperiment(cfg, map, checker, store.value(), options);
  if (!summary) return summary.error();
  Pass pass;
  pass.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto runs = store->runs();
  if (!runs) return runs.error();
  for (const bench::StoredRun& s : runs.value()) {
    const bench::RunRecord& r = s.record;
    Reached& f = pass.table[r.space][r.planner];
    ++f.runs;
    if (r.exact) ++f.exact;
    const long long reach = r.iterations >= 0 ? r.iterations : r.graphStates;
    if (reach >= 0) f.reach.push_back(static_cast<double>(reach));
    if (std::isfinite(r.normalizedLength)) f.normalized.push_back(r.normalizedLength);
  }
  return pass;
}

int benchJobs(const std::string& configPath, int jobs, const std::string& keep) {
  auto cfg = config::loadConfig(configPath);
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  if (jobs < 2) {
    printError("--jobs must be at least 2 (the comparison is against 1 job)");
    return kExitFailure;
  }
  if (cfg->isolation != config::Isolation::Process) {
    printError(configPath + ": bench jobs needs `isolation: process`");
    return kExitFailure;
  }
  auto map = env::loadMap(cfg->octomapFile);
  if (!map) {
    printError(map.error().describe());
    return kExitFailure;
  }
  auto checker = collision::makeChecker(cfg->collisionChecker, map.value(), cfg->robotBody);
  if (!checker) {
    printError(checker.error().describe());
    return kExitFailure;
  }
  const fs::path dir = keep.empty() ? fs::temp_directory_path() /
                                          ("voxbench_bench_jobs_" + std::to_string(std::random_device{}()))
                                    : fs::path(keep);
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path problems = dir / "problems.db", serial = dir / "jobs-1.db",
                 parallel = dir / ("jobs-" + std::to_string(jobs) + ".db");
  for (const auto& p : {problems, serial, parallel}) {
    if (fs::exists(p)) {
      printError(p.string() + ": exists; choose an empty --keep folder");
      return kExitFailure;
    }
  }
  bench::ExperimentOptions make;
  make.problemsOnly = true;
  make.jobs = jobs;
  std::fprintf(stderr, "bench jobs: the problem set\n");
  if (auto p = runPass(cfg.value(), map.value(), *checker.value(), problems, make); !p) {
    printError(p.error().describe());
    return kExitFailure;
  }
  bench::ExperimentOptions one;
  one.problemsFrom = problems;
  bench::ExperimentOptions many = one;
  many.jobs = jobs;
  std::fprintf(stderr, "bench jobs: 1 job\n");
  auto a = runPass(cfg.value(), map.value(), *checker.value(), serial, one);
  if (!a) {
    printError(a.error().describe());
    return kExitFailure;
  }
  std::fprintf(stderr, "bench jobs: %d jobs\n", jobs);
  auto b = runPass(cfg.value(), map.value(), *checker.value(), parallel, many);
  if (!b) {
    printError(b.error().describe());
    return kExitFailure;
  }

  std::printf(
      "bench jobs: %s, %d jobs on %zu usable cores, %d problems x %d runs per planner, %.2f s per run\n",
      configPath.c_str(), jobs, bench::allowedCpus().size(), cfg->epochs, cfg->batchSize,
      cfg->plannerTimeout);
  std::printf("wall time of the runs: 1 job %.1f s, %d jobs %.1f s (%.2f of 1 job's)\n", a->seconds, jobs,
              b->seconds, b->seconds / a->seconds);
  double worst = INFINITY;
  for (const auto& [space, planners] : a->table) {
    std::printf("\n%s\n", space.c_str());
    std::printf("  %-22s | %10s %10s %6s | %6s %6s | %7s %7s\n", "planner", "reach 1", "reach N", "N/1",
                "exact%", "exact%", "len 1", "len N");
    for (const auto& [name, f] : planners) {
      const Reached& g = b->table[space][name];
      const double r1 = median(f.reach), rn = median(g.reach);
      const double ratio = r1 > 0 ? rn / r1 : std::nan("");
      if (std::isfinite(ratio)) worst = std::min(worst, ratio);
      std::printf("  %-22s | %10s %10s %6s | %6s %6s | %7s %7s\n", name.c_str(),
                  formatOrDash(r1, "%.0f").c_str(), formatOrDash(rn, "%.0f").c_str(),
                  formatOrDash(ratio, "%.2f").c_str(),
                  formatOrDash(f.runs ? 100.0 * f.exact / f.runs : NAN, "%.0f").c_str(),
                  formatOrDash(g.runs ? 100.0 * g.exact / g.runs : NAN, "%.0f").c_str(),
                  formatOrDash(median(f.normalized), "%.1f").c_str(),
                  formatOrDash(median(g.normalized), "%.1f").c_str());
    }
  }
  std::printf(
      "\nreach = median iterations (graph states where a planner reports none) within the time limit;\n"
      "len = median normalized length (exact solutions). Lowest N/1 ratio: %s. Databases: %s\n",
      formatOrDash(worst, "%.2f").c_str(), dir.c_str());
  if (keep.empty()) fs::remove_all(dir, ec);
  return kExitOk;
}

}  // namespace

void addBenchJobsCommand(CLI::App& app, int& exitCode) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "jobs", "Run the same seeds with 1 job and with N, and compare what time-limited planners reach");
  auto configPath = std::make_shared<std::string>();
  auto keep = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(2);
  cmd->add_option("--config", *configPath, "Benchmark config")->required();
  cmd->add_option("--jobs,-j", *jobs, "Parallel jobs to compare with 1 (>= 2)");
  cmd->add_option("--keep", *keep, "Folder to keep the databases in (default: a temporary one)");
  cmd->callback([configPath, jobs, keep, &exitCode] { exitCode = benchJobs(*configPath, *jobs, *keep); });
}

}  // namespace voxbench::app
