// `voxbench run CONFIG [--out DB] [--resume]`: the paper's experiment into a results database.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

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
  std::string jobs = "1";
  bool problemsOnly = false;
  std::string problems;
  std::string shard;
};

// `--shard K/N`: 1 <= K <= N.
core::Result<bench::Shard> parseShard(const std::string& text) {
  bench::Shard shard;
  char slash = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> shard.index >> slash >> shard.count) || slash != '/' || (in >> extra)) {
    return core::Error{"--shard: expected K/N (shard K of N, 1 <= K <= N), got '" + text + "'"};
  }
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    return core::Error{"--shard " + text + ": K must be between 1 and N, and N at least 1"};
  }
  return shard;
}

// `--jobs N|auto`: at least 1; auto is the cores this process may use.
core::Result<int> parseJobs(const std::string& text, const config::BenchmarkConfig& config) {
  const int cores = static_cast<int>(bench::allowedCpus().size());
  int jobs = 0;
  if (text == "auto") {
    jobs = cores;
  } else {
    std::size_t used = 0;
    try {
      jobs = std::stoi(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || jobs < 1) {
      return core::Error{"--jobs: expected a whole number >= 1 or 'auto', got '" + text + "'"};
    }
  }
  if (jobs > 1 && config.isolation != config::Isolation::Process) {
    return core::Error{"--jobs " + text +
                       ": parallel trials need `isolation: process` (each trial is a child)"};
  }
  return jobs;
}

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

  env::LoadOptions load;
  load.updateInnerOccupancy = config.repairInnerNodes;
  load.keepTree = config.collisionChecker != "voxel";  // the voxel checker reads the occupied leaves alone
  auto map = env::loadMap(config.octomapFile, load);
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
  bench::Shard shard;
  if (!args.shard.empty()) {
    auto parsed = parseShard(args.shard);
    if (!parsed) {
      printError(parsed.error().describe());
      return kExitFailure;
    }
    if (args.problems.empty() && !args.problemsOnly) {
      printError(
          "--shard " + args.shard +
          " needs --problems DB: shards must share one problem set (make it once with --problems-only, "
          "itself sharded if need be, and merge), since problems made on each machine would differ with its "
          "load");
      return kExitFailure;
    }
    shard = parsed.value();
  }
  if (!args.problems.empty() && !fs::is_regular_file(args.problems)) {
    printError("--problems " + args.problems + ": no such database");
    return kExitFailure;
  }
  if (!args.problems.empty() && fs::exists(config.resultsOutputFile) &&
      fs::equivalent(args.problems, config.resultsOutputFile)) {
    printError("--problems " + args.problems + " is the output database itself; give another --out");
    return kExitFailure;
  }
  auto jobs = parseJobs(args.jobs, config);
  if (!jobs) {
    printError(jobs.error().describe());
    return kExitFailure;
  }
  if (const auto cores = bench::allowedCpus().size(); static_cast<std::size_t>(jobs.value()) > cores) {
    std::fprintf(
        stderr, "warning: --jobs %d on %zu cores: trials share cores, and time-limited planners reach less\n",
        jobs.value(), cores);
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
               "voxbench run: %s on %s (%zu planners x %zu spaces x %d problems x %d runs, %.2f s each; "
               "%d job%s)\n",
               args.config.c_str(), config.octomapFile.c_str(), config.selectedPlanners.size(),
               config.stateSpaces.size(), config.epochs, config.batchSize, config.plannerTimeout,
               jobs.value(), jobs.value() == 1 ? "" : "s");
  bench::ExperimentOptions options;
  options.resume = args.resume;
  options.jobs = jobs.value();
  options.problemsOnly = args.problemsOnly;
  options.problemsFrom = args.problems.empty() ? fs::path() : fs::absolute(args.problems);
  options.shard = shard;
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
  cmd->add_option("--jobs,-j", args->jobs,
                  "Trials at once, each pinned to its own core(s): N >= 1 or auto (the usable cores)");
  auto* problemsOnly = cmd->add_flag("--problems-only", args->problemsOnly,
                                     "Make the problems and their ground truths only (a problems database)");
  cmd->add_option("--problems", args->problems,
                  "Take every problem from this problems database instead of generating them")
      ->excludes(problemsOnly);
  cmd->add_option("--shard", args->shard,
                  "Run only shard K of N of the trials (needs --problems); with --problems-only, make only "
                  "shard K of N of the problems");
  cmd->callback([args, &exitCode] { exitCode = run(*args); });
}

}  // namespace voxbench::app
