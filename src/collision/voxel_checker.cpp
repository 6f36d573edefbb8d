#include "voxbench/collision/voxel_checker.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <climits>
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
inline int floorInt(double x) noexcept {
  return static_cast<int>(x + 8.0) - 8;
}
// floor() for |x| < 2^30.
inline int floorWide(double x) noexcept {
  return static_cast<int>(x + 1073741824.0) - 1073741824;
}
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
};

// The cells (s = 1) or 4^3 blocks (s = 4) of grid row (j, k) whose centres lie within the half
// widths w[m] along the three robot axes (and within xLimit of the centre along x), set up once per
// query so that a row costs a few multiply-adds. In index units the bounds of slab m are
// base - gy * j - gz * k; slabs whose axis is orthogonal to x ("flat") test |fy j + fz k + f0| <= w.
// The cell ranges [a, b] of one row (empty when a > b).
struct Range {
  int a, b;
};

struct RowClassifier {
  double lo[3], hi[3], gy[3], gz[3];
  double fy[3], fz[3], f0[3], fw[3];
  int n = 0, nf = 0;
  double xLo = 0.0, xHi = 0.0, maxX = 0.0;
  bool never = false;  // some width is negative: no centre qualifies

  RowClassifier(const Slab slabs[3], const double c[3], const double w[3], double xLimit, double s,
                double maxIndex) {
    maxX = maxIndex;
    xLo = (-xLimit - 0.5 * s + c[0]) / s;
    xHi = (xLimit - 0.5 * s + c[0]) / s;
    for (int m = 0; m < 3; ++m) {
      if (w[m] < 0.0) never = true;
      const Slab& sl = slabs[m];
      const double sy = sl.ry * s, sz = sl.rz * s, o = sl.ry * (0.5 * s - c[1]) + sl.rz * (0.5 * s - c[2]);
      if (sl.flat) {
        fy[nf] = sy;
        fz[nf] = sz;
        f0[nf] = o;
        fw[nf] = w[m];
        ++nf;
        continue;
      }
      const double half = std::abs(w[m] * sl.invR), shift = -o * sl.invR - 0.5 * s + c[0];
      lo[n] = (shift - half) / s;
      hi[n] = (shift + half) / s;
      gy[n] = sl.ry * sl.invR;
      gz[n] = sl.rz * sl.invR;
      ++n;
    }
  }

  // The qualifying index range of row (j, k), clipped to [xa, xb]; empty when a > b.
  [[nodiscard]] Range row(int j, int k, int xa, int xb) const noexcept {
    const double dj = j, dk = k;
    for (int f = 0; f < nf; ++f) {
      if (std::abs(fy[f] * dj + fz[f] * dk + f0[f]) > fw[f]) return Range{1, 0};
    }
    double a = xLo, b = xHi;
    for (int m = 0; m < n; ++m) {
      const double t = gy[m] * dj + gz[m] * dk;
      a = std::max(a, lo[m] - t);
      b = std::min(b, hi[m] - t);
    }
    if (!(a <= b)) return Range{1, 0};
    return Range{std::max(ceilInt(std::clamp(a, -4.0, maxX)), xa),
                 std::min(floorInt(std::clamp(b, -4.0, maxX)), xb)};
  }
};

// FclChecker's rotation, bit for bit: core::quaternion() and Eigen's toRotationMatrix(), with
// sin/cos of a zero angle replaced by their exact values (yaw-only poses skip four libm calls).
Eigen::Matrix3d fclRotation(const core::Pose& p) noexcept {
  const double hr = p.roll / 2, hp = p.pitch / 2, hy = p.yaw / 2;
  const double cr = hr == 0 ? 1.0 : std::cos(hr), sr = hr == 0 ? hr : std::sin(hr);
  const double cp = hp == 0 ? 1.0 : std::cos(hp), sp = hp == 0 ? hp : std::sin(hp);
  const double cy = std::cos(hy), sy = std::sin(hy);
  const core::QuaternionWxyz q{cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                               cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy};
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

struct ShellRow {
  int base, j, k;
  std::uint64_t bits;
};

}  // namespace

VoxelChecker::VoxelChecker(const env::Map& map, const core::BoxSize& box) : grid_(), box_(box) {
  const auto start = std::chrono::steady_clock::now();
  grid_ = VoxelGrid::build(map.tree());
  blocks_ = VoxelGrid::coarsen(grid_);
  radius_ = 0.5 * std::sqrt(box.x * box.x + box.y * box.y + box.z * box.z);
  const double side[3] = {box.x, box.y, box.z};
  const double minSide = std::max(std::min(box.x, std::min(box.y, box.z)), 1e-9);
  double sub2 = 0.0;
  for (int m = 0; m < 3; ++m) {
    sub_[m] = std::clamp(static_cast<int>(std::ceil(side[m] / minSide - 1e-9)), 1, 8);
    sub2 += (side[m] / sub_[m]) * (side[m] / sub_[m]);
  }
  subRadius_ = 0.5 * std::sqrt(sub2);
  slack_ = 1e-6 * grid_.resolution() + 1e-9;
  field_ = DistanceField::build(grid_, radius_ + 0.2, 0.1);
  buildTime_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start);
}

