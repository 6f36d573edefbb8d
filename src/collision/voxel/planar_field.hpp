#pragma once
// voxbench::collision::PlanarField: the clearance of an upright box at one height (docs/collision.md,
// "Planar clearance"). Over the occupied cells whose z range meets the box's z band only (ground
// below the band and canopy above it do not count), a 2D Euclidean distance transform over bins of
// the grid (half a cell, one cell or 2^e cells), stored as lower bounds: the distance from a bin's
// centre to the nearest occupied bin's centre, less that bin's half diagonal (the nearest occupied
// point lies in that bin), rounded down to 1/8 of a bin.
#include <cstdint>
#include <vector>

namespace voxbench::collision {

class VoxelTree;

class PlanarField {
 public:
  PlanarField() = default;

  /// The field of `tree`'s cells that meet [zLo, zHi] (metres, grown by `margin` each way), in bins
  /// of the finest size (half a cell, then one cell, then powers of two) that keeps at most
  /// `maxBins` of them.
  [[nodiscard]] static PlanarField build(const VoxelTree& tree, double zLo, double zHi, double margin,
                                         std::size_t maxBins = std::size_t{2} << 20);

  /// Metres of field around the occupied columns' rectangle.
  static constexpr double kPadMetres = 3.0;
  /// What distance() gives where the band holds no cell at all.
  static constexpr double kNoCells = 1e9;

  /// A lower bound (m) on the horizontal distance from (x, y) to every occupied cell in the band
  /// (0 for coordinates that are not finite).
  [[nodiscard]] double distance(double x, double y) const noexcept;

  /// The band the field was built for (the arguments of build()).
  [[nodiscard]] double zLo() const noexcept { return zLo_; }
  [[nodiscard]] double zHi() const noexcept { return zHi_; }
  /// Metres per bin side.
  [[nodiscard]] double binSize() const noexcept { return bin_; }
  [[nodiscard]] int width() const noexcept { return w_; }
  [[nodiscard]] int height() const noexcept { return h_; }
  /// Bins of the band that hold an occupied cell.
  [[nodiscard]] std::size_t occupiedBins() const noexcept { return occupied_; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept {
    return sizeof(*this) + lower_.capacity() * sizeof(std::uint16_t);
  }

 private:
  double zLo_ = 0.0, zHi_ = 0.0;
  double x0_ = 0.0, y0_ = 0.0;  // metres of the field's lower corner
  double bin_ = 0.0, invBin_ = 0.0;
  double x1_ = 0.0, y1_ = 0.0;                            // the field's upper corner
  double ox0_ = 0.0, oy0_ = 0.0, ox1_ = 0.0, oy1_ = 0.0;  // the occupied columns' rectangle (FCL's faces)
  bool none_ = false;                                     // no cell in the band
  int w_ = 0, h_ = 0;
  std::size_t occupied_ = 0;
  std::vector<std::uint16_t> lower_;  // per bin, x fastest: the lower bound in 1/8 bins
};

}  // namespace voxbench::collision
