#include "cell_columns.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "box_query.hpp"
#include "isa.hpp"

namespace voxbench::collision {

using detail::floorWide;
using detail::kMargin;

CellColumns CellColumns::build(const VoxelTree& tree) {
  CellColumns c;
  // Cell z in 32 - 2 kBits bits and indices in 32 (far beyond the maps it suits: none is built beyond).
  if (tree.empty() || tree.dims()[2] >= (1 << (32 - 2 * kBits)) ||
      tree.occupiedCells() >= (std::size_t{1} << 32))
    return c;
  for (int a = 0; a < 3; ++a) c.dims_[a] = tree.dims()[static_cast<std::size_t>(a)];
  c.nx_ = static_cast<unsigned>((c.dims_[0] + kSide - 1) / kSide);
  c.ny_ = static_cast<unsigned>((c.dims_[1] + kSide - 1) / kSide);
  const std::size_t columns = static_cast<std::size_t>(c.nx_) * c.ny_;
  auto column = [&](int x, int y) {
    return static_cast<std::size_t>(y / kSide) * c.nx_ + static_cast<std::size_t>(x / kSide);
  };
  auto forEachCell = [&](auto&& fn) {
    tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
      for (; w != 0; w &= w - 1) {
        const int b = std::countr_zero(w);
        fn(x + (b & 3), y + ((b >> 2) & 3), z + (b >> 4));
      }
    });
  };
  c.start_.assign(columns + 1, 0);
  forEachCell([&](int x, int y, int) { ++c.start_[column(x, y) + 1]; });
  for (std::size_t i = 0; i < columns; ++i) c.start_[i + 1] += c.start_[i];
  // kPrefetch entries more at the end: a column's first two cache lines are prefetched (collides())
  // without asking where it ends.
  c.cells_.resize(c.start_[columns] + kPrefetch);
  std::vector<std::uint32_t> next(c.start_.begin(), c.start_.end() - 1);
  forEachCell([&](int x, int y, int z) {
    c.cells_[next[column(x, y)]++] = static_cast<std::uint32_t>(z) << (2 * kBits) |
                                     static_cast<std::uint32_t>(y % kSide) << kBits |
                                     static_cast<std::uint32_t>(x % kSide);
  });
  for (std::size_t i = 0; i < columns; ++i)
    std::sort(c.cells_.begin() + c.start_[i], c.cells_.begin() + c.start_[i + 1]);
  return c;
}

namespace {

// The i-th of [first, last] (0 <= i <= last - first) in the order mid, mid - 1, mid + 1, mid - 2,
// mid + 2, ..., those beyond the range left out.
int outward(int i, int mid, int first, int last) {
  const int both = std::min(mid - first, last - mid);  // steps taken on both sides
  if (i <= 2 * both) return i % 2 == 1 ? mid - (i + 1) / 2 : mid + i / 2;
  const int step = i - both;  // on the longer side only
  return mid - first > last - mid ? mid - step : mid + step;
}

}  // namespace

