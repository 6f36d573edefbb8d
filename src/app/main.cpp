// The `voxbench` command line: run, export, info, bench, render, replay, figures, scene.
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "command.hpp"
#include "voxbench/bench/debug_planner.hpp"

int main(int argc, char** argv) {
  // Test-only planners that crash on purpose (see debug_planner.hpp), only when asked for.
  if (const char* debug = std::getenv(voxbench::bench::kDebugPlannersEnv);
      debug && std::string_view(debug) == "1") {
    voxbench::bench::registerDebugPlanners();
  }
  CLI::App app{"voxbench: benchmark OMPL's optimizing planners on OctoMaps, headless"};
  app.require_subcommand(1);
  int exitCode = voxbench::app::kExitOk;
  voxbench::app::addRunCommand(app, exitCode);
  voxbench::app::addExportCommand(app, exitCode);
  voxbench::app::addMergeCommand(app, exitCode);
  voxbench::app::addRerunCommand(app, exitCode);
  voxbench::app::addInfoCommand(app, exitCode);
  voxbench::app::addWorldCommand(app, exitCode);
  voxbench::app::addCollideCommand(app, exitCode);
  voxbench::app::addBenchCollisionCommand(app, exitCode);
  voxbench::app::addBenchPlanningCommand(app, exitCode);
  voxbench::app::addBenchMotionCommand(app, exitCode);
  voxbench::app::addBenchNeighborsCommand(app, exitCode);
  voxbench::app::addBenchIsolationCommand(app, exitCode);
  voxbench::app::addBenchJobsCommand(app, exitCode);
  voxbench::app::addBenchBoundsCommand(app, exitCode);
  voxbench::app::addBenchGroundTruthCommand(app, exitCode);
#ifdef VOXBENCH_WITH_RENDER
  voxbench::app::addRenderCommand(app, exitCode);
  voxbench::app::addSceneCommand(app, exitCode);
  voxbench::app::addReplayCommand(app, exitCode);
  voxbench::app::addFiguresCommand(app, exitCode);
  voxbench::app::addExploreCommand(app, exitCode);
  voxbench::app::addBenchExploreCommand(*voxbench::app::benchCommand(app), exitCode);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version exit 0; every usage error exits 2 (CLI11's own codes vary by error kind).
    return app.exit(e) == 0 ? 0 : 2;
  }
  return exitCode;
}
