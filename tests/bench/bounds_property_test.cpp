// The certified lower bound against real planners: every planner of the paper, in every space, on
// seeded random problems of the bundled map. A bound that an exact path beats is a bug.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "../support/synthetic_map.hpp"
#include "voxbench/bench/experiment.hpp"
#include "voxbench/bench/problem_bounds.hpp"
#include "voxbench/bench/store.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/space.hpp"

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
  // The best known path is stored, passes the re-check and has the stored length; improved ones
  // (cut at the goal region, shortened) appear.
  int improved = 0;
  for (const bench::Problem& p : problems.value()) {
    const bench::ProblemBounds& b = bounds.at({p.space, p.index});
    if (!std::isfinite(b.upper)) continue;
    ASSERT_FALSE(b.upperPath.empty()) << p.space << " problem " << p.index;
    const auto space = config::parseSpaceName(p.space);
    ASSERT_TRUE(space.has_value());
    auto ctx = planning::makeContext(*space, cfg.value(), *checker.value(), map->resolution());
    const auto metres = bench::validPathMetres(*ctx, p, b.upperPath, cfg->goalTolerance);
    ASSERT_TRUE(metres.has_value()) << p.space << " problem " << p.index << ": " << b.upperSource;
    EXPECT_NEAR(*metres, b.upper, 1e-6) << p.space << " problem " << p.index;
    improved += b.upperSource.find("shortened") != std::string::npos ||
                b.upperSource.find("to the goal region") != std::string::npos;
  }
  EXPECT_GE(improved, 4) << "most best known paths are improved";
}

// Free space but for a far pillar: the 1.0 x 0.7 m box in SE2 between (-5, 0) and (5, 0).
class BestKnownPath : public ::testing::Test {
 protected:
  BestKnownPath() {
    auto tree = std::make_shared<octomap::OcTree>(0.1);
    testing::fillBox(*tree, 8, 8, 0, 8.5, 8.5, 1);
    tree->updateInnerOccupancy();
    map_ = std::make_unique<env::Map>(tree, "pillar.bt", "OcTree");
    cfg_.bounds = {-10, 10, -10, 10, 0.3, 1.7, -M_PI, M_PI};
    cfg_.robotBody = {1.0, 0.7, 0.5};
    cfg_.robotZ = 0.45;
    cfg_.goalTolerance = 0.5;
    cfg_.motionCheckResolution = 0.1;
    auto checker = collision::makeChecker("voxel", *map_, cfg_.robotBody);
    EXPECT_TRUE(checker.ok());
    checker_ = std::move(checker.value());
    ctx_ = planning::makeContext(config::SpaceType::SE2, cfg_, *checker_, 0.1);
    problem_.space = "SE2";
    problem_.start = {-5, 0, 0.45, 0, 0, 0};
    problem_.goal = {5, 0, 0.45, 0, 0, 0};
  }
  std::unique_ptr<env::Map> map_;
  config::BenchmarkConfig cfg_;
  std::unique_ptr<collision::CollisionChecker> checker_;
  std::unique_ptr<planning::PlanningContext> ctx_;
  bench::Problem problem_;
};

TEST_F(BestKnownPath, AZigZagIsShortenedByItsSeedAndStaysValid) {
  const std::vector<core::Pose> zigzag{
      {-5, 0, 0.45, 0, 0, 0}, {-2, 4, 0.45, 0, 0, 1}, {1, -4, 0.45, 0, 0, -1}, {5, 0, 0.45, 0, 0, 0}};
  const auto before = bench::validPathMetres(*ctx_, problem_, zigzag, cfg_.goalTolerance);
  ASSERT_TRUE(before.has_value());
  const auto shortened = bench::shortenPath(*ctx_, zigzag, 300, 7);
  const auto after = bench::validPathMetres(*ctx_, problem_, shortened, cfg_.goalTolerance);
  ASSERT_TRUE(after.has_value());
  EXPECT_LT(*after, 0.7 * *before);
  EXPECT_GE(*after, 10.0 - 1e-9);
  EXPECT_EQ(bench::shortenPath(*ctx_, zigzag, 300, 7), shortened) << "the seed decides";
  // A wall across the way: the shortcuts that cross it are refused.
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  testing::fillBox(*tree, -0.2, -10, 0, 0.2, 3, 1);
  tree->updateInnerOccupancy();
  const env::Map walled(tree, "wall.bt", "OcTree");
  auto wallChecker = collision::makeChecker("voxel", walled, cfg_.robotBody);
  ASSERT_TRUE(wallChecker.ok());
  auto ctx = planning::makeContext(config::SpaceType::SE2, cfg_, *wallChecker.value(), 0.1);
  const std::vector<core::Pose> around{
      {-5, 0, 0.45, 0, 0, 0}, {-1, 5, 0.45, 0, 0, 0}, {1, 5, 0.45, 0, 0, 0}, {5, 0, 0.45, 0, 0, 0}};
  ASSERT_TRUE(bench::validPathMetres(*ctx, problem_, around, cfg_.goalTolerance).has_value());
  const auto kept = bench::shortenPath(*ctx, around, 300, 7);
  const auto keptMetres = bench::validPathMetres(*ctx, problem_, kept, cfg_.goalTolerance);
  ASSERT_TRUE(keptMetres.has_value());
  EXPECT_GT(*keptMetres, 2 * std::hypot(5.0, 3.0 + 0.35)) << "it still goes around the wall's end";
}

TEST_F(BestKnownPath, IsCutWhereItEntersTheGoalRegion) {
  const std::vector<core::Pose> straight{
      {-5, 0, 0.45, 0, 0, 0}, {0, 0, 0.45, 0, 0, 0}, {5, 0, 0.45, 0, 0, 0}};
  const auto cut = bench::goalRegionPrefix(*ctx_, problem_, straight, cfg_.goalTolerance);
  ASSERT_EQ(cut.size(), 3u);
  EXPECT_NEAR(cut.back().x, 4.5, 1e-5);
  const auto metres = bench::validPathMetres(*ctx_, problem_, cut, cfg_.goalTolerance);
  ASSERT_TRUE(metres.has_value());
  EXPECT_NEAR(*metres, 9.5, 1e-5);
  // One that never enters the region is not cut, nor one already inside it at its last motion's start.
  EXPECT_TRUE(
      bench::goalRegionPrefix(*ctx_, problem_, {straight[0], straight[1]}, cfg_.goalTolerance).empty());
  const std::vector<core::Pose> late{{-5, 0, 0.45, 0, 0, 0}, {4.6, 0, 0.45, 0, 0, 0}, {5, 0, 0.45, 0, 0, 0}};
  const auto lateCut = bench::goalRegionPrefix(*ctx_, problem_, late, cfg_.goalTolerance);
  ASSERT_EQ(lateCut.size(), 2u) << "cut on the first motion, at 4.5";
  EXPECT_NEAR(lateCut.back().x, 4.5, 1e-5);
}

}  // namespace
}  // namespace voxbench
