#pragma once
// voxbench::collision::CellColumns: the occupied cells of a map whose cells lie far apart, by
// column, read in place of the tree walk (docs/collision.md, "CellColumns").
#include <cstdint>
#include <vector>

#include "isa.hpp"
#include "voxel_tree.hpp"

namespace voxbench::collision {

namespace detail {
struct Query;
class ExactCellTest;
}  // namespace detail

// The occupied cells of the tree by column of kSide x kSide cells, each column's cells in
// ascending z: a query reads the columns under the box's axis-aligned bounds, only their cells in
// its z range, and classifies each cell against the box on the separating axes of two boxes.
// Where most blocks of 4^3 cells hold one cell (a sparse scan: the factory map), this reads a few
// contiguous runs where the walk descends four levels of nodes beyond the caches.
class CellColumns {
 public:
  static constexpr int kBits = 4, kSide = 1 << kBits;

  CellColumns() = default;
  static CellColumns build(const VoxelTree& tree);

  [[nodiscard]] bool empty() const noexcept { return cells_.empty(); }
  [[nodiscard]] std::size_t memoryBytes() const noexcept {
    return (start_.size() + cells_.size()) * sizeof(std::uint32_t);
  }
  /// True when the query box collides with an occupied cell: a cell that overlaps the box by more
  /// than the margin on every separating axis collides; one that may touch it goes to FCL's test
  /// (`exact`), run last. In the code of instruction set I (isa.hpp).
  template <detail::Isa I>
  [[nodiscard]] bool collides(const detail::Query& q, detail::ExactCellTest& exact) const noexcept;

 private:
  template <detail::Isa I>
  [[nodiscard]] bool collidesBody(const detail::Query& q, detail::ExactCellTest& exact) const noexcept;

  // A cache line of cells (the array ends with as many more entries).
  static constexpr std::uint32_t kPrefetch = 64 / sizeof(std::uint32_t);

  int dims_[3] = {};
  unsigned nx_ = 0, ny_ = 0;  // columns per axis
  // First cell of column (x, y) at y nx_ + x; one entry more at the end.
  std::vector<std::uint32_t> start_;
  // z << 2 kBits | y << kBits | x, the cell's coordinates within its column.
  std::vector<std::uint32_t> cells_;
};

VOXBENCH_ISA_DECLARE(bool, CellColumns::collides,
                     (const detail::Query& q, detail::ExactCellTest& exact) const)

}  // namespace voxbench::collision
