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

// One robot axis m seen along a grid x-row: the body coordinate is l(s) = r * s + off(j, k) with
// s = x - c0 in cells and off = ry * dy + rz * dz. |l| <= w holds for s between (wLo - off) * invR
// and (wHi - off) * invR, with wLo/wHi = -/+ w ordered by the sign of r.
struct Slab {
  bool flat = true;  // r == 0 (to the last denormal): l does not depend on s
  double invR = 0.0;
  double ry = 0.0, rz = 0.0;
  double inLo = 0.0, inHi = 0.0;    // +-(half side - margin): centres inside the box
  double outLo = 0.0, outHi = 0.0;  // +-(half side + the cell's half projection + margin)
  double inW = 0.0, outW = 0.0;     // the unsigned widths, for flat slabs
};

struct ShellRow {
  int base, j, k;
  std::uint64_t bits;
};

// The cell ranges [a, b] of one row (empty when a > b).
struct Range {
  int a, b;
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

  const double invRes = 1.0 / grid_.resolution();
  const auto& dims = grid_.dims();
  {
    // Rotation-free filters (the three sincos of the rotation cost more than most queries):
    // the cube around the box's bounding sphere must reach a non-empty brick, and an occupied
    // cell containing the box centre is a certain hit.
    const double radius = 0.5 * std::sqrt(box_.x * box_.x + box_.y * box_.y + box_.z * box_.z) * invRes + 1.0;
    const double u[3] = {(pose.x - grid_.boundary(0, 0)) * invRes, (pose.y - grid_.boundary(1, 0)) * invRes,
                         (pose.z - grid_.boundary(2, 0)) * invRes};
    int cubeLo[3], cubeHi[3];
    for (int a = 0; a < 3; ++a) {
      if (!(u[a] + radius >= 0.0 && u[a] - radius <= static_cast<double>(dims[a]))) return false;  // also NaN
      cubeLo[a] = std::max(floorInt(std::max(u[a] - radius, -4.0)), 0);
      cubeHi[a] = std::min(floorInt(std::min(u[a] + radius, dims[a] + 4.0)), dims[a] - 1);
    }
    if (!grid_.anyBrickIn(cubeLo, cubeHi)) return false;
    if (std::min(box_.x, std::min(box_.y, box_.z)) * invRes > 1e-3 &&
        grid_.occupied(floorInt(std::clamp(u[0], -4.0, dims[0] + 4.0)), floorInt(std::clamp(u[1], -4.0, dims[1] + 4.0)),
                       floorInt(std::clamp(u[2], -4.0, dims[2] + 4.0)))) {
      return true;
    }
  }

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
    const double r = rb.R[0][m];
    s.flat = std::abs(r) < 1e-200;
    s.invR = s.flat ? 0.0 : 1.0 / r;
    s.ry = rb.R[1][m];
    s.rz = rb.R[2][m];
    s.inW = Bu[m] - kMargin;
    s.outW = Bu[m] + 0.5 * (rb.Q[0][m] + rb.Q[1][m] + rb.Q[2][m]) + kMargin;
    const double sign = r > 0 ? 1.0 : -1.0;
    s.inLo = -sign * s.inW;
    s.inHi = sign * s.inW;
    s.outLo = -sign * s.outW;
    s.outHi = sign * s.outW;
  }
  const double xOut = e[0] + 0.5 + kMargin;
  const double maxX = dims[0] + 4.0;
  // Cells of row (dy, dz) whose centre is inside the box, clipped to [xa, xb].
  auto innerRange = [&](const double off[3], int xa, int xb) {
    double sLo = -1e300, sHi = 1e300;
    for (int m = 0; m < 3; ++m) {
      const Slab& s = slabs[m];
      if (s.flat) {
        if (std::abs(off[m]) > s.inW) return Range{1, 0};
        continue;
      }
      sLo = std::max(sLo, (s.inLo - off[m]) * s.invR);
      sHi = std::min(sHi, (s.inHi - off[m]) * s.invR);
    }
    return Range{std::max(ceilInt(std::clamp(sLo + c[0] - 0.5, -4.0, maxX)), xa),
                 std::min(floorInt(std::clamp(sHi + c[0] - 0.5, -4.0, maxX)), xb)};
  };
  // Cells of the row not separated from the box along any face axis, clipped to [xa, xb].
  auto outerRange = [&](const double off[3], int xa, int xb) {
    double sLo = -xOut, sHi = xOut;
    for (int m = 0; m < 3; ++m) {
      const Slab& s = slabs[m];
      if (s.flat) {
        if (std::abs(off[m]) > s.outW) return Range{1, 0};
        continue;
      }
      sLo = std::max(sLo, (s.outLo - off[m]) * s.invR);
      sHi = std::min(sHi, (s.outHi - off[m]) * s.invR);
    }
    return Range{std::max(ceilInt(std::clamp(sLo + c[0] - 0.5, -4.0, maxX)), xa),
                 std::min(floorInt(std::clamp(sHi + c[0] - 0.5, -4.0, maxX)), xb)};
  };
  auto offsets = [&](int j, int k, double off[3]) {
    const double dy = j + 0.5 - c[1], dz = k + 0.5 - c[2];
    for (int m = 0; m < 3; ++m) off[m] = slabs[m].ry * dy + slabs[m].rz * dz;
  };

  constexpr int kBX = VoxelGrid::kBrickX;
  // Quick accept: an occupied cell whose centre is inside the box, on the 3 x 3 x-rows nearest
  // the centre (most colliding poses end here).
  {
    const int jc = std::clamp(floorInt(std::clamp(c[1], -4.0, dims[1] + 4.0)), lo[1], hi[1]);
    const int kc = std::clamp(floorInt(std::clamp(c[2], -4.0, dims[2] + 4.0)), lo[2], hi[2]);
    static constexpr int kOrder[3] = {0, -1, 1};
    for (int dk : kOrder) {
      const int k = kc + dk;
      if (k < lo[2] || k > hi[2]) continue;
      for (int dj : kOrder) {
        const int j = jc + dj;
        if (j < lo[1] || j > hi[1]) continue;
        bool any = false;
        for (int b = lo[0] / kBX; b <= hi[0] / kBX && !any; ++b) any = grid_.rowWord(b, j, k) != 0;
        if (!any) continue;
        double off[3];
        offsets(j, k, off);
        const Range in = innerRange(off, lo[0], hi[0]);
        for (int b = in.a / kBX; in.a <= in.b && b <= in.b / kBX; ++b) {
          const int first = std::max(in.a, b * kBX) - b * kBX, last = std::min(in.b, b * kBX + kBX - 1) - b * kBX;
          if ((grid_.rowWord(b, j, k) & bitRange(first, last)) != 0) return true;
        }
      }
    }
  }

  ShellRow shell[96];
  int shellCount = 0;
  const double* bx = grid_.boundaries(0);
  const double* by = grid_.boundaries(1);
  const double* bz = grid_.boundaries(2);
  auto exactRow = [&](const ShellRow& row) {
    for (std::uint64_t bits = row.bits; bits != 0; bits &= bits - 1) {
      const int i = row.base + std::countr_zero(bits);
      int leafLo[3], leafHi[3];
      if (grid_.coarseLeaf(i, row.j, row.k, leafLo, leafHi)) {  // FCL tests the whole cube
        const double cubeLo[3] = {bx[leafLo[0]], by[leafLo[1]], bz[leafLo[2]]};
        const double cubeHi[3] = {bx[leafHi[0] + 1], by[leafHi[1] + 1], bz[leafHi[2] + 1]};
        if (detail::fclBoxBoxIntersect(cubeLo, cubeHi, rb)) return true;
        continue;
      }
      const double cellLo[3] = {bx[i], by[row.j], bz[row.k]};
      const double cellHi[3] = {bx[i + 1], by[row.j + 1], bz[row.k + 1]};
      if (detail::fclBoxBoxIntersect(cellLo, cellHi, rb)) return true;
    }
    return false;
  };

  constexpr int kCellsX = kBX * VoxelGrid::kChunkX;
  constexpr int kCellsY = VoxelGrid::kBrickY * VoxelGrid::kChunkY;
  constexpr int kCellsZ = VoxelGrid::kBrickZ * VoxelGrid::kChunkZ;
  for (int cz = lo[2] / kCellsZ; cz <= hi[2] / kCellsZ; ++cz) {
    for (int cy = lo[1] / kCellsY; cy <= hi[1] / kCellsY; ++cy) {
      for (int cx = lo[0] / kCellsX; cx <= hi[0] / kCellsX; ++cx) {
        const VoxelGrid::Chunk* chunk = grid_.chunk(cx, cy, cz);
        if (chunk == nullptr) continue;
        const int bx0 = std::max(lo[0] / kBX - cx * VoxelGrid::kChunkX, 0);
        const int bx1 = std::min(hi[0] / kBX - cx * VoxelGrid::kChunkX, VoxelGrid::kChunkX - 1);
        const int by0 = std::max(lo[1] / VoxelGrid::kBrickY - cy * VoxelGrid::kChunkY, 0);
        const int by1 = std::min(hi[1] / VoxelGrid::kBrickY - cy * VoxelGrid::kChunkY, VoxelGrid::kChunkY - 1);
        const int bz0 = std::max(lo[2] / VoxelGrid::kBrickZ - cz * VoxelGrid::kChunkZ, 0);
        const int bz1 = std::min(hi[2] / VoxelGrid::kBrickZ - cz * VoxelGrid::kChunkZ, VoxelGrid::kChunkZ - 1);
        const std::uint64_t columns = bitRange(bx0, bx1) * 0x1111111111111111ull;
        const std::uint64_t rows = bitRange(by0 * VoxelGrid::kChunkX, by1 * VoxelGrid::kChunkX + VoxelGrid::kChunkX - 1);
        for (int lbz = bz0; lbz <= bz1; ++lbz) {
          const int z0 = (cz * VoxelGrid::kChunkZ + lbz) * VoxelGrid::kBrickZ;
          const int ka = std::max(lo[2], z0) - z0, kb = std::min(hi[2], z0 + VoxelGrid::kBrickZ - 1) - z0;
          const std::uint64_t kSpread = bitRange(4 * ka, 4 * kb + 3) & 0x1111ull;
          for (std::uint64_t m = chunk->nonEmpty[static_cast<std::size_t>(lbz)] & columns & rows; m != 0; m &= m - 1) {
            const int b = std::countr_zero(m);
            const int lbx = b % VoxelGrid::kChunkX, lby = b / VoxelGrid::kChunkX;
            const std::uint32_t id =
                chunk->bricks[static_cast<std::size_t>(lbx + VoxelGrid::kChunkX * (lby + VoxelGrid::kChunkY * lbz))];
            const int y0 = (cy * VoxelGrid::kChunkY + lby) * VoxelGrid::kBrickY;
            const int ja = std::max(lo[1], y0) - y0, jb = std::min(hi[1], y0 + VoxelGrid::kBrickY - 1) - y0;
            std::uint64_t wanted = grid_.rowSummary(id) & (bitRange(ja, jb) * kSpread);
            if (wanted == 0) continue;
            const VoxelGrid::Brick& brick = grid_.brick(id);
            const int base = (cx * VoxelGrid::kChunkX + lbx) * kBX;
            const int xa = std::max(lo[0], base), xb = std::min(hi[0], base + kBX - 1);
            const std::uint64_t xMask = bitRange(xa - base, xb - base);
            for (; wanted != 0; wanted &= wanted - 1) {
              const int r = std::countr_zero(wanted);
              const std::uint64_t word = brick.rows[static_cast<std::size_t>(r)] & xMask;
              if (word == 0) continue;
              const int j = y0 + r % VoxelGrid::kBrickY, k = z0 + r / VoxelGrid::kBrickY;
              double off[3];
              offsets(j, k, off);
              const Range out = outerRange(off, xa, xb);
              if (out.a > out.b) continue;
              std::uint64_t candidates = word & bitRange(out.a - base, out.b - base);
              if (candidates == 0) continue;
              const Range in = innerRange(off, xa, xb);
              if (in.a <= in.b) {
                const std::uint64_t innerMask = bitRange(in.a - base, in.b - base);
                if ((candidates & innerMask) != 0) return true;
                candidates &= ~innerMask;
                if (candidates == 0) continue;
              }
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
  for (int r = 0; r < shellCount; ++r) {
    if (exactRow(shell[r])) return true;
  }
  return false;
}

}  // namespace voxbench::collision
