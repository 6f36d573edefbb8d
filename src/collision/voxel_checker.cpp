#include "voxbench/collision/voxel_checker.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cmath>

#include "box_box_sat.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::collision {

namespace {

// Classification margin, in cells. Cells whose centre is within this distance of a classification
// boundary go to the exact test, so rounding in the fast path (~1e-11 cells) never decides.
constexpr double kMargin = 1e-6;

constexpr std::uint64_t bitRange(int lo, int hi) noexcept {  // bits lo..hi, 0 <= lo <= hi < 64
  return (~0ull >> (63 - (hi - lo))) << lo;
}

// floor() and ceil() for x >= -8 without a libm call; the margins make the last-ulp rounding harmless.
inline int floorInt(double x) noexcept { return static_cast<int>(x + 8.0) - 8; }
inline int ceilInt(double x) noexcept {
  const double y = x + 8.0;
  const int t = static_cast<int>(y);
  return (static_cast<double>(t) < y ? t + 1 : t) - 8;
}

// One robot axis m seen along a grid x-row: the body coordinate is l(s) = r * s + off(j, k), with
// s = x - c0 in cells.
struct Slab {
  double r = 0.0;      // R(0, m)
  double invR = 0.0;   // 1 / r (unused when flat)
  bool flat = true;    // r == 0 (to the last denormal): l does not depend on s
  double ry = 0.0;     // R(1, m)
  double rz = 0.0;     // R(2, m)
  double wIn = 0.0;    // half side minus margin: centres inside the box
  double wOut = 0.0;   // half side plus the cell's half projection plus margin
};

// Narrows [lo, hi] to the s with |r s + off| <= w. Returns false when empty.
inline bool clip(const Slab& slab, double off, double w, double& lo, double& hi) noexcept {
  if (slab.flat) return std::abs(off) <= w;
  double a = (-w - off) * slab.invR, b = (w - off) * slab.invR;
  if (a > b) std::swap(a, b);
  lo = std::max(lo, a);
  hi = std::min(hi, b);
  return lo <= hi;
}

struct ShellRow {
  int base, j, k;
  std::uint64_t bits;
};

}  // namespace

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box) : grid_(), box_(box) {
  const auto start = std::chrono::steady_clock::now();
  grid_ = VoxelGrid::build(map.tree());
  buildTime_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
}

