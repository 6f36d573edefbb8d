// Ground truth: the `planner` method keeps today's records, the `shortcut` method's path is valid
// and no longer than a short planner run, and the solvability check stops at its first solution.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "../support/wall_world.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/ground_truth.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/core/seed.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;
using bench::RunStatus;

class GroundTruthTest : public testing::WallWorld {
 protected:
  // A one-problem SE2 config on the wall map, its ground_truth and solvability_check given.
  static config::BenchmarkConfig parse(const std::string& groundTruth, const std::string& solvability) {
    const std::string text =
        "octomap_file: " + mapPath_->string() +
        "\n"
        "selected_planners: [RRTstar]\n"
        "state_spaces: [SE2]\n"
        "planner_timeout: 0.2\n"
        "state_space_bounds: {minx: -9, maxx: 9, miny: -9, maxy: 9, minz: 0.5, maxz: 1.5, "
        "minyaw: -3.14, maxyaw: 3.14}\n"
        "robot_body_dimens: {x: 1.0, y: 0.6, z: 0.4}\n"
        "robot_z: 1.0\n"
        "min_euclidean_dist_start_to_goal: 8\n"
        "epochs: 1\n"
        "batch_size: 1\n"
        "seed: 42\n"
        "solvability_check: " +
        solvability + "\nground_truth: " + groundTruth + "\n";
    auto c = config::parseConfig(text, "gt.yaml", dir_->path());
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().describe());
    return c.ok() ? c.value() : config::BenchmarkConfig{};
  }
  // The problem that runExperiment() makes for `cfg` (problems only).
  static bench::Problem makeProblem(const config::BenchmarkConfig& cfg,
                                    const collision::CollisionChecker& checker, const std::string& name) {
    auto store = bench::ResultStore::open(*dir_ / (name + ".db"));
    EXPECT_TRUE(store.ok());
    bench::ExperimentOptions opt;
    opt.progress = nullptr;
    opt.problemsOnly = true;
    auto s = bench::runExperiment(cfg, *map_, checker, store.value(), opt);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().describe());
    auto p = store->findProblem("SE2", 0);
    EXPECT_TRUE(p.ok() && p.value());
    return p.ok() && p.value() ? *p.value() : bench::Problem{};
  }
};

TEST_F(GroundTruthTest, MethodPlannerStoresTheRunTodaysSeedFormulaGivesAndItsResolvedConfigIsUnchanged) {
  // FMT* draws a fixed number of samples, so its path depends on the seed alone.
  const auto legacy = parse("{planner: FMT, time: 5}", "{planner: FMT, time: 5}");
  const auto explicitly = parse("{method: planner, planner: FMT, time: 5}", "{planner: FMT, time: 5}");
  EXPECT_EQ(legacy.groundTruth.method, config::GroundTruthMethod::Planner);
  EXPECT_TRUE(config::sameSettings(legacy, explicitly));
  EXPECT_EQ(config::toYaml(legacy).find("method"), std::string::npos)
      << "a planner ground truth is written as before methods existed";
  collision::FclChecker checker(*map_, legacy.robotBody);
  const bench::Problem p = makeProblem(explicitly, checker, "planner");
  ASSERT_EQ(p.gtStatus, RunStatus::ExactSolution);
  EXPECT_EQ(p.gtPlanner, "FMT");

  // Today's ground truth: one run of the planner with the seed derived from (problem seed,
  // accepted attempt, 2), the better of it and the solvability path.
  auto spec = trial(legacy, checker, "FMT", 5.0, p.start, p.goal);
  spec.runIndex = -2;
  spec.seed =
      core::deriveSeed(p.seed, {static_cast<std::uint64_t>(p.attempts - 1), 2}) & 0x7FFFFFFFFFFFFFFFull;
  spec.problemMakerParams = &legacy.groundTruth.params;
  const bench::RunRecord today = bench::executeTrial(spec);
  spec.seed =
      core::deriveSeed(p.seed, {static_cast<std::uint64_t>(p.attempts - 1), 1}) & 0x7FFFFFFFFFFFFFFFull;
  spec.runIndex = -1;
  spec.problemMakerParams = &legacy.solvability.params;
  const bench::RunRecord solvability = bench::executeTrial(spec);
  ASSERT_TRUE(today.exact && solvability.exact);
  const bench::RunRecord& best = today.metricLength <= solvability.metricLength ? today : solvability;
  EXPECT_EQ(p.gtMetricLength, best.metricLength);
  EXPECT_EQ(p.gtLength, best.length);
  EXPECT_EQ(p.gtPath, best.interpolatedPath);
  EXPECT_EQ(p.gtRawPath, best.path);
  EXPECT_EQ(p.gtMethod, &best == &today ? "planner" : "solvability_check");
}

