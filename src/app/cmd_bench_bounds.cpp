// `voxbench bench bounds --config CONFIG [--problems N] [--map MAP]`: the certified lower bound
// (docs/bounds.md) on N seeded start/goal pairs per state space of a config (valid poses, no
// planner): the time to build the space's grid (once) and the search's per problem, how it was
// computed, and how far it rises above the obstacle-free distance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "command.hpp"
#include "planning_world.hpp"
#include "sample_stats.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bounds/lower_bound.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::app {
namespace {

int benchBounds(const std::string& configPath, int problems, const std::string& mapOverride) {
  if (problems < 1 || problems > 100000) {
    printError("--problems must be 1..100000");
    return kExitFailure;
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
  std::printf("lower bound on %s (%s), %d problems per space, cell %.3g m, motion slack %.3g m\n",
              cfg->octomapFile.filename().c_str(), configPath.c_str(), problems, map.resolution() / 2,
              options.motionSlack);
  std::printf("%-7s %8s %9s %9s %9s %9s %12s %12s  %s\n", "space", "problems", "fallback", "grid_s",
              "median_s", "max_s", "bound/free", "max_ratio", "method of the slowest");
  for (config::SpaceType space : cfg->stateSpaces) {
    std::mt19937_64 rng(bench::problemSeed(cfg.value(), space, 0));
    const bounds::Relaxation relaxation = bounds::prepareRelaxation(map, cfg.value(), space, options);
    std::vector<double> seconds, ratio;
    int fallbacks = 0;
    std::string slowest;
    double slowestSeconds = -1;
    for (int k = 0; k < problems; ++k) {
      auto pair = bench::sampleCandidate(cfg.value(), checker, space, rng, terrain);
      if (!pair) {
        printError(std::string(config::spaceName(space)) + ": " + pair.error().message);
        return kExitFailure;
      }
      const bounds::LowerBound lb = bounds::computeLowerBound(relaxation, pair->first, pair->second);
      seconds.push_back(lb.seconds);
      if (lb.freeSpaceMetres - cfg->goalTolerance > 0)
        ratio.push_back(lb.metres / (lb.freeSpaceMetres - cfg->goalTolerance));
      fallbacks += lb.fallback ? 1 : 0;
      if (lb.seconds > slowestSeconds) {
        slowestSeconds = lb.seconds;
        slowest = lb.method;
      }
    }
    std::printf("%-7s %8d %9d %9.3f %9.3f %9.3f %12.4f %12.4f  %s\n",
                std::string(config::spaceName(space)).c_str(), problems, fallbacks, relaxation.seconds(),
                nearestRankQuantile(seconds, 0.5), maxOf(seconds), nearestRankQuantile(ratio, 0.5),
                maxOf(ratio), slowest.c_str());
  }
  return kExitOk;
}

}  // namespace

void addBenchBoundsCommand(CLI::App& app, int& exitCode) {
  auto* cmd = benchCommand(app)->add_subcommand(
      "bounds", "Compute the certified lower bound on seeded problems of a config: time, method, tightness");
  auto configPath = std::make_shared<std::string>();
  auto map = std::make_shared<std::string>();
  auto problems = std::make_shared<int>(10);
  cmd->add_option("--config", *configPath, "Benchmark config")->required();
  cmd->add_option("--problems", *problems, "Start/goal pairs per state space")->capture_default_str();
  cmd->add_option("--map", *map, "Map file (overrides octomap_file)");
  cmd->callback(
      [configPath, problems, map, &exitCode] { exitCode = benchBounds(*configPath, *problems, *map); });
}

}  // namespace voxbench::app
