#pragma once
// voxbench::collision::VoxelGrid: the occupied cells of an OctoMap exactly as FCL's fcl::OcTree
// sees them, stored as a sparse bricked bit grid for fast box queries.
//
// Index:
//   VoxelGrid::build()   - walks the octree the way FCL's box-vs-OcTree traversal does.
//   Brick, Chunk         - 64x4x4-cell bit bricks (one 64-bit word per x-row) grouped 4x16x16
//                          into chunks; empty and full bricks are shared, empty chunks absent.
//   boundary()           - FCL's own floating-point coordinate of every cell face.
//   coarsen()            - the 4x4x4-block occupancy grid the checker uses as a coarse level.
//
// What counts as occupied (read from fcl/geometry/octree/octree-inl.h and
// fcl/narrowphase/detail/traversal/octree/octree_solver-inl.h, FCL 0.7):
//   - a leaf is occupied when its log-odds >= the tree's occupancy threshold (log-odds), free
//     when <= 0, uncertain otherwise; only occupied leaves can collide;
//   - an inner node is descended only when it is itself occupied (>= threshold): FCL prunes
//     free and uncertain inner nodes without looking at their children;
//   - a pruned (coarse) leaf is one big cube; here it is expanded into its finest cells, whose
//     union is the same cube;
//   - a cell's faces are FCL's: the root box [-2^d r/2, 2^d r/2] halved recursively with
//     (min + max) * 0.5, so the SAT sees bit-identical voxel boxes.
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace octomap {
class OcTree;
}

namespace voxbench::collision {

class VoxelGrid {
 public:
  static constexpr int kBrickX = 64, kBrickY = 4, kBrickZ = 4;     // cells per brick
  static constexpr int kChunkX = 4, kChunkY = 16, kChunkZ = 16;    // bricks per chunk
  static constexpr std::uint32_t kEmptyBrick = 0, kFullBrick = 1;  // shared brick ids

  /// 16 x-rows of 64 cells; row index = y + 4 * z (cells within the brick), bit = x.
  struct Brick {
    std::array<std::uint64_t, kBrickY * kBrickZ> rows{};
  };
  /// Brick ids of a 4x16x16-brick chunk and, per brick layer z, a mask of its non-empty bricks
  /// (bit = by * 4 + bx).
  struct Chunk {
    std::array<std::uint32_t, kChunkX * kChunkY * kChunkZ> bricks{};
    std::array<std::uint64_t, kChunkZ> nonEmpty{};
  };

  /// An empty grid (no occupied cell).
  VoxelGrid();

  /// The occupied cells of `tree` as FCL sees them. Not thread-safe while building; the result is
  /// immutable.
  [[nodiscard]] static VoxelGrid build(const octomap::OcTree& tree);

  /// The 4x4x4-block occupancy of `fine`: cell (I, J, K) of the result is occupied when any of the
  /// fine cells [4I, 4I + 3] x [4J, 4J + 3] x [4K, 4K + 3] is. Only the bit grid is filled (no
  /// boundaries, no coarse leaves): it is a filter for box queries, not a map.
  [[nodiscard]] static VoxelGrid coarsen(const VoxelGrid& fine);

