#pragma once
// voxbench::bounds: a certified lower bound on the optimal path length of a planning problem.
//
// Index:
//   LowerBoundOptions   - grid cell size, the motion validator's slack, memory and work limits.
//   LowerBound          - the bound in metres, how it was obtained, what it cost.
//   Relaxation          - the blocked grid of one space, shared by its problems.
//   prepareRelaxation() - builds it (the expensive part: the octree walk and the inflation).
//   computeLowerBound() - the bound for one start/goal pair of one state space.
//   curveDistance()     - the obstacle-free DUBINS / REEDS curve length between two poses.
//   validatedMotionRadius() - the disc (ball) free around every point of a validated motion.
//
// The bound is no longer than the metric length (metres travelled by the box centre: xy for
// SE2, DUBINS and REEDS, xyz for SE3; planning::metricDistance) of any exact solution that the
// validity checker and motion validator accept. The proof is in docs/bounds.md.
#include <cstddef>
#include <memory>
#include <string>

#include "voxbench/config/config.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::env {
class Map;
}

namespace voxbench::bounds {

/// Settings of the bound. Plain data; the defaults suit maps of a few hundred metres.
struct LowerBoundOptions {
  /// Grid cell side, m; 0: half the map resolution, doubled while the grid has more than maxCells.
  double cellSize = 0.0;
  /// Half the largest centre travel (m) between consecutive checked states of a validated motion:
  /// half the motion-check resolution for voxbench's validators (both check states, not the sweep).
  double motionSlack = 0.0;
  /// Grid cells allowed before falling back to the obstacle-free distance ("too large for memory").
  std::size_t maxCells = std::size_t{1} << 26;
  /// SE3: (cell, height interval) entries allowed (24 bytes each) before falling back.
  std::size_t maxIntervals = std::size_t{1} << 24;
  /// Blocked-region corners allowed before the grid is coarsened (a coarse cell is blocked only
  /// when all its cells are); after kMaxCoarsening halvings the bound falls back.
  std::size_t maxCorners = 20000;
  /// Grid cells the line-of-sight tests may visit in total before falling back.
  double maxWork = 4e8;
};

/// A lower bound on the metric length of every exact solution of a problem.
struct LowerBound {
  double metres = 0.0;
  /// How it was computed, for the problem's record: "visibility disc r=0.25 cell=0.05 corners=812"
  /// or "fallback euclidean: <why>". Starts with "fallback" exactly when the grid search was not used.
  std::string method;
  bool fallback = false;
  double seconds = 0.0;          // wall time of the computation
  double freeSpaceMetres = 0.0;  // the obstacle-free part of the bound (straight line or curve)
};

/// The conservative grid of one state space of a config: what every problem of the space shares.
/// Move-only; borrows the config (which must outlive it); immutable, so thread-safe to read.
class Relaxation {
 public:
  struct Impl;
  explicit Relaxation(std::unique_ptr<Impl> impl);
  Relaxation(Relaxation&&) noexcept;
  Relaxation& operator=(Relaxation&&) noexcept;
  ~Relaxation();
  /// Wall time its construction took.
  [[nodiscard]] double seconds() const noexcept;

 private:
  friend LowerBound computeLowerBound(const Relaxation&, const core::Pose&, const core::Pose&);
  std::unique_ptr<Impl> impl_;
};

/// The relaxation of `space` for `config`'s box, bounds and ground model. Never fails: what cannot
/// be built (terrain, too large for memory) makes every bound from it a fallback that says why.
[[nodiscard]] Relaxation prepareRelaxation(const env::Map& map, const config::BenchmarkConfig& config,
                                           config::SpaceType space, const LowerBoundOptions& options = {});

/// The lower bound for `start` -> `goal` from a prepared relaxation (`seconds`: this problem's part).
[[nodiscard]] LowerBound computeLowerBound(const Relaxation& relaxation, const core::Pose& start,
                                           const core::Pose& goal);

/// The lower bound for `start` -> `goal` (box-centre poses, as stored in a Problem) in `space`,
/// for `config`'s robot box, bounds, goal tolerance and ground model. Never fails: what cannot be
/// computed (terrain ground model, too large, over budget) falls back to the obstacle-free distance
/// minus the goal tolerance, and says so in `method`. Thread-safe (reads the map only). The same as
/// prepareRelaxation() then computeLowerBound(), with `seconds` covering both.
[[nodiscard]] LowerBound computeLowerBound(const env::Map& map, const config::BenchmarkConfig& config,
                                           config::SpaceType space, const core::Pose& start,
                                           const core::Pose& goal, const LowerBoundOptions& options = {});

/// The shortest DUBINS (forward only) or REEDS (forward and reverse) curve from `a` to `b` with
/// `turningRadius`, m (OMPL's DubinsStateSpace / ReedsSheppStateSpace distance). `space` must be
/// one of the two.
[[nodiscard]] double curveDistance(config::SpaceType space, double turningRadius, const core::Pose& a,
                                   const core::Pose& b);

/// The radius of the disc (planar spaces) or ball (SE3) around every point of a validated motion
/// that lies inside the union of the inscribed discs (balls) of radius `inscribed` at the checked
/// states, which are at most 2 * `slack` of centre travel apart along the motion: sqrt(r^2 -
/// slack^2) where the centre moves straight between them (SE2, SE3), less the curve's offset from
/// its chord for DUBINS (curvature at most 1 / `turningRadius`), r - slack for REEDS (a cusp). The
/// proof is in docs/bounds.md.
[[nodiscard]] double validatedMotionRadius(config::SpaceType space, double inscribed, double slack,
                                           double turningRadius);

}  // namespace voxbench::bounds
