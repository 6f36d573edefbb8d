// The certified lower bound against real planners: every planner of the paper, in every space, on
// seeded random problems of the bundled map. A bound that an exact path beats is a bug.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "../support/synthetic_map.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench {
namespace {

TEST(BoundsProperty, NoExactPathOfAnyPlannerInAnySpaceIsShorterThanTheLowerBound) {
  testing::TempDir dir;
  const std::string text =
      std::string("octomap_file: ") + VOXBENCH_ASSETS_DIR +
      "/maps/vox_nav_botanbot_f.bt\n"
      "state_spaces: [SE2, SE3, DUBINS, REEDS]\n"
      "selected_planners: [PRMstar, LazyPRMstar, RRTstar, RRTsharp, RRTXstatic, "
      "InformedRRTstar, BITstar, ABITstar, AITstar, LBTRRT, SST, SPARS, SPARStwo, FMT, "
      "CForest, AnytimePathShortening]\n"
      "planner_timeout: 0.15\n"
      "epochs: 2\n"
      "batch_size: 1\n"
      "seed: 2501\n"
      "solvability_check: {planner: RRTstar, time: 0.5}\n"
      "ground_truth: {planner: RRTstar, time: 0.5}\n"
      "parallel_instances: 2\n"
      "isolation_grace: 2\n"
      "state_space_bounds: {minx: -12, maxx: 24, miny: -26, maxy: 3, minz: 0.35, maxz: 1.2, "
      "minyaw: -3.14159, maxyaw: 3.14159}\n"
      "robot_z: 0.45\n"
      "robot_body_dimens: {x: 1.0, y: 0.7, z: 0.5}\n"
      "min_turning_radius: 1.5\n"
      "goal_tolerance: 0.2\n"
      "min_euclidean_dist_start_to_goal: 12\n"
      "motion_check_resolution: 0.1\n";
  auto cfg = config::parseConfig(text, "bounds.yaml", dir.path());
  ASSERT_TRUE(cfg.ok()) << cfg.error().describe();
  auto map = env::loadMap(cfg->octomapFile);
  ASSERT_TRUE(map.ok()) << map.error().message;
  auto checker = collision::makeChecker("voxel", map.value(), cfg->robotBody);
  ASSERT_TRUE(checker.ok());
  auto store = bench::ResultStore::open(dir / "bounds.db");
  ASSERT_TRUE(store.ok());
  bench::ExperimentOptions options;
  options.progress = nullptr;
  auto summary = bench::runExperiment(cfg.value(), map.value(), *checker.value(), store.value(), options);
  ASSERT_TRUE(summary.ok()) << summary.error().describe();

  std::map<std::pair<std::string, int>, bench::ProblemBounds> bounds;
  auto stored = store->bounds();
  ASSERT_TRUE(stored.ok());
  for (const auto& b : stored.value()) bounds[{b.space, b.index}] = b;
  ASSERT_EQ(bounds.size(), 8u) << "every problem has its bounds";
  for (const auto& [key, b] : bounds) {
    EXPECT_EQ(b.lowerMethod.rfind("visibility", 0), 0u)
        << key.first << " " << key.second << ": " << b.lowerMethod;
    EXPECT_GT(b.lower, 0.0);
    // The best known path is at least as long as the bound, and at most the ground truth's.
    EXPECT_GE(b.upper, b.lower) << key.first << " " << key.second;
    EXPECT_GE(b.gap(), 0.0);
    EXPECT_FALSE(b.upperSource.empty());
  }
  // The ground truth's own path passes the upper bound's re-check: the best known path is never
  // longer than the ground truth.
  auto problems = store->problems();
  ASSERT_TRUE(problems.ok());
  for (const bench::Problem& p : problems.value()) {
    if (p.gtStatus != bench::RunStatus::ExactSolution) continue;
    ASSERT_FALSE(p.gtRawPath.empty()) << p.space << " problem " << p.index;
    EXPECT_LE(bounds.at({p.space, p.index}).upper, p.gtMetricLength * (1 + 1e-9))
        << p.space << " problem " << p.index << ": the ground truth's path fails the re-check";
  }
  std::map<std::string, int> exact;
  auto runs = store->runs();
  ASSERT_TRUE(runs.ok());
  for (const auto& r : runs.value()) {
    const bench::RunRecord& rec = r.record;
    if (rec.status != bench::RunStatus::ExactSolution) continue;
    ++exact[rec.space];
    const bench::ProblemBounds& b = bounds.at({rec.space, rec.problemIndex});
    EXPECT_GE(rec.metricLength, b.lower) << rec.space << " problem " << rec.problemIndex << " " << rec.planner
                                         << ": an exact path beats the lower bound (" << b.lowerMethod << ")";
    EXPECT_GE(rec.metricLength, b.upper * (1 - 1e-9))
        << rec.space << " " << rec.planner << ": shorter than the best";
  }
  for (const char* space : {"SE2", "SE3", "DUBINS", "REEDS"}) {
    EXPECT_GE(exact[space], 12) << space << ": the property needs exact paths to test";
  }
}

}  // namespace
}  // namespace voxbench