TEST_F(GroundTruthTest, TheShortcutPathIsValidAndNoLongerThanAShortPlannerRun) {
  const auto cfg =
      parse("{method: shortcut, planner: RRTstar, time: 1.5, runs: 1}", "{planner: RRTstar, time: 1}");
  collision::FclChecker checker(*map_, cfg.robotBody);
  const core::Pose start{-6, -4, 1.0, 0, 0, 0}, goal{6, 4, 1.0, 0, 0, 0};
  auto spec = trial(cfg, checker, "RRTstar", 0.3, start, goal);
  spec.runIndex = -2;
  spec.seed = 7;
  const bench::RunRecord planner = bench::executeTrial(spec);  // a short plain run, the same seed
  spec.timeLimit = cfg.groundTruth.time;
  spec.groundTruth = &cfg.groundTruth;
  const bench::RunRecord shortcut = bench::executeTrial(spec);
  ASSERT_TRUE(planner.exact) << planner.failure;
  ASSERT_TRUE(shortcut.exact) << shortcut.failure;
  // The validators' verdict on the path's own states and motions (a motion validator that checks
  // every motion_check_resolution metres may refuse a sub-motion of an accepted one between two
  // interpolated states: that holds for every planner's path alike).
  EXPECT_TRUE(bench::validPath(spec, shortcut.path)) << "every state and motion passes the validators";
  EXPECT_LE(shortcut.metricLength, planner.metricLength + 1e-9);
  EXPECT_LT(shortcut.time, cfg.groundTruth.time + 0.5);
  // The straight line crosses the wall: a path that validPath() accepts cannot take it.
  EXPECT_FALSE(bench::validPath(spec, {start, goal}));
  EXPECT_GT(shortcut.metricLength, std::hypot(12.0, 8.0));
}

TEST_F(GroundTruthTest, AGroundTruthPlannedWithTheVoxelCheckerIsAcceptedByFclAndRecordedAsTheReference) {
  // An FCL config whose ground truth plans with the voxel checker: the path is re-checked by FCL.
  const auto cfg = parse("{method: shortcut, planner: RRTstar, time: 1.0, runs: 1, checker: voxel}",
                         "{planner: RRTstar, time: 2}\ncollision_checker: fcl");
  ASSERT_EQ(cfg.collisionChecker, "fcl");
  ASSERT_EQ(cfg.groundTruth.checker, "voxel");
  collision::FclChecker checker(*map_, cfg.robotBody);
  const bench::Problem p = makeProblem(cfg, checker, "voxel-gt");
  ASSERT_EQ(p.gtStatus, RunStatus::ExactSolution);
  EXPECT_FALSE(p.gtDegraded);
  EXPECT_EQ(p.gtMethod, "shortcut") << "the voxel search's path is the reference, not the solvability path";
  auto spec = trial(cfg, checker, "RRTstar", 1.0, p.start, p.goal);
  EXPECT_TRUE(bench::validPath(spec, p.gtRawPath)) << "FCL accepts every state and motion of the reference";
  EXPECT_GE(p.gtMetricLength, cfg.minStartGoalDistance);
}

TEST_F(GroundTruthTest, TheSolvabilityCheckStopsAtItsFirstExactSolution) {
  // The `planner` method keeps today's check, which spends its whole time; any other stops early.
  const auto fast = parse("{method: shortcut, planner: RRTstar, time: 0.5}", "{planner: RRTstar, time: 8}");
  const auto today = parse("{planner: RRTstar, time: 0.5}", "{planner: RRTstar, time: 1}");
  collision::FclChecker checker(*map_, fast.robotBody);
  const bench::Problem early = makeProblem(fast, checker, "early");
  EXPECT_EQ(early.gtMethod, "shortcut");
  EXPECT_LT(early.solvabilitySeconds, 2.0) << "the wall map's problems are solved within a fraction of 8 s";
  EXPECT_GT(early.gtSeconds, 0.0);
  const bench::Problem full = makeProblem(today, checker, "full");
  EXPECT_GE(full.solvabilitySeconds, 0.95);
  // The same candidates are accepted either way: both checks accept the first candidate here.
  EXPECT_EQ(early.start, full.start);
  EXPECT_EQ(early.goal, full.goal);
}

}  // namespace
}  // namespace voxbench
