#include "free_grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <tuple>

namespace voxbench::bounds {
namespace {

// Distance from a point to a closed interval.
double gapTo(double v, double lo, double hi) noexcept {
  return std::max({0.0, lo - v, v - hi});
}

// The cells every point of which lies within `reach` of the footprint [x0, x1] x [y0, y1], each
// given with the distance of its farthest point. The distance to a box is convex, so over a cell it
// is largest at a corner; per axis the farther corner coordinate is the one farther from the box.
template <typename F>
void cellsWithin(const Grid& g, double x0, double y0, double x1, double y1, double reach, F&& f) {
  const int i0 = std::max(0, static_cast<int>(std::floor((x0 - reach - g.x0) / g.cell)));
  const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((x1 + reach - g.x0) / g.cell)));
  const int j0 = std::max(0, static_cast<int>(std::floor((y0 - reach - g.y0) / g.cell)));
  const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((y1 + reach - g.y0) / g.cell)));
  for (int j = j0; j <= j1; ++j) {
    const double cy0 = g.y0 + j * g.cell;
    const double dy = std::max(gapTo(cy0, y0, y1), gapTo(cy0 + g.cell, y0, y1));
    if (dy >= reach) continue;
    for (int i = i0; i <= i1; ++i) {
      const double cx0 = g.x0 + i * g.cell;
      const double dx = std::max(gapTo(cx0, x0, x1), gapTo(cx0 + g.cell, x0, x1));
      const double d = std::hypot(dx, dy);
      if (d < reach) f(i, j, d);
    }
  }
}

}  // namespace

std::size_t Grid::blockedCount() const noexcept {
  return static_cast<std::size_t>(std::count(blocked.begin(), blocked.end(), 1));
}

double gridCells(double xmin, double xmax, double ymin, double ymax, double cell) {
  return std::ceil((xmax - xmin) / cell) * std::ceil((ymax - ymin) / cell);
}

Grid makeGrid(double xmin, double xmax, double ymin, double ymax, double cell) {
  assert(cell > 0 && xmax > xmin && ymax > ymin);
  Grid g;
  g.x0 = xmin;
  g.y0 = ymin;
  g.cell = cell;
  g.nx = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil((ymax - ymin) / cell)));
  g.blocked.assign(static_cast<std::size_t>(g.nx) * g.ny, 0);
  return g;
}

void blockCylinder(Grid& grid, const std::vector<Box>& boxes, double radius, double zlo, double zhi,
                   double margin) {
  const double reach = radius - margin;
  if (reach <= 0) return;
  for (const Box& b : boxes) {
    if (!(b.z1 > zlo + margin && b.z0 < zhi - margin)) continue;
    cellsWithin(grid, b.x0, b.y0, b.x1, b.y1, reach, [&](int i, int j, double) { grid.set(i, j, true); });
  }
}

bool blockBallColumns(Grid& grid, const std::vector<Box>& boxes, double radius, double zlo, double zhi,
                      double margin, std::size_t maxIntervals) {
  const double r = radius - margin;
  if (r <= 0) return true;
  // The boxes' z extents merged per footprint (a column of voxels is one interval).
  std::map<std::tuple<double, double, double, double>, std::vector<std::pair<double, double>>> columns;
  for (const Box& b : boxes) columns[{b.x0, b.y0, b.x1, b.y1}].emplace_back(b.z0, b.z1);
  struct Interval {
    std::size_t cell;
    double lo, hi;
  };
  std::vector<Interval> intervals;
  for (auto& [footprint, zs] : columns) {
    std::sort(zs.begin(), zs.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& z : zs) {
      if (!merged.empty() && z.first <= merged.back().second) {
        merged.back().second = std::max(merged.back().second, z.second);
      } else {
        merged.push_back(z);
      }
    }
    const auto& [x0, y0, x1, y1] = footprint;
    bool full = false;
    cellsWithin(grid, x0, y0, x1, y1, r, [&](int i, int j, double d) {
      // The ball at every point of the cell and height z overlaps the box when its centre is
      // closer than r to it: horizontally at most d away, so vertically within w.
      const double w = std::sqrt(std::max(0.0, r * r - d * d));
      for (const auto& [z0, z1] : merged) {
        if (intervals.size() >= maxIntervals) {
          full = true;
          return;
        }
        intervals.push_back({static_cast<std::size_t>(j) * grid.nx + i, z0 - w, z1 + w});
      }
    });
    if (full) return false;
  }
  std::sort(intervals.begin(), intervals.end(), [](const Interval& a, const Interval& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.lo < b.lo;
  });
  // Open intervals cover [zlo, zhi] when each starts below the height covered so far.
  for (std::size_t k = 0; k < intervals.size();) {
    const std::size_t cell = intervals[k].cell;
    double covered = zlo;
    bool open = false;  // `covered` itself lies inside an interval
    for (; k < intervals.size() && intervals[k].cell == cell; ++k) {
      const Interval& iv = intervals[k];
      if (iv.lo < covered && iv.hi > covered) {
        covered = iv.hi;
        open = true;
      }
    }
    if (open && covered > zhi) grid.blocked[cell] = 1;
  }
  return true;
}

void freeDisc(Grid& grid, double x, double y, double radius) {
  const int i0 = std::max(0, static_cast<int>(std::floor((x - radius - grid.x0) / grid.cell)));
  const int i1 = std::min(grid.nx - 1, static_cast<int>(std::floor((x + radius - grid.x0) / grid.cell)));
  const int j0 = std::max(0, static_cast<int>(std::floor((y - radius - grid.y0) / grid.cell)));
  const int j1 = std::min(grid.ny - 1, static_cast<int>(std::floor((y + radius - grid.y0) / grid.cell)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const double cx0 = grid.x0 + i * grid.cell, cy0 = grid.y0 + j * grid.cell;
      if (std::hypot(gapTo(x, cx0, cx0 + grid.cell), gapTo(y, cy0, cy0 + grid.cell)) <= radius)
        grid.set(i, j, false);
    }
  }
}

Grid coarsen(const Grid& fine) {
  Grid g;
  g.x0 = fine.x0;
  g.y0 = fine.y0;
  g.cell = fine.cell * 2;
  g.nx = (fine.nx + 1) / 2;
  g.ny = (fine.ny + 1) / 2;
  g.blocked.assign(static_cast<std::size_t>(g.nx) * g.ny, 0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      g.set(i, j,
            fine.isBlocked(2 * i, 2 * j) && fine.isBlocked(2 * i + 1, 2 * j) &&
                fine.isBlocked(2 * i, 2 * j + 1) && fine.isBlocked(2 * i + 1, 2 * j + 1));
    }
  }
  return g;
}

}  // namespace voxbench::bounds
