#include "box_sweep.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <optional>
#include <type_traits>

namespace voxbench::collision::detail {

namespace {

inline int ceilWide(double x) noexcept {
  return -floorWide(-x);
}

// An empty interval of cell indices (as doubles).
constexpr double kNone = 1e9;

// A layer of cells (an int: layer k) or of the flat sweep's tall cells: the cells of "layer" k
// (fractional: their centre is at height k + 1/2) grown by g above and below, so that on an axis
// of slope s (cells per layer) their bounds widen by g |s|.
struct TallLayer {
  double k, g;
};
inline double layerOf(int k) noexcept {
  return k;
}
inline double layerOf(const TallLayer& l) noexcept {
  return l.k;
}
template <typename K>
inline double grown(double w, double slope, const K& layer) noexcept {
  if constexpr (std::is_same_v<K, TallLayer>) {
    return w + layer.g * std::abs(slope);
  } else {
    return w;
  }
}

// The separating axes besides the grid's, in row form. On a unit axis L the cell (i, j, k) and the
// box overlap iff |L . (cell centre - box centre)| <= reach (the box's half width along L plus the
// cell's). An axis with L_x != 0 bounds the cells of a row: i in [t - w, t + w], t = A j + Bk k + C
// (a line; the face normals first). One with L_x == 0 does not depend on i: it bounds the rows of a
// layer, j in [t - w, t + w], t = Aj k + Cj, or (L_y == 0 too) the layer itself. |L_x| or |L_y|
// below 1e-12 moves the offset by less than 1e-8 cells over the bitmap: far inside the margin.
// Every bound comes grown (P: the cells the box may touch) and shrunk (C: overlapped by more than
// the margin).
struct Axes {
  struct Line {
    double A, Bk, C, wP, wC;
  };
  struct RowBound {
    double Lz, k0, Aj, Cj, wP, wC, rP, rC;
    bool perLayer;
  };
  Line lines[12];
  RowBound rows[12];
  int nLines = 0, nFaces = 0, nRows = 0;

  // Adds axis L (unit) for the box centre cr (dense-relative), the box's half width r along L.
  void add(const double L[3], const double cr[3], double r, bool face) noexcept {
    const double reach = r + 0.5 * (std::abs(L[0]) + std::abs(L[1]) + std::abs(L[2]));
    const double k0 = L[0] * (0.5 - cr[0]) + L[1] * (0.5 - cr[1]) + L[2] * (0.5 - cr[2]);
    if (std::abs(L[0]) >= 1e-12) {
      const double inv = 1.0 / L[0];
      lines[nLines++] = {-L[1] * inv, -L[2] * inv, -k0 * inv, (reach + kMargin) * std::abs(inv),
                         (reach - kMargin) * std::abs(inv)};
      nFaces += face ? 1 : 0;
      return;
    }
    RowBound b{L[2], k0, 0.0, 0.0, 0.0, 0.0, reach + kMargin, reach - kMargin, false};
    if (std::abs(L[1]) >= 1e-12) {
      const double inv = 1.0 / L[1];
      b.Aj = -L[2] * inv;
      b.Cj = -k0 * inv;
      b.wP = b.rP * std::abs(inv);
      b.wC = b.rC * std::abs(inv);
    } else {
      b.perLayer = true;
    }
    rows[nRows++] = b;
  }

  // Narrows the rows [jP0, jP1] (may touch) and [jC0, jC1] (may be overlapped) of layer k; clears
  // layerC when no cell of the layer can be overlapped.
  template <typename K>
  void narrowRows(const K& k, double& jP0, double& jP1, double& jC0, double& jC1,
                  bool& layerC) const noexcept {
    for (int r = 0; r < nRows; ++r) {
      const RowBound& b = rows[r];
      if (b.perLayer) {
        const double v = std::abs(b.Lz * layerOf(k) + b.k0);
        if (!(v <= grown(b.rP, b.Lz, k))) jP0 = kNone;
        if (!(v <= grown(b.rC, b.Lz, k))) layerC = false;
        continue;
      }
      const double tj = b.Aj * layerOf(k) + b.Cj;
      const double wP = grown(b.wP, b.Aj, k), wC = grown(b.wC, b.Aj, k);
      jP0 = std::max(jP0, tj - wP);
      jP1 = std::min(jP1, tj + wP);
      jC0 = std::max(jC0, tj - wC);
      jC1 = std::min(jC1, tj + wC);
    }
  }