bool VoxelChecker::collides(const core::Pose& pose) const {
  countCheck();
  if (grid_.empty()) return false;

  // The rotation exactly as FclChecker hands it to FCL.
  const core::QuaternionWxyz q = core::quaternion(pose);
  const Eigen::Matrix3d M = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
  detail::RobotBox rb{};
  const double side[3] = {box_.x, box_.y, box_.z};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      rb.R[i][j] = M(i, j);
      rb.Q[i][j] = std::abs(M(i, j));
    }
    rb.B[i] = side[i] * 0.5;
  }
  rb.T[0] = pose.x;
  rb.T[1] = pose.y;
  rb.T[2] = pose.z;
  rb.maxB = std::max(rb.B[0], std::max(rb.B[1], rb.B[2]));

  // Grid units: cell (i, j, k) spans [i, i + 1] x [j, j + 1] x [k, k + 1].
  const double invRes = 1.0 / grid_.resolution();
  const auto& dims = grid_.dims();
  double c[3], e[3], Bu[3];
  int lo[3], hi[3];
  for (int m = 0; m < 3; ++m) Bu[m] = rb.B[m] * invRes;
  for (int a = 0; a < 3; ++a) {
    c[a] = (rb.T[a] - grid_.boundary(a, 0)) * invRes;
    e[a] = rb.Q[a][0] * Bu[0] + rb.Q[a][1] * Bu[1] + rb.Q[a][2] * Bu[2];
    // Cells with |centre - c| <= e + 0.5 + margin along this axis.
    const double first = std::max(c[a] - e[a] - 1.0 - kMargin, -2.0);
    const double last = std::min(c[a] + e[a] + kMargin, static_cast<double>(dims[a]) + 2.0);
    if (last < 0.0 || first > static_cast<double>(dims[a] - 1)) return false;
    lo[a] = std::max(ceilInt(first), 0);
    hi[a] = std::min(floorInt(last), dims[a] - 1);
    if (lo[a] > hi[a]) return false;
  }

  Slab slabs[3];
  for (int m = 0; m < 3; ++m) {
    Slab& s = slabs[m];
    s.r = rb.R[0][m];
    s.flat = std::abs(s.r) < 1e-200;
    s.invR = s.flat ? 0.0 : 1.0 / s.r;
    s.ry = rb.R[1][m];
    s.rz = rb.R[2][m];
    const double halfProjection = 0.5 * (rb.Q[0][m] + rb.Q[1][m] + rb.Q[2][m]);
    s.wIn = Bu[m] - kMargin;
    s.wOut = Bu[m] + halfProjection + kMargin;
  }
  const double xOut = e[0] + 0.5 + kMargin;

  ShellRow shell[96];
  int shellCount = 0;
  const double* bx = grid_.boundaries(0);
  const double* by = grid_.boundaries(1);
  const double* bz = grid_.boundaries(2);
  auto exact = [&](int i, int j, int k) {
    const double cellLo[3] = {bx[i], by[j], bz[k]};
    const double cellHi[3] = {bx[i + 1], by[j + 1], bz[k + 1]};
    return detail::fclBoxBoxIntersect(cellLo, cellHi, rb);
  };
  auto exactRow = [&](const ShellRow& row) {
    for (std::uint64_t bits = row.bits; bits != 0; bits &= bits - 1) {
      if (exact(row.base + std::countr_zero(bits), row.j, row.k)) return true;
    }
    return false;
  };

  constexpr int kCellsX = VoxelGrid::kBrickX * VoxelGrid::kChunkX;
  constexpr int kCellsY = VoxelGrid::kBrickY * VoxelGrid::kChunkY;
  constexpr int kCellsZ = VoxelGrid::kBrickZ * VoxelGrid::kChunkZ;
  for (int cz = lo[2] / kCellsZ; cz <= hi[2] / kCellsZ; ++cz) {
    for (int cy = lo[1] / kCellsY; cy <= hi[1] / kCellsY; ++cy) {
      for (int cx = lo[0] / kCellsX; cx <= hi[0] / kCellsX; ++cx) {
        const VoxelGrid::Chunk* chunk = grid_.chunk(cx, cy, cz);
        if (chunk == nullptr) continue;
        const int bx0 = std::max(lo[0] / VoxelGrid::kBrickX - cx * VoxelGrid::kChunkX, 0);
        const int bx1 = std::min(hi[0] / VoxelGrid::kBrickX - cx * VoxelGrid::kChunkX, VoxelGrid::kChunkX - 1);
        const int by0 = std::max(lo[1] / VoxelGrid::kBrickY - cy * VoxelGrid::kChunkY, 0);
        const int by1 = std::min(hi[1] / VoxelGrid::kBrickY - cy * VoxelGrid::kChunkY, VoxelGrid::kChunkY - 1);
        const int bz0 = std::max(lo[2] / VoxelGrid::kBrickZ - cz * VoxelGrid::kChunkZ, 0);
        const int bz1 = std::min(hi[2] / VoxelGrid::kBrickZ - cz * VoxelGrid::kChunkZ, VoxelGrid::kChunkZ - 1);
        const std::uint64_t columns = bitRange(bx0, bx1) * 0x1111111111111111ull;
        const std::uint64_t rows = bitRange(by0 * VoxelGrid::kChunkX, by1 * VoxelGrid::kChunkX + VoxelGrid::kChunkX - 1);
        for (int lbz = bz0; lbz <= bz1; ++lbz) {
          for (std::uint64_t m = chunk->nonEmpty[static_cast<std::size_t>(lbz)] & columns & rows; m != 0; m &= m - 1) {
            const int b = std::countr_zero(m);
            const int lbx = b % VoxelGrid::kChunkX, lby = b / VoxelGrid::kChunkX;
            const VoxelGrid::Brick& brick = grid_.brick(
                chunk->bricks[static_cast<std::size_t>(lbx + VoxelGrid::kChunkX * (lby + VoxelGrid::kChunkY * lbz))]);
            const int base = (cx * VoxelGrid::kChunkX + lbx) * VoxelGrid::kBrickX;
            const int y0 = (cy * VoxelGrid::kChunkY + lby) * VoxelGrid::kBrickY;
            const int z0 = (cz * VoxelGrid::kChunkZ + lbz) * VoxelGrid::kBrickZ;
            const int xa = std::max(lo[0], base), xb = std::min(hi[0], base + VoxelGrid::kBrickX - 1);
            const std::uint64_t xMask = bitRange(xa - base, xb - base);
            for (int k = std::max(lo[2], z0); k <= std::min(hi[2], z0 + VoxelGrid::kBrickZ - 1); ++k) {
              const double dz = k + 0.5 - c[2];
              for (int j = std::max(lo[1], y0); j <= std::min(hi[1], y0 + VoxelGrid::kBrickY - 1); ++j) {
                const std::uint64_t word =
                    brick.rows[static_cast<std::size_t>((j - y0) + VoxelGrid::kBrickY * (k - z0))] & xMask;
                if (word == 0) continue;
                const double dy = j + 0.5 - c[1];
                double off[3];
                for (int s = 0; s < 3; ++s) off[s] = slabs[s].ry * dy + slabs[s].rz * dz;
                // Certain hits: centres inside the box.
                double inLo = -1e300, inHi = 1e300;
                bool inside = true;
                for (int s = 0; s < 3 && inside; ++s) inside = clip(slabs[s], off[s], slabs[s].wIn, inLo, inHi);
                std::uint64_t innerMask = 0;
                if (inside) {
                  const int ia = std::max(ceilInt(std::max(inLo + c[0] - 0.5, -4.0)), xa);
                  const int ib = std::min(floorInt(std::min(inHi + c[0] - 0.5, dims[0] + 4.0)), xb);
                  if (ia <= ib) {
                    innerMask = bitRange(ia - base, ib - base);
                    if ((word & innerMask) != 0) return true;
                  }
                }
                // Possible hits: not separated along any face axis.
                double outLo = -xOut, outHi = xOut;
                bool near = true;
                for (int s = 0; s < 3 && near; ++s) near = clip(slabs[s], off[s], slabs[s].wOut, outLo, outHi);
                if (!near) continue;
                const int oa = std::max(ceilInt(std::max(outLo + c[0] - 0.5, -4.0)), xa);
                const int ob = std::min(floorInt(std::min(outHi + c[0] - 0.5, dims[0] + 4.0)), xb);
                if (oa > ob) continue;
                const std::uint64_t candidates = word & bitRange(oa - base, ob - base) & ~innerMask;
                if (candidates == 0) continue;
                const ShellRow row{base, j, k, candidates};
                if (shellCount < static_cast<int>(std::size(shell))) {
                  shell[shellCount++] = row;
                } else if (exactRow(row)) {
                  return true;
                }
              }
            }
          }
        }
      }
    }
  }
  for (int r = 0; r < shellCount; ++r) {
    if (exactRow(shell[r])) return true;
  }
  return false;
}

}  // namespace voxbench::collision