bool VoxelChecker::collides(const core::Pose& pose) const {
  countCheck();
  if (grid_.empty()) return false;

  const double invRes = 1.0 / grid_.resolution();
  const auto& dims = grid_.dims();
  double centreClearance = 0.0;  // the distance field's bound at the centre's block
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
    // The clearance of the centre's block exceeds the bounding sphere.
    if (!field_.empty()) {
      const double invK = 1.0 / field_.cellsPerBlock();
      centreClearance =
          field_.lowerBound(floorWide(u[0] * invK), floorWide(u[1] * invK), floorWide(u[2] * invK));
      if (centreClearance > radius_ + slack_) return false;
    }
    if (std::min(box_.x, std::min(box_.y, box_.z)) * invRes > 1e-3 &&
        grid_.occupied(floorInt(std::clamp(u[0], -4.0, dims[0] + 4.0)),
                       floorInt(std::clamp(u[1], -4.0, dims[1] + 4.0)),
                       floorInt(std::clamp(u[2], -4.0, dims[2] + 4.0)))) {
      return true;
    }
  }

  // The rotation exactly as FclChecker hands it to FCL.
  const Eigen::Matrix3d M = fclRotation(pose);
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

  // Sphere cover: every sub-box of the sub_ grid lies in a ball of subRadius_ around its centre; when
  // each ball's block has more clearance than that, nothing touches the box.
  // With an odd sub-box count per axis the middle ball is centred on the pose: when the centre's
  // clearance is below its radius the cover cannot succeed, so skip it.
  const bool middleFails = (sub_[0] & sub_[1] & sub_[2] & 1) != 0 && !(centreClearance > subRadius_ + slack_);
  if (!field_.empty() && !middleFails) {
    const double invKRes = invRes / field_.cellsPerBlock();
    const double o0 = grid_.boundary(0, 0), o1 = grid_.boundary(1, 0), o2 = grid_.boundary(2, 0);
    bool allFree = true;
    for (int a = 0; a < sub_[0] && allFree; ++a) {
      const double sa = (2.0 * a + 1.0 - sub_[0]) / sub_[0] * rb.B[0];
      for (int b = 0; b < sub_[1] && allFree; ++b) {
        const double sb = (2.0 * b + 1.0 - sub_[1]) / sub_[1] * rb.B[1];
        for (int d = 0; d < sub_[2]; ++d) {
          const double sd = (2.0 * d + 1.0 - sub_[2]) / sub_[2] * rb.B[2];
          const double p0 = rb.T[0] + rb.R[0][0] * sa + rb.R[0][1] * sb + rb.R[0][2] * sd;
          const double p1 = rb.T[1] + rb.R[1][0] * sa + rb.R[1][1] * sb + rb.R[1][2] * sd;
          const double p2 = rb.T[2] + rb.R[2][0] * sa + rb.R[2][1] * sb + rb.R[2][2] * sd;
          if (!(field_.lowerBound(floorWide((p0 - o0) * invKRes), floorWide((p1 - o1) * invKRes),
                                  floorWide((p2 - o2) * invKRes)) > subRadius_ + slack_)) {
            allFree = false;
            break;
          }
        }
      }
    }
    if (allFree) return false;
  }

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
  double qSum[3];
  for (int m = 0; m < 3; ++m) {
    Slab& s = slabs[m];
    const double r = rb.R[0][m];
    s.flat = std::abs(r) < 1e-200;
    s.invR = s.flat ? 0.0 : 1.0 / r;
    s.ry = rb.R[1][m];
    s.rz = rb.R[2][m];
    qSum[m] = rb.Q[0][m] + rb.Q[1][m] + rb.Q[2][m];
  }
  // Half widths along each robot axis, for cells (s = 1) and 4^3 blocks (s = 4): "in" holds the
  // centres of cells/blocks lying inside the box, "out" those of cells/blocks that may touch it.
  const auto& bdims = blocks_.dims();
  const double maxX = dims[0] + 4.0, maxBlockX = bdims[0] + 4.0;
  double w[3];
  for (int m = 0; m < 3; ++m) w[m] = Bu[m] - kMargin;
  const RowClassifier cellIn(slabs, c, w, 1e300, 1.0, maxX);
  for (int m = 0; m < 3; ++m) w[m] = Bu[m] + 0.5 * qSum[m] + kMargin;
  const RowClassifier cellOut(slabs, c, w, e[0] + 0.5 + kMargin, 1.0, maxX);
  for (int m = 0; m < 3; ++m) w[m] = Bu[m] - 2.0 * qSum[m] - kMargin;
  const RowClassifier blockIn(slabs, c, w, 1e300, 4.0, maxBlockX);
  for (int m = 0; m < 3; ++m) w[m] = Bu[m] + 2.0 * qSum[m] + kMargin;
  const RowClassifier blockOut(slabs, c, w, e[0] + 2.0 + kMargin, 4.0, maxBlockX);
  // Bits [a, b] of row (j, k) of `g`, word by word; calls f(base, word) for non-zero words.
  constexpr int kBX = VoxelGrid::kBrickX;
  auto anyIn = [](const VoxelGrid& g, Range r, int j, int k) {
    for (int b = r.a / kBX; r.a <= r.b && b <= r.b / kBX; ++b) {
      const int first = std::max(r.a, b * kBX) - b * kBX, last = std::min(r.b, b * kBX + kBX - 1) - b * kBX;
      if ((g.rowWord(b, j, k) & bitRange(first, last)) != 0) return true;
    }
    return false;
  };

  // 1. Quick accept: an occupied cell whose centre is inside the box, on the 3 x 3 x-rows nearest
  //    the centre (most colliding poses end here).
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
        const Range in = cellIn.row(j, k, lo[0], hi[0]);
        if (in.a <= in.b && anyIn(grid_, in, j, k)) return true;
      }
    }
  }

  // 2. Coarse hit search, from the centre out: a non-empty 4^3 block lying inside the box holds an
  //    occupied cell inside the box.
  if (!blockIn.never) {
    const int bLo[3] = {lo[0] / 4, lo[1] / 4, lo[2] / 4}, bHi[3] = {hi[0] / 4, hi[1] / 4, hi[2] / 4};
    const int jc = std::clamp(floorInt(std::clamp(c[1] * 0.25, -4.0, bdims[1] + 4.0)), bLo[1], bHi[1]);
    const int kc = std::clamp(floorInt(std::clamp(c[2] * 0.25, -4.0, bdims[2] + 4.0)), bLo[2], bHi[2]);
    for (int dk = 0; kc - dk >= bLo[2] || kc + dk <= bHi[2]; ++dk) {
      for (int sk = 0; sk < (dk == 0 ? 1 : 2); ++sk) {
        const int k = sk == 0 ? kc + dk : kc - dk;
        if (k < bLo[2] || k > bHi[2]) continue;
        for (int dj = 0; jc - dj >= bLo[1] || jc + dj <= bHi[1]; ++dj) {
          bool anyHere = false;
          for (int sj = 0; sj < (dj == 0 ? 1 : 2); ++sj) {
            const int j = sj == 0 ? jc + dj : jc - dj;
            if (j < bLo[1] || j > bHi[1]) continue;
            const Range in = blockIn.row(j, k, bLo[0], bHi[0]);
            if (in.a > in.b) continue;
            anyHere = true;
            if (anyIn(blocks_, in, j, k)) return true;
          }
          if (!anyHere && dj > 0) break;  // the inner region is convex: past its edge in j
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

  // 3. Every 4^3 block row that may touch the box; in its candidate blocks, every cell row.
  for (int bk = lo[2] / 4; bk <= hi[2] / 4; ++bk) {
    for (int bj = lo[1] / 4; bj <= hi[1] / 4; ++bj) {
      const Range ob = blockOut.row(bj, bk, lo[0] / 4, hi[0] / 4);
      if (ob.a > ob.b) continue;
      int first = INT_MAX, last = -1;  // occupied candidate blocks
      for (int b = ob.a / kBX; b <= ob.b / kBX; ++b) {
        const int f = std::max(ob.a, b * kBX) - b * kBX, l = std::min(ob.b, b * kBX + kBX - 1) - b * kBX;
        const std::uint64_t word = blocks_.rowWord(b, bj, bk) & bitRange(f, l);
        if (word == 0) continue;
        first = std::min(first, b * kBX + std::countr_zero(word));
        last = b * kBX + 63 - std::countl_zero(word);
      }
      if (last < 0) continue;
      const int xa = std::max(lo[0], 4 * first), xb = std::min(hi[0], 4 * last + 3);
      const int k0 = std::max(lo[2], 4 * bk), k1 = std::min(hi[2], 4 * bk + 3);
      const int j0 = std::max(lo[1], 4 * bj), j1 = std::min(hi[1], 4 * bj + 3);
      for (int k = k0; k <= k1; ++k) {
        for (int j = j0; j <= j1; ++j) {
          const Range out = cellOut.row(j, k, xa, xb);
          if (out.a > out.b) continue;
          for (int b = out.a / kBX; b <= out.b / kBX; ++b) {
            const int base = b * kBX;
            const int f = std::max(out.a, base) - base, l = std::min(out.b, base + kBX - 1) - base;
            std::uint64_t candidates = grid_.rowWord(b, j, k) & bitRange(f, l);
            if (candidates == 0) continue;
            const Range in = cellIn.row(j, k, std::max(out.a, base), std::min(out.b, base + kBX - 1));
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
  for (int r = 0; r < shellCount; ++r) {
    if (exactRow(shell[r])) return true;
  }
  return false;
}

}  // namespace voxbench::collision