  // Cell (i, j, k) (within the grid axes' reach) on every axis: 0 separated, 1 touching within
  // the margin either way, 2 overlapped by more than it (`gridC`: so it is on the grid axes).
  [[nodiscard]] int classify(int i, int j, int k, bool gridC) const noexcept {
    bool possible = true, certain = gridC;
    for (int r = 0; r < nRows; ++r) {
      const RowBound& b = rows[r];
      if (b.perLayer) {
        const double v = std::abs(b.Lz * k + b.k0);
        possible = possible & (v <= b.rP);
        certain = certain & (v <= b.rC);
        continue;
      }
      const double v = std::abs(j - (b.Aj * k + b.Cj));
      possible = possible & (v <= b.wP);
      certain = certain & (v <= b.wC);
    }
    for (int a = 0; a < nLines; ++a) {
      const Line& l = lines[a];
      const double v = std::abs(i - (l.A * j + l.Bk * k + l.C));
      possible = possible & (v <= l.wP);
      certain = certain & (v <= l.wC);
    }
    return possible ? (certain ? 2 : 1) : 0;
  }

  // Narrows [lo, hi] to the cells that rows [ja, jb] of layer k may touch by lines [from, to): each
  // line's bounds are linear in j, so their loosest over the rows lie at the ends (every row's own
  // bounds, narrowCells(), lie within).
  template <typename K>
  void narrowSpan(int from, int to, int ja, int jb, const K& k, double& lo, double& hi) const noexcept {
    for (int a = from; a < to; ++a) {
      const Line& l = lines[a];
      const double ca = l.A * ja + l.Bk * layerOf(k) + l.C, cb = l.A * jb + l.Bk * layerOf(k) + l.C;
      const double w = grown(l.wP, l.Bk, k);
      lo = std::max(lo, std::min(ca, cb) - w);
      hi = std::min(hi, std::max(ca, cb) + w);
    }
  }

