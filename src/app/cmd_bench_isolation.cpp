// `voxbench bench isolation [--config CONFIG | --map MAP] [--runs N] [--time S] [--planner P]`:
// the per-run cost of process isolation. The same planner run (RRT* for 1 s by default) on one
// seeded problem, N times in a child process and N times in this process, interleaved, both
// through the experiment's wire format (RunRecord -> JSON -> RunRecord); plus N empty children
// (fork + pipe + wait alone). Prints the overhead in ms and as a percentage of the run's time
// limit; exits 1 when it exceeds 5 %.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <ompl/util/Console.h>

#include "command.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/records.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/config/planner_names.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {
namespace fs = std::filesystem;

namespace {

constexpr double kMaxOverheadPercent = 5.0;
constexpr const char* kDefaultMap = "assets/maps/vox_nav_botanbot_f.bt";

struct IsolationArgs {
  std::string config;
  std::string map;
  int runs = 10;
  double time = 1.0;
  std::string planner = "RRTstar";
};

struct Stats {
  double mean = 0.0, median = 0.0, min = 0.0, max = 0.0;  // seconds
};

Stats statsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A planar config for a map without one: SE2, a 1.0 x 0.7 x 0.5 m box, bounds inset 1 m from
// the map's extent, and the box at the lowest height where a quarter of random poses are free
// (so that it rests just above the ground, as in configs/quick.yaml).
config::BenchmarkConfig configForMap(const env::Map& map) {
  config::BenchmarkConfig c;
  c.octomapFile = map.source();
  c.robotBody = {1.0, 0.7, 0.5};
  const core::Aabb& b = map.bounds();
  c.bounds.minx = b.min.x + 1.0;
  c.bounds.maxx = std::max(c.bounds.minx, b.max.x - 1.0);
  c.bounds.miny = b.min.y + 1.0;
  c.bounds.maxy = std::max(c.bounds.miny, b.max.y - 1.0);
  c.bounds.minz = b.min.z;
  c.bounds.maxz = b.max.z;
  c.minStartGoalDistance = 0.4 * std::hypot(c.bounds.maxx - c.bounds.minx, c.bounds.maxy - c.bounds.miny);
  c.robotZ = b.min.z + 0.5 * c.robotBody.z;
  auto checker = collision::makeChecker("fcl", map, c.robotBody);
  if (!checker) return c;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(c.bounds.minx, c.bounds.maxx), uy(c.bounds.miny, c.bounds.maxy);
  for (double z = b.min.z + 0.5 * c.robotBody.z; z < b.max.z; z += map.resolution()) {
    int freePoses = 0;
    constexpr int kSamples = 200;
    for (int i = 0; i < kSamples; ++i)
      freePoses += checker.value()->collides({ux(rng), uy(rng), z, 0, 0, 0}) ? 0 : 1;
    if (freePoses * 4 >= kSamples) {
      c.robotZ = z;
      break;
    }
  }
  return c;
}

int run(const IsolationArgs& args) {
  const auto planner = config::canonicalPlannerName(args.planner);
  if (!planner) {
    printError("unknown planner '" + args.planner + "'");
    return kExitFailure;
  }
  config::BenchmarkConfig config;
  fs::path mapPath;
  if (!args.config.empty()) {
    auto cfg = config::loadConfig(args.config);
    if (!cfg) {
      printError(cfg.error().describe());
      return kExitFailure;
    }
    config = std::move(cfg.value());
    mapPath = config.octomapFile;
  } else {
    mapPath = args.map.empty() ? fs::path(kDefaultMap) : fs::path(args.map);
  }
  auto map = env::loadMap(mapPath);
  if (!map) {
    printError(map.error().describe() + (args.config.empty() && args.map.empty()
                                             ? " (run from the repository root, or pass --map or --config)"
                                             : ""));
    return kExitFailure;
  }
  if (args.config.empty()) config = configForMap(map.value());
  config.plannerTimeout = args.time;
  config.selectedPlanners = {*planner};
  config.stateSpaces = {config::SpaceType::SE2};
  auto checker = collision::makeChecker(config.collisionChecker, map.value(), config.robotBody);
  if (!checker) {
    printError(checker.error().describe());
    return kExitFailure;
  }

  std::mt19937_64 rng(bench::problemSeed(config, config::SpaceType::SE2, 0));
  auto problem = bench::sampleCandidate(config, *checker.value(), config::SpaceType::SE2, rng);
  if (!problem) {
    printError(mapPath.string() + ": " + problem.error().message);
    return kExitFailure;
  }
  bench::TrialSpec spec;
  spec.config = &config;
  spec.checker = checker.value().get();
  spec.mapResolution = map->resolution();
  spec.space = config::SpaceType::SE2;
  spec.planner = *planner;
  spec.timeLimit = args.time;
  spec.start = problem->first;
  spec.goal = problem->second;

  std::printf("voxbench bench isolation: %s for %.2f s on %s (%s checker), %d runs each way\n",
              planner->c_str(), args.time, mapPath.c_str(), std::string(checker.value()->name()).c_str(),
              args.runs);
  std::printf("problem: start (%.2f, %.2f, %.2f) goal (%.2f, %.2f, %.2f)\n", spec.start.x, spec.start.y,
              spec.start.z, spec.goal.x, spec.goal.y, spec.goal.z);
  std::fflush(stdout);

  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  // The work stamps when it began and ended (steady_clock is CLOCK_MONOTONIC, one clock for
  // every process), so that a run splits into start (fork, child setup), work and finish (result
  // through the pipe, child exit, wait, parse).
  const auto work = [&spec] {
    const double begin = nowSeconds();
    std::string json = bench::toJson(bench::runTrial(spec));
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "%.9f %.9f\n", begin, nowSeconds());
    return stamp + json;
  };
  bench::ChildLimits limits;
  limits.wallSeconds = args.time + config.killGrace;
  limits.memoryMb = config.maxMemoryMb;

