#pragma once
// voxbench::collision::HitMap: the points from which a ball, or an upright cylinder, centred there
// certainly (kCertain) or possibly (kPossible) reaches an occupied cell of a VoxelTree, in units of
// g^3 cells: the voxel checker's rotation-free hit and free certificates (docs/collision.md,
// "HitMap"). Its sparse layout answers bit for bit what the dense bitmap of the same units would.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "voxbench/core/huge_pages.hpp"

namespace voxbench::collision {

class VoxelTree;

class HitMap {
 public:
  enum class Shape {
    kBall,      // the ball of radius `radius`
    kCylinder,  // the cylinder of radius `radius` and half-height `halfHeight`, axis along z
  };

  enum class Bound {
    kCertain,   // set: every point of the unit reaches an occupied cell
    kPossible,  // clear: no point of the unit reaches one
  };

  /// How the bricks of a map are stored (for tests and the benchmark's report).
  struct Layout {
    std::size_t clearBricks = 0, setBricks = 0, storedBricks = 0;  // bricks inside the unit bounds' bricks
    std::size_t tables = 0;                                        // superbricks with a table
    std::size_t flaggedSuperbricks = 0;  // superbricks all clear or all set (no table)
    bool direct = false;                 // one entry per brick replaces the superbricks' tables
    bool dense = false;                  // every brick stored (no table, no flags)
  };

  /// How bricks are found (kAuto: every brick where they take at most build()'s maxDenseBytes,
  /// else the direct table where it takes no more than twice the tables' memory or at most 256 KiB;
  /// the others for tests).
  enum class Index { kAuto, kSuperbricks, kDirect, kDense };

  HitMap() = default;

  /// build()'s default bound on its work (word operations).
  static constexpr std::size_t kDefaultWork = std::size_t{64} << 20;

  /// The map of `shape` (sizes in cells) over `tree`, with the smallest unit whose tables take at
  /// most `maxBytes` and whose build does at most `maxWork` word operations. Empty when the tree is
  /// empty, or no unit size fits, or (kCertain) no unit size shows any hit (the shape is smaller
  /// than a unit) or it would only repeat the occupied cells (the shape reaches no other cell).
  /// `maxDenseBytes`: kAuto stores every brick where they take at most this (see "Layout").
  [[nodiscard]] static HitMap build(const VoxelTree& tree, Bound bound, Shape shape, double radius,
                                    double halfHeight, std::size_t maxBytes = std::size_t{16} << 20,
                                    std::size_t maxWork = kDefaultWork, Index lookup = Index::kAuto,
                                    std::size_t maxDenseBytes = 0);

  [[nodiscard]] bool empty() const noexcept { return top_.empty(); }
  /// Cells per unit side (a power of two).
  [[nodiscard]] int cellsPerUnit() const noexcept { return 1 << log2_; }
  [[nodiscard]] Bound bound() const noexcept { return bound_; }
  /// The bit of the unit holding (x, y, z), in grid cells (cell i spans [i, i + 1]): kCertain, the
  /// shape centred there certainly meets an occupied cell; kPossible, it may. False outside the
  /// map and when empty(). |x|, |y|, |z| < 2^30.
  /// kRound: the rounding down by SSE4.1's round instruction, for callers compiled for x86-64-v3
  /// (two instructions instead of five); the same answers.
  template <bool kRound = false>
  [[nodiscard]] bool contains(double x, double y, double z) const noexcept {
    return bit(unitOf<kRound>(x, 0), unitOf<kRound>(y, 1), unitOf<kRound>(z, 2));
  }
  /// True when contains(c + R d) for one of the n offsets d (cells; R grid from body axes), tried
  /// in order: the same bits as n calls of contains(), with the unit scale folded into c and R
  /// (a power of two: exact). kRound as for contains().
  template <bool kRound = false>
  [[nodiscard]] bool containsAny(const double c[3], const double R[3][3], const std::array<double, 3>* d,
                                 int n) const noexcept {
    double cs[3], Rs[3][3];
    for (int a = 0; a < 3; ++a) {
      cs[a] = c[a] * invUnit_;
      for (int m = 0; m < 3; ++m) Rs[a][m] = R[a][m] * invUnit_;
    }
    for (int i = 0; i < n; ++i) {
      const double* o = d[i].data();
      unsigned v[3];
      for (int a = 0; a < 3; ++a)
        v[a] = unitAt<kRound>(cs[a] + Rs[a][0] * o[0] + Rs[a][1] * o[1] + Rs[a][2] * o[2], a);
      if (bit(v[0], v[1], v[2])) return true;
    }
    return false;
  }
  /// Starts loading what contains(x, y, z) reads beyond the superbrick table (which is small enough
  /// to stay in cache): the brick table entry (or the direct table's, or the brick itself).
  template <bool kRound = false>
  void prefetch(double x, double y, double z) const noexcept {
    const unsigned ux = unitOf<kRound>(x, 0), uy = unitOf<kRound>(y, 1), uz = unitOf<kRound>(z, 2);
    if (!inside(ux, uy, uz)) return;
    if (!dense_.empty()) {
      __builtin_prefetch(&dense_[directEntry(ux, uy, uz)].w[uz & 7u]);
      return;
    }
    if (!direct_.empty()) {
      __builtin_prefetch(&direct_[directEntry(ux, uy, uz)]);
      return;
    }
    const std::uint32_t e = superbrick(ux, uy, uz);
    if (e >= 2) __builtin_prefetch(&tables_[tableEntry(e, ux, uy, uz)]);
  }
  /// The unit bit of unit (ux, uy, uz) in unit coordinates (cell index >> log2): for tests.
  [[nodiscard]] bool unitSet(int ux, int uy, int uz) const noexcept;
  [[nodiscard]] std::size_t memoryBytes() const noexcept {
    return top_.capacity() * sizeof(std::uint32_t) + tables_.capacity() * sizeof(std::uint32_t) +
           direct_.capacity() * sizeof(std::uint32_t) + bricks_.capacity() * sizeof(Brick) +
           dense_.capacity() * sizeof(Brick);
  }
  [[nodiscard]] Layout layout() const noexcept { return layout_; }

