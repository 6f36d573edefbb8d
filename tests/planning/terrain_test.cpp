// Planning with `ground_model: terrain`: the box stands on the ground, tilted with it; steep
// slopes, steps and holes are invalid; a ramp that blocks the fixed-height box is climbed.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "voxbench/bench/trial.hpp"
#include "voxbench/collision/fcl_checker.hpp"
#include "voxbench/config/config.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/metrics.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/terrain.hpp"
#include "voxbench/planning/validity.hpp"

namespace voxbench {
namespace {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using config::SpaceType;

constexpr double kDeg = M_PI / 180.0;

// A map whose ground's top in each column is height(x, y), three cells thick, over
// [x0, x1] x [y0, y1].
env::Map groundMap(double res, double x0, double x1, double y0, double y1,
                   const std::function<double(double, double)>& height) {
  auto tree = std::make_shared<octomap::OcTree>(res);
  for (double x = x0 + res / 2; x < x1; x += res) {
    for (double y = y0 + res / 2; y < y1; y += res) {
      const double h = height(x, y);
      const double top = std::floor(h / res + 0.5) * res;  // the cell boundary nearest h
      for (int k = 1; k <= 3; ++k)
        tree->updateNode(octomap::point3d(float(x), float(y), float(top - (k - 0.5) * res)), true);
    }
  }
  tree->updateInnerOccupancy();
  return env::Map(tree, "ground.bt", "OcTree");
}

config::TerrainSettings settings(double maxSlopeDeg, double maxStep) {
  config::TerrainSettings s;
  s.clearance = 0.1;
  s.maxSlope = maxSlopeDeg;
  s.maxStep = maxStep;
  s.groundBand = 0.3;
  return s;
}

planning::TerrainModel model(const env::Map& map, const config::TerrainSettings& s, core::BoxSize box) {
  const core::Aabb& b = map.bounds();
  return planning::TerrainModel(env::ElevationMap::build(map.tree(), b.min.x, b.min.y, b.max.x, b.max.y), s,
                                box);
}

TEST(Terrain, TheBoxOnAnAnalyticPlaneFollowsItsNormal) {
  const double a = 0.2, b = 0.15, c = -0.1;  // z = a + b x + c y
  const env::Map map = groundMap(0.05, -3, 3, -3, 3, [&](double x, double y) { return a + b * x + c * y; });
  const core::BoxSize box{1.0, 0.6, 0.4};
  const auto t = model(map, settings(30, 0.2), box);
  const double n[3] = {-b / std::sqrt(1 + b * b + c * c), -c / std::sqrt(1 + b * b + c * c),
                       1 / std::sqrt(1 + b * b + c * c)};
  for (double yaw : {0.0, 0.7, 2.0, -2.5}) {
    const planning::GroundPose g = t.place(0.3, -0.4, yaw);
    ASSERT_EQ(g.verdict, planning::GroundVerdict::Ok) << planning::verdictName(g.verdict);
    const auto r = core::rotation(g.pose);  // row-major; column 2 is the box's z axis
    const double dot = r[2] * n[0] + r[5] * n[1] + r[8] * n[2];
    EXPECT_GT(dot, std::cos(1.0 * kDeg)) << "yaw " << yaw;
    // The box's x axis points along the heading, in the plane.
    EXPECT_NEAR(r[0] * n[0] + r[3] * n[1] + r[6] * n[2], 0.0, 0.02);
    EXPECT_GT(r[0] * std::cos(yaw) + r[3] * std::sin(yaw), 0.9);
    // The centre stays above (x, y), clearance + half the box from the plane.
    EXPECT_DOUBLE_EQ(g.pose.x, 0.3);
    const double distance = (g.pose.z - (a + b * 0.3 + c * -0.4)) * n[2];
    EXPECT_NEAR(distance, 0.1 + 0.2, 0.03);
    EXPECT_NEAR(g.slope, std::atan(std::hypot(b, c)), 1.0 * kDeg);
  }
}

TEST(Terrain, ASlopeJustUnderMaxSlopeIsValidAndJustOverIsNot) {
  const core::BoxSize box{1.0, 0.6, 0.4};
  // Cutting the plane into 2.5 cm cells moves the fitted slope by up to about a degree.
  for (double deg : {18.0, 22.0}) {
    const double g = std::tan(deg * kDeg);
    const env::Map map = groundMap(0.025, -1, 1, -1, 1, [&](double x, double) { return g * x; });
    const auto t = model(map, settings(20, 0.2), box);
    for (double yaw : {0.0, 0.5, M_PI}) {
      const planning::GroundPose p = t.place(0.0, 0.0, yaw);
      EXPECT_NEAR(p.slope / kDeg, deg, 1.0);
      EXPECT_EQ(p.verdict, deg < 20 ? planning::GroundVerdict::Ok : planning::GroundVerdict::TooSteep)
          << deg << " degrees, yaw " << yaw << ": " << planning::verdictName(p.verdict);
    }
  }
}

TEST(Terrain, AStepJustUnderMaxStepIsValidAndJustOverIsNot) {
  const core::BoxSize box{1.0, 0.6, 0.4};
  for (double step : {0.25, 0.35}) {
    const env::Map map =
        groundMap(0.05, -2, 2, -2, 2, [&](double x, double) { return x > 0.01 ? step : 0.0; });
    const auto t = model(map, settings(45, 0.3), box);
    const planning::GroundPose p = t.place(0.0, 0.0, 0.0);
    EXPECT_EQ(p.verdict, step < 0.3 ? planning::GroundVerdict::Ok : planning::GroundVerdict::Step)
        << step << " m: " << planning::verdictName(p.verdict) << ", step seen " << p.step;
    // Away from the step the ground is flat and level.
    const planning::GroundPose flat = t.place(-1.2, 0.0, 0.0);
    EXPECT_EQ(flat.verdict, planning::GroundVerdict::Ok);
    EXPECT_NEAR(flat.slope, 0.0, 1e-9);
  }
}

TEST(Terrain, AHoleUnderTheFootprintIsNoGround) {
  const env::Map map = groundMap(0.1, -2, 2, -2, 2, [](double, double) { return 0.0; });
  auto tree = std::make_shared<octomap::OcTree>(map.tree());
  for (int k = 1; k <= 3; ++k) tree->deleteNode(octomap::point3d(0.25f, 0.05f, float(-(k - 0.5) * 0.1)));
  const env::Map holed(tree, "holed.bt", "OcTree");
  const auto t = model(holed, settings(20, 0.2), {1.0, 0.6, 0.4});
  EXPECT_EQ(t.place(0.0, 0.0, 0.0).verdict, planning::GroundVerdict::NoGround);
  EXPECT_EQ(t.place(-1.0, 0.0, 0.0).verdict, planning::GroundVerdict::Ok);
}

TEST(Terrain, Se3StaysWithinTheGroundBandAndTiltsAtMostMaxSlope) {
  const env::Map map = groundMap(0.1, -2, 2, -2, 2, [](double, double) { return 0.0; });
  const auto t = model(map, settings(20, 0.2), {1.0, 0.6, 0.4});
  EXPECT_EQ(t.judge({0, 0, 0.2 + 0.25, 0, 0, 1.0}), planning::GroundVerdict::Ok);
  EXPECT_EQ(t.judge({0, 0, 0.2 + 0.35, 0, 0, 1.0}), planning::GroundVerdict::OutOfBand);
  EXPECT_EQ(t.judge({0, 0, 0.3, 15 * kDeg, 0, 0}), planning::GroundVerdict::Ok);
  EXPECT_EQ(t.judge({0, 0, 0.3, 0, 25 * kDeg, 0}), planning::GroundVerdict::Tilted);
  EXPECT_EQ(t.judge({5, 0, 0.3, 0, 0, 0}), planning::GroundVerdict::NoGround);
}

// The band is judged at the box's lowest face, corner by corner, not under its centre.
TEST(Terrain, Se3JudgesTheBandAtTheBoxsLowestCornersAndNeedsGroundUnderEach) {
  const env::Map map = groundMap(0.1, -2, 2, -2, 2, [](double, double) { return 0.0; });
  const auto t = model(map, settings(20, 0.2), {1.0, 0.6, 0.4});
  // Level, its underside 0.35 above the ground: out of the 0.3 band.
  EXPECT_EQ(t.judge({0, 0, 0.55, 0, 0, 0}), planning::GroundVerdict::OutOfBand);
  // Pitched 15 degrees at the same height: its lowest corner is 0.55 - 0.5 sin 15 - 0.2 cos 15 =
  // 0.23 above the ground.
  EXPECT_EQ(t.judge({0, 0, 0.55, 0, 15 * kDeg, 0}), planning::GroundVerdict::Ok);
  // Its centre over the ground, but a corner beyond the map's edge at x = 2.
  EXPECT_EQ(t.judge({1.4, 0, 0.45, 0, 0, 0}), planning::GroundVerdict::Ok);
  EXPECT_EQ(t.judge({1.7, 0, 0.45, 0, 0, 0}), planning::GroundVerdict::NoGround);
  // Turned 90 degrees, the same centre keeps its 0.3 m half-width inside.
  EXPECT_EQ(t.judge({1.6, 0, 0.45, 0, 0, M_PI / 2}), planning::GroundVerdict::Ok);
}

TEST(Terrain, NoGroundUnderTheBoundsIsAnErrorThatSaysWhere) {
  const env::Map map = groundMap(0.1, 10, 12, -1, 1, [](double, double) { return 0.0; });
  config::BenchmarkConfig cfg;
  cfg.groundModel = config::GroundModel::Terrain;
  cfg.bounds = {-5, 5, -4, 4, 0, 2, -M_PI, M_PI};
  cfg.robotBody = {1.0, 0.6, 0.4};
  auto t = planning::makeTerrain(map, cfg);
  ASSERT_FALSE(t.ok());
  const std::string& m = t.error().message;
  EXPECT_NE(m.find("ground.bt"), std::string::npos) << m;
  EXPECT_NE(m.find("x -5 .. 5, y -4 .. 4"), std::string::npos) << m;
  EXPECT_NE(m.find("span x 10 .. 12"), std::string::npos) << m;
}

TEST(Terrain, BoundsFarLargerThanTheMapTakeOnlyTheMapsColumns) {
  const env::Map map = groundMap(0.1, -2, 2, -2, 2, [](double, double) { return 0.0; });
  // 2e7 columns a side at 0.1 m: 1.6e15 bytes for the whole region.
  EXPECT_LT(env::ElevationMap::estimateBytes(map, -1e6, -1e6, 1e6, 1e6), std::size_t{1} << 20);
  config::BenchmarkConfig cfg;
  cfg.groundModel = config::GroundModel::Terrain;
  cfg.terrain = settings(20, 0.2);
  cfg.bounds = {-1e6, 1e6, -1e6, 1e6, 0, 2, -M_PI, M_PI};
  cfg.robotBody = {1.0, 0.6, 0.4};
  auto t = planning::makeTerrain(map, cfg);
  ASSERT_TRUE(t.ok()) << t.error().describe();
  EXPECT_EQ((*t)->place(0.0, 0.0, 0.0).verdict, planning::GroundVerdict::Ok);
  EXPECT_EQ((*t)->place(50.0, 0.0, 0.0).verdict, planning::GroundVerdict::NoGround);
}

// A ridge across the whole width: ramps of 11 degrees up to a 0.8 m plateau and down again.
double ridge(double x, double) {
  const double u = std::abs(x);
  return u < 1 ? 0.8 : (u < 5 ? 0.8 * (5 - u) / 4 : 0.0);
}

class RampWorld : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }

