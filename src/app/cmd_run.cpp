// `voxbench run CONFIG [--out DB] [--resume]`: the paper's experiment into a results database.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "command.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/writer_lock.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {
namespace fs = std::filesystem;

namespace {

struct RunArgs {
  std::string config;
  std::string out;
  bool resume = false;
  bool force = false;
  std::string checker;
  bool quiet = false;
};

// Says which and why when `out` cannot hold a database: a directory, a parent that is a file, a
// folder that cannot be created or written, a read-only file. Creates missing parent folders.
core::Status checkOut(const fs::path& out) {
  std::error_code ec;
  if (fs::is_directory(out, ec)) {
    return core::Error{out.string() +
                       ": is a directory; --out (results_output_file) names the database file"};
  }
  for (fs::path p = out.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
      return core::Error{out.string() + ": cannot be created: " + p.string() + " is a file, not a folder"};
    }
  }
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::exists(parent, ec) && !fs::create_directories(parent, ec)) {
    return core::Error{out.string() + ": cannot create its folder " + parent.string() + ": " + ec.message()};
  }
  if (fs::exists(out, ec) && ::access(out.c_str(), W_OK) != 0) {
    return core::Error{out.string() + ": is read-only (" + std::strerror(errno) +
                       "); make it writable or choose another --out"};
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    return core::Error{out.string() + ": its folder " + parent.string() + " is not writable (" +
                       std::strerror(errno) + "); SQLite writes its journal and voxbench its lock there"};
  }
  return {};
}

constexpr int kExitStopped = 130;  // 128 + SIGINT, as a shell reports an interrupted command

int run(const RunArgs& args) {
  auto cfg = config::loadConfig(args.config);
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  config::BenchmarkConfig config = std::move(cfg.value());
  if (!args.out.empty()) config.resultsOutputFile = fs::absolute(args.out);
  if (!args.checker.empty()) config.collisionChecker = args.checker;
  for (const auto& [planner, params] : config.plannerParams) {
    if (std::find(config.selectedPlanners.begin(), config.selectedPlanners.end(), planner) !=
        config.selectedPlanners.end())
      continue;
    std::fprintf(
        stderr,
        "warning: %s:%d: planner_params.%s: %s is not in selected_planners; its parameters do nothing\n",
        args.config.c_str(), params.empty() ? 0 : params.front().line, planner.c_str(), planner.c_str());
  }

  auto map = env::loadMap(config.octomapFile, {config.repairInnerNodes});
  if (!map) {
    printError(map.error().describe());
    return kExitFailure;
  }
  if (const std::string w = env::staleInnerWarning(map.value()); !w.empty()) {
    std::fprintf(stderr, "warning: %s: %s\n", config.octomapFile.c_str(), w.c_str());
  }
  if (auto s = bench::checkBoundsAgainstMap(config, map.value()); !s) {
    printError(s.error().describe());
    return kExitFailure;
  }
  auto checker = collision::makeChecker(config.collisionChecker, map.value(), config.robotBody);
  if (!checker) {
    printError(checker.error().describe());
    return kExitFailure;
  }
  // Planner parameters are checked before a database is created.
  auto settings = bench::resolvePlannerSettings(config, map.value(), *checker.value());
  if (!settings) {
    printError(settings.error().describe());
    return kExitFailure;
  }
  if (auto s = checkOut(config.resultsOutputFile); !s) {
    printError(s.error().describe());
    return kExitFailure;
  }
  // One writer per database, locked before it is read, written or (--force) deleted.
  auto lock = bench::WriterLock::acquire(config.resultsOutputFile);
  if (!lock) {
    printError(lock.error().describe());
    return kExitFailure;
  }
  std::error_code ec;
  if (args.force) {
    for (const char* suffix : {"", "-wal", "-shm"})
      fs::remove(config.resultsOutputFile.string() + suffix, ec);
  }
  const bool existed = fs::exists(config.resultsOutputFile, ec);
  auto store = bench::ResultStore::open(config.resultsOutputFile);
  if (!store) {
    printError(store.error().describe());
    return kExitFailure;
  }
  if (bench::stopRequested()) {
    std::fprintf(stderr, "stopped before the first run\n");
    return kExitStopped;
  }
  std::fprintf(stderr,
               "voxbench run: %s on %s (%zu planners x %zu spaces x %d problems x %d runs, %.2f s each)\n",
               args.config.c_str(), config.octomapFile.c_str(), config.selectedPlanners.size(),
               config.stateSpaces.size(), config.epochs, config.batchSize, config.plannerTimeout);
  bench::ExperimentOptions options;
  options.resume = args.resume;
  options.progress = args.quiet ? nullptr : stderr;
  options.plannerSettings = std::move(settings.value());
  bench::stopOnTerminationSignals();  // from here on a signal stops cleanly; before, it just ends
  auto summary = bench::runExperiment(config, map.value(), *checker.value(), store.value(), options);
  const auto self = store->makeSelfContained();
  if (bench::stopRequested()) {
    auto kept = store->runCount();
    std::fprintf(stderr,
                 "\nstopped: %zu runs kept in %s; continue with `voxbench run %s --out %s --resume`\n",
                 kept ? kept.value() : std::size_t{0}, config.resultsOutputFile.c_str(), args.config.c_str(),
                 config.resultsOutputFile.c_str());
    return kExitStopped;
  }
  if (!self) printError(self.error().describe());
  if (!summary) {
    printError(summary.error().describe());
    // A new database with no problem and no run would only block the corrected config.
    auto runs = store->runCount();
    auto problems = store->problems();
    if (!existed && runs && runs.value() == 0 && problems && problems->empty()) {
      store = core::Error{"closed"};
      for (const char* suffix : {"", "-wal", "-shm", "-journal"})
        fs::remove(config.resultsOutputFile.string() + suffix, ec);
      std::fprintf(stderr, "no problem or run was stored: %s removed\n", config.resultsOutputFile.c_str());
      return kExitFailure;
    }
    auto kept = store->runCount();
    if (kept && kept.value() > 0 && !args.resume) {
      std::fprintf(stderr, "the %zu finished runs are kept in %s; continue with --resume\n", kept.value(),
                   config.resultsOutputFile.c_str());
    }
    return kExitFailure;
  }
  std::fputs(bench::formatSummary(summary.value()).c_str(), stdout);
  std::printf("results: %s\n", config.resultsOutputFile.c_str());
  return kExitOk;
}

}  // namespace

void addRunCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run the benchmark a YAML config describes into a results database");
  cmd->add_option("config", args->config, "YAML configuration (see the README's configuration reference)")
      ->required();
  cmd->add_option("--out,-o", args->out, "Results database (overrides results_output_file)");
  auto* resume =
      cmd->add_flag("--resume", args->resume, "Continue a database: skip every run already stored");
  cmd->add_flag("--force", args->force, "Delete an existing results database first and start over")
      ->excludes(resume);
  cmd->add_option("--checker", args->checker, "Collision checker (overrides collision_checker): fcl | voxel");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress output");
  cmd->callback([args, &exitCode] { exitCode = run(*args); });
}

}  // namespace voxbench::app
