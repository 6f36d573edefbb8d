// The fast motion validator against the step-by-step reference: the same answers on both
// checkMotion overloads (lastValid's fraction and state included), on random motions over the
// bundled maps in all four spaces with an exact clearance (so that skipping goes as far as the
// rule allows), on motions that graze one voxel at the resolution step and through a wall one
// voxel thick; and far fewer checks where the space is open.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../support/clearance_checker.hpp"
#include "../support/synthetic_map.hpp"
#include "voxbench/collision/voxel_checker.hpp"
#include "voxbench/env/elevation.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/planning/motion_sampler.hpp"
#include "voxbench/planning/space.hpp"
#include "voxbench/planning/terrain.hpp"
#include "voxbench/planning/validity.hpp"

#ifndef VOXBENCH_ASSETS_DIR
#error "VOXBENCH_ASSETS_DIR must name the repository's assets folder"
#endif

namespace voxbench {
namespace {
namespace ob = ompl::base;
using config::SpaceType;

constexpr SpaceType kSpaces[] = {SpaceType::SE2, SpaceType::SE3, SpaceType::Dubins, SpaceType::Reeds};

// Both validators on one context (the step-by-step one installed, the fast one beside it).
struct Pair {
  std::unique_ptr<planning::PlanningContext> ctx;
  std::shared_ptr<planning::FastMotionValidator> fast;
  double resolution = 0.1;
};

Pair makePair(SpaceType type, const config::BenchmarkConfig& cfg, const collision::CollisionChecker& checker,
              double mapResolution, planning::FastMotionValidator::Options options = {}) {
  Pair p;
  p.ctx = planning::makeContext(type, cfg, checker, mapResolution, nullptr, planning::MotionCheck::Step);
  p.resolution = p.ctx->motionResolution;
  p.fast = std::make_shared<planning::FastMotionValidator>(p.ctx->si, *p.ctx, p.resolution,
                                                           planning::sweepRadius(type, checker.box()),
                                                           cfg.minTurningRadius, options);
  return p;
}

struct Outcome {
  bool ok = false, okLast = false;
  double fraction = -1.0;
  std::vector<double> state;
};

Outcome run(const ob::MotionValidator& v, const ob::SpaceInformation& si, const ob::State* a,
            const ob::State* b) {
  Outcome o;
  o.ok = v.checkMotion(a, b);
  ob::State* last = si.allocState();
  si.copyState(last, a);
  std::pair<ob::State*, double> lastValid(last, -1.0);
  o.okLast = v.checkMotion(a, b, lastValid);
  o.fraction = lastValid.second;
  si.getStateSpace()->copyToReals(o.state, last);
  si.freeState(last);
  return o;
}

// Fast against step-by-step on `a` -> `b`; returns the reference's outcome.
Outcome expectSame(const Pair& p, const ob::State* a, const ob::State* b, const std::string& what) {
  const Outcome ref = run(*p.ctx->motion, *p.ctx->si, a, b);
  const Outcome got = run(*p.fast, *p.ctx->si, a, b);
  EXPECT_EQ(got.ok, ref.ok) << what;
  EXPECT_EQ(got.okLast, ref.okLast) << what;
  EXPECT_EQ(got.ok, got.okLast) << what;
  EXPECT_EQ(got.fraction, ref.fraction) << what;  // exact: the same i / n
  EXPECT_EQ(got.state, ref.state) << what;        // bit for bit
  return ref;
}

config::BenchmarkConfig mapConfig(const env::Map& map, const core::BoxSize& box, double robotZ) {
  config::BenchmarkConfig cfg;
  const core::Aabb& b = map.bounds();
  // A little inside the map: some motions (curves above all) leave the bounds.
  cfg.bounds = {b.min.x + 1, b.max.x - 1, b.min.y + 1, b.max.y - 1, b.min.z, b.max.z, -M_PI, M_PI};
  cfg.robotBody = box;
  cfg.robotZ = robotZ;
  cfg.minTurningRadius = 1.5;
  return cfg;
}

class BundledMaps : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }
};

