// `voxbench rerun DB --space S --problem P --run R --planner NAME`: re-runs one stored trial from
// its recorded seed and the database's resolved configuration, and says whether it reproduced.
#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "planning_world.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/config/planner_names.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/terrain.hpp"

namespace voxbench::app {
namespace {

struct RerunArgs {
  std::string db, space, planner, map;
  int problem = 0, run = 0;
};

bool samePath(const std::vector<core::Pose>& a, const std::vector<core::Pose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const core::Pose& p = a[i];
    const core::Pose& q = b[i];
    if (std::abs(p.x - q.x) > 1e-9 || std::abs(p.y - q.y) > 1e-9 || std::abs(p.z - q.z) > 1e-9 ||
        std::abs(p.yaw - q.yaw) > 1e-9 || std::abs(p.roll - q.roll) > 1e-9 ||
        std::abs(p.pitch - q.pitch) > 1e-9) {
      return false;
    }
  }
  return true;
}

int rerun(const RerunArgs& a) {
  auto store = bench::ResultStore::openReadOnly(a.db);
  if (!store) {
    printError(store.error().describe());
    return kExitFailure;
  }
  auto yaml = store->meta("config_yaml");
  if (!yaml) {
    printError(yaml.error().describe());
    return kExitFailure;
  }
  if (!yaml->has_value()) {
    printError(a.db + ": no resolved configuration stored (vb_meta.config_yaml)");
    return kExitFailure;
  }
  auto cfg = config::parseConfig(**yaml, a.db + ":vb_meta.config_yaml", {}, {.requireFiles = false});
  if (!cfg) {
    printError(cfg.error().describe());
    return kExitFailure;
  }
  const auto space = config::parseSpaceName(a.space);
  const auto planner = config::canonicalPlannerName(a.planner);
  if (!space || !planner) {
    printError("--space must be SE2, SE3, DUBINS or REEDS and --planner a planner name");
    return kExitFailure;
  }
  auto problem = store->findProblem(std::string(config::spaceName(*space)), a.problem);
  if (!problem) {
    printError(problem.error().describe());
    return kExitFailure;
  }
  if (!problem->has_value()) {
    printError(a.db + ": no " + a.space + " problem " + std::to_string(a.problem));
    return kExitFailure;
  }
  auto runs = store->runs();
  if (!runs) {
    printError(runs.error().describe());
    return kExitFailure;
  }
  const bench::RunRecord* stored = nullptr;
  for (const auto& r : runs.value()) {
    if (r.record.space == config::spaceName(*space) && r.record.problemIndex == a.problem &&
        r.record.runIndex == a.run && r.record.planner == *planner) {
      stored = &r.record;
    }
  }
  if (!stored) {
    printError(a.db + ": no run " + std::to_string(a.run) + " of " + *planner + " on " + a.space +
               " problem " + std::to_string(a.problem));
    return kExitFailure;
  }
  if (!a.map.empty()) cfg->octomapFile = a.map;
  env::LoadOptions load;
  load.keepTree = cfg->collisionChecker != "voxel";  // the voxel checker reads the occupied leaves alone
  auto world = loadPlanningWorld(cfg.value(), load);
  if (!world) {
    printError(world.error().describe());
    return kExitFailure;
  }
  const env::Map& map = world.value()->map;
  const collision::CollisionChecker& checker = *world.value()->checker;
  const planning::TerrainModel* terrain = world.value()->terrain.get();
  bench::TrialSpec spec;
  spec.config = &cfg.value();
  spec.checker = &checker;
  spec.mapResolution = map.resolution();
  spec.terrain = terrain;
  spec.space = *space;
  spec.planner = *planner;
  spec.timeLimit = cfg->plannerTimeout;
  spec.start = (*problem)->start;
  spec.goal = (*problem)->goal;
  spec.problemIndex = a.problem;
  spec.runIndex = a.run;
  spec.seed = stored->seed;
  spec.groundTruthMetres = (*problem)->gtMetricLength;
  const bench::RunRecord again = bench::executeTrial(spec);

  auto show = [](const char* what, const bench::RunRecord& r) {
    std::printf("%-8s status %-22s metres %8.3f  states %3lld  iterations %6lld  checks %8llu\n", what,
                std::string(bench::statusName(r.status)).c_str(), r.metricLength, r.pathStates, r.iterations,
                static_cast<unsigned long long>(r.collisionChecks));
  };
  std::printf("%s %s problem %d run %d, seed %llu\n", planner->c_str(), a.space.c_str(), a.problem, a.run,
              static_cast<unsigned long long>(stored->seed));
  show("stored", *stored);
  show("re-run", again);
  const bool sameWork =
      again.collisionChecks == stored->collisionChecks && again.iterations == stored->iterations;
  if (again.status == stored->status && samePath(again.path, stored->path) && sameWork) {
    std::printf("reproduced exactly: the same status, path, iterations and collision checks\n");
  } else if (again.status == stored->status && samePath(again.path, stored->path)) {
    std::printf(
        "reproduced the solution, not the run: the same status and path, but %s did a different amount "
        "of work in %.2f s (it is not deterministic under a time limit)\n",
        planner->c_str(), cfg->plannerTimeout);
  } else if (cfg->isolation == config::Isolation::None) {
    std::printf(
        "not reproduced: the database was written with isolation: none, where OMPL is seeded once per "
        "process and runs depend on their order\n");
  } else {
    std::printf(
        "not reproduced: %s drew the same random samples but is not deterministic under a time limit: "
        "how far it gets in %.2f s depends on the machine's speed and load\n",
        planner->c_str(), cfg->plannerTimeout);
  }
  return kExitOk;
}

}  // namespace

void addRerunCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<RerunArgs>();
  auto* cmd =
      app.add_subcommand("rerun", "Re-run one stored trial from its recorded seed and say if it reproduced");
  cmd->add_option("db", args->db, "Results database")->required();
  cmd->add_option("--space", args->space, "State space")->required();
  cmd->add_option("--problem", args->problem, "Problem index")->required();
  cmd->add_option("--run", args->run, "Run index")->required();
  cmd->add_option("--planner", args->planner, "Planner")->required();
  cmd->add_option("--map", args->map, "Map file (default: the stored config's octomap_file)");
  cmd->callback([args, &exitCode] { exitCode = rerun(*args); });
}

}  // namespace voxbench::app
