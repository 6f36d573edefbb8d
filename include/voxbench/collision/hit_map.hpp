#pragma once
// voxbench::collision::HitMap: the points from which a ball, or an upright cylinder, centred there
// certainly (or possibly) reaches into an occupied cell of a VoxelTree: rotation-free "hit" and
// "free" certificates for the voxel checker, finer than DistanceField's.
//
// Index:
//   HitMap::build() - dilates the occupied units (g^3 cells, g a power of two) by the stamp of unit
//                     offsets k for which the shape reaches a cell of the unit k away whatever
//                     (kCertain) or for some (kPossible) positions of the centre in its unit and of
//                     the cell in its unit (per axis the two lie at most g (|k| + 1) - 1 and at
//                     least g max(|k| - 1, 0) cells apart), bit-parallel on a dense bitmap of units.
//   contains()      - the bit of the unit holding a point (grid cells).
//
// kCertain: a set bit means that for every point p of the unit's closed box some occupied cell's
// closed box meets the open shape centred at p. The voxel checker builds it for its box's inscribed
// shapes less a margin, so a hit it shows is a real overlap that FCL reports too.
// kPossible: a clear bit means that for no point p of the unit's closed box does an occupied cell's
// closed box meet the closed shape centred at p. Built for the box's circumscribed shape plus a
// margin, a clear bit is a real gap that FCL sees too.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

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

  HitMap() = default;

  /// The map of `shape` (sizes in cells) over `tree`, with the smallest unit whose bitmap takes at
  /// most `maxBytes` and whose build does at most `maxWork` word operations. Empty when the tree is
  /// empty, or no unit size fits, or (kCertain) no unit size shows any hit (the shape is smaller
  /// than a unit) or it would only repeat the occupied cells (the shape reaches no other cell).
  [[nodiscard]] static HitMap build(const VoxelTree& tree, Bound bound, Shape shape, double radius,
                                    double halfHeight, std::size_t maxBytes = std::size_t{16} << 20,
                                    std::size_t maxWork = std::size_t{64} << 20);

  [[nodiscard]] bool empty() const noexcept { return bits_.empty(); }
  /// Cells per unit side (a power of two).
  [[nodiscard]] int cellsPerUnit() const noexcept { return 1 << log2_; }
  [[nodiscard]] Bound bound() const noexcept { return bound_; }
  /// The bit of the unit holding (x, y, z), in grid cells (cell i spans [i, i + 1]): kCertain, the
  /// shape centred there certainly meets an occupied cell; kPossible, it may. False outside the
  /// map and when empty(). |x|, |y|, |z| < 2^30.
  [[nodiscard]] bool contains(double x, double y, double z) const noexcept {
    const unsigned ux = static_cast<unsigned>(floorExact(x * invUnit_) - lo_[0]);
    const unsigned uy = static_cast<unsigned>(floorExact(y * invUnit_) - lo_[1]);
    const unsigned uz = static_cast<unsigned>(floorExact(z * invUnit_) - lo_[2]);
    if (ux >= dims_[0] || uy >= dims_[1] || uz >= dims_[2]) return false;
    return ((bits_[(static_cast<std::size_t>(uz) * dims_[1] + uy) * words_ + ux / 64] >> (ux % 64)) & 1u) !=
           0;
  }
  /// The unit bit of unit (ux, uy, uz) in unit coordinates (cell index >> log2): for tests.
  [[nodiscard]] bool unitSet(int ux, int uy, int uz) const noexcept;
  [[nodiscard]] std::size_t memoryBytes() const noexcept { return bits_.capacity() * sizeof(std::uint64_t); }

 private:
  // floor() for |x| < 2^31 without a libm call, exact (the unit of a point on a face is the upper one).
  static int floorExact(double x) noexcept {
    const int i = static_cast<int>(x);
    return i - (x < static_cast<double>(i) ? 1 : 0);
  }

  Bound bound_ = Bound::kCertain;
  int log2_ = 0;
  double invUnit_ = 1.0;
  std::array<int, 3> lo_{};  // unit coordinate of the bitmap's first unit
  std::array<unsigned, 3> dims_{};
  std::size_t words_ = 0;  // words per x-row
  std::vector<std::uint64_t> bits_;
};

}  // namespace voxbench::collision