TEST_P(BundledMaps, FastAgreesWithStepByStepInEverySpace) {
  auto loaded = env::loadMap(std::filesystem::path(VOXBENCH_ASSETS_DIR) / "maps" / GetParam());
  ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
  const env::Map& map = loaded.value();
  const core::BoxSize box{1.0, 0.7, 0.5};
  const collision::VoxelChecker voxel(map, box);
  const testing::ExactClearanceChecker exact(map, voxel);
  const config::BenchmarkConfig cfg = mapConfig(map, box, planning::nearSurfaceZ(map, voxel, 7));
  // The exact clearance (skipping as far as the rule allows), then the voxel checker's own.
  for (const collision::CollisionChecker* checker :
       {static_cast<const collision::CollisionChecker*>(&exact),
        static_cast<const collision::CollisionChecker*>(&voxel)}) {
    const std::size_t kMotions = checker == &exact ? 20000 : 8000;
    for (SpaceType type : kSpaces) {
      const Pair p = makePair(type, cfg, *checker, map.resolution());
      const auto motions = planning::sampleMotions(*p.ctx, map, kMotions, 5.0, 11 + static_cast<int>(type));
      ob::ScopedState<> a(p.ctx->space), b(p.ctx->space);
      std::size_t invalid = 0, skipped = 0;
      const std::string where =
          std::string(config::spaceName(type)) + " with " + std::string(checker->name());
      for (std::size_t i = 0; i < motions.size(); ++i) {
        planning::setPose(*p.ctx, motions[i].from, a.get());
        planning::setPose(*p.ctx, motions[i].to, b.get());
        const std::string what =
            where + " motion " + std::to_string(i) + " (" + planning::motionKindName(motions[i].kind) + ")";
        const Outcome ref = expectSame(p, a.get(), b.get(), what);
        if (!ref.ok) ++invalid;
        if (::testing::Test::HasFailure()) return;
      }
      const planning::MotionStats step = p.ctx->motion->stats(), fast = p.fast->stats();
      skipped = step.checks - fast.checks;
      // The sample must hold both answers, and skipping must have happened.
      EXPECT_GT(invalid, kMotions / 100) << where;
      EXPECT_LT(invalid, kMotions - kMotions / 100) << where;
      EXPECT_LT(fast.checks, step.checks) << where << ": " << skipped << " checks saved";
      if (checker == &voxel && type != SpaceType::SE3) {
        // The planar clearance skips most states of a planar motion.
        EXPECT_LT(fast.checks * 4, step.checks) << where << ": " << fast.checks << " of " << step.checks;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Assets, BundledMaps,
                         ::testing::Values("vox_nav_botanbot_f.bt", "forest_gen_forest0.bt"),
                         [](const auto& p) { return p.param.substr(0, p.param.find('_')); });

// A synthetic map with one occupied voxel, or a wall, at 0.1 m, free from -5 to 5 m.
env::Map syntheticMap(const std::function<void(octomap::OcTree&)>& fill, const testing::TempDir& dir,
                      const std::string& name) {
  octomap::OcTree tree(0.1);
  for (double x = -5 + 0.05; x < 5; x += 0.1)
    for (double y = -5 + 0.05; y < 5; y += 0.1)
      for (double z = 0.05; z < 2; z += 0.1)
        tree.updateNode(octomap::point3d(float(x), float(y), float(z)), false);
  fill(tree);
  tree.updateInnerOccupancy();
  auto loaded = env::loadMap(testing::writeBt(tree, dir / name));
  EXPECT_TRUE(loaded.ok());
  return std::move(loaded.value());
}

config::BenchmarkConfig smallConfig(const core::BoxSize& box) {
  config::BenchmarkConfig cfg;
  cfg.bounds = {-4.5, 4.5, -4.5, 4.5, 0.3, 1.7, -M_PI, M_PI};
  cfg.robotBody = box;
  cfg.robotZ = 1.0;
  cfg.minTurningRadius = 1.0;
  cfg.motionCheckResolution = 0.1;
  return cfg;
}

TEST(FastMotionValidator, GrazesOneVoxelAtTheResolutionStep) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  testing::TempDir dir;
  // The voxel [1.0, 1.1] x [0.5, 0.6] x [0.9, 1.0]; a 0.2 x 0.2 x 0.2 box along y = 0.
  const env::Map map = syntheticMap(
      [](octomap::OcTree& t) { t.updateNode(octomap::point3d(1.05f, 0.55f, 0.95f), true); }, dir, "one.bt");
  const core::BoxSize box{0.2, 0.2, 0.2};
  const collision::VoxelChecker voxel(map, box);
  const testing::ExactClearanceChecker exact(map, voxel);
  const config::BenchmarkConfig cfg = smallConfig(box);
  int hits = 0, misses = 0;
  for (SpaceType type : {SpaceType::SE2, SpaceType::SE3}) {
    const Pair p = makePair(type, cfg, exact, map.resolution());
    ob::ScopedState<> a(p.ctx->space), b(p.ctx->space);
    // The box's side y + 0.1 meets the voxel's face y = 0.5 at y = 0.4 (touching: FCL's contact
    // counts); from x -2 to 4 in 60 steps of 0.1 m, the box covers the voxel's x range from step
    // 29 (x 0.9) to step 32 (x 1.2); a tiny shift off the lattice moves where the graze begins.
    for (double dy : {0.4, 0.4 - 1e-9, 0.4 + 1e-9, 0.3999}) {
      for (double dx : {0.0, 0.05, 1e-9, -1e-9}) {
        planning::setPose(*p.ctx, {-2 + dx, dy, 1.0, 0, 0, 0}, a.get());
        planning::setPose(*p.ctx, {4 + dx, dy, 1.0, 0, 0, 0}, b.get());
        const Outcome ref = expectSame(p, a.get(), b.get(), "graze dy " + std::to_string(dy));
        (ref.ok ? misses : hits)++;
        if (!ref.ok) {
          // The first colliding state lies where the box first reaches the voxel.
          EXPECT_NEAR(-2 + dx + 6 * (ref.fraction + 1.0 / 60), 0.9, 0.1 + 1e-6) << dy << " " << dx;
        }
      }
    }
  }
  EXPECT_GT(hits, 0);
  EXPECT_GT(misses, 0);  // beyond y 0.4 + tolerance the box passes the voxel
}

TEST(FastMotionValidator, TheTestCheckersClearanceIsExactAndSound) {
  testing::TempDir dir;
  const env::Map map = syntheticMap(
      [](octomap::OcTree& t) { t.updateNode(octomap::point3d(1.05f, 0.55f, 0.95f), true); }, dir, "one.bt");
  const core::BoxSize box{0.2, 0.2, 0.2};
  const collision::VoxelChecker voxel(map, box);
  const testing::ExactClearanceChecker exact(map, voxel);
  const double r = 0.5 * std::sqrt(0.12);
  // Above the voxel's top face (z 1.0) by 0.5 m; diagonally off its corner (1.1, 0.6, 1.0).
  EXPECT_NEAR(exact.clearance({1.05, 0.55, 1.5, 0, 0, 0}), 0.5 - r, 1e-6);
  EXPECT_NEAR(exact.clearance({1.4, 0.9, 1.3, 0.3, 0.2, 0.1}), std::sqrt(0.27) - r, 1e-6);
  EXPECT_EQ(exact.clearance({1.05, 0.55, 1.1, 0, 0, 0}), 0.0);  // the sphere reaches the voxel
  // Sound: a positive clearance means the box is free in every orientation.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5), a(-M_PI, M_PI);
  int positive = 0;
  for (int i = 0; i < 20000; ++i) {
    const core::Pose p{1.05 + u(rng), 0.55 + u(rng), 0.95 + u(rng), a(rng), a(rng) / 2, a(rng)};
    if (exact.clearance(p) > 0) {
      ++positive;
      EXPECT_FALSE(voxel.collides(p)) << p.x << " " << p.y << " " << p.z;
    }
  }
  EXPECT_GT(positive, 1000);
}

TEST(FastMotionValidator, FindsAWallOneVoxelThickInEverySpace) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  testing::TempDir dir;
  const env::Map map =
      syntheticMap([](octomap::OcTree& t) { testing::fillBox(t, 0.0, -5, 0, 0.1, 5, 2); }, dir, "wall.bt");
  const core::BoxSize box{0.6, 0.4, 0.4};
  const collision::VoxelChecker voxel(map, box);
  const testing::ExactClearanceChecker exact(map, voxel);
  const config::BenchmarkConfig cfg = smallConfig(box);
  for (SpaceType type : kSpaces) {
    const Pair p = makePair(type, cfg, exact, map.resolution());
    ob::ScopedState<> a(p.ctx->space), b(p.ctx->space);
    for (double y : {-3.0, 0.0, 0.37, 2.5}) {
      for (double yaw : {0.0, 0.3, -0.7}) {
        planning::setPose(*p.ctx, {-3, y, 1.0, 0, 0, yaw}, a.get());
        planning::setPose(*p.ctx, {3, y + 0.5, 1.0, 0, 0, yaw}, b.get());
        const Outcome ref = expectSame(p, a.get(), b.get(), std::string(config::spaceName(type)) + " wall");
        EXPECT_FALSE(ref.ok) << config::spaceName(type) << " y " << y << " yaw " << yaw;
        // The same motion short of the wall is free, and costs the fast validator few checks.
        planning::setPose(*p.ctx, {-2.5, y, 1.0, 0, 0, yaw}, b.get());
        const Outcome free = expectSame(p, a.get(), b.get(), std::string(config::spaceName(type)) + " short");
        EXPECT_TRUE(free.ok) << config::spaceName(type);
      }
    }
    EXPECT_LT(p.fast->stats().checks * 3, p.ctx->motion->stats().checks) << config::spaceName(type);
  }
}

// Ground (z 0..0.1) under the whole map and a wall one voxel thick at x 0..0.1; the box at z 0.35
// spans z 0.15..0.55, so its bounding sphere reaches the ground everywhere (no sphere clearance) and
// the planar clearance still skips: the voxel checker's own, the same answers.
TEST(FastMotionValidator, ThePlanarClearanceSkipsOverGroundAndStopsAtAWall) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  testing::TempDir dir;
  const env::Map map = syntheticMap(
      [](octomap::OcTree& t) {
        testing::fillBox(t, -5, -5, 0, 5, 5, 0.1);
        testing::fillBox(t, 0.0, -5, 0.1, 0.1, 5, 2);
      },
      dir, "ground_wall.bt");
  const core::BoxSize box{0.6, 0.4, 0.4};
  const collision::VoxelChecker voxel(map, box);
  config::BenchmarkConfig cfg = smallConfig(box);
  cfg.robotZ = 0.35;
  EXPECT_EQ(voxel.clearance({-3, 0, 0.35, 0, 0, 0}), 0.0);
  EXPECT_GT(voxel.planarClearance({-3, 0, 0.35, 0, 0, 0}), 2.0);
  for (SpaceType type : {SpaceType::SE2, SpaceType::Dubins, SpaceType::Reeds}) {
    const Pair p = makePair(type, cfg, voxel, map.resolution());
    ob::ScopedState<> a(p.ctx->space), b(p.ctx->space);
    for (double y : {-3.0, 0.0, 0.37, 2.5}) {
      for (double yaw : {0.0, 0.3, -0.7}) {
        planning::setPose(*p.ctx, {-3, y, 0.35, 0, 0, yaw}, a.get());
        planning::setPose(*p.ctx, {3, y + 0.5, 0.35, 0, 0, yaw}, b.get());
        const Outcome ref = expectSame(p, a.get(), b.get(), std::string(config::spaceName(type)) + " wall");
        EXPECT_FALSE(ref.ok) << config::spaceName(type) << " y " << y << " yaw " << yaw;
        planning::setPose(*p.ctx, {-3 + 1.5 * std::cos(yaw), y + 1.5 * std::sin(yaw), 0.35, 0, 0, yaw},
                          b.get());
        const Outcome free = expectSame(p, a.get(), b.get(), std::string(config::spaceName(type)) + " short");
        EXPECT_TRUE(free.ok) << config::spaceName(type);
      }
    }
    EXPECT_LT(p.fast->stats().checks * 5, p.ctx->motion->stats().checks) << config::spaceName(type);
  }
}