  static config::BenchmarkConfig cfg(config::GroundModel ground) {
    config::BenchmarkConfig c;
    c.bounds = {-9, 9, -3, 3, 0, 2, -M_PI, M_PI};
    c.robotBody = {1.0, 0.6, 0.4};
    c.robotZ = 0.45;
    c.groundModel = ground;
    c.terrain = settings(20, 0.25);
    c.motionCheckResolution = 0.1;
    return c;
  }

  // Solves start (-8, 0) -> goal (8, 0) with RRT-Connect; returns the path (empty when none).
  static bool solve(const planning::PlanningContext& ctx, og::PathGeometric& out, double seconds) {
    ob::ScopedState<> start(ctx.space), goal(ctx.space);
    planning::setPose(ctx, {-8, 0, 0.45, 0, 0, 0}, start.get());
    planning::setPose(ctx, {8, 0, 0.45, 0, 0, 0}, goal.get());
    auto pdef = std::make_shared<ob::ProblemDefinition>(ctx.si);
    pdef->setStartAndGoalStates(start, goal, 0.2);
    auto planner = std::make_shared<og::RRTConnect>(ctx.si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus st = planner->ob::Planner::solve(seconds);
    if (st != ob::PlannerStatus::EXACT_SOLUTION) return false;
    out = *pdef->getSolutionPath()->as<og::PathGeometric>();
    return true;
  }

  env::Map map_ = groundMap(0.1, -10, 10, -4, 4, ridge);
};

TEST_F(RampWorld, FixedZFindsNoPathAndTerrainClimbsTheRamp) {
  const config::BenchmarkConfig fixed = cfg(config::GroundModel::FixedZ);
  collision::FclChecker checker(map_, fixed.robotBody);
  auto flat = planning::makeContext(SpaceType::SE2, fixed, checker, 0.1);
  og::PathGeometric none(flat->si);
  EXPECT_FALSE(solve(*flat, none, 1.0)) << "the ridge blocks the box at robot_z";

  const config::BenchmarkConfig ground = cfg(config::GroundModel::Terrain);
  auto terrain = planning::makeTerrain(map_, ground);
  ASSERT_TRUE(terrain.ok()) << terrain.error().describe();
  auto ctx = planning::makeContext(SpaceType::SE2, ground, checker, 0.1, terrain.value().get());
  og::PathGeometric path(ctx->si);
  ASSERT_TRUE(solve(*ctx, path, 10.0));
  path.interpolate(200);
  double highest = -1e9, steepest = 0.0;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const core::Pose p = planning::poseOf(*ctx, path.getState(i));
    highest = std::max(highest, p.z);
    steepest = std::max(steepest, std::abs(p.pitch));
    EXPECT_FALSE(checker.collides(p));
  }
  EXPECT_NEAR(highest, 0.8 + 0.1 + 0.2, 0.08) << "the box crossed the plateau";
  EXPECT_GT(steepest, 8 * kDeg) << "and tilted on the ramps";
  // Lengths are along the ground: longer than the flat distance by the climb.
  EXPECT_GT(planning::metricLength(*ctx, path), planning::metricLength(*flat, path) + 0.05);
}