  /// True when no cell is occupied.
  [[nodiscard]] bool empty() const noexcept { return occupiedCells_ == 0; }
  /// Cells per axis of the grid (covers every occupied cell; cell 0 is octree key keyOrigin()).
  [[nodiscard]] const std::array<int, 3>& dims() const noexcept { return dims_; }
  [[nodiscard]] const std::array<int, 3>& keyOrigin() const noexcept { return keyOrigin_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  /// FCL's coordinate of the lower face of cell `index` on `axis` (index in [0, dims()[axis]]).
  [[nodiscard]] double boundary(int axis, int index) const noexcept {
    return boundaries_[static_cast<std::size_t>(axis)][static_cast<std::size_t>(index)];
  }
  /// Pointer to the boundary table of `axis` (dims()[axis] + 1 entries).
  [[nodiscard]] const double* boundaries(int axis) const noexcept {
    return boundaries_[static_cast<std::size_t>(axis)].data();
  }

  /// When occupied cell (i, j, k) comes from a pruned coarse leaf, that leaf's inclusive cell
  /// range (FCL tests the leaf as one box; near-exact ties round differently on its cells).
  [[nodiscard]] bool coarseLeaf(int i, int j, int k, int lo[3], int hi[3]) const;

  /// True when grid cell (i, j, k) is occupied; cells outside the grid are free.
  [[nodiscard]] bool occupied(int i, int j, int k) const noexcept;

  /// The chunk at chunk coordinates (cx, cy, cz), or nullptr when it has no occupied cell or is
  /// outside the grid.
  [[nodiscard]] const Chunk* chunk(int cx, int cy, int cz) const noexcept {
    if (cx < 0 || cy < 0 || cz < 0 || cx >= chunkDims_[0] || cy >= chunkDims_[1] || cz >= chunkDims_[2]) {
      return nullptr;
    }
    const std::uint32_t id = chunkIds_[index(cx, cy, cz)];
    return id == 0 ? nullptr : &chunks_[id];
  }
  [[nodiscard]] const Brick& brick(std::uint32_t id) const noexcept { return bricks_[id]; }
  /// True when a non-empty brick overlaps the inclusive cell box [lo, hi] (clamped to the grid).
  [[nodiscard]] bool anyBrickIn(const int lo[3], const int hi[3]) const noexcept;
  /// Bit r set when row r of brick `id` has an occupied cell.
  [[nodiscard]] std::uint16_t rowSummary(std::uint32_t id) const noexcept { return rowSummaries_[id]; }
  /// Occupancy bits of cells [64 bx, 64 bx + 63] of x-row (j, k) (bit = x - 64 bx); 0 outside.
  [[nodiscard]] std::uint64_t rowWord(int bx, int j, int k) const noexcept {
    if (!dense_.empty()) {
      if (static_cast<unsigned>(bx) >= static_cast<unsigned>(denseWords_) ||
          static_cast<unsigned>(j) >= static_cast<unsigned>(dims_[1]) ||
          static_cast<unsigned>(k) >= static_cast<unsigned>(dims_[2])) {
        return 0;
      }
      return dense_[static_cast<std::size_t>(bx) +
                    static_cast<std::size_t>(denseWords_) *
                        (static_cast<std::size_t>(j) +
                         static_cast<std::size_t>(dims_[1]) * static_cast<std::size_t>(k))];
    }
    const int by = j / kBrickY, bz = k / kBrickZ;
    const Chunk* c = chunk(bx / kChunkX, by / kChunkY, bz / kChunkZ);
    if (c == nullptr || j < 0 || k < 0 || bx < 0) return 0;
    const std::uint32_t id = c->bricks[static_cast<std::size_t>(
        bx % kChunkX + kChunkX * (by % kChunkY + kChunkY * (bz % kChunkZ)))];
    return bricks_[id].rows[static_cast<std::size_t>(j % kBrickY + kBrickY * (k % kBrickZ))];
  }
  [[nodiscard]] const std::array<int, 3>& chunkDims() const noexcept { return chunkDims_; }
  /// True when rowWord() reads a dense row table (built when it takes at most kDenseRowBytes and at
  /// most twice the sparse bricks, or 1 MiB).
  [[nodiscard]] bool denseRows() const noexcept { return !dense_.empty(); }
  static constexpr std::size_t kDenseRowBytes = std::size_t{48} << 20;

  [[nodiscard]] std::size_t occupiedCells() const noexcept { return occupiedCells_; }
  [[nodiscard]] std::size_t dataBricks() const noexcept { return bricks_.size() - 2; }
  [[nodiscard]] std::size_t chunkCount() const noexcept { return chunks_.size() - 1; }
  /// Bytes held by the grid (capacity of every table).
  [[nodiscard]] std::size_t memoryBytes() const noexcept;

 private:
  [[nodiscard]] std::size_t index(int cx, int cy, int cz) const noexcept {
    return static_cast<std::size_t>(cx) +
           static_cast<std::size_t>(chunkDims_[0]) *
               (static_cast<std::size_t>(cy) +
                static_cast<std::size_t>(chunkDims_[1]) * static_cast<std::size_t>(cz));
  }
  void fillBox(const std::array<int, 3>& lo, const std::array<int, 3>& hi);  // inclusive cell ranges
  void orRow(int bx, int j, int k, std::uint64_t bits);                      // row (j, k) of brick column bx
  std::uint32_t& brickSlot(int bx, int by, int bz);
  void finish();

  double resolution_ = 0.0;
  std::array<int, 3> dims_{};
  std::array<int, 3> keyOrigin_{};
  std::array<int, 3> chunkDims_{};
  std::array<std::vector<double>, 3> boundaries_{};
  std::vector<std::uint32_t> chunkIds_;      // dense over chunk coordinates, 0 = no chunk
  std::vector<Chunk> chunks_;                // chunks_[0] is unused
  std::vector<Brick> bricks_;                // bricks_[0] empty, bricks_[1] full
  std::vector<std::uint16_t> rowSummaries_;  // per brick: non-empty rows
  std::size_t occupiedCells_ = 0;
  std::vector<std::uint64_t> dense_;  // every x-row word, when small enough (x-word fastest, then y, z)
  int denseWords_ = 0;                // words per x-row of dense_
  std::unordered_map<std::uint64_t, std::uint8_t> coarseLeaves_;  // lowest cell -> log2(side)
  std::uint32_t coarseSizes_ = 0;                                 // bit s: some leaf has side 2^s
};

}  // namespace voxbench::collision
