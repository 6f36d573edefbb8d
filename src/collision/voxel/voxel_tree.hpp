#pragma once
// voxbench::collision::VoxelTree: the occupied cells of an OctoMap exactly as FCL's fcl::OcTree
// sees them (occupied leaves under occupied inner nodes, pruned leaves as one cube, FCL's own cell
// faces), in a 64-ary tree built for box queries that touch few cache lines, with a dense bitmap
// and a slab's flat columns beside it (docs/collision.md, "VoxelTree").
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "voxbench/core/huge_pages.hpp"
#include "voxbench/env/leaves.hpp"

namespace voxbench::collision {

namespace detail {
// Set bits of w. std::popcount is a libgcc call on x86-64 without POPCNT (-mpopcnt, not assumed
// here); this SWAR count is inline and branch-free.
[[nodiscard]] inline std::uint32_t bitCount(std::uint64_t w) noexcept {
#if defined(__POPCNT__)
  return static_cast<std::uint32_t>(std::popcount(w));
#else
  w = w - ((w >> 1) & 0x5555555555555555ull);
  w = (w & 0x3333333333333333ull) + ((w >> 2) & 0x3333333333333333ull);
  w = (w + (w >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return static_cast<std::uint32_t>((w * 0x0101010101010101ull) >> 56);
#endif
}
}  // namespace detail

class VoxelTree {
 public:
  static constexpr int kMaxLevels = 3;  // node levels above the blocks (sides 16, 64, 256 cells)
  static constexpr std::uint32_t kFull = ~std::uint32_t{0};  // Node::first of a full node

  struct Node {
    std::uint64_t mask = 0;         // non-empty children, bit = x + 4 y + 16 z (child coordinates)
    std::uint32_t first = 0;        // index of the first child one level down, or kFull
    std::uint8_t lo[3]{}, hi[3]{};  // tight inclusive bounds of the occupied cells, node-relative
    std::uint8_t rep[3]{};          // an occupied cell (the one nearest the bounds' centre), node-relative
  };

  VoxelTree() = default;

  /// The occupied cells of `leaves` as FCL sees them (the fclVisible ones). The top level is the
  /// lowest whose nodes are at least `minTopSide` cells wide (queries then start from few root
  /// nodes), raised while the root table would exceed 2^21 entries.
  [[nodiscard]] static VoxelTree build(const env::OccupiedLeaves& leaves, int minTopSide = 1);
  /// The same from a tree's leaves (env::collectOccupiedLeaves()).
  [[nodiscard]] static VoxelTree build(const octomap::OcTree& tree, int minTopSide = 1) {
    return build(env::collectOccupiedLeaves(tree), minTopSide);
  }

  [[nodiscard]] bool empty() const noexcept { return occupiedCells_ == 0; }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  /// Cells per axis of the indexed region (whole top-level nodes); cell 0 is key keyOrigin().
  [[nodiscard]] const std::array<int, 3>& dims() const noexcept { return dims_; }
  [[nodiscard]] const std::array<int, 3>& keyOrigin() const noexcept { return keyOrigin_; }
  /// FCL's coordinate of the lower face of cell `index` on `axis` (index in [0, dims()[axis]]).
  [[nodiscard]] double boundary(int axis, int index) const noexcept {
    return boundaries_[static_cast<std::size_t>(axis)][static_cast<std::size_t>(index)];
  }
  [[nodiscard]] const double* boundaries(int axis) const noexcept {
    return boundaries_[static_cast<std::size_t>(axis)].data();
  }

  /// Node levels above the blocks (1..kMaxLevels); the root table indexes level top().
  [[nodiscard]] int top() const noexcept { return top_; }
  /// Cells per side of a level-`level` node (level 0: a block, 4 cells).
  [[nodiscard]] static constexpr int side(int level) noexcept { return 4 << (2 * level); }
  /// Root table size per axis (nodes of level top()).
  [[nodiscard]] const std::array<int, 3>& rootDims() const noexcept { return rootDims_; }
  /// Index + 1 into nodes(top()) of root node (x, y, z), 0 when empty or outside.
  [[nodiscard]] std::uint32_t root(int x, int y, int z) const noexcept {
    const std::size_t i = rootIndex(x, y, z);
    return i == kOutside ? 0 : root_[i];
  }
  /// True when root node (x, y, z) exists: one bit per root entry, small enough to stay in cache.
  [[nodiscard]] bool rootOccupied(int x, int y, int z) const noexcept {
    const std::size_t i = rootIndex(x, y, z);
    return i != kOutside && ((rootBits_[i / 64] >> (i % 64)) & 1u) != 0;
  }
  [[nodiscard]] const Node* nodes(int level) const noexcept {
    return nodes_[static_cast<std::size_t>(level - 1)].data();
  }
  [[nodiscard]] std::size_t nodeCount(int level) const noexcept {
    return nodes_[static_cast<std::size_t>(level - 1)].size();
  }
  [[nodiscard]] const std::uint64_t* blocks() const noexcept { return blocks_.data(); }
  /// Index one level down of child `b` (its bit set in n.mask) of a node that is not full.
  [[nodiscard]] static std::uint32_t childIndex(const Node& n, int b) noexcept {
    return n.first + detail::bitCount(n.mask & ((1ull << b) - 1));
  }
  /// Tight inclusive bounds (0..3 per axis) of the set bits of a non-zero block word.
  static void blockBounds(std::uint64_t w, int lo[3], int hi[3]) noexcept {
    const unsigned zm = ((w & 0xFFFFull) != 0 ? 1u : 0u) | ((w & 0xFFFF0000ull) != 0 ? 2u : 0u) |
                        ((w & 0xFFFF00000000ull) != 0 ? 4u : 0u) | ((w >> 48) != 0 ? 8u : 0u);
    const std::uint64_t t = (w | (w >> 16) | (w >> 32) | (w >> 48)) & 0xFFFFu;
    const unsigned ym = ((t & 0xFu) != 0 ? 1u : 0u) | ((t & 0xF0u) != 0 ? 2u : 0u) |
                        ((t & 0xF00u) != 0 ? 4u : 0u) | ((t & 0xF000u) != 0 ? 8u : 0u);
    const unsigned xm = static_cast<unsigned>((t | (t >> 4) | (t >> 8) | (t >> 12)) & 0xFu);
    const unsigned masks[3] = {xm, ym, zm};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::countr_zero(masks[a]);
      hi[a] = 31 - std::countl_zero(masks[a]);
    }
  }
  [[nodiscard]] std::size_t blockCount() const noexcept { return blocks_.size(); }

  /// When occupied cell (i, j, k) comes from a pruned coarse leaf, that leaf's inclusive cell range.
  [[nodiscard]] bool coarseLeaf(int i, int j, int k, int lo[3], int hi[3]) const;
  /// True when any pruned leaf exists (coarseLeaf() can only answer true then).
  [[nodiscard]] bool hasCoarseLeaves() const noexcept { return coarseSizes_ != 0; }

  /// Calls fn(x, y, z, word) for every non-empty 4^3 block (x, y, z: its lowest cell), full nodes
  /// included (as full words).
  template <typename Fn>
  void forEachBlock(Fn&& fn) const {
    for (int z = 0; z < rootDims_[2]; ++z) {
      for (int y = 0; y < rootDims_[1]; ++y) {
        for (int x = 0; x < rootDims_[0]; ++x) {
          const std::uint32_t id = root(x, y, z);
          if (id == 0) continue;
          const int s = side(top_);
          const int o[3] = {x * s, y * s, z * s};
          visitBlocks(top_, id - 1, o, false, fn);
        }
      }
    }
  }

  /// occupied() by walking down the tree (what it does without a dense bitmap).
  [[nodiscard]] bool occupiedInTree(int i, int j, int k) const noexcept;

  /// True when grid cell (i, j, k) is occupied; cells outside the grid are free. One bit test when
  /// the tree keeps a dense bitmap (denseBitmap()), a walk down the tree otherwise.
  [[nodiscard]] bool occupied(int i, int j, int k) const noexcept {
    if (!dense_.empty()) {
      const unsigned x = static_cast<unsigned>(i - denseLo_[0]), y = static_cast<unsigned>(j - denseLo_[1]),
                     z = static_cast<unsigned>(k - denseLo_[2]);
      if (x >= denseDims_[0] || y >= denseDims_[1] || z >= denseDims_[2]) return false;
      return ((denseBrick(x >> 3, y >> 3, z >> 3)[z & 7u] >> (((y & 7u) << 3) | (x & 7u))) & 1u) != 0;
    }
    return occupiedInTree(i, j, k);
  }
  /// True when occupied() reads a dense bitmap over the occupied cells' bounds (kept when it takes
  /// at most kDenseBytes).
  [[nodiscard]] bool denseBitmap() const noexcept { return !dense_.empty(); }
  static constexpr std::size_t kDenseBytes = std::size_t{32} << 20;
  /// The dense bitmap is stored in bricks of 8^3 cells (one 64-byte line: word z, bit 8 y + x), x
  /// fastest, from cell denseOrigin(); denseBricks() per axis. Only with denseBitmap().
  [[nodiscard]] const std::array<int, 3>& denseOrigin() const noexcept { return denseLo_; }
  [[nodiscard]] const std::array<unsigned, 3>& denseBricks() const noexcept { return denseBricks_; }
  /// Brick (bx, by, bz) of the dense bitmap, in brick coordinates (each < denseBricks()).
  [[nodiscard]] const std::uint64_t* denseBrick(unsigned bx, unsigned by, unsigned bz) const noexcept {
    return dense_.data() + ((static_cast<std::size_t>(bz) * denseBricks_[1] + by) * denseBricks_[0] + bx) * 8;
  }

  /// Maps no higher than kFlatBricks bricks (a slab, such as a 2D scan's map) also keep, per column
  /// of bricks (bx, by), the OR of all its layers (bit 8 y + x: some layer holds that cell), which
  /// the flat sweep reads (box_sweep.hpp), and one bit per column that holds a cell.
  static constexpr unsigned kFlatBricks = 2;
  [[nodiscard]] bool flatColumns() const noexcept { return !flat_.empty(); }
  [[nodiscard]] const std::uint64_t* flatColumn(unsigned bx, unsigned by) const noexcept {
    return flat_.data() + static_cast<std::size_t>(by) * denseBricks_[0] + bx;
  }
  /// On such a map, the occupied layers of the column of cells (i, j) (dense-relative, inside the
  /// bitmap): bit k for cell (i, j, k). One load, where the bricks' words hold them one by one.
  [[nodiscard]] std::uint32_t flatLayers(unsigned i, unsigned j) const noexcept {
    const std::uint32_t block =
        flatLayerBlocks_[static_cast<std::size_t>(j >> 3) * denseBricks_[0] + (i >> 3)];
    return flatLayers_[std::size_t{block} * 64 + (((j & 7u) << 3) | (i & 7u))];
  }
  /// For occupiedBricks(row, bx, n): bit bx of flatSummaryRow(by) is set when flatColumn(bx, by)
  /// holds a cell; the next by's is summaryWords() further.
  [[nodiscard]] const std::uint64_t* flatSummaryRow(unsigned by) const noexcept {
    return flatSummary_.data() + static_cast<std::size_t>(by) * summaryWords_;
  }
  /// Layers of cells the dense bitmap covers (denseBricks()[2] * 8 at most).
  [[nodiscard]] int denseLayers() const noexcept { return static_cast<int>(denseDims_[2]); }

  /// Bit i (i < n <= 8): dense brick (bx + i, by, bz) holds an occupied cell. The sweeps read it
  /// before a row of bricks: one bit per brick stays in the caches that the bricks miss. Only with
  /// denseBitmap(); bx + n <= denseBricks()[0].
  [[nodiscard]] unsigned occupiedBricks(unsigned bx, int n, unsigned by, unsigned bz) const noexcept {
    return occupiedBricks(summaryRow(by, bz), bx, n);
  }
  /// The summary of bricks (*, by, bz), for occupiedBricks(row, bx, n); the next by's is
  /// summaryWords() further.
  [[nodiscard]] const std::uint64_t* summaryRow(unsigned by, unsigned bz) const noexcept {
    return summary_.data() + summaryOffset(by, bz);
  }
  [[nodiscard]] unsigned summaryWords() const noexcept { return summaryWords_; }
  /// The same per layer of cells: bit bx of layerSummaryRow(by, k) is set when layer k of brick
  /// (bx, by, k / 8) (its word k % 8) holds a cell; the next by's is summaryWords() further. The
  /// rotated sweep reads it for each layer.
  [[nodiscard]] const std::uint64_t* layerSummaryRow(unsigned by, unsigned k) const noexcept {
    return layerSummary_.data() + layerSummaryOffset(by, k);
  }
  static unsigned occupiedBricks(const std::uint64_t* row, unsigned bx, int n) noexcept {
    const unsigned w = bx / 64, s = bx % 64;
    std::uint64_t v = row[w] >> s;
    if (s + static_cast<unsigned>(n) > 64) v |= row[w + 1] << (64 - s);
    return static_cast<unsigned>(v) & ((1u << n) - 1u);
  }

  [[nodiscard]] std::size_t occupiedCells() const noexcept { return occupiedCells_; }
  /// Bytes of the nodes and blocks, which a walk down the tree reads.
  [[nodiscard]] std::size_t walkBytes() const noexcept {
    std::size_t bytes = blocks_.size() * sizeof(std::uint64_t);
    for (const auto& n : nodes_) bytes += n.size() * sizeof(Node);
    return bytes;
  }
  /// Bytes held by the tree (capacity of every table).
  [[nodiscard]] std::size_t memoryBytes() const noexcept;

 private:
  class Builder;  // build()'s phases (voxel_tree.cpp)

  static constexpr std::size_t kOutside = ~std::size_t{0};
  // Position of root node (x, y, z) in root_, or kOutside.
  [[nodiscard]] std::size_t rootIndex(int x, int y, int z) const noexcept {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(rootDims_[0]) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(rootDims_[1]) ||
        static_cast<unsigned>(z) >= static_cast<unsigned>(rootDims_[2])) {
      return kOutside;
    }
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(rootDims_[0]) *
               (static_cast<std::size_t>(y) +
                static_cast<std::size_t>(rootDims_[1]) * static_cast<std::size_t>(z));
  }
  // Position of the summary of bricks (*, by, bz) in summary_.
  [[nodiscard]] std::size_t summaryOffset(unsigned by, unsigned bz) const noexcept {
    return (static_cast<std::size_t>(bz) * denseBricks_[1] + by) * summaryWords_;
  }
  // Position of the summary of layer k of bricks (*, by, k / 8) in layerSummary_: the layout of
  // summary_, with layers of cells in place of layers of bricks.
  [[nodiscard]] std::size_t layerSummaryOffset(unsigned by, unsigned k) const noexcept {
    return summaryOffset(by, k);
  }
  template <typename Fn>
  void visitBlocks(int level, std::uint32_t index, const int o[3], bool full, Fn& fn) const {
    const Node* n = full ? nullptr : &nodes(level)[index];
    const bool allFull = full || n->first == kFull;
    const int cs = side(level - 1);
    std::uint32_t child = allFull ? 0 : n->first;
    for (std::uint64_t bits = allFull ? ~0ull : n->mask; bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const int co[3] = {o[0] + (b & 3) * cs, o[1] + ((b >> 2) & 3) * cs, o[2] + (b >> 4) * cs};
      if (level == 1) {
        fn(co[0], co[1], co[2], allFull ? ~0ull : blocks_[child]);
      } else {
        visitBlocks(level - 1, child, co, allFull, fn);
      }
      if (!allFull) ++child;
    }
  }

