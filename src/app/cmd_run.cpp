// `voxbench run CONFIG [--out DB] [--resume]`: the paper's experiment into a results database.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "command.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/store.hpp"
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

int run(const RunArgs& args) {
  auto cfg = config::loadConfig(args.config);
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  config::BenchmarkConfig config = std::move(cfg.value());
  if (!args.out.empty()) config.resultsOutputFile = fs::absolute(args.out);
  if (!args.checker.empty()) config.collisionChecker = args.checker;

  auto map = env::loadMap(config.octomapFile);
  if (!map) {
    printError(map.error().describe());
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
  std::error_code ec;
  if (args.force) {
    for (const char* suffix : {"", "-wal", "-shm"})
      fs::remove(config.resultsOutputFile.string() + suffix, ec);
  }
  if (config.resultsOutputFile.has_parent_path())
    fs::create_directories(config.resultsOutputFile.parent_path(), ec);
  auto store = bench::ResultStore::open(config.resultsOutputFile);
  if (!store) {
    printError(store.error().describe());
    return kExitFailure;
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
  auto summary = bench::runExperiment(config, map.value(), *checker.value(), store.value(), options);
  if (!summary) {
    printError(summary.error().describe());
    auto kept = store->runCount();
    if (kept && kept.value() > 0) {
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
