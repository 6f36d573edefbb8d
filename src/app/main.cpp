// The `voxbench` command line: run, export, info, bench, render, replay, figures, scene.
#include <cstdio>

#include "command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"voxbench: benchmark OMPL's optimizing planners on OctoMaps, headless"};
  app.require_subcommand(1);
  int exitCode = voxbench::app::kExitOk;
  voxbench::app::addRunCommand(app, exitCode);
  voxbench::app::addExportCommand(app, exitCode);
  voxbench::app::addInfoCommand(app, exitCode);
  voxbench::app::addCollideCommand(app, exitCode);
  voxbench::app::addBenchCollisionCommand(app, exitCode);
#ifdef VOXBENCH_WITH_RENDER
  voxbench::app::addRenderCommand(app, exitCode);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return exitCode;
}
