#include "voxbench/bounds/lower_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include "free_grid.hpp"
#include "occupied_boxes.hpp"
#include "visibility.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::bounds {
namespace {
using config::SpaceType;

// Metres by which a cell must overlap a voxel before it counts: far above the checkers' rounding.
constexpr double kMargin = 1e-4;
// Halvings of the grid allowed when it has too many corners.
constexpr int kMaxCoarsening = 3;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double freeSpaceDistance(const config::BenchmarkConfig& config, SpaceType space, const core::Pose& a,
                         const core::Pose& b) {
  switch (space) {
    case SpaceType::SE3:
      return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
    case SpaceType::Dubins:
    case SpaceType::Reeds:
      return std::max(std::hypot(b.x - a.x, b.y - a.y), curveDistance(space, config.minTurningRadius, a, b));
    case SpaceType::SE2:
      break;
  }
  return std::hypot(b.x - a.x, b.y - a.y);
}

}  // namespace

double validatedMotionRadius(SpaceType space, double r, double slack, double turningRadius) {
  const double nearest = r - slack;  // inside the nearer checked state's disc
  if (slack <= 0 || slack >= r) return nearest;
  // Between two checked states on a straight segment, the disc of sqrt(r^2 - slack^2) lies inside
  // the union of theirs.
  const double between = std::sqrt(r * r - slack * slack);
  switch (space) {
    case SpaceType::SE2:
    case SpaceType::SE3:
      return between;
    case SpaceType::Dubins: {
      // A forward curve of curvature <= 1 / R and length L = 2 slack <= pi R has a chord of at
      // least 2 R sin(L / 2R) (Schur), so it stays within sqrt(slack^2 - (R sin(slack / R))^2) of it.
      if (!(turningRadius > 0) || 2 * slack > M_PI * turningRadius) return nearest;
      const double half = turningRadius * std::sin(slack / turningRadius);
      const double off = std::sqrt(std::max(0.0, slack * slack - half * half));
      return std::max(nearest, between - off);
    }
    case SpaceType::Reeds:
      break;  // a cusp can lie slack away from both checked states
  }
  return nearest;
}

double curveDistance(SpaceType space, double turningRadius, const core::Pose& a, const core::Pose& b) {
  std::shared_ptr<ompl::base::SE2StateSpace> s;
  if (space == SpaceType::Dubins) {
    s = std::make_shared<ompl::base::DubinsStateSpace>(turningRadius);
  } else {
    s = std::make_shared<ompl::base::ReedsSheppStateSpace>(turningRadius);
  }
  ompl::base::ScopedState<ompl::base::SE2StateSpace> from(s), to(s);
  from->setXY(a.x, a.y);
  from->setYaw(a.yaw);
  to->setXY(b.x, b.y);
  to->setYaw(b.yaw);
  return s->distance(from.get(), to.get());
}

struct Relaxation::Impl {
  const config::BenchmarkConfig* config = nullptr;
  SpaceType space = SpaceType::SE2;
  LowerBoundOptions options;
  std::string fallback;  // why there is no grid ("" when there is one)
  Grid grid;
  double radius = 0;
  double seconds = 0;
};

Relaxation::Relaxation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Relaxation::Relaxation(Relaxation&&) noexcept = default;
Relaxation& Relaxation::operator=(Relaxation&&) noexcept = default;
Relaxation::~Relaxation() = default;

double Relaxation::seconds() const noexcept {
  return impl_->seconds;
}

Relaxation prepareRelaxation(const env::Map& map, const config::BenchmarkConfig& config, SpaceType space,
                             const LowerBoundOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto r = std::make_unique<Relaxation::Impl>();
  r->config = &config;
  r->space = space;
  r->options = options;
  auto done = [&] {
    r->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return Relaxation(std::move(r));
  };
  if (config.groundModel == config::GroundModel::Terrain) {
    r->fallback = "terrain ground model";
    return done();
  }
  const core::BoxSize& box = config.robotBody;
  const bool planar = config::isPlanar(space);
  const double slack = std::max(0.0, options.motionSlack);
  const double radius =
      validatedMotionRadius(space, (planar ? std::min(box.x, box.y) : std::min({box.x, box.y, box.z})) / 2,
                            slack, config.minTurningRadius);
  r->radius = radius;
  double cell = options.cellSize > 0 ? options.cellSize : map.resolution() / 2;
  const config::Bounds& b = config.bounds;
  // Checked states lie in the bounds. SE2's and SE3's centres move straight between them, so they
  // stay in the (convex) bounds; a curve's centre is within `slack` of a checked state.
  const double grow = space == SpaceType::SE2 || space == SpaceType::SE3 ? 0.0 : slack;
  const double xmin = b.minx - grow, xmax = b.maxx + grow, ymin = b.miny - grow, ymax = b.maxy + grow;
  const double zlo = planar ? config.robotZ - box.z / 2 : b.minz - grow;
  const double zhi = planar ? config.robotZ + box.z / 2 : b.maxz + grow;
  // A large domain takes coarser cells (blocking fewer of them), while they stay below the radius.
  double cells = gridCells(xmin, xmax, ymin, ymax, cell);
  while (cells > static_cast<double>(options.maxCells) && 2 * cell < radius) {
    cell *= 2;
    cells = gridCells(xmin, xmax, ymin, ymax, cell);
  }
  if (!(cells <= static_cast<double>(options.maxCells))) {
    r->fallback = "a grid of " + fmt("%.0f", cells) + " cells of " + fmt("%g", cell) + " m exceeds " +
                  std::to_string(options.maxCells) + " cells (too large for memory)";
    return done();
  }
  r->grid = makeGrid(xmin, xmax, ymin, ymax, cell);
  const double reach = std::max(0.0, radius);
  const core::Aabb region{{xmin - reach, ymin - reach, planar ? zlo : zlo - reach},
                          {xmax + reach, ymax + reach, planar ? zhi : zhi + reach}};
  const std::vector<Box> boxes =
      map.hasTree() ? occupiedBoxes(map.tree(), region) : occupiedBoxes(*map.heldLeaves(), region);
  if (planar) {
    blockCylinder(r->grid, boxes, radius, zlo, zhi, kMargin);
  } else if (!blockBallColumns(r->grid, boxes, radius, zlo, zhi, kMargin, options.maxIntervals)) {
    r->grid = Grid{};
    r->fallback = "the ball's height intervals exceed " + std::to_string(options.maxIntervals) +
                  " entries (too large for memory)";
  }
  return done();
}

