#include "box_sweep.hpp"

#include <bit>
#include <cstdint>

namespace voxbench::collision::detail {

namespace {

inline int ceilWide(double x) noexcept {
  return -floorWide(-x);
}

// An empty interval of cell indices (as doubles).
constexpr double kNone = 1e9;

// One separating axis in row form: the cell centre's offset from the box centre along the (unit)
// axis is a i + K(j, k), K = kj j + kk k + k0 (dense-relative cell indices); the cell and the box
// overlap along it iff |a i + K| <= r. Axes along which a is (almost) 0 do not depend on i.
struct Axis {
  double a = 0.0, inv = 0.0, kj = 0.0, kk = 0.0, k0 = 0.0;
  double rP = 0.0, rC = 0.0;  // r grown and shrunk by the margin
  bool constant = false;
};

// Narrows [pLo, pHi] (cells that may touch) and [cLo, cHi] (cells overlapped by more than the
// margin) by one axis at offset K.
inline void narrow(const Axis& ax, double K, double& pLo, double& pHi, double& cLo, double& cHi) noexcept {
  if (ax.constant) {
    const double v = std::abs(K);
    if (!(v <= ax.rP)) pLo = kNone;
    if (!(v <= ax.rC)) cLo = kNone;
    return;
  }
  const double p1 = (-ax.rP - K) * ax.inv, p2 = (ax.rP - K) * ax.inv;
  const double c1 = (-ax.rC - K) * ax.inv, c2 = (ax.rC - K) * ax.inv;
  pLo = std::max(pLo, std::min(p1, p2));
  pHi = std::min(pHi, std::max(p1, p2));
  cLo = std::max(cLo, std::min(c1, c2));
  cHi = std::min(cHi, std::max(c1, c2));
}

// The axis L (unit) in row form for the box centre cr (dense-relative) with box radius along it r.
inline Axis rowAxis(const double L[3], const double cr[3], double r) noexcept {
  Axis ax;
  ax.a = L[0];
  ax.kj = L[1];
  ax.kk = L[2];
  ax.k0 = L[0] * (0.5 - cr[0]) + L[1] * (0.5 - cr[1]) + L[2] * (0.5 - cr[2]);
  const double reach = r + 0.5 * (std::abs(L[0]) + std::abs(L[1]) + std::abs(L[2]));
  ax.rP = reach + kMargin;
  ax.rC = reach - kMargin;
  // |a| below 1e-12 moves the offset by less than 1e-8 cells over any row: far inside the margin.
  ax.constant = !(std::abs(L[0]) >= 1e-12);
  ax.inv = ax.constant ? 0.0 : 1.0 / L[0];
  return ax;
}

// Cells along grid axis a whose centre lies within e + 1/2 of the box centre (dense-relative):
// [p0, p1] grown by the margin, [c0, c1] shrunk, clipped to [0, last].
struct Range {
  int p0, p1, c0, c1;
};
inline Range gridRange(double c, double e, int last) noexcept {
  return {std::max(ceilWide(c - e - 1.0 - kMargin), 0), std::min(floorWide(c + e + kMargin), last),
          std::max(ceilWide(c - e - 1.0 + kMargin), 0), std::min(floorWide(c + e - kMargin), last)};
}

// The box centre relative to the dense bitmap and the cells its axis-aligned bounds reach per axis
// (for an upright box e[2] is its half height).
struct Bounds {
  Bounds(const VoxelTree& t, const Query& q) noexcept {
    const auto& o = t.denseOrigin();
    const auto& nb = t.denseBricks();
    for (int a = 0; a < 3; ++a) cr[a] = q.c[a] - o[static_cast<std::size_t>(a)];
    x = gridRange(cr[0], q.e[0], static_cast<int>(nb[0]) * 8 - 1);
    y = gridRange(cr[1], q.e[1], static_cast<int>(nb[1]) * 8 - 1);
    z = gridRange(cr[2], q.e[2], static_cast<int>(nb[2]) * 8 - 1);
  }
  double cr[3];
  Range x, y, z;
};

// Bits [lo, hi] of a word (0 <= lo, hi <= 63; none when lo > hi).
inline std::uint64_t bitRange(int lo, int hi) noexcept {
  if (lo > hi) return 0;
  return (~0ull >> (63 - (hi - lo))) << lo;
}

// Rows left for FCL's test: occupied cells that may touch the box, with none overlapped.
struct Band {
  static constexpr int kRows = 32;
  int j[kRows], k[kRows];  // k < 0: every possible z layer (upright)
  std::uint64_t bits[kRows];
  int count = 0;
};

// The dense bitmap's bit of dense-relative cell (i, j, k).
inline bool denseBit(const VoxelTree& t, int i, int j, int k) noexcept {
  const auto x = static_cast<unsigned>(i), y = static_cast<unsigned>(j), z = static_cast<unsigned>(k);
  return ((t.denseBrick(x >> 3, y >> 3, z >> 3)[z & 7u] >> (((y & 7u) << 3) | (x & 7u))) & 1u) != 0;
}

// FCL's test on the band's cells: bit b of row r is cell x0 + b; layers [z0, z1] for upright rows.
bool bandHits(const VoxelTree& t, const Band& band, int x0, int z0, int z1, ExactCellTest& exact) {
  const auto& o = t.denseOrigin();
  for (int r = 0; r < band.count; ++r) {
    const int k0 = band.k[r] < 0 ? z0 : band.k[r], k1 = band.k[r] < 0 ? z1 : band.k[r];
    for (std::uint64_t bits = band.bits[r]; bits != 0; bits &= bits - 1) {
      const int i = x0 + std::countr_zero(bits);
      for (int k = k0; k <= k1; ++k) {
        if (!denseBit(t, i, band.j[r], k)) continue;
        const int cell[3] = {i + o[0], band.j[r] + o[1], k + o[2]};
        if (exact(cell)) return true;
      }
    }
  }
  return false;
}

// Byte `row` (0..7) of each of n <= 8 words, as consecutive bytes of one word.
inline std::uint64_t gatherRow(const std::uint64_t* words, int n, int stride, unsigned row) noexcept {
  std::uint64_t v = 0;
  const unsigned shift = row * 8;
  for (int i = 0; i < n; ++i) v |= ((words[i * stride] >> shift) & 0xFFu) << (8 * i);
  return v;
}

}  // namespace

Sweep sweepUpright(const VoxelTree& t, const Query& q, ExactCellTest& exact) noexcept {
  const Bounds bounds(t, q);
  const double* cr = bounds.cr;
  const Range &x = bounds.x, &y = bounds.y, &z = bounds.z;
  if (x.p0 > x.p1 || y.p0 > y.p1 || z.p0 > z.p1) return Sweep::kFree;
  if (x.p1 - x.p0 >= kSweepWidth) return Sweep::kUndecided;

  // The footprint's two axes (the box's x and y axes, horizontal).
  Axis axes[2];
  for (int m = 0; m < 2; ++m) {
    const double L[3] = {q.R[0][m], q.R[1][m], 0.0};
    axes[m] = rowAxis(L, cr, q.B[m]);
  }
  const int bx0 = x.p0 >> 3, nbx = (x.p1 >> 3) - bx0 + 1;
  const int shift = x.p0 & 7;
  Band band;
  for (int by = y.p0 >> 3; by <= (y.p1 >> 3); ++by) {
    // The brick row's columns: the OR of their words over the possible (P) and the certain (C) z
    // layers.
    std::uint64_t colP[8], colC[8], any = 0;
    for (int bx = 0; bx < nbx; ++bx) {
      std::uint64_t p = 0, c = 0;
      for (int k = z.p0; k <= z.p1; ++k) {
        const std::uint64_t w = t.denseBrick(static_cast<unsigned>(bx0 + bx), static_cast<unsigned>(by),
                                             static_cast<unsigned>(k >> 3))[k & 7];
        p |= w;
        c |= (k >= z.c0 && k <= z.c1) ? w : 0;
      }
      colP[bx] = p;
      colC[bx] = c;
      any |= p;
    }
    if (any == 0) continue;
    for (int j = std::max(y.p0, by * 8); j <= std::min(y.p1, by * 8 + 7); ++j) {
      const auto row = static_cast<unsigned>(j & 7);
      const std::uint64_t bitsP = gatherRow(colP, nbx, 1, row) >> shift;
      if (bitsP == 0) continue;
      double pLo = x.p0, pHi = x.p1, cLo = x.c0, cHi = x.c1;
      for (const Axis& ax : axes) narrow(ax, ax.kj * j + ax.k0, pLo, pHi, cLo, cHi);
      const int p0 = ceilWide(std::max(pLo, -1.0)), p1 = floorWide(std::min(pHi, 1e8));
      const std::uint64_t touch = bitsP & bitRange(p0 - x.p0, std::min(p1, x.p1) - x.p0);
      if (touch == 0) continue;
      if (j >= y.c0 && j <= y.c1 && z.c0 <= z.c1) {
        const int c0 = ceilWide(std::max(cLo, -1.0)), c1 = floorWide(std::min(cHi, 1e8));
        const std::uint64_t bitsC = gatherRow(colC, nbx, 1, row) >> shift;
        if ((bitsC & bitRange(std::max(c0, x.p0) - x.p0, std::min(c1, x.p1) - x.p0)) != 0) return Sweep::kHit;
      }
      if (band.count == Band::kRows) {
        if (bandHits(t, band, x.p0, z.p0, z.p1, exact)) return Sweep::kHit;
        band.count = 0;
      }
      band.j[band.count] = j;
      band.k[band.count] = -1;
      band.bits[band.count++] = touch;
    }
  }
  return bandHits(t, band, x.p0, z.p0, z.p1, exact) ? Sweep::kHit : Sweep::kFree;
}

Sweep sweepRotated(const VoxelTree& t, const Query& q, ExactCellTest& exact) noexcept {
  const Bounds bounds(t, q);
  const double* cr = bounds.cr;
  const Range &x = bounds.x, &y = bounds.y, &z = bounds.z;
  if (x.p0 > x.p1 || y.p0 > y.p1 || z.p0 > z.p1) return Sweep::kFree;
  if (x.p1 - x.p0 >= kSweepWidth) return Sweep::kUndecided;

  // The 12 axes besides the grid's: the box's 3 face normals and the 9 cross products of a grid
  // axis with a box axis (unit length; a degenerate one is left to the walk).
  Axis axes[12];
  for (int m = 0; m < 3; ++m) {
    const double v[3] = {q.R[0][m], q.R[1][m], q.R[2][m]};
    axes[m] = rowAxis(v, cr, q.B[m]);
    for (int a = 0; a < 3; ++a) {
      double L[3] = {0.0, 0.0, 0.0};
      const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;  // e_a x v = (.., v[a2] at a1 negated, ..)
      L[a1] = -v[a2];
      L[a2] = v[a1];
      const double n = std::sqrt(L[a1] * L[a1] + L[a2] * L[a2]);
      if (!(n >= 1e-6)) return Sweep::kUndecided;
      L[a1] /= n;
      L[a2] /= n;
      double r = 0.0;
      for (int mm = 0; mm < 3; ++mm)
        r += q.B[mm] * std::abs(L[0] * q.R[0][mm] + L[1] * q.R[1][mm] + L[2] * q.R[2][mm]);
      // Order: the face normals, then e_x x v (independent of i), then the rest.
      axes[a == 0 ? 3 + m : 6 + 2 * m + (a - 1)] = rowAxis(L, cr, r);
    }
  }
  const int bx0 = x.p0 >> 3, nbx = (x.p1 >> 3) - bx0 + 1;
  const int shift = x.p0 & 7;
  Band band;
  for (int bz = z.p0 >> 3; bz <= (z.p1 >> 3); ++bz) {
    for (int by = y.p0 >> 3; by <= (y.p1 >> 3); ++by) {
      const std::uint64_t* bricks =
          t.denseBrick(static_cast<unsigned>(bx0), static_cast<unsigned>(by), static_cast<unsigned>(bz));
      std::uint64_t any = 0;
      for (int w = 0; w < nbx * 8; ++w) any |= bricks[w];
      if (any == 0) continue;
      const int k0 = std::max(z.p0, bz * 8), k1 = std::min(z.p1, bz * 8 + 7);
      const int j0 = std::max(y.p0, by * 8), j1 = std::min(y.p1, by * 8 + 7);
      for (int k = k0; k <= k1; ++k) {
        const std::uint64_t* words = bricks + (k & 7);
        const bool layerC = k >= z.c0 && k <= z.c1;
        for (int j = j0; j <= j1; ++j) {
          const std::uint64_t bits = gatherRow(words, nbx, 8, static_cast<unsigned>(j & 7)) >> shift;
          if (bits == 0) continue;
          // The face normals and the axes independent of i first: most rows end there.
          double pLo = x.p0, pHi = x.p1, cLo = x.c0, cHi = x.c1;
          for (int a = 0; a < 6; ++a)
            narrow(axes[a], axes[a].kj * j + axes[a].kk * k + axes[a].k0, pLo, pHi, cLo, cHi);
          int p0 = ceilWide(std::max(pLo, -1.0)), p1 = floorWide(std::min(pHi, 1e8));
          if ((bits & bitRange(p0 - x.p0, std::min(p1, x.p1) - x.p0)) == 0) continue;
          for (int a = 6; a < 12; ++a)
            narrow(axes[a], axes[a].kj * j + axes[a].kk * k + axes[a].k0, pLo, pHi, cLo, cHi);
          p0 = ceilWide(std::max(pLo, -1.0));
          p1 = floorWide(std::min(pHi, 1e8));
          const std::uint64_t touch = bits & bitRange(p0 - x.p0, std::min(p1, x.p1) - x.p0);
          if (touch == 0) continue;
          if (layerC && j >= y.c0 && j <= y.c1) {
            const int c0 = ceilWide(std::max(cLo, -1.0)), c1 = floorWide(std::min(cHi, 1e8));
            if ((bits & bitRange(std::max(c0, x.p0) - x.p0, std::min(c1, x.p1) - x.p0)) != 0)
              return Sweep::kHit;
          }
          if (band.count == Band::kRows) {
            if (bandHits(t, band, x.p0, 0, -1, exact)) return Sweep::kHit;
            band.count = 0;
          }
          band.j[band.count] = j;
          band.k[band.count] = k;
          band.bits[band.count++] = touch;
        }
      }
    }
  }
  return bandHits(t, band, x.p0, 0, -1, exact) ? Sweep::kHit : Sweep::kFree;
}

}  // namespace voxbench::collision::detail