 private:
  class Builder;  // one unit size's attempt (hit_map.cpp)

  struct alignas(64) Brick {
    std::uint64_t w[8];  // w[z]: bit 8 y + x
  };

  // Replaces the superbricks' tables by every brick or by one entry per brick, where `lookup` asks
  // for it or (kAuto) the sizes allow it (see "Layout").
  void chooseIndex(Index lookup, std::size_t maxDenseBytes, std::size_t maxBytes);

  // floor() for |x| < 2^31 without a libm call, exact (the unit of a point on a face is the upper one).
  // kRound: by the round instruction (only in code compiled for SSE4.1: elsewhere a libm call).
  template <bool kRound>
  static int floorExact(double x) noexcept {
    if constexpr (kRound) {
      return static_cast<int>(__builtin_floor(x));
    } else {
      const int i = static_cast<int>(x);
      return i - (x < static_cast<double>(i) ? 1 : 0);
    }
  }

  // The unit holding coordinate v (grid cells) along `axis`, relative to lo_ (wrapped negatives are
  // outside).
  template <bool kRound>
  [[nodiscard]] unsigned unitOf(double v, int axis) const noexcept {
    return unitAt<kRound>(v * invUnit_, axis);
  }
  // The same for a coordinate already in units (v * invUnit_).
  template <bool kRound>
  [[nodiscard]] unsigned unitAt(double scaled, int axis) const noexcept {
    return static_cast<unsigned>(floorExact<kRound>(scaled) - lo_[static_cast<std::size_t>(axis)]);
  }
  [[nodiscard]] bool inside(unsigned x, unsigned y, unsigned z) const noexcept {
    return x < dims_[0] && y < dims_[1] && z < dims_[2];
  }
  // The superbrick entry of unit (x, y, z) relative to lo_, inside().
  [[nodiscard]] std::uint32_t superbrick(unsigned x, unsigned y, unsigned z) const noexcept {
    return top_[(static_cast<std::size_t>(z >> 6) * topDims_[1] + (y >> 6)) * topDims_[0] + (x >> 6)];
  }
  // The position in tables_ of unit (x, y, z)'s brick entry, in the table of superbrick entry e >= 2.
  [[nodiscard]] static std::size_t tableEntry(std::uint32_t e, unsigned x, unsigned y, unsigned z) noexcept {
    return (static_cast<std::size_t>(e - 2) << 9) +
           ((((z >> 3) & 7u) << 6) | (((y >> 3) & 7u) << 3) | ((x >> 3) & 7u));
  }

  // The position in direct_ of unit (x, y, z)'s brick entry.
  [[nodiscard]] std::size_t directEntry(unsigned x, unsigned y, unsigned z) const noexcept {
    return (static_cast<std::size_t>(z >> 3) * brickDims_[1] + (y >> 3)) * brickDims_[0] + (x >> 3);
  }

  // The bit of unit (x, y, z) relative to lo_ (wrapped negatives are outside).
  [[nodiscard]] bool bit(unsigned x, unsigned y, unsigned z) const noexcept {
    if (!inside(x, y, z)) return false;
    if (!dense_.empty())
      return ((dense_[directEntry(x, y, z)].w[z & 7u] >> (((y & 7u) << 3) | (x & 7u))) & 1u) != 0;
    std::uint32_t e;
    if (!direct_.empty()) {
      e = direct_[directEntry(x, y, z)];
    } else {
      e = superbrick(x, y, z);
      if (e < 2) return e != 0;
      e = tables_[tableEntry(e, x, y, z)];
    }
    if (e < 2) return e != 0;
    return ((bricks_[e - 2].w[z & 7u] >> (((y & 7u) << 3) | (x & 7u))) & 1u) != 0;
  }

  Bound bound_ = Bound::kCertain;
  int log2_ = 0;
  double invUnit_ = 1.0;
  std::array<int, 3> lo_{};  // unit coordinate of the first unit
  std::array<unsigned, 3> dims_{};
  std::array<unsigned, 3> topDims_{};    // superbricks per axis
  std::array<unsigned, 3> brickDims_{};  // bricks per axis
  std::vector<std::uint32_t> top_;       // per superbrick: 0 clear, 1 set, 2 + table
  std::vector<std::uint32_t, core::HugePageAllocator<std::uint32_t>>
      tables_;                         // 512 per table, per brick: 0 clear, 1 set, 2 + brick
  std::vector<std::uint32_t> direct_;  // per brick, when tables_ is not kept: 0 clear, 1 set, 2 + brick
  std::vector<Brick, core::HugePageAllocator<Brick>> bricks_;
  std::vector<Brick, core::HugePageAllocator<Brick>> dense_;  // every brick, in directEntry() order
  Layout layout_;
};

}  // namespace voxbench::collision
