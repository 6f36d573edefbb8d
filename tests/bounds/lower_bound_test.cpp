// The lower bound on hand-built maps whose optimum is known, its conservative inflation against
// the collision checker, and its fallbacks.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "free_grid.hpp"
#include "occupied_boxes.hpp"
#include "visibility.hpp"
#include "voxbench/bounds/lower_bound.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::bounds {
namespace {
using config::SpaceType;

struct P {
  double x, y;
};

// Free space over [-10, 10]^2 x [0, 2] at `res`, plus the occupied boxes given.
env::Map makeMap(double res, const std::vector<Box>& occupied) {
  auto tree = std::make_shared<octomap::OcTree>(res);
  for (double x = -10 + res / 2; x < 10; x += res)
    for (double y = -10 + res / 2; y < 10; y += res)
      for (double z = res / 2; z < 2; z += res)
        tree->updateNode(octomap::point3d(float(x), float(y), float(z)), false);
  for (const Box& b : occupied) {
    for (double x = b.x0 + res / 2; x < b.x1; x += res)
      for (double y = b.y0 + res / 2; y < b.y1; y += res)
        for (double z = b.z0 + res / 2; z < b.z1; z += res)
          tree->updateNode(octomap::point3d(float(x), float(y), float(z)), true);
  }
  tree->updateInnerOccupancy();
  return env::Map(tree, "synthetic.bt", "OcTree");
}

config::BenchmarkConfig planarConfig(double side) {
  config::BenchmarkConfig c;
  c.bounds = {-10, 10, -10, 10, 0.3, 1.7};
  c.robotBody = {side, side, 0.5};
  c.robotZ = 0.5;
  c.goalTolerance = 0.0;
  return c;
}

double cross(P o, P a, P b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The length of the shortest path from s to t around the convex set conv(points) (s leftmost, t
// rightmost): the shorter of the two chains of the convex hull of {s, t} and the points.
double aroundConvex(P s, P t, std::vector<P> pts, bool upperOnly) {
  pts.push_back(s);
  pts.push_back(t);
  std::sort(pts.begin(), pts.end(), [](P a, P b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  auto chain = [&](bool upper) {
    std::vector<P> h;
    for (const P& p : pts) {
      while (h.size() >= 2 &&
             (upper ? cross(h[h.size() - 2], h.back(), p) >= 0 : cross(h[h.size() - 2], h.back(), p) <= 0))
        h.pop_back();
      h.push_back(p);
    }
    double len = 0;
    for (std::size_t k = 1; k < h.size(); ++k) len += std::hypot(h[k].x - h[k - 1].x, h[k].y - h[k - 1].y);
    return len;
  };
  return upperOnly ? chain(true) : std::min(chain(true), chain(false));
}

// Boundary points of the rectangle [x0, x1] x [y0, y1] grown by a disc of `rho`.
std::vector<P> roundedRectangle(double x0, double y0, double x1, double y1, double rho) {
  std::vector<P> out;
  const P corners[4] = {{x1, y1}, {x0, y1}, {x0, y0}, {x1, y0}};
  for (int q = 0; q < 4; ++q) {
    for (int k = 0; k <= 2000; ++k) {
      const double a = (q + k / 2000.0) * M_PI / 2;
      out.push_back({corners[q].x + rho * std::cos(a), corners[q].y + rho * std::sin(a)});
    }
  }
  return out;
}

// The radius below which the relaxation blocks every point: a point within r - 2 half-diagonals -
// margin of a voxel lies in a cell whose centre is within r - half-diagonal - margin of it.
double surelyBlockedRadius(double r, double cell) {
  return r - 2 * cell * std::sqrt(0.5) - 1e-4;
}

TEST(LowerBound, OnAnEmptyMapIsTheStraightLine) {
  const env::Map map = makeMap(0.2, {});
  config::BenchmarkConfig c = planarConfig(0.6);
  const core::Pose s{-7.3, -2.1, 0.5, 0, 0, 0.4}, g{6.2, 5.9, 0.5, 0, 0, -1.0};
  const LowerBound se2 = computeLowerBound(map, c, SpaceType::SE2, s, g);
  EXPECT_FALSE(se2.fallback) << se2.method;
  EXPECT_NEAR(se2.metres, std::hypot(g.x - s.x, g.y - s.y), 1e-9);
  core::Pose s3 = s, g3 = g;
  s3.z = 0.4;
  g3.z = 1.5;
  const LowerBound se3 = computeLowerBound(map, c, SpaceType::SE3, s3, g3);
  EXPECT_FALSE(se3.fallback) << se3.method;
  EXPECT_NEAR(se3.metres, std::sqrt(std::pow(g.x - s.x, 2) + std::pow(g.y - s.y, 2) + 1.1 * 1.1), 1e-9);
  // The goal tolerance comes off: a path may stop that far short of the goal.
  c.goalTolerance = 0.25;
  EXPECT_NEAR(computeLowerBound(map, c, SpaceType::SE2, s, g).metres, std::hypot(g.x - s.x, g.y - s.y) - 0.25,
              1e-9);
}

TEST(LowerBound, AroundAWallGoesThroughItsGapAndIsBracketedByTheDiscOptimum) {
  // A wall across x = 0 from the bottom of the bounds to y = 6: the gap is y 6..10.
  const double res = 0.1;
  const env::Map map = makeMap(res, {{-0.2, -10, 0, 0.2, 6, 2}});
  const config::BenchmarkConfig c = planarConfig(0.6);
  const core::Pose s{-5, 0, 0.5, 0, 0, 0}, g{5, 0, 0.5, 0, 0, 0};
  const LowerBound lb = computeLowerBound(map, c, SpaceType::SE2, s, g);
  ASSERT_FALSE(lb.fallback) << lb.method;
  const double r = 0.3;
  const double optimum =
      aroundConvex({-5, 0}, {5, 0}, roundedRectangle(-0.2, -10, 0.2, 6, r * (1 + 1e-4)), true);
  const double floor = aroundConvex(
      {-5, 0}, {5, 0}, roundedRectangle(-0.2, -10, 0.2, 6, surelyBlockedRadius(r, res / 2)), true);
  EXPECT_LE(lb.metres, optimum);
  EXPECT_GE(lb.metres, floor - 1e-9);
  EXPECT_GT(lb.metres, 14.0);  // far above the straight line (10 m): the wall is not crossed
  EXPECT_GT(lb.metres, 0.995 * optimum) << lb.method;
}

TEST(LowerBound, ANarrowGapTheDiscCannotPassIsClosed) {
  const double res = 0.1;
  // A full wall with a 0.4 m gap at y -0.2..0.2 (the disc is 0.6 m wide) and a 1.2 m gap at y 4.4..5.6.
  const env::Map map =
      makeMap(res, {{-0.2, -10, 0, 0.2, -0.2, 2}, {-0.2, 0.2, 0, 0.2, 4.4, 2}, {-0.2, 5.6, 0, 0.2, 10, 2}});
  const config::BenchmarkConfig c = planarConfig(0.6);
  const core::Pose s{-3, 0, 0.5, 0, 0, 0}, g{3, 0, 0.5, 0, 0, 0};
  const LowerBound lb = computeLowerBound(map, c, SpaceType::SE2, s, g);
  ASSERT_FALSE(lb.fallback) << lb.method;
  // Through the wide gap: at least the point path through its near corner, and no more than the
  // path through the gap's middle.
  const double viaMiddle = 2 * std::hypot(3.0, 5.0);
  const double viaCorner = 2 * std::hypot(3.0, 4.4 - surelyBlockedRadius(0.3, res / 2));
  EXPECT_GE(lb.metres, viaCorner - 1e-9);
  EXPECT_LE(lb.metres, viaMiddle);
}

TEST(LowerBound, AroundAPillarIsBracketedByTheDiscOptimum) {
  const double res = 0.1;
  const env::Map map = makeMap(res, {{-0.5, -0.5, 0, 0.5, 0.5, 2}});
  const config::BenchmarkConfig c = planarConfig(0.8);
  const core::Pose s{-4, 0, 0.5, 0, 0, 0}, g{4, 0, 0.5, 0, 0, 0};
  for (double cell : {0.05, 0.1}) {
    LowerBoundOptions o;
    o.cellSize = cell;
    const LowerBound lb = computeLowerBound(map, c, SpaceType::SE2, s, g, o);
    ASSERT_FALSE(lb.fallback) << lb.method;
    const double r = 0.4;
    const double optimum =
        aroundConvex({-4, 0}, {4, 0}, roundedRectangle(-0.5, -0.5, 0.5, 0.5, r * (1 + 1e-4)), false);
    const double floor = aroundConvex(
        {-4, 0}, {4, 0}, roundedRectangle(-0.5, -0.5, 0.5, 0.5, surelyBlockedRadius(r, cell)), false);
    EXPECT_LE(lb.metres, optimum) << "cell " << cell;
    EXPECT_GE(lb.metres, floor - 1e-9) << "cell " << cell;
    EXPECT_GT(lb.metres, 8.05) << "cell " << cell;  // the pillar is not crossed
  }
  // Seen from a corner the pillar does not block the line.
  EXPECT_NEAR(computeLowerBound(map, c, SpaceType::SE2, {-4, 3, 0.5, 0, 0, 0}, {4, 3, 0.5, 0, 0, 0}).metres,
              8.0, 1e-9);
}

TEST(LowerBound, OneRelaxationServesEveryProblemOfASpaceWithTheSameAnswers) {
  const env::Map map = makeMap(0.1, {{-0.5, -0.5, 0, 0.5, 0.5, 2}, {2, -3, 0, 2.4, 3, 2}});
  const config::BenchmarkConfig c = planarConfig(0.8);
  for (SpaceType space : {SpaceType::SE2, SpaceType::SE3, SpaceType::Reeds}) {
    const Relaxation shared = prepareRelaxation(map, c, space);
    for (const auto& [s, g] : std::vector<std::pair<core::Pose, core::Pose>>{
             {{-4, 0, 0.5, 0, 0, 0}, {4, 0, 0.5, 0, 0, 0}}, {{-3, 2, 0.5, 0, 0, 1}, {5, -1, 0.5, 0, 0, 2}}}) {
      const LowerBound a = computeLowerBound(shared, s, g), b = computeLowerBound(map, c, space, s, g);
      EXPECT_EQ(a.metres, b.metres);
      EXPECT_EQ(a.method, b.method);
      EXPECT_GT(a.metres, std::hypot(g.x - s.x, g.y - s.y)) << "the obstacles lengthen each problem";
    }
  }
}

TEST(LowerBound, TheMotionSlackShrinksTheDisc) {
  const env::Map map = makeMap(0.1, {{-0.5, -0.5, 0, 0.5, 0.5, 2}});
  const config::BenchmarkConfig c = planarConfig(0.8);
  const core::Pose s{-4, 0, 0.5, 0, 0, 0}, g{4, 0, 0.5, 0, 0, 0};
  LowerBoundOptions tight, slack;
  slack.motionSlack = 0.2;
  const double se2 = computeLowerBound(map, c, SpaceType::SE2, s, g, slack).metres;
  EXPECT_LT(se2, computeLowerBound(map, c, SpaceType::SE2, s, g, tight).metres);
  // REEDS keeps r - slack (a cusp), a smaller disc than SE2's sqrt(r^2 - slack^2).
  EXPECT_LT(computeLowerBound(map, c, SpaceType::Reeds, s, g, slack).metres, se2);
}

// Every point of a validated motion lies between two checked states at most 2 * slack of travel
// apart; the disc (ball) of validatedMotionRadius() around it lies inside their two discs (balls).
TEST(LowerBound, TheDiscAroundAPointBetweenCheckedStatesLiesInsideTheirDiscs) {
  const double r = 0.25, slack = 0.05, turning = 1.5;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1), angle(-M_PI, M_PI);
  auto unit3 = [&] {
    const double z = 2 * u(rng) - 1, a = angle(rng), s = std::sqrt(1 - z * z);
    return std::array<double, 3>{s * std::cos(a), s * std::sin(a), z};
  };
  auto dist3 = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  };
  // Straight motions (SE2 in the plane, SE3 in space): the ball's surface around any point of the
  // segment, the tightest case included (the midpoint of a 2 * slack segment, perpendicular).
  const double straight = validatedMotionRadius(SpaceType::SE3, r, slack, turning);
  EXPECT_EQ(straight, validatedMotionRadius(SpaceType::SE2, r, slack, turning));
  EXPECT_GT(straight, r - slack + 0.04);
  for (int n = 0; n < 200000; ++n) {
    const auto d = unit3(), e = unit3();
    const double len = n % 4 == 0 ? 2 * slack : 2 * slack * u(rng), t = n % 4 == 0 ? 0.5 : u(rng);
    const std::array<double, 3> s1{0, 0, 0}, s2{len * d[0], len * d[1], len * d[2]};
    const std::array<double, 3> p{t * s2[0], t * s2[1], t * s2[2]};
    const std::array<double, 3> q{p[0] + straight * e[0], p[1] + straight * e[1], p[2] + straight * e[2]};
    ASSERT_LE(std::min(dist3(q, s1), dist3(q, s2)), r + 1e-12) << n;
  }
  {  // 1% more and the midpoint's perpendicular point leaves both balls.
    const std::array<double, 3> s1{-slack, 0, 0}, s2{slack, 0, 0}, q{0, 1.01 * straight, 0};
    EXPECT_GT(std::min(dist3(q, s1), dist3(q, s2)), r);
  }
  // DUBINS: forward curves of two pieces of curvature at most 1 / turning, 2 * slack long at most.
  const double dubins = validatedMotionRadius(SpaceType::Dubins, r, slack, turning);
  EXPECT_GT(dubins, r - slack + 0.04);
  EXPECT_LT(dubins, straight);
  auto along = [&](double k1, double l1, double k2, double s) {  // the point at arc length s
    double x = 0, y = 0, h = 0;
    auto arc = [&](double k, double ds) {  // exact for constant curvature k
      if (std::abs(k) < 1e-12) {
        x += ds * std::cos(h);
        y += ds * std::sin(h);
      } else {
        x += (std::sin(h + k * ds) - std::sin(h)) / k;
        y -= (std::cos(h + k * ds) - std::cos(h)) / k;
      }
      h += k * ds;
    };
    arc(k1, std::min(s, l1));
    if (s > l1) arc(k2, s - l1);
    return std::array<double, 3>{x, y, 0};
  };
  for (int n = 0; n < 20000; ++n) {
    const double k1 = (2 * u(rng) - 1) / turning, k2 = n % 2 ? k1 : (2 * u(rng) - 1) / turning;
    const double len = n % 3 == 0 ? 2 * slack : 2 * slack * u(rng), l1 = len * u(rng);
    const auto s2 = along(k1, l1, k2, len), p = along(k1, l1, k2, len * u(rng));
    const double a = angle(rng);
    const std::array<double, 3> q{p[0] + dubins * std::cos(a), p[1] + dubins * std::sin(a), 0};
    ASSERT_LE(std::min(dist3(q, {0, 0, 0}), dist3(q, s2)), r + 1e-9) << n;
  }
  // REEDS: at a cusp both checked states can lie slack behind the point, so only r - slack holds.
  EXPECT_EQ(validatedMotionRadius(SpaceType::Reeds, r, slack, turning), r - slack);
  {
    const std::array<double, 3> s{-slack, 0, 0}, q{straight, 0, 0};
    EXPECT_GT(dist3(q, s), r) << "the straight radius would be unsound at a cusp";
  }
}

TEST(LowerBound, InSe3ABallFliesOverALowObstacleButNotThroughATallOne) {
  const double res = 0.1;
  config::BenchmarkConfig c = planarConfig(0.6);
  c.bounds.minz = 0.3;
  c.bounds.maxz = 1.7;
  const core::Pose s{-4, 0, 0.5, 0, 0, 0}, g{4, 0, 0.5, 0, 0, 0};
  // A 1 m pillar: the box flies over it (z up to 1.7), so the column is not blocked.
  const env::Map low = makeMap(res, {{-0.5, -0.5, 0, 0.5, 0.5, 1.0}});
  EXPECT_NEAR(computeLowerBound(low, c, SpaceType::SE3, s, g).metres, 8.0, 1e-9);
  // A pillar through every height: the ball goes around it.
  const env::Map tall = makeMap(res, {{-0.5, -0.5, 0, 0.5, 0.5, 2}});
  const LowerBound lb = computeLowerBound(tall, c, SpaceType::SE3, s, g);
  ASSERT_FALSE(lb.fallback) << lb.method;
  const double optimum =
      aroundConvex({-4, 0}, {4, 0}, roundedRectangle(-0.5, -0.5, 0.5, 0.5, 0.3 * (1 + 1e-4)), false);
  EXPECT_GT(lb.metres, 8.05);
  EXPECT_LE(lb.metres, optimum);
}

TEST(LowerBound, DubinsAndReedsTakeAtLeastTheFreeCurve) {
  const env::Map map = makeMap(0.2, {});
  config::BenchmarkConfig c = planarConfig(0.6);
  c.minTurningRadius = 2.0;
  // Facing away from each other: the curve is much longer than the 3 m line.
  const core::Pose s{0, 0, 0.5, 0, 0, M_PI}, g{3, 0, 0.5, 0, 0, 0};
  for (SpaceType space : {SpaceType::Dubins, SpaceType::Reeds}) {
    const LowerBound lb = computeLowerBound(map, c, space, s, g);
    EXPECT_NEAR(lb.metres, curveDistance(space, 2.0, s, g), 1e-9);
    EXPECT_GT(lb.metres, 3.0 + 2.0);
  }
}

TEST(LowerBound, TooLargeForMemoryFallsBackToTheStraightLineAndSaysSo) {
  const env::Map map = makeMap(0.2, {{-0.2, -10, 0, 0.2, 6, 2}});
  config::BenchmarkConfig c = planarConfig(0.6);
  c.goalTolerance = 0.2;
  LowerBoundOptions o;
  o.maxCells = 1000;
  const LowerBound lb =
      computeLowerBound(map, c, SpaceType::SE2, {-5, 0, 0.5, 0, 0, 0}, {5, 0, 0.5, 0, 0, 0}, o);
  EXPECT_TRUE(lb.fallback);
  EXPECT_NE(lb.method.find("fallback euclidean"), std::string::npos) << lb.method;
  EXPECT_NE(lb.method.find("too large for memory"), std::string::npos) << lb.method;
  EXPECT_NEAR(lb.metres, 10.0 - 0.2, 1e-12);
  c.groundModel = config::GroundModel::Terrain;
  const LowerBound terrain =
      computeLowerBound(map, c, SpaceType::SE2, {-5, 0, 0.5, 0, 0, 0}, {5, 0, 0.5, 0, 0, 0});
  EXPECT_NE(terrain.method.find("terrain"), std::string::npos) << terrain.method;
  EXPECT_TRUE(terrain.fallback);
  // SE3's height intervals have their own limit.
  LowerBoundOptions fewIntervals;
  fewIntervals.maxIntervals = 10;
  c.groundModel = config::GroundModel::FixedZ;
  const LowerBound se3 =
      computeLowerBound(map, c, SpaceType::SE3, {-5, 0, 0.5, 0, 0, 0}, {5, 0, 1.0, 0, 0, 0}, fewIntervals);
  EXPECT_NE(se3.method.find("too large for memory"), std::string::npos) << se3.method;
  EXPECT_NEAR(se3.metres, std::hypot(10.0, 0.5) - 0.2, 1e-12);
}

TEST(LowerBound, TooManyCornersCoarsensTheGridAndStaysSound) {
  const env::Map map = makeMap(0.1, {{-0.5, -0.5, 0, 0.5, 0.5, 2}});
  const config::BenchmarkConfig c = planarConfig(0.8);
  const core::Pose s{-4, 0, 0.5, 0, 0, 0}, g{4, 0, 0.5, 0, 0, 0};
  LowerBoundOptions few;
  few.maxCorners = 8;  // the rounded pillar at 0.05 m has more
  const LowerBound coarse = computeLowerBound(map, c, SpaceType::SE2, s, g, few);
  const LowerBound fine = computeLowerBound(map, c, SpaceType::SE2, s, g);
  EXPECT_NE(coarse.method.find("coarsened"), std::string::npos) << coarse.method;
  EXPECT_LE(coarse.metres, fine.metres + 1e-9);
}

// The bound sees the voxels the checkers see: none below an inner node marked free.
TEST(OccupiedBoxes, SkipTheChildrenOfAFreeInnerNodeAsFclDoes) {
  const env::Map map = makeMap(0.2, {{-0.2, -2, 0, 0.2, 2, 2}});
  const core::Aabb all{{-20, -20, -20}, {20, 20, 20}};
  const std::size_t seen = occupiedBoxes(map.tree(), all).size();
  EXPECT_GT(seen, 0u);
  octomap::OcTree stale(map.tree());
  for (auto it = stale.begin_tree(), end = stale.end_tree(); it != end; ++it) {
    if (!it.isLeaf()) it->setLogOdds(-2.0f);
  }
  EXPECT_EQ(occupiedBoxes(stale, all).size(), 0u);
  stale.updateInnerOccupancy();
  EXPECT_EQ(occupiedBoxes(stale, all).size(), seen);
  double volume = 0;
  for (const Box& b : occupiedBoxes(map.tree(), all)) volume += (b.x1 - b.x0) * (b.y1 - b.y0) * (b.z1 - b.z0);
  EXPECT_NEAR(volume, 0.4 * 4 * 2, 1e-6) << "each occupied voxel once, pruned leaves whole";
}

// Line of sight through the union of free cells: along a grid line with both sides blocked is
// blocked; through a pinch (two diagonal cells blocked) is free; into a blocked cell is blocked.
TEST(LineOfSight, FollowsTheUnionOfFreeCells) {
  Grid g = makeGrid(0, 4, 0, 4, 1);
  g.set(1, 1, true);
  g.set(2, 1, true);  // a wall of two cells along y = 1..2
  double work = 0;
  EXPECT_FALSE(lineOfSight(g, 1.5, 0.5, 1.5, 3.5, work));  // through the wall
  EXPECT_TRUE(lineOfSight(g, 0.5, 1.0, 3.5, 1.0, work));   // along its lower face
  EXPECT_FALSE(lineOfSight(g, 2.0, 0.5, 2.0, 2.5, work));  // along the grid line between its two cells
  Grid pinch = makeGrid(0, 2, 0, 2, 1);
  pinch.set(1, 1, true);
  pinch.set(0, 0, true);
  EXPECT_TRUE(lineOfSight(pinch, 0.5, 1.5, 1.5, 0.5, work));   // NW to SE through the shared corner
  EXPECT_FALSE(lineOfSight(pinch, 0.6, 0.4, 1.4, 1.6, work));  // SW to NE: through blocked cells
  EXPECT_FALSE(lineOfSight(pinch, 0.5, 1.5, 2.5, 1.5, work));  // leaves the grid
  EXPECT_GT(work, 0);
}

// Every blocked cell of the bundled map's relaxation is one where the robot box collides at any
// point of the cell and any yaw (planar), or any height and orientation (SE3), per the FCL checker.
TEST(Inflation, BlocksOnlyCellsWhereTheBoxAlwaysCollides) {
  auto loaded = env::loadMap(VOXBENCH_ASSETS_DIR "/maps/vox_nav_botanbot_f.bt");
  ASSERT_TRUE(loaded) << loaded.error().message;
  const env::Map& map = loaded.value();
  const core::BoxSize box{1.0, 0.7, 0.5};
  auto checker = collision::makeChecker("fcl", map, box);
  ASSERT_TRUE(checker);
  const double cell = map.resolution() / 2, zc = 0.45;
  Grid planar = makeGrid(-12, 24, -26, 3, cell);
  const core::Aabb region{{-13, -27, 0.2}, {25, 4, 0.7}};
  blockCylinder(planar, occupiedBoxes(map.tree(), region), 0.35, zc - 0.25, zc + 0.25, 1e-4);
  Grid columns = makeGrid(-12, 24, -26, 3, cell);
  const core::Aabb tall{{-13, -27, 0.35 - 0.25}, {25, 4, 1.2 + 0.25}};
  ASSERT_TRUE(blockBallColumns(columns, occupiedBoxes(map.tree(), tall), 0.25, 0.35, 1.2, 1e-4, 1u << 26));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1), angle(-M_PI, M_PI);
  int planarTested = 0, columnsTested = 0;
  for (const Grid* g : {&planar, &columns}) {
    std::vector<std::size_t> blocked;
    for (std::size_t k = 0; k < g->blocked.size(); ++k)
      if (g->blocked[k]) blocked.push_back(k);
    ASSERT_GT(blocked.size(), 100u);  // the plant rows are in the relaxation
    std::shuffle(blocked.begin(), blocked.end(), rng);
    for (std::size_t n = 0; n < std::min<std::size_t>(blocked.size(), 1500); ++n) {
      const std::size_t k = blocked[n];
      const int i = static_cast<int>(k % static_cast<std::size_t>(g->nx)),
                j = static_cast<int>(k / static_cast<std::size_t>(g->nx));
      core::Pose p;
      p.x = g->x0 + (i + u(rng)) * g->cell;
      p.y = g->y0 + (j + u(rng)) * g->cell;
      p.yaw = angle(rng);
      if (g == &planar) {
        p.z = zc;
        ++planarTested;
      } else {
        p.z = 0.35 + u(rng) * (1.2 - 0.35);
        p.roll = angle(rng);
        p.pitch = angle(rng) / 2;
        ++columnsTested;
      }
      ASSERT_TRUE(checker.value()->collides(p))
          << "cell " << i << "," << j << " at " << p.x << " " << p.y << " " << p.z;
    }
  }
  EXPECT_GT(planarTested, 0);
  EXPECT_GT(columnsTested, 0);
}

// A map loaded without its tree (the voxel checker's runs) gives the walk's cubes, in its order.
TEST(OccupiedBoxes, FromTheLeavesAreTheTreeWalksOwn) {
  const std::filesystem::path path =
      std::filesystem::path(VOXBENCH_ASSETS_DIR) / "maps/forest_gen_forest0.bt";
  auto tree = env::loadMap(path);
  env::LoadOptions leavesOnly;
  leavesOnly.keepTree = false;
  auto leaves = env::loadMap(path, leavesOnly);
  ASSERT_TRUE(tree.ok() && leaves.ok());
  for (const core::Aabb region : {core::Aabb{{-1.03, -2.21, 0.4}, {2.57, 1.19, 1.33}}, tree->bounds()}) {
    const auto a = bounds::occupiedBoxes(tree->tree(), region);
    const auto b = bounds::occupiedBoxes(*leaves->heldLeaves(), region);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_GT(a.size(), 10u);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(a[i].x0 == b[i].x0 && a[i].y0 == b[i].y0 && a[i].z0 == b[i].z0 && a[i].x1 == b[i].x1 &&
                  a[i].y1 == b[i].y1 && a[i].z1 == b[i].z1)
          << i;
    }
  }
}

}  // namespace
}  // namespace voxbench::bounds