  double resolution_ = 0.0;
  int top_ = 1;
  std::array<int, 3> dims_{};
  std::array<int, 3> keyOrigin_{};
  std::array<int, 3> rootDims_{};
  std::array<std::vector<double>, 3> boundaries_{};
  std::vector<std::uint32_t> root_;
  std::vector<std::uint64_t> rootBits_;
  std::array<std::vector<Node, core::HugePageAllocator<Node>>, kMaxLevels> nodes_{};
  std::vector<std::uint64_t, core::HugePageAllocator<std::uint64_t>> blocks_;
  std::size_t occupiedCells_ = 0;
  std::unordered_map<std::uint64_t, std::uint8_t> coarseLeaves_;  // lowest cell -> log2(side)
  std::uint32_t coarseSizes_ = 0;                                 // bit s: some leaf has side 2^s
  std::vector<std::uint64_t, core::HugePageAllocator<std::uint64_t>>
      dense_;                                // bricks of 8^3 cells from denseLo_ (see denseBrick())
  std::vector<std::uint64_t> summary_;       // one bit per brick holding a cell, x fastest (occupiedBricks())
  std::vector<std::uint64_t> layerSummary_;  // one bit per brick and layer of cells (layerSummaryRow())
  std::vector<std::uint64_t> flat_;          // per column of bricks, the OR of its layers (flatColumn())
  std::vector<std::uint64_t> flatSummary_;   // one bit per column of bricks holding a cell
  // flatLayers(): per column of bricks, its block of 64 columns' layers in flatLayers_ (block 0,
  // all clear, for the columns of bricks that hold no cell).
  std::vector<std::uint32_t> flatLayerBlocks_;
  std::vector<std::uint16_t> flatLayers_;
  unsigned summaryWords_ = 0;  // words per (by, bz) row of summary_
  std::array<int, 3> denseLo_{};
  std::array<unsigned, 3> denseDims_{};    // cells covered, per axis
  std::array<unsigned, 3> denseBricks_{};  // bricks per axis
};

}  // namespace voxbench::collision
