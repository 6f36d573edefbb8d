// Planning: state spaces from config, validity and motion checking, planners, path metrics.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>
#include <random>

#include <ompl/util/Console.h>
#include "../support/synthetic_map.hpp"

#include "voxbench/bench/isolate.hpp"
#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/config/planner_names.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/metrics.hpp"
#include "voxbench/planning/planners.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench {
namespace {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using config::SpaceType;

class PlanningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    dir_ = new testing::TempDir();
    auto loaded = env::loadMap(testing::writeBt(testing::wallWithGap(), *dir_ / "wall.bt"));
    ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
    map_ = new env::Map(std::move(loaded.value()));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete dir_;
  }

  static config::BenchmarkConfig smallConfig() {
    config::BenchmarkConfig c;
    c.bounds = {-9, 9, -9, 9, 0.3, 1.7, -M_PI, M_PI};
    c.robotBody = {1.0, 0.6, 0.4};
    c.robotZ = 1.0;
    c.minTurningRadius = 1.0;
    c.goalTolerance = 0.2;
    c.parallelInstances = 2;
    return c;
  }

  static testing::TempDir* dir_;
  static env::Map* map_;
};
testing::TempDir* PlanningTest::dir_ = nullptr;
env::Map* PlanningTest::map_ = nullptr;

TEST_F(PlanningTest, EachStateSpaceIsBuiltFromTheConfigWithItsBoundsAndType) {
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  for (SpaceType t : {SpaceType::SE2, SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds}) {
    auto ctx = planning::makeContext(t, cfg, checker, map_->resolution());
    ASSERT_TRUE(ctx->si->isSetup());
    EXPECT_DOUBLE_EQ(ctx->motionResolution, 0.2) << "defaults to the map resolution";
    if (t == SpaceType::SE3) {
      auto* se3 = ctx->space->as<ob::SE3StateSpace>();
      EXPECT_DOUBLE_EQ(se3->getBounds().low[2], 0.3);
      EXPECT_DOUBLE_EQ(se3->getBounds().high[2], 1.7);
    } else {
      auto* se2 = ctx->space->as<ob::SE2StateSpace>();
      EXPECT_DOUBLE_EQ(se2->getBounds().low[0], -9);
      EXPECT_DOUBLE_EQ(se2->getBounds().high[1], 9);
    }
  }
  auto dubins = planning::makeContext(SpaceType::Dubins, cfg, checker, 0.2);
  EXPECT_NE(dynamic_cast<ob::DubinsStateSpace*>(dubins->space.get()), nullptr);
  auto reeds = planning::makeContext(SpaceType::Reeds, cfg, checker, 0.2);
  EXPECT_NE(dynamic_cast<ob::ReedsSheppStateSpace*>(reeds->space.get()), nullptr);
}

TEST_F(PlanningTest, PosesRoundTripThroughStatesInEverySpace) {
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  for (SpaceType t : {SpaceType::SE2, SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds}) {
    auto ctx = planning::makeContext(t, cfg, checker, map_->resolution());
    ob::ScopedState<> s(ctx->space);
    const core::Pose in{1.5, -2.0, 0.8, t == SpaceType::SE3 ? 0.1 : 0.0, t == SpaceType::SE3 ? -0.2 : 0.0,
                        0.7};
    planning::setPose(*ctx, in, s.get());
    const core::Pose out = planning::poseOf(*ctx, s.get());
    EXPECT_NEAR(out.x, in.x, 1e-12);
    EXPECT_NEAR(out.y, in.y, 1e-12);
    EXPECT_NEAR(out.z, t == SpaceType::SE3 ? in.z : cfg.robotZ, 1e-12);
    EXPECT_NEAR(out.roll, in.roll, 1e-9);
    EXPECT_NEAR(out.pitch, in.pitch, 1e-9);
    EXPECT_NEAR(out.yaw, in.yaw, 1e-9);
  }
}