  // Narrows the cells [pLo, pHi] and [cLo, cHi] of row (j, k) by lines [from, to).
  template <typename K>
  void narrowCells(int from, int to, int j, const K& k, double& pLo, double& pHi, double& cLo,
                   double& cHi) const noexcept {
    for (int a = from; a < to; ++a) {
      const Line& l = lines[a];
      const double c = l.A * j + l.Bk * layerOf(k) + l.C;
      const double wP = grown(l.wP, l.Bk, k), wC = grown(l.wC, l.Bk, k);
      pLo = std::max(pLo, c - wP);
      pHi = std::min(pHi, c + wP);
      cLo = std::max(cLo, c - wC);
      cHi = std::min(cHi, c + wC);
    }
  }
};

// Cells along grid axis a whose centre lies within e + 1/2 of the box centre (dense-relative):
// [p0, p1] grown by the margin, [c0, c1] shrunk, clipped to [0, last].
struct Range {
  int p0, p1, c0, c1;
};
inline Range gridRange(double c, double e, int last) noexcept {
  return {std::max(ceilWide(c - e - 1.0 - kMargin), 0), std::min(floorWide(c + e + kMargin), last),
          std::max(ceilWide(c - e - 1.0 + kMargin), 0), std::min(floorWide(c + e - kMargin), last)};
}

// Bits [lo, hi] of a word (0 <= lo, hi <= 63; none when lo > hi).
inline std::uint64_t bitRange(int lo, int hi) noexcept {
  if (lo > hi) return 0;
  return (~0ull >> (63 - (hi - lo))) << lo;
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
  // No cell in reach (kFree), too wide for one x-row word (kUndecided), or neither (nullopt).
  [[nodiscard]] std::optional<Sweep> early() const noexcept {
    if (x.p0 > x.p1 || y.p0 > y.p1 || z.p0 > z.p1) return Sweep::kFree;
    if (x.p1 - x.p0 >= kSweepWidth) return Sweep::kUndecided;
    return std::nullopt;
  }
  // The bits of cells [ceil(lo), floor(hi)] (clipped to the x range) of a row, from cell x.p0.
  [[nodiscard]] std::uint64_t cells(double lo, double hi) const noexcept {
    const int c0 = std::max(ceilWide(std::max(lo, -1.0)), x.p0),
              c1 = std::min(floorWide(std::min(hi, 1e8)), x.p1);
    return bitRange(c0 - x.p0, c1 - x.p0);
  }
  double cr[3];
  Range x, y, z;
};

// Rows left for FCL's test: occupied cells that may touch the box, with none overlapped.
struct Band {
  static constexpr int kRows = 32;
  int j[kRows], k[kRows];  // k < 0: every possible z layer (upright)
  std::uint64_t bits[kRows];
  int count = 0;
};

// FCL's test on the band's cells: bit b of row r is cell x0 + b; layers [z0, z1] for upright rows
// (dense-relative cells).
bool bandHits(const VoxelTree& t, const Band& band, int x0, int z0, int z1, ExactCellTest& exact) {
  const auto& o = t.denseOrigin();
  for (int r = 0; r < band.count; ++r) {
    const int k0 = band.k[r] < 0 ? z0 : band.k[r], k1 = band.k[r] < 0 ? z1 : band.k[r];
    for (std::uint64_t bits = band.bits[r]; bits != 0; bits &= bits - 1) {
      const int i = x0 + std::countr_zero(bits);
      for (int k = k0; k <= k1; ++k) {
        const int cell[3] = {i + o[0], band.j[r] + o[1], k + o[2]};
        if (t.occupied(cell[0], cell[1], cell[2]) && exact(cell)) return true;
      }
    }
  }
  return false;
}

// Adds row (j, k) with cells `bits` to the band, testing a full band first: true on a hit.
bool addBand(Band& band, int j, int k, std::uint64_t bits, const VoxelTree& t, int x0, int z0, int z1,
             ExactCellTest& exact) {
  if (band.count == Band::kRows) {
    if (bandHits(t, band, x0, z0, z1, exact)) return true;
    band.count = 0;
  }
  band.j[band.count] = j;
  band.k[band.count] = k;
  band.bits[band.count++] = bits;
  return false;
}

// Byte `row` (0..7) of each of n <= 8 words, as consecutive bytes of one word.
inline std::uint64_t gatherRow(const std::uint64_t* words, int n, int stride, unsigned row) noexcept {
  const unsigned shift = row * 8;
  std::uint64_t v = (words[0] >> shift) & 0xFFu;  // n >= 1; the first two unrolled (small boxes)
  if (n > 1) v |= ((words[stride] >> shift) & 0xFFu) << 8;
  for (int i = 2; i < n; ++i) v |= ((words[i * stride] >> shift) & 0xFFu) << (8 * i);
  return v;
}

// The rows (bit r: row r of a brick row, 0..7) in which the OR of a brick row's words has a bit.
inline unsigned rowsOf(std::uint64_t any) noexcept {
  any |= any >> 4;  // each byte's bits into its lowest
  any |= any >> 2;
  any |= any >> 1;
  // Byte r's lowest bit to bit 56 + r (the partial products never overlap, so nothing carries).
  return static_cast<unsigned>(((any & 0x0101010101010101ull) * 0x0102040810204080ull) >> 56);
}

// The rows of which any of n words at `stride` holds a bit.
inline unsigned rowsWithBits(const std::uint64_t* words, int n, int stride) noexcept {
  std::uint64_t any = 0;
  for (int i = 0; i < n; ++i) any |= words[i * stride];
  return rowsOf(any);
}

// The same in the columns kept: bit 8 i + x of `columns` keeps cell x of word i.
inline unsigned rowsWithBits(const std::uint64_t* words, int n, int stride, std::uint64_t columns) noexcept {
  std::uint64_t any = 0;
  for (int i = 0; i < n; ++i)
    any |= words[i * stride] & (((columns >> (8 * i)) & 0xFFu) * 0x0101010101010101ull);
  return rowsOf(any);
}

// Rows [lo, hi] of brick row b as bits 0..7 (none when they miss it).
inline unsigned rowSpan(int lo, int hi, int b) noexcept {
  const int l = std::max(lo - b * 8, 0), h = std::min(hi - b * 8, 7);
  return l > h ? 0u : ((0xFFu >> (7 - (h - l))) << l) & 0xFFu;
}

// Calls hit(j, bits) for each row j in [j0, j1] of brick row `by` whose bits (n words at `stride`,
// from cell `shift` of the first) are not all clear, until it returns true; true when it did.
// Where 2 rows or more hold a bit in a row of 3 bricks or more, only those with a bit in
// columns() (as in rowsWithBits(): the cells the brick row's rows may touch) are visited: next to
// a surface most bits lie outside the box's rows. Fewer rows or bricks seldom pay for columns().
template <typename Hit, typename Columns>
VOXBENCH_ALWAYS_INLINE bool forRowsWithBits(const std::uint64_t* words, int n, int stride, int shift, int by,
                                            int j0, int j1, Columns&& columns, Hit&& hit) {
  unsigned rows = rowsWithBits(words, n, stride) & rowSpan(j0, j1, by);
  if (const unsigned two = rows & (rows - 1); n >= 3 && two != 0)
    rows &= rowsWithBits(words, n, stride, columns());
  for (; rows != 0; rows &= rows - 1) {
    const auto row = static_cast<unsigned>(std::countr_zero(rows));
    const std::uint64_t bits = gatherRow(words, n, stride, row) >> shift;
    if (bits != 0 && hit(by * 8 + static_cast<int>(row), bits)) return true;
  }
  return false;
}

// The rotation's axes are all clear of the grid's (the cross products e_a x v_m are not
// degenerate): else the sweeps leave the box to the walk.
inline bool crossable(const Query& q) noexcept {
  for (int m = 0; m < 3; ++m) {
    for (int a = 0; a < 3; ++a) {
      if (!(1.0 - q.Q[a][m] * q.Q[a][m] >= 1e-12)) return false;
    }
    if (!(q.Q[1][m] >= 1e-12 && q.Q[2][m] >= 1e-12)) return false;
  }
  return true;
}

// Adds axes besides the grid's (Axes::add): the box's face normals, the cross products e_x x v_m
// (row bounds), and e_y x v_m and e_z x v_m (lines), as asked.
VOXBENCH_ALWAYS_INLINE void addAxes(Axes& axes, const Query& q, const double cr[3], bool faces, bool edgesX,
                                    bool edgesYZ) noexcept {
  // e_a x v_m (unit) and the box's half width along it, B_m1 |R[a][m2]| + B_m2 |R[a][m1]| (the
  // other two body axes m1, m2) over the normalisation.
  auto addEdge = [&](int a, int m) {
    double L[3] = {0.0, 0.0, 0.0};
    const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;  // e_a x v = (.., -v[a2] at a1, v[a1] at a2, ..)
    const double inv = 1.0 / std::sqrt(1.0 - q.Q[a][m] * q.Q[a][m]);
    L[a1] = -q.R[a2][m] * inv;
    L[a2] = q.R[a1][m] * inv;
    const int m1 = (m + 1) % 3, m2 = (m + 2) % 3;
    axes.add(L, cr, (q.B[m1] * q.Q[a][m2] + q.B[m2] * q.Q[a][m1]) * inv, false);
  };
  if (faces) {
    for (int m = 0; m < 3; ++m) {
      const double v[3] = {q.R[0][m], q.R[1][m], q.R[2][m]};
      axes.add(v, cr, q.B[m], true);
    }
  }
  if (edgesX) {
    for (int m = 0; m < 3; ++m) addEdge(0, m);
  }
  if (edgesYZ) {
    for (int m = 0; m < 3; ++m) {
      addEdge(1, m);
      addEdge(2, m);
    }
  }
}

// The cells of row j (layer k, as narrowRows()) among `bits` (from cell x.p0) that the box may
// touch, by the face normals and then the edge axes (added on the first row that needs them: most
// rows end at the faces); [cLo, cHi]: the cells it may overlap by more than the margin.
template <typename K>
VOXBENCH_ALWAYS_INLINE std::uint64_t touched(Axes& axes, bool& edgesAdded, const Query& q,
                                             const Bounds& bounds, int j, const K& k, std::uint64_t bits,
                                             double& cLo, double& cHi) noexcept {
  double pLo = bounds.x.p0, pHi = bounds.x.p1;
  cLo = bounds.x.c0;
  cHi = bounds.x.c1;
  axes.narrowCells(0, axes.nFaces, j, k, pLo, pHi, cLo, cHi);
  if ((bits & bounds.cells(pLo, pHi)) == 0) return 0;
  if (!edgesAdded) {
    addAxes(axes, q, bounds.cr, false, false, true);
    edgesAdded = true;
  }
  axes.narrowCells(axes.nFaces, axes.nLines, j, k, pLo, pHi, cLo, cHi);
  return bits & bounds.cells(pLo, pHi);
}

// Calls hit(j, bits) for each row j in [j0, j1] of layer k (as narrowRows()) that holds a bit in the
// columns the box's face normals may reach, until it returns true; true when it did. `words`: the
// layer's words of the first brick row, `stride` apart along x and `step` from one brick row to the
// next; `summary`: that brick row's occupancy (VoxelTree::occupiedBricks()), summaryWords() from one
// to the next. A brick row none of whose bricks in the box's bounds holds a cell is not read.
template <typename K, typename Hit>
VOXBENCH_ALWAYS_INLINE bool forReachableRows(const VoxelTree& t, const Axes& axes, const Bounds& bounds,
                                             const std::uint64_t* summary, const std::uint64_t* words,
                                             int stride, std::size_t step, int j0, int j1, const K& k,
                                             Hit&& hit) {
  const int bx0 = bounds.x.p0 >> 3, nbx = (bounds.x.p1 >> 3) - bx0 + 1, shift = bounds.x.p0 & 7;
  for (int by = j0 >> 3; by <= (j1 >> 3); ++by, summary += t.summaryWords(), words += step) {
    if (VoxelTree::occupiedBricks(summary, static_cast<unsigned>(bx0), nbx) == 0) continue;
    auto columns = [&] {  // by the face normals
      double lo = bounds.x.p0, hi = bounds.x.p1;
      axes.narrowSpan(0, axes.nFaces, std::max(j0, by * 8), std::min(j1, by * 8 + 7), k, lo, hi);
      return bounds.cells(lo, hi) << shift;
    };
    if (forRowsWithBits(words, nbx, stride, shift, by, j0, j1, columns, hit)) return true;
  }
  return false;
}

// An upright box's footprint: its two horizontal axes (the box's x and y axes: they bound the rows
// of every layer alike), the rows [j0, j1] it may touch and [c0j, c1j] it may overlap by more than
// the margin, and layersC, cleared where no layer can be overlapped (given as the z range's).
struct Footprint {
  Axes axes;
  int j0, j1, c0j, c1j;
  bool layersC;
  Footprint(const Query& q, const Bounds& bounds, bool layers) noexcept : layersC(layers) {
    for (int m = 0; m < 2; ++m) {
      const double L[3] = {q.R[0][m], q.R[1][m], 0.0};
      axes.add(L, bounds.cr, q.B[m], true);
    }
    double jP0 = bounds.y.p0, jP1 = bounds.y.p1, jC0 = bounds.y.c0, jC1 = bounds.y.c1;
    axes.narrowRows(0, jP0, jP1, jC0, jC1, layersC);
    j0 = ceilWide(std::max(jP0, -1.0));
    j1 = floorWide(std::min(jP1, 1e8));
    c0j = ceilWide(std::max(jC0, -1.0));
    c1j = floorWide(std::min(jC1, 1e8));
  }
};

template <Isa>
VOXBENCH_ALWAYS_INLINE Sweep upright(const VoxelTree& t, const Query& q, ExactCellTest& exact) noexcept {
  const Bounds bounds(t, q);
  if (const auto e = bounds.early()) return *e;
  const Range &x = bounds.x, &z = bounds.z;
  const Footprint f(q, bounds, z.c0 <= z.c1);
  const Axes& axes = f.axes;
  const int j0 = f.j0, j1 = f.j1, c0j = f.c0j, c1j = f.c1j;
  const bool layersC = f.layersC;

  const int bx0 = x.p0 >> 3, nbx = (x.p1 >> 3) - bx0 + 1;
  const int shift = x.p0 & 7;
  Band band;
  for (int by = j0 >> 3; by <= (j1 >> 3); ++by) {
    // The brick row's columns: the OR of their words over the possible (P) and the certain (C) z
    // layers.
    std::uint64_t colP[8] = {}, colC[8] = {}, any = 0;
    for (int bz = z.p0 >> 3; bz <= (z.p1 >> 3); ++bz) {
      if (t.occupiedBricks(static_cast<unsigned>(bx0), nbx, static_cast<unsigned>(by),
                           static_cast<unsigned>(bz)) == 0)
        continue;  // most bricks next to a surface hold no cell: not read
      const std::uint64_t* bricks =
          t.denseBrick(static_cast<unsigned>(bx0), static_cast<unsigned>(by), static_cast<unsigned>(bz));
      const int k0 = std::max(z.p0, bz * 8) & 7, k1 = std::min(z.p1, bz * 8 + 7) & 7;
      const int c0 = std::max(z.c0, bz * 8) - bz * 8, c1 = std::min(z.c1, bz * 8 + 7) - bz * 8;
      for (int bx = 0; bx < nbx; ++bx) {
        const std::uint64_t* w = bricks + bx * 8;
        std::uint64_t p = 0, c = 0;
        for (int k = k0; k <= k1; ++k) p |= w[k];
        for (int k = c0; k <= c1; ++k) c |= w[k];
        colP[bx] |= p;
        colC[bx] |= c;
        any |= p;
      }
    }
    if (any == 0) continue;
    auto columns = [&] {
      double lo = x.p0, hi = x.p1;
      axes.narrowSpan(0, axes.nLines, std::max(j0, by * 8), std::min(j1, by * 8 + 7), 0, lo, hi);
      return bounds.cells(lo, hi) << shift;
    };
    const bool hit =
        forRowsWithBits(colP, nbx, 1, shift, by, j0, j1, columns, [&](int j, std::uint64_t bitsP) {
          double pLo = x.p0, pHi = x.p1, cLo = x.c0, cHi = x.c1;
          axes.narrowCells(0, axes.nLines, j, 0, pLo, pHi, cLo, cHi);
          const std::uint64_t touch = bitsP & bounds.cells(pLo, pHi);
          if (touch == 0) return false;
          if (layersC && j >= c0j && j <= c1j &&
              ((gatherRow(colC, nbx, 1, static_cast<unsigned>(j & 7)) >> shift) & bounds.cells(cLo, cHi)) !=
                  0)
            return true;
          return addBand(band, j, -1, touch, t, x.p0, z.p0, z.p1, exact);
        });
    if (hit) return Sweep::kHit;
  }
  return bandHits(t, band, x.p0, z.p0, z.p1, exact) ? Sweep::kHit : Sweep::kFree;
}

template <Isa>
VOXBENCH_ALWAYS_INLINE Sweep rotated(const VoxelTree& t, const Query& q, ExactCellTest& exact) noexcept {
  const Bounds bounds(t, q);
  if (const auto e = bounds.early()) return *e;
  const Range &x = bounds.x, &y = bounds.y, &z = bounds.z;

  // The 12 axes besides the grid's: the box's 3 face normals and the 9 cross products e_a x v_m of
  // a grid axis with a box axis (unit length). A cross product is degenerate when v_m is within
  // 1e-6 of e_a (left to the walk); e_y x v_m and e_z x v_m (lines, added when a row first needs
  // them) have L_x = v_m,z / n and -v_m,y / n; e_x x v_m has L_x == 0 (row bounds).
  if (!crossable(q)) return Sweep::kUndecided;
  Axes axes;
  addAxes(axes, q, bounds.cr, true, true, false);
  bool edgesAdded = false;

  const int bx0 = x.p0 >> 3, nbx = (x.p1 >> 3) - bx0 + 1;
  const std::size_t brickRow = std::size_t{t.denseBricks()[0]} * 8;  // words from one brick row to the next
  Band band;
  for (int k = z.p0; k <= z.p1; ++k) {
    // Entering a layer of bricks: where none of its bricks in the box's bounds holds a cell, its
    // layers are skipped at once (above and below a surface most are empty).
    if (k == z.p0 || (k & 7) == 0) {
      const std::uint64_t* row =
          t.summaryRow(static_cast<unsigned>(y.p0 >> 3), static_cast<unsigned>(k >> 3));
      unsigned any = 0;
      for (int by = y.p0 >> 3; by <= (y.p1 >> 3); ++by, row += t.summaryWords())
        any |= VoxelTree::occupiedBricks(row, static_cast<unsigned>(bx0), nbx);
      if (any == 0) {
        k |= 7;  // the loop's ++k: the next brick layer
        continue;
      }
    }
    // The rows of this layer the box may touch (P) and may overlap (C).
    double jP0 = y.p0, jP1 = y.p1, jC0 = y.c0, jC1 = y.c1;
    bool layerC = k >= z.c0 && k <= z.c1;
    axes.narrowRows(k, jP0, jP1, jC0, jC1, layerC);
    const int j0 = ceilWide(std::max(jP0, -1.0)), j1 = floorWide(std::min(jP1, 1e8));
    const int c0j = ceilWide(std::max(jC0, -1.0)), c1j = floorWide(std::min(jC1, 1e8));
    if (j0 > j1) continue;
    const std::uint64_t* summary =
        t.layerSummaryRow(static_cast<unsigned>(j0 >> 3), static_cast<unsigned>(k));
    const std::uint64_t* layer = t.denseBrick(static_cast<unsigned>(bx0), static_cast<unsigned>(j0 >> 3),
                                              static_cast<unsigned>(k >> 3)) +
                                 (k & 7);
    const bool hit = forReachableRows(
        t, axes, bounds, summary, layer, 8, brickRow, j0, j1, k,
        [&](int j, std::uint64_t bits) VOXBENCH_LAMBDA_ALWAYS_INLINE {
          double cLo, cHi;
          const std::uint64_t touch = touched(axes, edgesAdded, q, bounds, j, k, bits, cLo, cHi);
          if (touch == 0) return false;
          if (layerC && j >= c0j && j <= c1j && (bits & bounds.cells(cLo, cHi)) != 0) return true;
          return addBand(band, j, k, touch, t, x.p0, 0, -1, exact);
        });
    if (hit) return Sweep::kHit;
  }
  return bandHits(t, band, x.p0, 0, -1, exact) ? Sweep::kHit : Sweep::kFree;
}

// The flat sweep, for maps no higher than VoxelTree::kFlatBricks bricks: the map's layers within
// the box's reach as one layer of tall cells, whose bits are the OR of their columns' layers
// (VoxelTree::flatColumn()). A tall cell holds every occupied cell of its column in those layers,
// and its separating axes are the cells' (both are axis-aligned boxes): where the box may touch no
// tall cell, it touches no cell. The occupied cells of the tall cells it may touch are then
// classified one by one on every axis: separated, overlapped by more than the margin (a hit), or
// left for FCL's test, run last.
template <Isa>
VOXBENCH_ALWAYS_INLINE Sweep flat(const VoxelTree& t, const Query& q, ExactCellTest& exact) noexcept {
  const Bounds bounds(t, q);
  if (const auto e = bounds.early()) return *e;
  if (!crossable(q)) return Sweep::kUndecided;
  const Range &x = bounds.x, &y = bounds.y, &z = bounds.z;
  const int k0 = z.p0, k1 = std::min(z.p1, t.denseLayers() - 1);
  if (k0 > k1) return Sweep::kFree;
  const TallLayer tall{0.5 * (k0 + k1), 0.5 * (k1 - k0)};  // layers k0..k1 as one
  Axes axes;
  addAxes(axes, q, bounds.cr, true, true, false);
  double jP0 = y.p0, jP1 = y.p1, jC0 = y.c0, jC1 = y.c1;
  bool layerC = false;
  axes.narrowRows(tall, jP0, jP1, jC0, jC1, layerC);
  const int j0 = ceilWide(std::max(jP0, -1.0)), j1 = floorWide(std::min(jP1, 1e8));
  if (j0 > j1) return Sweep::kFree;
  const int bx0 = x.p0 >> 3;
  const auto& o = t.denseOrigin();
  bool edgesAdded = false;
  DeferredCells<64> deferred;
  const auto kLayers = static_cast<std::uint32_t>(bitRange(k0, k1));  // of VoxelTree::flatLayers()
  const bool hit = forReachableRows(
      t, axes, bounds, t.flatSummaryRow(static_cast<unsigned>(j0 >> 3)),
      t.flatColumn(static_cast<unsigned>(bx0), static_cast<unsigned>(j0 >> 3)), 1, t.denseBricks()[0], j0, j1,
      tall, [&](int j, std::uint64_t bits) VOXBENCH_LAMBDA_ALWAYS_INLINE {
        double cLo, cHi;
        // The occupied cells of the tall cells the box may touch, on every axis.
        for (std::uint64_t touch = touched(axes, edgesAdded, q, bounds, j, tall, bits, cLo, cHi); touch != 0;
             touch &= touch - 1) {
          const int i = x.p0 + std::countr_zero(touch);
          // Its occupied layers in one load (VoxelTree::flatLayers()), so that only its occupied
          // cells are visited.
          for (std::uint32_t layers =
                   t.flatLayers(static_cast<unsigned>(i), static_cast<unsigned>(j)) & kLayers;
               layers != 0; layers &= layers - 1) {
            const int k = std::countr_zero(layers);
            const bool gridC =
                (i >= x.c0) & (i <= x.c1) & (j >= y.c0) & (j <= y.c1) & (k >= z.c0) & (k <= z.c1);
            const int c = axes.classify(i, j, k, gridC);
            if (c == 0) continue;
            if (c == 2) return true;
            const int cell[3] = {i + o[0], j + o[1], k + o[2]};
            if (deferred.add(cell, exact)) return true;
          }
        }
        return false;
      });
  return hit || deferred.anyHit(exact) ? Sweep::kHit : Sweep::kFree;
}

// The upright sweep on a map no higher than VoxelTree::kFlatBricks bricks: the rows' words come from
// the flat columns (all layers ORed: one word per column of bricks, where the upright sweep reads
// the bricks of every layer of bricks the box reaches), and each column the footprint may touch is
// then placed by its occupied layers (VoxelTree::flatLayers()). The box is a prism, so a cell is overlapped
// by more than the margin where its column is on the footprint's axes and its layer is within the
// box's z range shrunk by it: a hit; the cells of the columns it may touch in the layers it may
// touch are otherwise left for FCL's test (within the margin of touching on one of those axes).
template <Isa>
VOXBENCH_ALWAYS_INLINE Sweep uprightFlat(const VoxelTree& t, const Query& q, ExactCellTest& exact) noexcept {
  const Bounds bounds(t, q);
  if (const auto e = bounds.early()) return *e;
  const Range &x = bounds.x, &z = bounds.z;
  const int k0 = z.p0, k1 = std::min(z.p1, t.denseLayers() - 1);
  if (k0 > k1) return Sweep::kFree;
  const Footprint f(q, bounds, true);
  const Axes& axes = f.axes;
  const int j0 = f.j0, j1 = f.j1, c0j = f.c0j, c1j = f.c1j;
  if (j0 > j1) return Sweep::kFree;
  // Layers of VoxelTree::flatLayers() the box may touch, and overlap by more than the margin.
  const auto possible = static_cast<std::uint32_t>(bitRange(k0, k1));
  const auto certain =
      f.layersC ? static_cast<std::uint32_t>(bitRange(std::max(z.c0, k0), std::min(z.c1, k1))) : 0u;
  const auto& o = t.denseOrigin();
  DeferredCells<64> deferred;
  const bool hit = forReachableRows(
      t, axes, bounds, t.flatSummaryRow(static_cast<unsigned>(j0 >> 3)),
      t.flatColumn(static_cast<unsigned>(x.p0 >> 3), static_cast<unsigned>(j0 >> 3)), 1, t.denseBricks()[0],
      j0, j1, 0, [&](int j, std::uint64_t bits) VOXBENCH_LAMBDA_ALWAYS_INLINE {
        double pLo = x.p0, pHi = x.p1, cLo = x.c0, cHi = x.c1;
        axes.narrowCells(0, axes.nLines, j, 0, pLo, pHi, cLo, cHi);
        const std::uint64_t overlapped = j >= c0j && j <= c1j ? bounds.cells(cLo, cHi) : 0;
        for (std::uint64_t touch = bits & bounds.cells(pLo, pHi); touch != 0; touch &= touch - 1) {
          const int b = std::countr_zero(touch), i = x.p0 + b;
          const std::uint32_t layers = t.flatLayers(static_cast<unsigned>(i), static_cast<unsigned>(j));
          if (((overlapped >> b) & 1u) != 0 && (layers & certain) != 0) return true;
          for (std::uint32_t m = layers & possible; m != 0; m &= m - 1) {
            const int cell[3] = {i + o[0], j + o[1], std::countr_zero(m) + o[2]};
            if (deferred.add(cell, exact)) return true;
          }
        }
        return false;
      });
  return hit || deferred.anyHit(exact) ? Sweep::kHit : Sweep::kFree;
}

}  // namespace

#define VOXBENCH_SWEEP_PARAMS (const VoxelTree& t, const Query& q, ExactCellTest& exact)
VOXBENCH_ISA_COPIES(Sweep, sweepUpright, upright, VOXBENCH_SWEEP_PARAMS, (t, q, exact))
VOXBENCH_ISA_COPIES(Sweep, sweepRotated, rotated, VOXBENCH_SWEEP_PARAMS, (t, q, exact))
VOXBENCH_ISA_COPIES(Sweep, sweepFlat, flat, VOXBENCH_SWEEP_PARAMS, (t, q, exact))
VOXBENCH_ISA_COPIES(Sweep, sweepUprightFlat, uprightFlat, VOXBENCH_SWEEP_PARAMS, (t, q, exact))
#undef VOXBENCH_SWEEP_PARAMS

}  // namespace voxbench::collision::detail