LowerBound computeLowerBound(const Relaxation& relaxation, const core::Pose& start, const core::Pose& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  const Relaxation::Impl& r = *relaxation.impl_;
  const config::BenchmarkConfig& config = *r.config;
  const SpaceType space = r.space;
  const LowerBoundOptions& options = r.options;
  const double tol = config.goalTolerance;
  LowerBound out;
  out.freeSpaceMetres = freeSpaceDistance(config, space, start, goal);
  const std::string freeName =
      space == SpaceType::Dubins || space == SpaceType::Reeds ? "curve" : "euclidean";
  auto finish = [&](LowerBound b) {
    b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
  };
  auto fallback = [&](const std::string& why) {
    out.fallback = true;
    out.metres = std::max(0.0, out.freeSpaceMetres - tol);
    out.method = "fallback " + freeName + ": " + why;
    return finish(out);
  };
  if (!r.fallback.empty()) return fallback(r.fallback);
  const bool planar = config::isPlanar(space);
  const double radius = r.radius;
  Grid grid = r.grid;
  std::string notes;
  // A valid start's cell is never blocked; free it anyway should the checker disagree.
  {
    // A start on the grid's far edge (the bounds' maximum) lies in the last cell.
    const int si = std::min(static_cast<int>(std::floor(grid.gx(start.x))), grid.nx - 1),
              sj = std::min(static_cast<int>(std::floor(grid.gy(start.y))), grid.ny - 1);
    if (grid.isBlocked(si, sj)) {
      notes += " start-cell-freed";
      if (si >= 0 && sj >= 0 && si < grid.nx && sj < grid.ny) grid.set(si, sj, false);
    }
  }
  // The path ends within the goal tolerance: the disc around the goal is free, and the straight
  // step from the path's end to the goal (at most `tol`) is subtracted below.
  freeDisc(grid, goal.x, goal.y, tol);

  PathResult path;
  int halvings = 0;
  for (;; ++halvings) {
    path = shortestPath(grid, grid.gx(start.x), grid.gy(start.y), grid.gx(goal.x), grid.gy(goal.y),
                        options.maxCorners, options.maxWork);
    if (!path.tooManyCorners) break;
    if (halvings == kMaxCoarsening) {
      return fallback(std::to_string(path.corners) + " corners at " + fmt("%g", grid.cell) +
                      " m cells exceed " + std::to_string(options.maxCorners));
    }
    grid = coarsen(grid);
  }
  if (path.overBudget) {
    return fallback("the visibility search exceeded its work limit (" + fmt("%.3g", options.maxWork) +
                    " cells) with " + std::to_string(path.corners) + " corners");
  }
  if (!std::isfinite(path.length)) {
    return fallback("the goal is unreachable in the relaxation (" + std::to_string(grid.blockedCount()) +
                    " blocked cells): the checker and the bound disagree");
  }
  const double planarMetres = std::max(0.0, path.length * grid.cell - tol);
  double metres = planarMetres;
  if (!planar) {
    // A 3D path is at least as long as sqrt(horizontal^2 + vertical^2) of its travel.
    const double vertical = std::max(0.0, std::abs(goal.z - start.z) - tol);
    metres = std::max(std::hypot(planarMetres, vertical), out.freeSpaceMetres - tol);
  } else {
    metres = std::max(metres, out.freeSpaceMetres - tol);
  }
  out.metres = std::max(0.0, metres);
  out.method =
      std::string("visibility ") + (planar ? "disc" : "ball-column") + " r=" + fmt("%.3g", radius) +
      " cell=" + fmt("%.3g", grid.cell) +
      (path.expansions == 0 ? std::string(" line-of-sight") : " corners=" + std::to_string(path.corners)) +
      (halvings > 0 ? " coarsened=" + std::to_string(halvings) : "") + notes;
  return finish(out);
}

LowerBound computeLowerBound(const env::Map& map, const config::BenchmarkConfig& config, SpaceType space,
                             const core::Pose& start, const core::Pose& goal,
                             const LowerBoundOptions& options) {
  const Relaxation relaxation = prepareRelaxation(map, config, space, options);
  LowerBound b = computeLowerBound(relaxation, start, goal);
  b.seconds += relaxation.seconds();
  return b;
}

}  // namespace voxbench::bounds