TEST_F(PlanningTest, TheMotionValidatorCatchesAThinWallBetweenDistantStates) {
  // OMPL's default resolution (1% of the extent, here ~0.26 m for SE2 incl. yaw) could still
  // straddle a 0.4 m wall; ours checks every 0.2 m of travel. A 16 m edge through the wall must fail.
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto ctx = planning::makeContext(SpaceType::SE2, cfg, checker, map_->resolution());
  ob::ScopedState<> a(ctx->space), b(ctx->space), c(ctx->space);
  planning::setPose(*ctx, {-8, -5, 1, 0, 0, 0}, a.get());
  planning::setPose(*ctx, {8, -5, 1, 0, 0, 0}, b.get());
  planning::setPose(*ctx, {-8, 8, 1, 0, 0, 0}, c.get());
  ASSERT_TRUE(ctx->si->isValid(a.get()));
  ASSERT_TRUE(ctx->si->isValid(b.get()));
  EXPECT_FALSE(ctx->si->checkMotion(a.get(), b.get())) << "edge crosses the wall";
  EXPECT_TRUE(ctx->si->checkMotion(a.get(), c.get())) << "edge stays on one side";
  auto* mv = dynamic_cast<planning::ResolutionMotionValidator*>(ctx->si->getMotionValidator().get());
  ASSERT_NE(mv, nullptr);
  EXPECT_EQ(mv->steps(a.get(), b.get()), 80u) << "16 m at 0.2 m";
  std::pair<ob::State*, double> last(ctx->si->allocState(), 0.0);
  EXPECT_FALSE(mv->checkMotion(a.get(), b.get(), last));
  EXPECT_GT(last.second, 0.3);
  EXPECT_LT(last.second, 0.5) << "the last valid state lies before the wall at x = 0";
  ctx->si->freeState(last.first);
  EXPECT_GT(ctx->checks(), 0u);
}

TEST_F(PlanningTest, TurningInPlaceIsCheckedAlongTheSweptArc) {
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto ctx = planning::makeContext(SpaceType::SE2, cfg, checker, map_->resolution());
  auto* mv = dynamic_cast<planning::ResolutionMotionValidator*>(ctx->si->getMotionValidator().get());
  ob::ScopedState<> a(ctx->space), b(ctx->space);
  planning::setPose(*ctx, {-5, -5, 1, 0, 0, 0}, a.get());
  planning::setPose(*ctx, {-5, -5, 1, 0, 0, M_PI / 2}, b.get());
  // corner radius 0.5 * hypot(1.0, 0.6) = 0.583 m; pi/2 of it is 0.916 m: 5 steps at 0.2 m.
  EXPECT_EQ(mv->steps(a.get(), b.get()), 5u);
}

TEST_F(PlanningTest, MetricLengthIsMetresWhileOmplSe2LengthAddsHalfTheYawChange) {
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto ctx = planning::makeContext(SpaceType::SE2, cfg, checker, map_->resolution());
  og::PathGeometric path(ctx->si);
  ob::ScopedState<> s(ctx->space);
  // An L: 3 m east, then turn to north and go 4 m.
  for (const core::Pose& p : {core::Pose{0, 0, 1, 0, 0, 0}, core::Pose{3, 0, 1, 0, 0, 0},
                              core::Pose{3, 0, 1, 0, 0, M_PI / 2}, core::Pose{3, 4, 1, 0, 0, M_PI / 2}}) {
    planning::setPose(*ctx, p, s.get());
    path.append(s.get());
  }
  const auto m = planning::computeMetrics(*ctx, path, 20);
  EXPECT_NEAR(m.metricLength, 7.0, 1e-12);
  EXPECT_NEAR(m.length, 7.0 + 0.5 * M_PI / 2, 1e-12) << "OMPL's SE2 distance weighs yaw by 0.5";
  EXPECT_EQ(m.states, 4u);
  EXPECT_EQ(m.interpolatedStates, 20u);
  EXPECT_NEAR(m.interpolatedMetricLength, 7.0, 1e-9) << "interpolation keeps a polyline's length";
  EXPECT_NEAR(planning::normalizedLength(7.0, 3.5), 200.0, 1e-12);
  EXPECT_NEAR(planning::normalizedLength(3.0, 4.0), 75.0, 1e-12) << "never clamped at 100";
}

