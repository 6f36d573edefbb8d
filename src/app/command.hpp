#pragma once
// voxbench::app: the subcommands of the `voxbench` command line. Each add*Command() registers
// one subcommand on `app`; its callback stores the process exit code in `exitCode`.
// Library code returns Results; only this layer prints messages and chooses exit codes.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace voxbench::app {

/// Exit codes: 0 ok, 1 runtime failure (bad input, missing file), 2 usage error (CLI11's).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;

/// The `bench` parent subcommand (collision, render, planning, isolation...), created on first use.
inline CLI::App* benchCommand(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App* a) { return a->get_name() == "bench"; })) return sub;
  auto* bench = app.add_subcommand("bench", "Benchmark commands that print speed and memory figures");
  bench->require_subcommand(1);
  return bench;
}

/// Prints `message` as "error: ..." on stderr.
inline void printError(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
}

void addInfoCommand(CLI::App& app, int& exitCode);
/// `world --seed S --size WxH --resolution R --out FILE.bt`: a procedural outdoor world (cmd_world.cpp).
void addWorldCommand(CLI::App& app, int& exitCode);
/// `render` and `bench render` (only when built with VOXBENCH_BUILD_RENDER, VOXBENCH_WITH_RENDER).
void addRenderCommand(CLI::App& app, int& exitCode);
void addBenchRenderCommand(CLI::App& bench, int& exitCode);
#ifdef VOXBENCH_WITH_RENDER
/// `scene SCRIPT` (cmd_scene.cpp), `replay DB` (cmd_replay.cpp), `figures DB` (cmd_figures.cpp).
void addSceneCommand(CLI::App& app, int& exitCode);
void addReplayCommand(CLI::App& app, int& exitCode);
void addFiguresCommand(CLI::App& app, int& exitCode);
/// `explore [DB]` (cmd_explore.cpp): the interactive explorer served to a browser.
void addExploreCommand(CLI::App& app, int& exitCode);
/// `bench explore [DB]` (cmd_bench_explore.cpp): fps, latency and idle CPU of one explorer tab.
void addBenchExploreCommand(CLI::App& bench, int& exitCode);

#endif
void addRunCommand(CLI::App& app, int& exitCode);
/// `rerun DB ...`: one stored trial again from its seed (cmd_rerun.cpp).
void addRerunCommand(CLI::App& app, int& exitCode);
/// `bench planning`: the same problems with the FCL and the voxel checker (cmd_bench_planning.cpp).
void addBenchPlanningCommand(CLI::App& app, int& exitCode);
/// `bench motion`: the step-by-step and the fast motion validator (cmd_bench_motion.cpp).
void addBenchMotionCommand(CLI::App& app, int& exitCode);
/// `bench neighbors`: OMPL's nearest-neighbour structure against voxbench's (cmd_bench_neighbors.cpp).
void addBenchNeighborsCommand(CLI::App& app, int& exitCode);
/// `bench ground-truth`: ground-truth methods, metres against seconds (cmd_bench_ground_truth.cpp).
void addBenchGroundTruthCommand(CLI::App& app, int& exitCode);
void addExportCommand(CLI::App& app, int& exitCode);
/// `merge PART... --out DB`: the shards of one benchmark in one database (cmd_merge.cpp).
void addMergeCommand(CLI::App& app, int& exitCode);
/// `collide` (pose file -> 1/0 per line) and `bench collision` (FCL vs voxel checker).
void addCollideCommand(CLI::App& app, int& exitCode);
void addBenchCollisionCommand(CLI::App& app, int& exitCode);
/// `bench isolation`: the per-run cost of a child process vs in-process; exits 1 above 5 %.
void addBenchIsolationCommand(CLI::App& app, int& exitCode);
/// `bench jobs`: the same seeds with 1 job and with N (cmd_bench_jobs.cpp).
void addBenchJobsCommand(CLI::App& app, int& exitCode);
/// `bench bounds`: the certified lower bound's time and tightness (cmd_bench_bounds.cpp).
void addBenchBoundsCommand(CLI::App& app, int& exitCode);

}  // namespace voxbench::app