// On the ramp a motion is checked at least every motion_check_resolution along the ground.
TEST_F(RampWorld, MotionsAreCheckedAtTheResolutionAlongTheGround) {
  const config::BenchmarkConfig c = cfg(config::GroundModel::Terrain);
  auto terrain = planning::makeTerrain(map_, c);
  ASSERT_TRUE(terrain.ok()) << terrain.error().describe();
  collision::FclChecker checker(map_, c.robotBody);
  auto ctx = planning::makeContext(SpaceType::SE2, c, checker, 0.1, terrain.value().get());
  ob::ScopedState<> a(ctx->space), b(ctx->space);
  planning::setPose(*ctx, {1.5, 0, 0.45, 0, 0, 0}, a.get());  // up the ramp's 11 degrees
  planning::setPose(*ctx, {4.5, 0, 0.45, 0, 0, 0}, b.get());
  const unsigned steps = planning::motionSteps(*ctx, a.get(), b.get(), 0.1, 0.0);
  const double along = planning::groundDistance(*ctx, a.get(), b.get());
  EXPECT_GT(along, 3.0 * 1.015) << "the ramp lengthens the motion";
  EXPECT_GE(steps * 0.1, along) << steps << " steps for " << along << " m along the ground";
  // On the flat part of the map the step count is within the 1 / cos(max_slope) allowance.
  planning::setPose(*ctx, {5.5, 0, 0.45, 0, 0, 0}, a.get());
  planning::setPose(*ctx, {8.5, 0, 0.45, 0, 0, 0}, b.get());
  EXPECT_EQ(planning::motionSteps(*ctx, a.get(), b.get(), 0.1, 0.0),
            static_cast<unsigned>(std::ceil(3.0 / 0.1 / std::cos(20 * kDeg))));
}