TEST_F(PlanningTest, SmoothnessMatchesOmplsFormulaOnAHandComputedPath) {
  // OMPL: for consecutive segments a, b and chord c, angle = pi - acos((a^2+b^2-c^2)/(2ab)),
  // k = 2 angle / (a + b), smoothness = sum k^2. A right angle with unit legs: angle = pi/2,
  // k = pi/2, k^2 = pi^2/4.
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto ctx = planning::makeContext(SpaceType::SE3, cfg, checker, map_->resolution());
  og::PathGeometric path(ctx->si);
  ob::ScopedState<> s(ctx->space);
  for (const core::Pose& p :
       {core::Pose{0, 0, 1, 0, 0, 0}, core::Pose{1, 0, 1, 0, 0, 0}, core::Pose{1, 1, 1, 0, 0, 0}}) {
    planning::setPose(*ctx, p, s.get());
    path.append(s.get());
  }
  const auto m = planning::computeMetrics(*ctx, path, 3);
  EXPECT_NEAR(m.smoothness, M_PI * M_PI / 4, 1e-9);
  EXPECT_NEAR(m.metricLength, 2.0, 1e-12);
  og::PathGeometric straight(ctx->si);
  for (double x : {0.0, 1.0, 2.0, 3.0}) {
    planning::setPose(*ctx, {x, 0, 1, 0, 0, 0}, s.get());
    straight.append(s.get());
  }
  EXPECT_NEAR(planning::computeMetrics(*ctx, straight, 10).smoothness, 0.0, 1e-12) << "a straight line is 0";
}

TEST_F(PlanningTest, DubinsMetricLengthIsTheCurveLength) {
  const auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto ctx = planning::makeContext(SpaceType::Dubins, cfg, checker, map_->resolution());
  ob::ScopedState<> a(ctx->space), b(ctx->space);
  planning::setPose(*ctx, {0, 0, 1, 0, 0, 0}, a.get());
  planning::setPose(*ctx, {1, 1, 1, 0, 0, M_PI / 2}, b.get());  // a quarter circle of radius 1
  EXPECT_NEAR(planning::metricDistance(*ctx, a.get(), b.get()), M_PI / 2, 1e-9);
}

TEST_F(PlanningTest, CurveSpacesRememberDistancesWithoutChangingThem) {
  // The contexts' Dubins and Reeds-Shepp spaces remember recent distances: every answer, asked
  // once or again, in either order, from spaces of two turning radii in turn (one thread-local
  // memory), is OMPL's own space's, bit for bit.
  auto cfg = smallConfig();
  collision::FclChecker checker(*map_, cfg.robotBody);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (SpaceType t : {SpaceType::Dubins, SpaceType::Reeds}) {
    std::vector<std::unique_ptr<planning::PlanningContext>> ctxs;
    std::vector<ob::StateSpacePtr> plain;
    for (double radius : {1.0, 2.5}) {
      cfg.minTurningRadius = radius;
      ctxs.push_back(planning::makeContext(t, cfg, checker, map_->resolution()));
      plain.push_back(t == SpaceType::Dubins
                          ? ob::StateSpacePtr(std::make_shared<ob::DubinsStateSpace>(radius))
                          : std::make_shared<ob::ReedsSheppStateSpace>(radius));
    }
    std::vector<ob::ScopedState<>> states;
    for (int i = 0; i < 40; ++i) {
      states.emplace_back(ctxs[0]->space);
      planning::setPose(*ctxs[0], {8 * u(rng), 8 * u(rng), 1, 0, 0, M_PI * u(rng)}, states.back().get());
    }
    for (int i = 0; i < 20000; ++i) {
      const std::size_t c = rng() % 2;
      const ob::State* a = states[rng() % states.size()].get();
      const ob::State* b = states[rng() % states.size()].get();
      ASSERT_EQ(ctxs[c]->space->distance(a, b), plain[c]->distance(a, b)) << config::spaceName(t) << " " << i;
    }
  }
}

TEST_F(PlanningTest, AnUnknownPlannerParameterIsRejectedWithItsLineAndTheValidNames) {
  auto cfg = smallConfig();
  cfg.sourceFile = "x.yaml";
  cfg.plannerParams["RRTstar"] = {{"range", "2.5", 7}, {"rnage", "1", 8}};
  cfg.plannerParams["BITstar"] = {{"samples_per_batch", "not-a-number", 11}};
  collision::FclChecker checker(*map_, cfg.robotBody);
  auto ctx = planning::makeContext(SpaceType::SE2, cfg, checker, map_->resolution());
  const auto status = planning::validatePlannerParams(cfg, ctx->si);
  ASSERT_FALSE(status.ok());
  const std::string text = status.error().describe();
  EXPECT_NE(text.find("x.yaml:8: planner_params.RRTstar.rnage"), std::string::npos) << text;
  EXPECT_NE(text.find("range"), std::string::npos) << "lists the valid names";
  EXPECT_NE(text.find("x.yaml:11: planner_params.BITstar.samples_per_batch"), std::string::npos) << text;
  EXPECT_EQ(text.find(":7:"), std::string::npos) << "a valid override is not an error";
  auto planner = planning::makePlanner("RRTstar", ctx->si, [&] {
    auto c = cfg;
    c.plannerParams["RRTstar"] = {{"range", "2.5", 7}};
    return c;
  }());
  ASSERT_TRUE(planner.ok());
  std::string range;
  ASSERT_TRUE(planner.value()->params().getParam("range", range));
  EXPECT_DOUBLE_EQ(std::stod(range), 2.5);
}

