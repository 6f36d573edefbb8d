#include "planar_field.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "voxel_tree.hpp"

namespace voxbench::collision {

namespace {

constexpr double kFar = 1e30;  // a squared distance larger than any on the grid

// Squared distance transform along one line: d[q] = min_p f[p] + (q - p)^2 (Felzenszwalb and
// Huttenlocher's lower envelope of parabolas). f holds integers (or kFar); every d is exact.
void transformLine(const double* f, int n, double* d, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kFar) continue;  // no parabola (kFar's arithmetic would lose the others')
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kFar;
      z[1] = kFar;
      continue;
    }
    auto meet = [&](int p) {
      return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
    };
    double s = meet(v[k]);
    while (s <= z[k]) s = meet(v[--k]);  // z[0] = -kFar: k stays >= 0
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kFar;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q] = kFar;
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

PlanarField PlanarField::build(const VoxelTree& tree, double zLo, double zHi, double margin,
                               std::size_t maxBins) {
  PlanarField f;
  f.zLo_ = zLo;
  f.zHi_ = zHi;
  if (tree.empty()) return f;
  const int nx = tree.dims()[0], ny = tree.dims()[1], nz = tree.dims()[2];
  // The layers of cells whose z range [boundary(k), boundary(k + 1)] meets the grown band.
  int kLo = 0, kHi = nz - 1;
  while (kLo < nz && tree.boundary(2, kLo + 1) < zLo - margin) ++kLo;
  while (kHi >= 0 && tree.boundary(2, kHi) > zHi + margin) --kHi;

  // The columns of cells that hold a cell in the band, and their bounds.
  std::vector<std::uint64_t> columns((static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + 63) / 64,
                                     0);
  int lo[2] = {nx, ny}, hi[2] = {-1, -1};
  if (kLo <= kHi) {
    tree.forEachBlock([&](int x, int y, int z, std::uint64_t word) {
      std::uint64_t layers = 0;
      for (int l = 0; l < 4; ++l) {
        if (z + l >= kLo && z + l <= kHi) layers |= (word >> (16 * l)) & 0xFFFFu;
      }
      for (; layers != 0; layers &= layers - 1) {
        const int b = std::countr_zero(layers);
        const int i = x + (b & 3), j = y + (b >> 2);
        const std::size_t c =
            static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(j);
        columns[c / 64] |= std::uint64_t{1} << (c % 64);
        lo[0] = std::min(lo[0], i);
        lo[1] = std::min(lo[1], j);
        hi[0] = std::max(hi[0], i);
        hi[1] = std::max(hi[1], j);
      }
    });
  }
  const double res = tree.resolution();
  if (hi[0] < 0) {  // nothing in the band: every upright box at this height is free
    f.none_ = true;
    return f;
  }
  f.ox0_ = tree.boundary(0, lo[0]);
  f.oy0_ = tree.boundary(1, lo[1]);
  f.ox1_ = tree.boundary(0, hi[0] + 1);
  f.oy1_ = tree.boundary(1, hi[1] + 1);
  // The field covers the occupied columns' rectangle and `pad` cells around it (beyond it the
  // distance to the rectangle bounds the distance to the cells), in bins of half a cell (e = -1)
  // where that fits, else of 2^e cells.
  const int pad = static_cast<int>(std::ceil(kPadMetres / res));
  const int cx = hi[0] - lo[0] + 1 + 2 * pad, cy = hi[1] - lo[1] + 1 + 2 * pad;
  const int i0 = lo[0] - pad, j0 = lo[1] - pad;
  int e = -1;
  auto side = [](int cells, int ex) { return ex < 0 ? 2 * cells : (cells + (1 << ex) - 1) >> ex; };
  while (e < 20 && static_cast<double>(side(cx, e)) * side(cy, e) > static_cast<double>(maxBins)) ++e;
  const int w = side(cx, e), h = side(cy, e);
  f.w_ = w;
  f.h_ = h;
  f.bin_ = std::ldexp(res, e);
  f.invBin_ = 1.0 / f.bin_;
  f.x0_ = tree.boundary(0, 0) + i0 * res;
  f.y0_ = tree.boundary(1, 0) + j0 * res;
  f.x1_ = f.x0_ + w * f.bin_;
  f.y1_ = f.y0_ + h * f.bin_;

  // Occupied bins: a column in the band marks the bins it overlaps.
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (int j = lo[1]; j <= hi[1]; ++j) {
    for (int i = lo[0]; i <= hi[0]; ++i) {
      const std::size_t c =
          static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(j);
      if (((columns[c / 64] >> (c % 64)) & 1u) == 0) continue;
      const int a = i - i0, b = j - j0;
      if (e < 0) {
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx)
            occ[static_cast<std::size_t>(2 * a + dx) +
                static_cast<std::size_t>(w) * static_cast<std::size_t>(2 * b + dy)] = 1;
      } else {
        occ[static_cast<std::size_t>(a >> e) +
            static_cast<std::size_t>(w) * static_cast<std::size_t>(b >> e)] = 1;
      }
    }
  }

  // The squared distance, in bins, from each bin's centre to the nearest occupied bin's centre.
  const std::size_t n = occ.size();
  std::vector<double> d2(n, kFar);
  for (int b = 0; b < h; ++b) {
    const std::size_t row = static_cast<std::size_t>(b) * static_cast<std::size_t>(w);
    double last = -kFar;
    for (int a = 0; a < w; ++a) {
      if (occ[row + a]) {
        last = a;
        ++f.occupied_;
      }
      if (last > -kFar) d2[row + a] = (a - last) * (a - last);
    }
    last = kFar;
    for (int a = w - 1; a >= 0; --a) {
      if (occ[row + a]) last = a;
      if (last < kFar) d2[row + a] = std::min(d2[row + a], (last - a) * (last - a));
    }
  }
  {
    const int m = h;
    std::vector<double> col(static_cast<std::size_t>(m)), out(static_cast<std::size_t>(m));
    std::vector<int> v(static_cast<std::size_t>(m));
    std::vector<double> z(static_cast<std::size_t>(m) + 1);
    for (int a = 0; a < w; ++a) {
      for (int b = 0; b < m; ++b)
        col[static_cast<std::size_t>(b)] = d2[static_cast<std::size_t>(a) + static_cast<std::size_t>(w) * b];
      transformLine(col.data(), m, out.data(), v.data(), z.data());
      for (int b = 0; b < m; ++b)
        d2[static_cast<std::size_t>(a) + static_cast<std::size_t>(w) * b] = out[static_cast<std::size_t>(b)];
    }
  }
  // Lower bounds in 1/8 bins: the nearest occupied point lies in the nearest occupied bin, within its
  // half diagonal of that bin's centre; rounded down, with a relative margin against sqrt's rounding.
  f.lower_.resize(n);
  const double halfDiagonal = 0.5 * std::sqrt(2.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double lb = d2[i] >= kFar ? 65535.0 : (std::sqrt(d2[i]) - halfDiagonal) * 8.0 * (1.0 - 1e-12);
    f.lower_[i] = static_cast<std::uint16_t>(std::clamp(std::floor(lb), 0.0, 65535.0));
  }
  return f;
}

double PlanarField::distance(double x, double y) const noexcept {
  if (!(std::abs(x) < 1e12 && std::abs(y) < 1e12)) return 0.0;  // also NaN
  if (none_) return kNoCells;
  if (lower_.empty()) return 0.0;
  const double u = (x - x0_) * invBin_, v = (y - y0_) * invBin_;
  if (u < 0.0 || v < 0.0 || u >= w_ || v >= h_) {
    // Beyond the field: every occupied cell lies within the occupied columns' rectangle.
    const double dx = std::max({ox0_ - x, 0.0, x - ox1_}), dy = std::max({oy0_ - y, 0.0, y - oy1_});
    return std::hypot(dx, dy);
  }
  const int a = static_cast<int>(u), b = static_cast<int>(v);
  const double off = std::hypot(u - a - 0.5, v - b - 0.5);
  const double lb =
      lower_[static_cast<std::size_t>(a) + static_cast<std::size_t>(w_) * static_cast<std::size_t>(b)] *
          0.125 -
      off;
  return lb > 0.0 ? lb * bin_ : 0.0;
}

}  // namespace voxbench::collision