TEST_F(RampWorld, AStoredTrialsPathCarriesTheTiltedGroundPoses) {
  config::BenchmarkConfig c = cfg(config::GroundModel::Terrain);
  c.interpolationParameter = 200;
  auto terrain = planning::makeTerrain(map_, c);
  ASSERT_TRUE(terrain.ok()) << terrain.error().describe();
  collision::FclChecker checker(map_, c.robotBody);
  bench::TrialSpec spec;
  spec.config = &c;
  spec.checker = &checker;
  spec.mapResolution = 0.1;
  spec.terrain = terrain.value().get();
  spec.space = SpaceType::SE2;
  spec.planner = "RRTstar";
  spec.timeLimit = 3.0;
  spec.start = {-8, 0, 0.45, 0, 0, 0};
  spec.goal = {8, 0, 0.45, 0, 0, 0};
  spec.seed = 3;
  const bench::RunRecord r = bench::runTrial(spec);
  ASSERT_TRUE(r.solved) << bench::statusName(r.status) << " " << r.failure;
  double highest = -1e9, steepest = 0.0;
  for (const core::Pose& p : r.interpolatedPath) {
    highest = std::max(highest, p.z);
    steepest = std::max(steepest, std::abs(p.pitch));
  }
  EXPECT_GT(highest, 1.0) << "the stored path climbs onto the plateau";
  EXPECT_GT(steepest, 8 * kDeg) << "and its poses tilt on the ramps, as replays draw them";
  double flat = 0.0;  // the same interpolated path's horizontal length
  for (std::size_t i = 1; i < r.interpolatedPath.size(); ++i)
    flat += std::hypot(r.interpolatedPath[i].x - r.interpolatedPath[i - 1].x,
                       r.interpolatedPath[i].y - r.interpolatedPath[i - 1].y);
  EXPECT_GT(r.interpolatedMetricLength, flat + 0.1) << "metres along the ground, up and down the ramps";
}

