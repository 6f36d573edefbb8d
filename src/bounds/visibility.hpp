#pragma once
// The exact Euclidean shortest path through the union of a grid's free cells (closed squares),
// by A* over the convex corners of the blocked region: a shortest path in a polygonal domain
// bends only at such corners, and its segments are tangent to the obstacle there.
#include <cstddef>

#include "free_grid.hpp"

namespace voxbench::bounds {

/// What shortestPath() found. Lengths in grid units (one cell side = 1).
struct PathResult {
  double length = 0;  // +inf when the goal is unreachable
  std::size_t corners = 0;
  std::size_t expansions = 0;
  double work = 0;              // grid cells the line-of-sight tests visited
  bool tooManyCorners = false;  // more than maxCorners: nothing searched
  bool overBudget = false;      // work exceeded maxWork: no length
};

/// True when the segment a -> b (grid units) lies in the union of the free cells. Permissive by
/// at most 1e-9 cells at cell boundaries: it never reports a segment of the union as blocked.
/// Adds the cells visited to `work`.
[[nodiscard]] bool lineOfSight(const Grid& grid, double ax, double ay, double bx, double by, double& work);

/// The shortest path from (sx, sy) to (tx, ty), grid units, through the free cells.
[[nodiscard]] PathResult shortestPath(const Grid& grid, double sx, double sy, double tx, double ty,
                                      std::size_t maxCorners, double maxWork);

}  // namespace voxbench::bounds
