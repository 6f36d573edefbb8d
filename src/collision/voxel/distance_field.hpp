#pragma once
// voxbench::collision::DistanceField: a conservative clearance map over blocks of k^3 cells of a
// VoxelTree (uint8 counts of unit() metres, rounded down: true lower bounds), and ClearBits, the same
// against one clearance, one bit per block (docs/collision.md, "DistanceField and ClearBits").
#include <array>
#include <cstdint>
#include <vector>

namespace voxbench::collision {

class VoxelTree;
class ClearBits;

/// The tile table of DistanceField (and ClearBits, which shares it): blocks in tiles of 8^3 blocks,
/// from block `origin`, `extent` blocks per axis.
struct TileGrid {
  static constexpr unsigned kTile = 8;  // blocks per tile side
  std::array<int, 3> origin{};          // block coordinate of the first block of tile 0
  std::array<unsigned, 3> extent{};     // blocks covered by the tile table, per axis
  std::array<std::size_t, 3> tileDims{};

  /// Block (bx, by, bz)'s tile (its index in the tile table) and its coordinates within the tile;
  /// false beyond the table.
  [[nodiscard]] bool locate(int bx, int by, int bz, std::size_t& tile, unsigned local[3]) const noexcept {
    const unsigned x = static_cast<unsigned>(bx - origin[0]), y = static_cast<unsigned>(by - origin[1]),
                   z = static_cast<unsigned>(bz - origin[2]);
    if (x >= extent[0] || y >= extent[1] || z >= extent[2]) return false;
    tile = (x / kTile) + tileDims[0] * ((y / kTile) + tileDims[1] * static_cast<std::size_t>(z / kTile));
    local[0] = x % kTile;
    local[1] = y % kTile;
    local[2] = z % kTile;
    return true;
  }
};

class DistanceField {
 public:
  static constexpr int kTile = TileGrid::kTile;  // blocks per tile side

  DistanceField() = default;

  /// Clearance of `grid` up to at least `saturation` metres, with blocks of the smallest power-of-two
  /// cell count whose side is >= `minBlock` metres, made coarser while the work (stamped block
  /// visits) or the tile memory would exceed the budgets.
  [[nodiscard]] static DistanceField build(const VoxelTree& grid, double saturation, double minBlock,
                                           std::size_t maxBytes = std::size_t{96} << 20,
                                           std::size_t maxWork = std::size_t{200} << 20);

  [[nodiscard]] bool empty() const noexcept { return cellsPerBlock_ == 0; }
  /// Cells per block side (a power of two) and its log2.
  [[nodiscard]] int cellsPerBlock() const noexcept { return cellsPerBlock_; }
  [[nodiscard]] int log2CellsPerBlock() const noexcept { return log2_; }
  /// Metres per stored count.
  [[nodiscard]] double unit() const noexcept { return unit_; }
  [[nodiscard]] double saturation() const noexcept { return 255.0 * unit_; }

  /// Stored count for block (bx, by, bz) (block = floor(cell index / k)); 255 when saturated.
  [[nodiscard]] std::uint8_t at(int bx, int by, int bz) const noexcept {
    std::size_t tile;
    unsigned l[3];
    if (!grid_.locate(bx, by, bz, tile, l)) return 255;
    const std::uint32_t id = tileIds_[tile];
    if (id == 0) return 255;
    return tiles_[id][l[0] + kTile * (l[1] + kTile * l[2])];
  }
  /// Lower bound (metres) on the distance from any point of block (bx, by, bz) to an occupied cell.
  [[nodiscard]] double lowerBound(int bx, int by, int bz) const noexcept { return at(bx, by, bz) * unit_; }

  [[nodiscard]] std::size_t tileCount() const noexcept { return tiles_.size() - 1; }
  [[nodiscard]] std::size_t memoryBytes() const noexcept;

 private:
  friend class ClearBits;
  using Tile = std::array<std::uint8_t, kTile * kTile * kTile>;
  int cellsPerBlock_ = 0, log2_ = 0;
  double unit_ = 0.0;
  TileGrid grid_;
  std::vector<std::uint32_t> tileIds_;  // 0 = saturated
  std::vector<Tile> tiles_;             // tiles_[0] unused
};

/// Where a DistanceField's bound exceeds `clearance`: the same blocks, tiles and block coordinates,
/// one bit per block. Tiles with every bit alike share one copy.
class ClearBits {
 public:
  ClearBits() = default;
  ClearBits(const DistanceField& field, double clearance);

  [[nodiscard]] bool empty() const noexcept { return tiles_.empty(); }
  /// True when field.lowerBound(bx, by, bz) > clearance.
  [[nodiscard]] bool clear(int bx, int by, int bz) const noexcept {
    std::size_t tile;
    unsigned l[3];
    if (!grid_.locate(bx, by, bz, tile, l)) return beyond_;
    if (((allClear_[tile / 64] >> (tile % 64)) & 1u) != 0) return true;
    return ((tiles_[tileIds_[tile]][l[2]] >> (l[1] * kTile + l[0])) & 1u) != 0;
  }
  /// Tiles stored (the shared all-clear and all-blocked ones included).
  [[nodiscard]] std::size_t tileCount() const noexcept { return tiles_.size(); }
  [[nodiscard]] std::size_t memoryBytes() const noexcept;

 private:
  static constexpr int kTile = DistanceField::kTile;
  using Tile = std::array<std::uint64_t, kTile>;  // one word per z layer, bit y * 8 + x
  bool beyond_ = false;                           // the answer beyond the field's tiles (saturated)
  TileGrid grid_;                                 // the field's
  std::vector<std::uint32_t> tileIds_;
  std::vector<Tile> tiles_;  // tiles_[0]: the saturated one
  // One bit per tile of the table: every block of it clear. A query in empty space (most uniform
  // poses on a large map) reads this small table alone.
  std::vector<std::uint64_t> allClear_;
};

}  // namespace voxbench::collision
