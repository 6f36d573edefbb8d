// `voxbench bench neighbors --config CONFIG [--planner P] [--space S] [--checker C] [--structure S]
// [--iterations N] [--runs R]`: OMPL's default nearest-neighbour structure ("ompl") against what
// makePlanner() installs ("planar": PlanarNeighbors in DUBINS and REEDS, GNAT still in SE2; see
// planning/planners.hpp), with the FCL and the voxel checker, in SE2, DUBINS and REEDS. Each run plans
// one start-goal pair (drawn from the config's seed within its bounds: both valid, at least
// min_euclidean_dist_start_to_goal apart) in its own child seeded from the config, for planner_timeout
// seconds or for --iterations iterations. `--checker free` plans the same start and goal with every
// pose free at no cost: the planner's own work per iteration at that tree size (in open space, where
// every sample connects and rewires, it is not less than among obstacles). Per space, checker and
// structure it prints the median iterations, microseconds an iteration and graph states, then the
// iteration gain voxel / FCL per structure. With --iterations (and one space, checker and structure) a
// callgrind run counts the instructions of a fixed amount of planning.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/util/Console.h>

#include "command.hpp"
#include "sample_stats.hpp"
#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/config/planner_names.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"

namespace voxbench::app {
namespace {
namespace ob = ompl::base;
using config::SpaceType;

struct Options {
  std::string config, planner = "RRTstar", space = "all", checker = "both", structure = "both";
  long long iterations = 0;
  int runs = 1;
};

struct Outcome {
  double iterations = 0, seconds = 0, states = 0;
};

// Every pose free, at no cost, with unbounded clearance (the fast validator skips every state of a
// motion): what is left of an iteration is the planner's own work.
class FreeChecker final : public collision::CollisionChecker {
 public:
  explicit FreeChecker(core::BoxSize box) : box_(box) {}
  [[nodiscard]] bool collides(const core::Pose& /*pose*/) const override {
    countCheck();
    return false;
  }
  [[nodiscard]] core::BoxSize box() const noexcept override { return box_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "free"; }
  [[nodiscard]] double clearance(const core::Pose& /*pose*/) const noexcept override { return 1e6; }

