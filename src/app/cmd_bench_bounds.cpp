// `voxbench bench bounds --config CONFIG [--problems N] [--map MAP] [--cell-size M] [--results DB] [--each]`:
// the certified lower bound (docs/bounds.md) on N seeded start/goal pairs per state space of a
// config (valid poses, no planner): the time to build the space's grid (once) and the search's per
// problem, how it was computed, and how far it rises above the obstacle-free distance. With
// --results, the problems are the database's, and the gap to each one's stored best known path is
// printed too: how a cell size would change the gaps, without planning again.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "command.hpp"
#include "planning_world.hpp"
#include "sample_stats.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/problem_bounds.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bounds/lower_bound.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::app {
namespace {

struct BoundsArgs {
  std::string config, map, results;
  int problems = 10;
  double cellSize = 0.0;
  bool each = false;
};

int benchBounds(const BoundsArgs& args) {
  const std::string& configPath = args.config;
  const std::string& mapOverride = args.map;
  const int problems = args.problems;
  if (problems < 1 || problems > 100000) {
    printError("--problems must be 1..100000");
    return kExitFailure;
  }
  if (!(args.cellSize >= 0) || args.cellSize > 10) {
    printError("--cell-size must be 0 (the default: half the map resolution) to 10 m");
    return kExitFailure;
  }
  // --results: each space's stored problems and their best known paths.
  std::map<std::string, std::vector<std::pair<bench::Problem, double>>> stored;
  if (!args.results.empty()) {
    auto store = bench::ResultStore::openReadOnly(args.results);
    if (!store) {
      printError(store.error().describe());
      return kExitFailure;
    }
    auto ps = store->problems();
    auto bs = store->bounds();
    if (!ps || !bs) {
      printError(args.results + ": " + (!ps ? ps.error().describe() : bs.error().describe()));
      return kExitFailure;
    }
    std::map<std::pair<std::string, int>, double> upper;
    for (const bench::ProblemBounds& b : bs.value()) upper[{b.space, b.index}] = b.upper;
    for (const bench::Problem& p : ps.value()) {
      const auto u = upper.find({p.space, p.index});
      stored[p.space].emplace_back(p, u == upper.end() ? std::nan("") : u->second);
    }
  }
  auto cfg = config::loadConfig(configPath);
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  if (!mapOverride.empty()) cfg->octomapFile = mapOverride;
  auto world = loadPlanningWorld(cfg.value());
  if (!world) {
    printError(world.error().describe());
    return kExitFailure;
  }
  const env::Map& map = world.value()->map;
  const collision::CollisionChecker& checker = *world.value()->checker;
  const planning::TerrainModel* terrain = world.value()->terrain.get();
  bounds::LowerBoundOptions options;
  options.motionSlack = (cfg->motionCheckResolution > 0 ? cfg->motionCheckResolution : map.resolution()) / 2;
  options.cellSize = args.cellSize;
  std::printf("lower bound on %s (%s), %s, cell %.3g m, motion slack %.3g m\n",
              cfg->octomapFile.filename().c_str(), configPath.c_str(),
              args.results.empty() ? (std::to_string(problems) + " problems per space").c_str()
                                   : ("the problems of " + args.results).c_str(),
              args.cellSize > 0 ? args.cellSize : map.resolution() / 2, options.motionSlack);
  std::printf("%-7s %8s %9s %9s %9s %9s %12s %12s %11s  %s\n", "space", "problems", "fallback", "grid_s",
              "median_s", "max_s", "bound/free", "max_ratio", "median_gap", "method of the slowest");
  for (config::SpaceType space : cfg->stateSpaces) {
    const std::string spaceStr(config::spaceName(space));
    if (!args.results.empty() && stored[spaceStr].empty()) continue;
    std::mt19937_64 rng(bench::problemSeed(cfg.value(), space, 0));
    const bounds::Relaxation relaxation = bounds::prepareRelaxation(map, cfg.value(), space, options);
    std::vector<double> seconds, ratio, gaps;
    std::vector<std::string> lines;
    int fallbacks = 0;
    std::string slowest;
    double slowestSeconds = -1;
    const int count = args.results.empty() ? problems : static_cast<int>(stored[spaceStr].size());
    for (int k = 0; k < count; ++k) {
      std::pair<core::Pose, core::Pose> pose;
      double upper = std::nan("");
      if (args.results.empty()) {
        auto pair = bench::sampleCandidate(cfg.value(), checker, space, rng, terrain);
        if (!pair) {
          printError(spaceStr + ": " + pair.error().message);
          return kExitFailure;
        }
        pose = pair.value();
      } else {
        pose = {stored[spaceStr][k].first.start, stored[spaceStr][k].first.goal};
        upper = stored[spaceStr][k].second;
      }
      const bounds::LowerBound lb = bounds::computeLowerBound(relaxation, pose.first, pose.second);
      if (std::isfinite(upper) && lb.metres > 0) gaps.push_back(upper / lb.metres - 1);
      if (args.each) {
        char line[512];
        std::snprintf(line, sizeof line, "  %-6s %4d %9.3f %9.3f %9.3f %8.2f%%  %s", spaceStr.c_str(), k,
                      lb.freeSpaceMetres, lb.metres, upper,
                      std::isfinite(upper) && lb.metres > 0 ? 100 * (upper / lb.metres - 1) : std::nan(""),
                      lb.method.c_str());
        lines.emplace_back(line);
      }
      seconds.push_back(lb.seconds);
      if (lb.freeSpaceMetres - cfg->goalTolerance > 0)
        ratio.push_back(lb.metres / (lb.freeSpaceMetres - cfg->goalTolerance));
      fallbacks += lb.fallback ? 1 : 0;
      if (lb.seconds > slowestSeconds) {
        slowestSeconds = lb.seconds;
        slowest = lb.method;
      }
    }
    char gapText[32] = "-";
    if (!gaps.empty()) std::snprintf(gapText, sizeof gapText, "%.2f%%", 100 * nearestRankQuantile(gaps, 0.5));
    std::printf("%-7s %8d %9d %9.3f %9.3f %9.3f %12.4f %12.4f %11s  %s\n", spaceStr.c_str(), count, fallbacks,
                relaxation.seconds(), nearestRankQuantile(seconds, 0.5), maxOf(seconds),
                nearestRankQuantile(ratio, 0.5), maxOf(ratio), gapText, slowest.c_str());
    if (args.each) {
      std::printf("  %-6s %4s %9s %9s %9s %9s  %s\n", "space", "idx", "free_m", "lower_m", "upper_m", "gap",
                  "method");
      for (const std::string& line : lines) std::printf("%s\n", line.c_str());
    }
  }
  return kExitOk;
}

}  // namespace

void addBenchBoundsCommand(CLI::App& app, int& exitCode) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "bounds", "Compute the certified lower bound on seeded problems of a config: time, method, tightness");
  auto args = std::make_shared<BoundsArgs>();
  cmd->add_option("--config", args->config, "Benchmark config")->required();
  cmd->add_option("--problems", args->problems, "Start/goal pairs per state space")->capture_default_str();
  cmd->add_option("--map", args->map, "Map file (overrides octomap_file)");
  cmd->add_option("--cell-size", args->cellSize, "Grid cell side in m (0: half the map resolution)")
      ->capture_default_str();
  cmd->add_option("--results", args->results,
                  "Results database: bound its problems, and print the gap to their best known paths");
  cmd->add_flag("--each", args->each, "Also print every problem's bound, best known path and gap");
  cmd->callback([args, &exitCode] { exitCode = benchBounds(*args); });
}

}  // namespace voxbench::app