TEST(TerrainConfig, ThePaperWorldConfigsLoadWithGroundUnderTheirBounds) {
  for (const char* name : {"se2", "se3", "dubins", "reeds"}) {
    const auto path = std::filesystem::path(VOXBENCH_SOURCE_DIR) / "configs" /
                      ("paper_world_" + std::string(name) + ".yaml");
    auto c = config::loadConfig(path);
    ASSERT_TRUE(c.ok()) << c.error().describe();
    EXPECT_EQ(c->groundModel, config::GroundModel::Terrain) << name;
    EXPECT_DOUBLE_EQ(c->minStartGoalDistance, 85.0) << name;
    EXPECT_DOUBLE_EQ(c->bounds.maxx - c->bounds.minx, 200.0) << name;
    EXPECT_DOUBLE_EQ(c->bounds.maxy - c->bounds.miny, 100.0) << name;
    auto map = env::loadMap(c->octomapFile);
    ASSERT_TRUE(map.ok()) << map.error().describe();
    auto terrain = planning::makeTerrain(map.value(), c.value());
    ASSERT_TRUE(terrain.ok()) << terrain.error().describe();
    EXPECT_EQ(terrain.value()->elevation().holes(), 0u) << name;
  }
}

TEST(TerrainConfig, GroundModelAndTerrainKeysParseAndRoundTrip) {
  const std::string text =
      "ground_model: terrain\n"
      "terrain: {clearance: 0.05, max_slope: 15, max_step: 0.2, ground_band: 0.4}\n"
      "octomap_file: m.bt\nselected_planners: [RRTstar]\n";
  auto c = config::parseConfig(text, "t.yaml", ".", {false});
  ASSERT_TRUE(c.ok()) << c.error().describe();
  EXPECT_EQ(c->groundModel, config::GroundModel::Terrain);
  EXPECT_DOUBLE_EQ(c->terrain.maxSlope, 15.0);
  EXPECT_DOUBLE_EQ(c->terrain.groundBand, 0.4);
  auto back = config::parseConfig(config::toYaml(c.value()), "t.yaml", ".", {false});
  ASSERT_TRUE(back.ok()) << back.error().describe();
  EXPECT_TRUE(config::sameSettings(c.value(), back.value()));
}

TEST(TerrainConfig, ZeroOrNegativeTerrainValuesAreErrorsWithFileAndLine) {
  const std::string text =
      "ground_model: terrain\n"
      "terrain:\n"
      "  clearance: 0\n"
      "  max_slope: 20\n"
      "  max_step: -0.1\n"
      "  ground_band: 0.5\n"
      "octomap_file: m.bt\nselected_planners: [RRTstar]\n";
  auto c = config::parseConfig(text, "t.yaml", ".", {false});
  ASSERT_FALSE(c.ok());
  const std::string all = c.error().describe();
  EXPECT_NE(all.find("t.yaml:3: terrain.clearance: expected a positive number of metres"), std::string::npos)
      << all;
  EXPECT_NE(all.find("t.yaml:5: terrain.max_step: expected a positive number of metres"), std::string::npos)
      << all;
  // The other two keys, zero and negative.
  auto other = config::parseConfig(
      "ground_model: terrain\nterrain:\n  max_slope: 0\n  ground_band: -1\noctomap_file: m.bt\n"
      "selected_planners: [RRTstar]\n",
      "t.yaml", ".", {false});
  ASSERT_FALSE(other.ok());
  const std::string both = other.error().describe();
  EXPECT_NE(both.find("t.yaml:3: terrain.max_slope: expected"), std::string::npos) << both;
  EXPECT_NE(both.find("t.yaml:4: terrain.ground_band: expected a positive number of metres"),
            std::string::npos)
      << both;
  auto bad = config::parseConfig("ground_model: hover\noctomap_file: m.bt\nselected_planners: [RRTstar]\n",
                                 "t.yaml", ".", {false});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().describe().find("t.yaml:1: ground_model"), std::string::npos)
      << bad.error().describe();
}

}  // namespace
}  // namespace voxbench