TEST(FastMotionValidator, EveryOptionGivesTheSameAnswers) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  auto loaded = env::loadMap(std::filesystem::path(VOXBENCH_ASSETS_DIR) / "maps" / "vox_nav_botanbot_f.bt");
  ASSERT_TRUE(loaded.ok()) << loaded.error().describe();
  const env::Map& map = loaded.value();
  const core::BoxSize box{1.0, 0.7, 0.5};
  const collision::VoxelChecker voxel(map, box);
  const testing::ExactClearanceChecker exact(map, voxel);
  const config::BenchmarkConfig cfg = mapConfig(map, box, 0.45);
  for (SpaceType type : {SpaceType::SE2, SpaceType::Reeds}) {
    for (int bits = 0; bits < 8; ++bits) {
      planning::FastMotionValidator::Options o;
      o.clearance = (bits & 1) != 0;
      o.bisect = (bits & 2) != 0;
      o.curveOnce = (bits & 4) != 0;
      const Pair p = makePair(type, cfg, exact, map.resolution(), o);
      const auto motions = planning::sampleMotions(*p.ctx, map, 400, 5.0, 5 + bits);
      ob::ScopedState<> a(p.ctx->space), b(p.ctx->space);
      for (std::size_t i = 0; i < motions.size(); ++i) {
        planning::setPose(*p.ctx, motions[i].from, a.get());
        planning::setPose(*p.ctx, motions[i].to, b.get());
        (void)expectSame(p, a.get(), b.get(),
                         "options " + std::to_string(bits) + " motion " + std::to_string(i));
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
}

TEST(FastMotionValidator, MakeContextChoosesByChecker) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  testing::TempDir dir;
  const env::Map map = syntheticMap([](octomap::OcTree&) {}, dir, "empty.bt");
  const core::BoxSize box{0.6, 0.4, 0.4};
  const collision::VoxelChecker voxel(map, box);
  const testing::ExactClearanceChecker other(map, voxel);
  const config::BenchmarkConfig cfg = smallConfig(box);
  auto fast = planning::makeContext(SpaceType::SE2, cfg, voxel, map.resolution());
  EXPECT_NE(dynamic_cast<const planning::FastMotionValidator*>(fast->motion.get()), nullptr);
  EXPECT_EQ(fast->si->getMotionValidator().get(), fast->motion.get());
  auto step = planning::makeContext(SpaceType::SE2, cfg, other, map.resolution());
  EXPECT_NE(dynamic_cast<const planning::ResolutionMotionValidator*>(step->motion.get()), nullptr);
  // On terrain a state's validity is the terrain checker's: the step-by-step validator, voxel or not.
  config::TerrainSettings ts;
  const core::Aabb& mb = map.bounds();
  const planning::TerrainModel terrain(
      env::ElevationMap::build(map.tree(), mb.min.x, mb.min.y, mb.max.x, mb.max.y), ts, box);
  auto onTerrain = planning::makeContext(SpaceType::SE2, cfg, voxel, map.resolution(), &terrain);
  EXPECT_NE(dynamic_cast<const planning::ResolutionMotionValidator*>(onTerrain->motion.get()), nullptr);
  // Its counts: one motion, its checks, all within the context's checks.
  ob::ScopedState<> a(step->space), b(step->space);
  planning::setPose(*step, {-2, 0, 1, 0, 0, 0}, a.get());
  planning::setPose(*step, {2, 0, 1, 0, 0, 0}, b.get());
  EXPECT_TRUE(step->motion->checkMotion(a.get(), b.get()));
  EXPECT_EQ(step->motionStats().motions, 1u);
  EXPECT_EQ(step->motionStats().checks, 40u);  // 4 m at 0.1 m
  EXPECT_EQ(step->checks(), 40u);
}

}  // namespace
}  // namespace voxbench
