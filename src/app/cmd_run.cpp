// `voxbench run CONFIG [--out DB] [--resume]`: the paper's experiment into a results database.
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "voxbench/bench/experiment.hpp"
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
};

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
               "voxbench run: %s on %s (%zu planners x %zu spaces x %d problems x %d runs, %.2f s each)\n",
               args.config.c_str(), config.octomapFile.c_str(), config.selectedPlanners.size(),
               config.stateSpaces.size(), config.epochs, config.batchSize, config.plannerTimeout);
  bench::ExperimentOptions options;
  options.resume = args.resume;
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
  cmd->callback([args, &exitCode] { exitCode = run(*args); });
}

}  // namespace voxbench::app