template <detail::Isa>
VOXBENCH_ALWAYS_INLINE bool CellColumns::collidesBody(const detail::Query& q,
                                                      detail::ExactCellTest& exact) const noexcept {
  // Cells whose centre lies within e + 1/2 of the box's centre per axis (grown by the margin).
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(-floorWide(-(q.c[a] - q.e[a] - 1.0 - kMargin)), 0);
    hi[a] = std::min(floorWide(q.c[a] + q.e[a] + kMargin), dims_[a] - 1);
    if (lo[a] > hi[a]) return false;
  }
  // Each cell on the separating axes of two boxes: the grid's, the box's, and (when the box is
  // tilted) their nine edge pairs'. Beyond an axis's reach grown by the margin: separated; within
  // every axis's reach shrunk by it: overlapped (the cells in between go to FCL's test).
  double touch[3], overlap[3], gridTouch[3], gridOverlap[3];
  for (int k = 0; k < 3; ++k) {
    touch[k] = q.B[k] + q.q[k] + kMargin;
    overlap[k] = q.B[k] + q.q[k] - kMargin;
    gridTouch[k] = q.e[k] + 0.5 + kMargin;
    gridOverlap[k] = q.e[k] + 0.5 - kMargin;
  }
  // An upright box's edge axes are the grid's and its own again, or degenerate (FCL pads their
  // reach, so they never separate it where those do not).
  const bool upright = q.R[0][2] == 0.0 && q.R[1][2] == 0.0 && q.R[2][0] == 0.0 && q.R[2][1] == 0.0;
  // Edge axis e_a x v_m, unnormalized (length n <= 1): d . axis = d[a2] R[a1][m] - d[a1] R[a2][m].
  // Its reach is grown and shrunk by the margin itself, not by n times it: at least the margin
  // along the unit axis, with no square root.
  double edgeR1[9], edgeR2[9], edgeTouch[9], edgeOverlap[9];
  // False when an edge axis is so short (n < 1e-3) that FCL's padding of its reach (10 machine
  // epsilons a term) could exceed the margin: no cell is then taken as overlapped.
  bool certain = true;
  if (!upright) {
    for (int a = 0; a < 3; ++a) {
      const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
      for (int m = 0; m < 3; ++m) {
        const int i = 3 * a + m, m1 = (m + 1) % 3, m2 = (m + 2) % 3;
        const double n2 = q.R[a1][m] * q.R[a1][m] + q.R[a2][m] * q.R[a2][m];
        const double reach = 0.5 * (q.Q[a1][m] + q.Q[a2][m]) + q.B[m1] * q.Q[a][m2] + q.B[m2] * q.Q[a][m1];
        edgeR1[i] = q.R[a1][m];
        edgeR2[i] = q.R[a2][m];
        edgeTouch[i] = reach + kMargin;
        edgeOverlap[i] = reach - kMargin;
        certain = certain && n2 >= 1e-6;
      }
    }
  }
  const std::uint32_t keyLo = static_cast<std::uint32_t>(lo[2]) << (2 * kBits);
  const std::uint32_t keyHi = (static_cast<std::uint32_t>(hi[2] + 1) << (2 * kBits)) - 1;
  detail::DeferredCells<64> deferred;
  // The columns' starts, then their cells' first two cache lines, are all asked for before any is
  // read. The second line whatever the column's size: a branch on that size would wait for the
  // next column's start to load, and mispredict.
  const int cy0 = lo[1] / kSide, cy1 = hi[1] / kSide, cx0 = lo[0] / kSide, cx1 = hi[0] / kSide;
  for (int cy = cy0; cy <= cy1; ++cy) {
    const std::uint32_t* row = start_.data() + static_cast<std::size_t>(cy) * nx_;
    __builtin_prefetch(row + cx0);
    __builtin_prefetch(row + cx1 + 1);
  }
  for (int cy = cy0; cy <= cy1; ++cy) {
    const std::uint32_t* row = start_.data() + static_cast<std::size_t>(cy) * nx_;
    for (int cx = cx0; cx <= cx1; ++cx) {
      const std::uint32_t* cells = cells_.data() + row[cx];
      __builtin_prefetch(cells);
      __builtin_prefetch(cells + kPrefetch);
    }
  }
  // Outward from the centre's column, where a hit is likeliest.
  const int mx = std::clamp(floorWide(q.c[0]) / kSide, cx0, cx1),
            my = std::clamp(floorWide(q.c[1]) / kSide, cy0, cy1);
  for (int iy = 0; iy <= cy1 - cy0; ++iy) {
    const int cy = outward(iy, my, cy0, cy1);
    for (int ix = 0; ix <= cx1 - cx0; ++ix) {
      const int cx = outward(ix, mx, cx0, cx1);
      const std::size_t col = static_cast<std::size_t>(cy) * nx_ + static_cast<std::size_t>(cx);
      const std::uint32_t* end = cells_.data() + start_[col + 1];
      // A column holds a few dozen cells: read in order, they beat a binary search's dependent
      // loads.
      const std::uint32_t* p = cells_.data() + start_[col];
      while (p != end && *p < keyLo) ++p;
      for (; p != end && *p <= keyHi; ++p) {
        const int cell[3] = {cx * kSide + static_cast<int>(*p & (kSide - 1u)),
                             cy * kSide + static_cast<int>((*p >> kBits) & (kSide - 1u)),
                             static_cast<int>(*p >> (2 * kBits))};
        // A column's cells beyond the bounds along x or y are out on the grid axes below: no
        // branch of their own.
        const double d[3] = {cell[0] + 0.5 - q.c[0], cell[1] + 0.5 - q.c[1], cell[2] + 0.5 - q.c[2]};
        bool out = false, in = certain;
        for (int k = 0; k < 3; ++k) {
          const double l = std::abs(q.R[0][k] * d[0] + q.R[1][k] * d[1] + q.R[2][k] * d[2]);
          const double g = std::abs(d[k]);
          out = out | (l > touch[k]) | (g > gridTouch[k]);
          in = in & (l < overlap[k]) & (g < gridOverlap[k]);
        }
        if (out) continue;
        if (!upright) {
          for (int a = 0; a < 3; ++a) {
            const double da1 = d[(a + 1) % 3], da2 = d[(a + 2) % 3];
            for (int m = 0; m < 3; ++m) {
              const int i = 3 * a + m;
              const double l = std::abs(da2 * edgeR1[i] - da1 * edgeR2[i]);
              out = out | (l > edgeTouch[i]);
              in = in & (l < edgeOverlap[i]);
            }
          }
          if (out) continue;
        }
        if (in) return true;
        if (deferred.add(cell, exact)) return true;
      }
    }
  }
  return deferred.anyHit(exact);
}

VOXBENCH_ISA_COPIES(bool, CellColumns::collides, CellColumns::collidesBody,
                    (const detail::Query& q, detail::ExactCellTest& exact) const, (q, exact))

}  // namespace voxbench::collision
