#pragma once
// A 2D grid of blocked cells over the box centre's domain, made conservatively: a cell is blocked
// only when the inscribed cylinder (planar spaces) or ball (SE3, every height) collides at every
// point of it. Cells outside the grid are blocked (the centre never leaves the domain).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "occupied_boxes.hpp"

namespace voxbench::bounds {

/// Cell (i, j) spans [x0 + i cell, x0 + (i + 1) cell] x [y0 + j cell, ...]. Row-major.
struct Grid {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, cell = 1;
  std::vector<std::uint8_t> blocked;  // nx * ny, 1 = blocked

  [[nodiscard]] bool isBlocked(int i, int j) const noexcept {
    return i < 0 || j < 0 || i >= nx || j >= ny || blocked[static_cast<std::size_t>(j) * nx + i] != 0;
  }
  void set(int i, int j, bool b) noexcept { blocked[static_cast<std::size_t>(j) * nx + i] = b ? 1 : 0; }
  /// Metric point -> grid units (cell corners at integers).
  [[nodiscard]] double gx(double x) const noexcept { return (x - x0) / cell; }
  [[nodiscard]] double gy(double y) const noexcept { return (y - y0) / cell; }
  [[nodiscard]] std::size_t blockedCount() const noexcept;
};

/// An empty grid of `cell` covering [xmin, xmax] x [ymin, ymax] (rounded outwards to cells).
[[nodiscard]] Grid makeGrid(double xmin, double xmax, double ymin, double ymax, double cell);
/// Cells the grid of makeGrid() would have, without allocating it.
[[nodiscard]] double gridCells(double xmin, double xmax, double ymin, double ymax, double cell);

/// Blocks the cells where an upright cylinder of `radius` spanning heights [zlo, zhi] overlaps a
/// box (by more than `margin`, m) at every point of the cell: every corner of the cell is closer
/// than radius - margin to the box's footprint, and the box overlaps the band.
void blockCylinder(Grid& grid, const std::vector<Box>& boxes, double radius, double zlo, double zhi,
                   double margin);

/// Blocks the cells where a ball of `radius` centred at every height in [zlo, zhi] overlaps a box
/// (by more than `margin`) at every point of the cell. Returns false (grid unchanged) when the
/// height intervals would take more than `maxIntervals` entries.
[[nodiscard]] bool blockBallColumns(Grid& grid, const std::vector<Box>& boxes, double radius, double zlo,
                                    double zhi, double margin, std::size_t maxIntervals);

/// Frees every cell that meets the closed disc of `radius` around metric point (x, y).
void freeDisc(Grid& grid, double x, double y, double radius);

/// The grid at twice the cell size: a coarse cell is blocked only when its four cells are.
[[nodiscard]] Grid coarsen(const Grid& fine);

}  // namespace voxbench::bounds