 private:
  core::BoxSize box_;
};

// A valid start and goal of `ctx`'s space at least cfg's distance apart, drawn from `seed`.
bool drawProblem(const planning::PlanningContext& ctx, const config::BenchmarkConfig& cfg, std::uint64_t seed,
                 ob::State* start, ob::State* goal) {
  std::mt19937_64 rng(seed);
  const config::Bounds& b = cfg.bounds;
  std::uniform_real_distribution<double> ux(b.minx, b.maxx), uy(b.miny, b.maxy), uyaw(-M_PI, M_PI);
  const auto draw = [&](ob::State* s) {
    for (int i = 0; i < 100000; ++i) {
      planning::setPose(ctx, {ux(rng), uy(rng), cfg.robotZ, 0, 0, uyaw(rng)}, s);
      if (ctx.si->isValid(s)) return true;
    }
    return false;
  };
  for (int i = 0; i < 1000; ++i) {
    if (!draw(start) || !draw(goal)) return false;
    const core::Pose a = planning::poseOf(ctx, start), g = planning::poseOf(ctx, goal);
    if (std::hypot(a.x - g.x, a.y - g.y) >= cfg.minStartGoalDistance) return true;
  }
  return false;
}

// One run in a fresh child seeded from the config: "iterations seconds graph-states", or an error.
// `drawWith` draws the start and goal (the map's checker, also for the free one: the same problem).
core::Result<Outcome> runOnce(const config::BenchmarkConfig& cfg, const Options& opt, SpaceType space,
                              const collision::CollisionChecker& checker,
                              const collision::CollisionChecker& drawWith, double mapResolution, bool planar,
                              int run) {
  const bench::ChildOutcome out = bench::runInChild(
      [&]() -> std::string {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        if (!bench::seedOmpl(cfg.seed + static_cast<std::uint64_t>(run)))
          return "error: OMPL's RNG was seeded";
        auto ctx = planning::makeContext(
            space, cfg, checker, mapResolution, nullptr,
            checker.name() == "free" ? planning::MotionCheck::Fast : planning::MotionCheck::Auto);
        auto drawCtx = planning::makeContext(space, cfg, drawWith, mapResolution);
        auto made = planning::makePlanner(opt.planner, ctx->si, cfg);
        if (!made) return "error: " + made.error().describe();
        ob::PlannerPtr planner = made.value();
        if (!planar && !planning::installOmplNeighbors(*planner)) {
          return "error: " + opt.planner + " takes no nearest-neighbour structure from voxbench";
        }
        ob::ScopedState<> start(ctx->space), goal(ctx->space);
        {
          ob::ScopedState<> a(drawCtx->space), b(drawCtx->space);
          if (!drawProblem(*drawCtx, cfg, cfg.seed + static_cast<std::uint64_t>(space), a.get(), b.get())) {
            return "error: no valid start and goal far enough apart";
          }
          planning::setPose(*ctx, planning::poseOf(*drawCtx, a.get()), start.get());
          planning::setPose(*ctx, planning::poseOf(*drawCtx, b.get()), goal.get());
        }
        auto pdef = std::make_shared<ob::ProblemDefinition>(ctx->si);
        pdef->setStartAndGoalStates(start, goal, cfg.goalTolerance);
        pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(ctx->si));
        planner->setProblemDefinition(pdef);
        planner->setup();
        long long asked = 0;
        const long long limit = opt.iterations;
        const ob::PlannerTerminationCondition ptc =
            limit > 0 ? ob::PlannerTerminationCondition([&asked, limit] { return asked++ >= limit; })
                      : ob::timedPlannerTerminationCondition(cfg.plannerTimeout);
        const auto t0 = std::chrono::steady_clock::now();
        planner->solve(ptc);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto& props = planner->getPlannerProgressProperties();
        const auto it = props.find("iterations INTEGER");
        const std::string iterations = it == props.end() ? "-1" : it->second();
        ob::PlannerData data(ctx->si);
        planner->getPlannerData(data);
        return iterations + " " + std::to_string(seconds) + " " + std::to_string(data.numVertices());
      },
      {std::max(120.0, 20.0 * cfg.plannerTimeout), 0.0});
  if (out.kind != bench::ChildOutcome::Kind::Ok) return core::Error{"child: " + out.message};
  if (out.payload.rfind("error: ", 0) == 0) return core::Error{out.payload.substr(7)};
  std::istringstream in(out.payload);
  Outcome o;
  in >> o.iterations >> o.seconds >> o.states;
  return o;
}

std::string fmt(double v, const char* f = "%.0f") {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

int benchNeighbors(const Options& opt) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  auto cfg = config::loadConfig(opt.config);
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  auto planner = config::canonicalPlannerName(opt.planner);
  if (!planner) {
    printError("--planner " + opt.planner + ": unknown planner");
    return kExitFailure;
  }
  Options o = opt;
  o.planner = *planner;
  std::vector<SpaceType> spaces;
  if (opt.space == "all") {
    spaces = {SpaceType::SE2, SpaceType::Dubins, SpaceType::Reeds};
  } else if (auto s = config::parseSpaceName(opt.space); s && *s != SpaceType::SE3) {
    spaces = {*s};
  } else {
    printError("--space '" + opt.space + "': expected SE2, DUBINS, REEDS or all");
    return kExitFailure;
  }
  std::vector<std::string> checkers;
  if (opt.checker == "both") {
    checkers = {"fcl", "voxel"};
  } else if (opt.checker == "all") {
    checkers = {"fcl", "voxel", "free"};
  } else if (opt.checker == "fcl" || opt.checker == "voxel" || opt.checker == "free") {
    checkers = {opt.checker};
  } else {
    printError("--checker '" + opt.checker + "': expected fcl, voxel, free, both (fcl and voxel) or all");
    return kExitFailure;
  }
  std::vector<bool> structures;
  if (opt.structure == "both") {
    structures = {false, true};
  } else if (opt.structure == "ompl" || opt.structure == "planar") {
    structures = {opt.structure == "planar"};
  } else {
    printError("--structure '" + opt.structure + "': expected ompl, planar or both");
    return kExitFailure;
  }
  if (opt.runs < 1 || opt.iterations < 0) {
    printError("--runs must be >= 1 and --iterations >= 0");
    return kExitFailure;
  }
  auto map = env::loadMap(cfg->octomapFile, {cfg->repairInnerNodes});
  if (!map) {
    printError(map.error().describe());
    return kExitFailure;
  }
  std::map<std::string, std::unique_ptr<collision::CollisionChecker>> made;
  for (const std::string& c : checkers) {
    if (c == "free") {
      made[c] = std::make_unique<FreeChecker>(cfg->robotBody);
      continue;
    }
    auto checker = collision::makeChecker(c, map.value(), cfg->robotBody);
    if (!checker) {
      printError(checker.error().describe());
      return kExitFailure;
    }
    made[c] = std::move(checker.value());
  }

  std::printf("bench neighbors: %s, %s, %s, %d run(s) each; medians over runs\n", opt.config.c_str(),
              o.planner.c_str(),
              opt.iterations > 0 ? (std::to_string(opt.iterations) + " iterations a run").c_str()
                                 : (fmt(cfg->plannerTimeout, "%.2f") + " s a run").c_str(),
              opt.runs);
  std::printf("  %-6s %-6s %-9s | %10s %10s %10s\n", "space", "check", "structure", "iterations", "us/iter",
              "states");
  // The problems are drawn with the voxel checker when there is one (the same answers as FCL's).
  std::unique_ptr<collision::CollisionChecker> drawOwn;
  const collision::CollisionChecker* drawWith = nullptr;
  if (made.count("voxel")) {
    drawWith = made["voxel"].get();
  } else if (made.count("fcl")) {
    drawWith = made["fcl"].get();
  } else {
    auto voxel = collision::makeChecker("voxel", map.value(), cfg->robotBody);
    if (!voxel) {
      printError(voxel.error().describe());
      return kExitFailure;
    }
    drawOwn = std::move(voxel.value());
    drawWith = drawOwn.get();
  }
  for (SpaceType space : spaces) {
    std::map<std::pair<std::string, bool>, double> iterations;
    for (const std::string& c : checkers) {
      for (bool planar : structures) {
        std::vector<double> its, us, states;
        for (int r = 0; r < opt.runs; ++r) {
          auto one = runOnce(cfg.value(), o, space, *made[c], *drawWith, map->resolution(), planar, r);
          if (!one) {
            printError(std::string(config::spaceName(space)) + " " + c + ": " + one.error().describe());
            return kExitFailure;
          }
          its.push_back(one->iterations);
          us.push_back(one->iterations > 0 ? 1e6 * one->seconds / one->iterations : std::nan(""));
          states.push_back(one->states);
        }
        iterations[{c, planar}] = median(its);
        std::printf("  %-6s %-6s %-9s | %10s %10s %10s\n", std::string(config::spaceName(space)).c_str(),
                    c.c_str(), planar ? "planar" : "ompl", fmt(median(its)).c_str(),
                    fmt(median(us), "%.1f").c_str(), fmt(median(states)).c_str());
      }
    }
    if (made.count("fcl") && made.count("voxel") && opt.iterations == 0) {
      for (bool planar : structures) {
        std::printf("  %-6s iteration gain voxel / fcl with %s: %sx\n",
                    std::string(config::spaceName(space)).c_str(), planar ? "planar" : "ompl",
                    fmt(iterations[{"voxel", planar}] / iterations[{"fcl", planar}], "%.1f").c_str());
      }
    }
    if (made.count("fcl") && made.count("free") && opt.iterations == 0) {
      for (bool planar : structures) {
        std::printf("  %-6s iteration gain free (no obstacles, no checking cost) / fcl with %s: %sx\n",
                    std::string(config::spaceName(space)).c_str(), planar ? "planar" : "ompl",
                    fmt(iterations[{"free", planar}] / iterations[{"fcl", planar}], "%.1f").c_str());
      }
    }
  }
  return kExitOk;
}

}  // namespace