// Every planner of Table I, in every state space, constructs and solves a trivial problem
// (start and goal 6 m apart on one side of the wall).
class EveryPlannerSolves : public PlanningTest,
                           public ::testing::WithParamInterface<std::tuple<std::string, SpaceType>> {};

// OMPL 1.5.2 planners that abort (an internal assertion) on some problems in some spaces. The
// benchmark records these as Crash (SIGABRT); see the README's known issues.
bool knownToAbort(const std::string& planner, SpaceType space) {
  return planner == "LBTRRT" && (space == SpaceType::Dubins || space == SpaceType::Reeds);
}

TEST_P(EveryPlannerSolves, ATrivialProblem) {
  const auto& [planner, space] = GetParam();
  auto cfg = smallConfig();
  cfg.interpolationParameter = 30;
  collision::FclChecker checker(*map_, cfg.robotBody);
  bench::TrialSpec spec;
  spec.config = &cfg;
  spec.checker = &checker;
  spec.mapResolution = map_->resolution();
  spec.space = space;
  spec.planner = planner;
  // FMT* stops when its batch of samples is searched: a generous limit costs no time, and a loaded
  // machine cannot turn its answer into a timeout.
  spec.timeLimit = planner == "FMT" ? 10.0 : planner == "SPARS" || planner == "SPARStwo" ? 2.0 : 0.4;
  spec.start = {-6, -6, 1.0, 0, 0, 0};
  spec.goal = {-3, -1, 1.0, 0, 0, 0};
  spec.groundTruthMetres = std::hypot(3.0, 5.0);
  spec.seed = 7;
  // In a child process, as the benchmark runs it: a planner that aborts cannot take the test down.
  const bench::ChildOutcome out = bench::runInChild(
      [&spec] {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        bench::seedOmpl(spec.seed);
        return bench::toJson(bench::runTrial(spec));
      },
      {30.0, 0.0});
  if (out.kind == bench::ChildOutcome::Kind::Crash && knownToAbort(planner, space)) {
    GTEST_SKIP() << planner << " aborted in OMPL (" << out.message << "), a known OMPL 1.5.2 issue";
  }
  ASSERT_EQ(out.kind, bench::ChildOutcome::Kind::Ok) << out.message;
  const bench::RunRecord r = bench::runFromJson(out.payload).value();
  EXPECT_TRUE(r.solved) << planner << ": " << bench::statusName(r.status) << " " << r.failure;
  if (!r.solved) return;
  EXPECT_GE(r.pathStates, 2);
  EXPECT_GT(r.collisionChecks, 0u);
  EXPECT_GE(r.metricLength, std::hypot(3.0, 5.0) - 0.5)
      << "no shorter than the straight line (minus goal tolerance)";
  EXPECT_NEAR(r.normalizedLength, 100.0 * r.metricLength / spec.groundTruthMetres, 1e-9);
  EXPECT_EQ(static_cast<long long>(r.path.size()), r.pathStates);
  EXPECT_EQ(r.interpolatedStates, std::max<long long>(30, r.pathStates));
}

std::string paramName(const ::testing::TestParamInfo<EveryPlannerSolves::ParamType>& info) {
  return std::get<0>(info.param) + "_" + std::string(config::spaceName(std::get<1>(info.param)));
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlannerSolves,
                         ::testing::Combine(::testing::ValuesIn(config::plannerNames()),
                                            ::testing::Values(SpaceType::SE2, SpaceType::SE3,
                                                              SpaceType::Dubins, SpaceType::Reeds)),
                         paramName);

}  // namespace
}  // namespace voxbench