  // Interleaved, so that drift (other load, a warming cache) falls on both sides alike.
  std::vector<double> inChild, inProcess, empty;
  std::vector<double> startChild, startProcess, workChild, workProcess, finishChild, finishProcess;
  int solvedChild = 0, solvedProcess = 0;
  for (int i = 0; i < args.runs; ++i) {
    spec.runIndex = i;
    spec.seed = bench::runSeed(config, config::SpaceType::SE2, 0, *planner, i);
    for (const bool child : {true, false}) {
      const double t0 = nowSeconds();
      const bench::ChildOutcome out = child ? bench::runInChild(work, limits) : bench::runInProcess(work);
      double begin = t0, end = t0;
      std::size_t eol = std::string::npos;
      if (out.kind == bench::ChildOutcome::Kind::Ok &&
          std::sscanf(out.payload.c_str(), "%lf %lf", &begin, &end) == 2) {
        eol = out.payload.find('\n');
      }
      auto rec =
          eol != std::string::npos
              ? bench::runFromJson(std::string_view(out.payload).substr(eol + 1))
              : core::Result<bench::RunRecord>(core::Error{out.message.empty() ? "no result" : out.message});
      const double wall = nowSeconds() - t0;
      if (!rec) {
        printError(std::string(child ? "child" : "in-process") + " run " + std::to_string(i) +
                   " failed: " + rec.error().message);
        return kExitFailure;
      }
      (child ? inChild : inProcess).push_back(wall);
      (child ? startChild : startProcess).push_back(begin - t0);
      (child ? workChild : workProcess).push_back(end - begin);
      (child ? finishChild : finishProcess).push_back(t0 + wall - end);
      if (rec->solved) ++(child ? solvedChild : solvedProcess);
    }
  }
  for (int i = 0; i < std::max(args.runs, 20); ++i) {
    const bench::ChildOutcome out = bench::runInChild([] { return std::string(); }, {10.0, 0.0});
    if (out.kind != bench::ChildOutcome::Kind::Ok) {
      printError("empty child failed: " + out.message);
      return kExitFailure;
    }
    empty.push_back(out.wallSeconds);
  }

  const Stats c = statsOf(inChild), p = statsOf(inProcess), e = statsOf(empty);
  auto row = [](const char* name, const Stats& s) {
    std::printf("  %-28s mean %9.2f ms  median %9.2f ms  min %9.2f ms  max %9.2f ms\n", name, s.mean * 1e3,
                s.median * 1e3, s.min * 1e3, s.max * 1e3);
  };
  row("run in a child process", c);
  row("run in this process", p);
  row("empty child (fork+pipe+wait)", e);
  std::printf(
      "  median split, child vs in-process: start %.2f vs %.2f ms, work %.2f vs %.2f ms, finish %.2f vs "
      "%.2f ms\n",
      statsOf(startChild).median * 1e3, statsOf(startProcess).median * 1e3, statsOf(workChild).median * 1e3,
      statsOf(workProcess).median * 1e3, statsOf(finishChild).median * 1e3,
      statsOf(finishProcess).median * 1e3);
  std::printf("  solved: %d/%d in children, %d/%d in process\n", solvedChild, args.runs, solvedProcess,
              args.runs);
  const double overhead = c.median - p.median;
  const double percent = 100.0 * overhead / args.time;
  std::printf(
      "overhead per run: %.2f ms (median child - median in-process; mean %.2f ms), %.2f %% of a %.2f s run "
      "(limit %.0f %%)\n",
      overhead * 1e3, (c.mean - p.mean) * 1e3, percent, args.time, kMaxOverheadPercent);
  std::printf("of which fork+pipe+wait alone: %.2f ms (median)\n", e.median * 1e3);
  if (percent > kMaxOverheadPercent) {
    printError("isolation overhead " + std::to_string(percent) + " % exceeds " +
               std::to_string(kMaxOverheadPercent) + " %");
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void addBenchIsolationCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<IsolationArgs>();
  auto* cmd = benchCommand(app)->add_subcommand(
      "isolation", "Per-run cost of running each planner in its own process vs in this process");
  auto* cfg = cmd->add_option("--config,-c", args->config, "YAML config: its map, box, bounds and checker");
  cmd->add_option("--map,-m", args->map, std::string("OctoMap (default ") + kDefaultMap + ")")->excludes(cfg);
  cmd->add_option("--runs,-n", args->runs, "Runs each way")->check(CLI::PositiveNumber);
  cmd->add_option("--time,-t", args->time, "Planner time limit, s")->check(CLI::PositiveNumber);
  cmd->add_option("--planner,-p", args->planner, "Planner (canonical OMPL name)");
  cmd->callback([args, &exitCode] { exitCode = run(*args); });
}

}  // namespace voxbench::app