void addBenchNeighborsCommand(CLI::App& app, int& exitCode) {
  auto opt = std::make_shared<Options>();
  auto* cmd = benchCommand(app)->add_subcommand(
      "neighbors", "OMPL's nearest-neighbour structure against voxbench's, with FCL and the voxel checker");
  cmd->add_option("--config", opt->config, "Benchmark config (map, box, bounds, seed, planner_timeout)")
      ->required();
  cmd->add_option("--planner", opt->planner, "Planner (one that takes the structure)")->capture_default_str();
  cmd->add_option("--space", opt->space, "SE2, DUBINS, REEDS or all")->capture_default_str();
  cmd->add_option(
         "--checker", opt->checker,
         "fcl, voxel, free (every pose free at no cost: the planner's own work), both (fcl and voxel) or all")
      ->capture_default_str();
  cmd->add_option("--structure", opt->structure, "ompl, planar or both")->capture_default_str();
  cmd->add_option("--iterations", opt->iterations, "Iterations a run (0: planner_timeout seconds)")
      ->capture_default_str();
  cmd->add_option("--runs", opt->runs, "Runs per space, checker and structure")->capture_default_str();
  cmd->callback([opt, &exitCode] { exitCode = benchNeighbors(*opt); });
}

}  // namespace voxbench::app
