#include "voxbench/collision/voxel_grid.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <climits>

namespace voxbench::collision {

namespace {

struct Leaf {
  std::array<int, 3> key;  // lowest key of the cube
  int size;                // cells per side
};

// FCL's OcTreeShapeIntersectRecurse without cost sources: descends occupied inner nodes only and
// reports the occupied leaves it reaches.
void collectLeaves(const octomap::OcTree& tree, const octomap::OcTreeNode* node, std::array<int, 3> key,
                   int size, double occupiedLogOdds, std::vector<Leaf>& out) {
  const double logOdds = node->getLogOdds();
  if (!tree.nodeHasChildren(node)) {
    if (logOdds >= occupiedLogOdds) out.push_back({key, size});
    return;
  }
  if (logOdds <= 0.0) return;             // free inner node: FCL stops
  if (logOdds < occupiedLogOdds) return;  // uncertain inner node: FCL stops (no cost query)
  const int half = size / 2;
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const std::array<int, 3> child{key[0] + ((i & 1) ? half : 0), key[1] + ((i & 2) ? half : 0),
                                   key[2] + ((i & 4) ? half : 0)};
    collectLeaves(tree, tree.getNodeChild(node, i), child, half, occupiedLogOdds, out);
  }
}

// FCL's computeChildBV: the faces of every cell along one axis, bit-identical.
void splitBoundaries(std::vector<double>& b, std::size_t lo, std::size_t hi) {
  if (hi - lo < 2) return;
  const std::size_t mid = lo + (hi - lo) / 2;
  b[mid] = (b[lo] + b[hi]) * 0.5;
  splitBoundaries(b, lo, mid);
  splitBoundaries(b, mid, hi);
}

constexpr std::uint64_t bitRange(int lo, int hi) noexcept {  // bits lo..hi inclusive, 0 <= lo <= hi < 64
  return (~0ull >> (63 - (hi - lo))) << lo;
}

std::uint64_t packCell(int i, int j, int k) noexcept {
  return static_cast<std::uint64_t>(i) | (static_cast<std::uint64_t>(j) << 21) |
         (static_cast<std::uint64_t>(k) << 42);
}

}  // namespace

VoxelGrid::VoxelGrid() : chunks_(1), bricks_(2), rowSummaries_{0, 0xFFFF} {
  bricks_[kFullBrick].rows.fill(~0ull);
}

VoxelGrid VoxelGrid::build(const octomap::OcTree& tree) {
  VoxelGrid g;
  g.resolution_ = tree.getResolution();
  const int depth = static_cast<int>(tree.getTreeDepth());
  const int keys = 1 << depth;
  std::vector<Leaf> leaves;
  if (tree.getRoot() != nullptr) {
    collectLeaves(tree, tree.getRoot(), {0, 0, 0}, keys, static_cast<double>(tree.getOccupancyThresLog()),
                  leaves);
  }
  if (leaves.empty()) return g;

  std::array<int, 3> lo{INT_MAX, INT_MAX, INT_MAX}, hi{INT_MIN, INT_MIN, INT_MIN};
  for (const Leaf& l : leaves) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], l.key[a]);
      hi[a] = std::max(hi[a], l.key[a] + l.size - 1);
    }
  }
  g.keyOrigin_ = lo;
  const std::array<int, 3> cellsPerChunk{kBrickX * kChunkX, kBrickY * kChunkY, kBrickZ * kChunkZ};
  for (int a = 0; a < 3; ++a) {
    g.dims_[a] = hi[a] - lo[a] + 1;
    g.chunkDims_[a] = (g.dims_[a] + cellsPerChunk[a] - 1) / cellsPerChunk[a];
  }
  g.chunkIds_.assign(static_cast<std::size_t>(g.chunkDims_[0]) * static_cast<std::size_t>(g.chunkDims_[1]) *
                         static_cast<std::size_t>(g.chunkDims_[2]),
                     0u);

  // FCL's root box is [-delta, delta], delta = 2^depth * resolution / 2, halved per level.
  std::vector<double> all(static_cast<std::size_t>(keys) + 1);
  const double delta = static_cast<double>(1 << depth) * g.resolution_ / 2;
  all.front() = -delta;
  all.back() = delta;
  splitBoundaries(all, 0, all.size() - 1);
  for (int a = 0; a < 3; ++a) {
    const auto first = all.begin() + lo[a];
    g.boundaries_[a].assign(first, first + g.dims_[a] + 1);
  }

  for (const Leaf& l : leaves) {
    if (l.size > 1) {
      const int log2 = std::countr_zero(static_cast<unsigned>(l.size));
      g.coarseLeaves_.emplace(packCell(l.key[0] - lo[0], l.key[1] - lo[1], l.key[2] - lo[2]),
                              static_cast<std::uint8_t>(log2));
      g.coarseSizes_ |= 1u << log2;
    }
    g.fillBox({l.key[0] - lo[0], l.key[1] - lo[1], l.key[2] - lo[2]},
              {l.key[0] - lo[0] + l.size - 1, l.key[1] - lo[1] + l.size - 1, l.key[2] - lo[2] + l.size - 1});
  }
  g.finish();
  return g;
}

VoxelGrid VoxelGrid::coarsen(const VoxelGrid& fine) {
  constexpr int kF = 4;
  VoxelGrid g;
  if (fine.empty()) return g;
  g.resolution_ = fine.resolution_ * kF;
  const std::array<int, 3> cellsPerChunk{kBrickX * kChunkX, kBrickY * kChunkY, kBrickZ * kChunkZ};
  for (int a = 0; a < 3; ++a) {
    g.dims_[a] = (fine.dims_[a] + kF - 1) / kF;
    g.chunkDims_[a] = (g.dims_[a] + cellsPerChunk[a] - 1) / cellsPerChunk[a];
  }
  g.chunkIds_.assign(static_cast<std::size_t>(g.chunkDims_[0]) * static_cast<std::size_t>(g.chunkDims_[1]) *
                         static_cast<std::size_t>(g.chunkDims_[2]),
                     0u);
  for (int cz = 0; cz < fine.chunkDims_[2]; ++cz) {
    for (int cy = 0; cy < fine.chunkDims_[1]; ++cy) {
      for (int cx = 0; cx < fine.chunkDims_[0]; ++cx) {
        const Chunk* c = fine.chunk(cx, cy, cz);
        if (c == nullptr) continue;
        for (std::size_t s = 0; s < c->bricks.size(); ++s) {
          const std::uint32_t id = c->bricks[s];
          if (id == kEmptyBrick) continue;
          const int bx = cx * kChunkX + static_cast<int>(s % kChunkX);
          const int by = cy * kChunkY + static_cast<int>((s / kChunkX) % kChunkY);
          const int bz = cz * kChunkZ + static_cast<int>(s / (kChunkX * kChunkY));
          // A fine brick's 64 x-cells are 16 blocks of one coarse brick column.
          for (int r = 0; r < kBrickY * kBrickZ; ++r) {
            const std::uint64_t w = fine.bricks_[id].rows[static_cast<std::size_t>(r)];
            if (w == 0) continue;
            std::uint64_t bits = 0;
            for (int b = 0; b < kBrickX / kF; ++b) {
              if (((w >> (kF * b)) & 0xFull) != 0) bits |= 1ull << b;
            }
            const int j = by * kBrickY + r % kBrickY, k = bz * kBrickZ + r / kBrickY;
            g.orRow(bx / kF, j / kF, k / kF, bits << ((bx % kF) * (kBrickX / kF)));
          }
        }
      }
    }
  }
  g.finish();
  return g;
}

void VoxelGrid::orRow(int bx, int j, int k, std::uint64_t bits) {
  std::uint32_t& slot = brickSlot(bx, j / kBrickY, k / kBrickZ);
  if (slot == kFullBrick) return;
  if (slot == kEmptyBrick) {
    slot = static_cast<std::uint32_t>(bricks_.size());
    bricks_.emplace_back();
  }
  bricks_[slot].rows[static_cast<std::size_t>(j % kBrickY + kBrickY * (k % kBrickZ))] |= bits;
}

std::uint32_t& VoxelGrid::brickSlot(int bx, int by, int bz) {
  const std::size_t c = index(bx / kChunkX, by / kChunkY, bz / kChunkZ);
  if (chunkIds_[c] == 0) {
    chunkIds_[c] = static_cast<std::uint32_t>(chunks_.size());
    chunks_.emplace_back();
  }
  Chunk& chunk = chunks_[chunkIds_[c]];
  return chunk
      .bricks[static_cast<std::size_t>(bx % kChunkX + kChunkX * (by % kChunkY + kChunkY * (bz % kChunkZ)))];
}

void VoxelGrid::fillBox(const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  for (int bz = lo[2] / kBrickZ; bz <= hi[2] / kBrickZ; ++bz) {
    const int z0 = std::max(lo[2], bz * kBrickZ) - bz * kBrickZ,
              z1 = std::min(hi[2], bz * kBrickZ + kBrickZ - 1) - bz * kBrickZ;
    for (int by = lo[1] / kBrickY; by <= hi[1] / kBrickY; ++by) {
      const int y0 = std::max(lo[1], by * kBrickY) - by * kBrickY,
                y1 = std::min(hi[1], by * kBrickY + kBrickY - 1) - by * kBrickY;
      for (int bx = lo[0] / kBrickX; bx <= hi[0] / kBrickX; ++bx) {
        const int x0 = std::max(lo[0], bx * kBrickX) - bx * kBrickX,
                  x1 = std::min(hi[0], bx * kBrickX + kBrickX - 1) - bx * kBrickX;
        std::uint32_t& slot = brickSlot(bx, by, bz);
        if (slot == kFullBrick) continue;
        const bool whole =
            x0 == 0 && x1 == kBrickX - 1 && y0 == 0 && y1 == kBrickY - 1 && z0 == 0 && z1 == kBrickZ - 1;
        if (whole && slot == kEmptyBrick) {
          slot = kFullBrick;
          continue;
        }
        if (slot == kEmptyBrick) {
          slot = static_cast<std::uint32_t>(bricks_.size());
          bricks_.emplace_back();
        }
        Brick& b = bricks_[slot];
        const std::uint64_t mask = bitRange(x0, x1);
        for (int z = z0; z <= z1; ++z) {
          for (int y = y0; y <= y1; ++y) b.rows[static_cast<std::size_t>(y + kBrickY * z)] |= mask;
        }
      }
    }
  }
}

void VoxelGrid::finish() {
  // Replace all-ones data bricks by the shared full brick and drop the orphans.
  std::vector<Brick> kept(2);
  kept[kFullBrick].rows.fill(~0ull);
  occupiedCells_ = 0;
  for (std::size_t c = 1; c < chunks_.size(); ++c) {
    Chunk& chunk = chunks_[c];
    chunk.nonEmpty.fill(0);
    for (std::size_t s = 0; s < chunk.bricks.size(); ++s) {
      std::uint32_t& id = chunk.bricks[s];
      if (id == kEmptyBrick) continue;
      if (id != kFullBrick) {
        const Brick& b = bricks_[id];
        const bool full =
            std::all_of(b.rows.begin(), b.rows.end(), [](std::uint64_t r) { return r == ~0ull; });
        if (full) {
          id = kFullBrick;
        } else {
          kept.push_back(b);
          id = static_cast<std::uint32_t>(kept.size() - 1);
        }
      }
      for (std::uint64_t r : kept[id].rows) occupiedCells_ += static_cast<std::size_t>(std::popcount(r));
      const std::size_t bx = s % kChunkX, by = (s / kChunkX) % kChunkY, bz = s / (kChunkX * kChunkY);
      chunk.nonEmpty[bz] |= 1ull << (by * kChunkX + bx);
    }
  }
  kept.shrink_to_fit();
  bricks_ = std::move(kept);
  rowSummaries_.assign(bricks_.size(), 0);
  for (std::size_t id = 0; id < bricks_.size(); ++id) {
    for (std::size_t r = 0; r < bricks_[id].rows.size(); ++r) {
      if (bricks_[id].rows[r] != 0)
        rowSummaries_[id] = static_cast<std::uint16_t>(rowSummaries_[id] | (1u << r));
    }
  }
  chunks_.shrink_to_fit();

  // The dense row table, when it fits.
  dense_.clear();
  denseWords_ = (dims_[0] + kBrickX - 1) / kBrickX;
  const std::size_t words = static_cast<std::size_t>(denseWords_) * static_cast<std::size_t>(dims_[1]) *
                            static_cast<std::size_t>(dims_[2]);
  // Only where it is not much bigger than the sparse bricks: a table far larger than them costs
  // more in cache misses than it saves in lookups.
  const std::size_t sparseBytes = chunkIds_.size() * sizeof(std::uint32_t) + chunks_.size() * sizeof(Chunk) +
                                  bricks_.size() * sizeof(Brick);
  const std::size_t denseBytes = words * sizeof(std::uint64_t);
  if (occupiedCells_ == 0 || denseBytes > kDenseRowBytes ||
      denseBytes > std::max<std::size_t>(2 * sparseBytes, 1u << 20)) {
    return;
  }
  std::vector<std::uint64_t> dense(words, 0);
  for (int k = 0; k < dims_[2]; ++k) {
    for (int j = 0; j < dims_[1]; ++j) {
      for (int b = 0; b < denseWords_; ++b) {
        dense[static_cast<std::size_t>(b) +
              static_cast<std::size_t>(denseWords_) *
                  (static_cast<std::size_t>(j) +
                   static_cast<std::size_t>(dims_[1]) * static_cast<std::size_t>(k))] = rowWord(b, j, k);
      }
    }
  }
  dense_ = std::move(dense);
}

bool VoxelGrid::occupied(int i, int j, int k) const noexcept {
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return false;
  const int bx = i / kBrickX, by = j / kBrickY, bz = k / kBrickZ;
  const Chunk* c = chunk(bx / kChunkX, by / kChunkY, bz / kChunkZ);
  if (c == nullptr) return false;
  const std::uint32_t id =
      c->bricks[static_cast<std::size_t>(bx % kChunkX + kChunkX * (by % kChunkY + kChunkY * (bz % kChunkZ)))];
  const std::uint64_t row = bricks_[id].rows[static_cast<std::size_t>(j % kBrickY + kBrickY * (k % kBrickZ))];
  return ((row >> (i % kBrickX)) & 1u) != 0;
}

bool VoxelGrid::coarseLeaf(int i, int j, int k, int lo[3], int hi[3]) const {
  if (coarseSizes_ == 0) return false;
  const int cell[3] = {i, j, k};
  for (std::uint32_t sizes = coarseSizes_; sizes != 0; sizes &= sizes - 1) {
    const int log2 = std::countr_zero(sizes);
    const int side = 1 << log2;
    int first[3];
    for (int a = 0; a < 3; ++a) first[a] = ((cell[a] + keyOrigin_[a]) & ~(side - 1)) - keyOrigin_[a];
    const auto it = coarseLeaves_.find(packCell(first[0], first[1], first[2]));
    if (it == coarseLeaves_.end() || it->second != log2) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = first[a];
      hi[a] = first[a] + side - 1;
    }
    return true;
  }
  return false;
}

bool VoxelGrid::anyBrickIn(const int lo[3], const int hi[3]) const noexcept {
  constexpr int kCells[3] = {kBrickX * kChunkX, kBrickY * kChunkY, kBrickZ * kChunkZ};
  int a[3], b[3];
  for (int d = 0; d < 3; ++d) {
    a[d] = std::max(lo[d], 0);
    b[d] = std::min(hi[d], dims_[d] - 1);
    if (a[d] > b[d]) return false;
  }
  for (int cz = a[2] / kCells[2]; cz <= b[2] / kCells[2]; ++cz) {
    for (int cy = a[1] / kCells[1]; cy <= b[1] / kCells[1]; ++cy) {
      for (int cx = a[0] / kCells[0]; cx <= b[0] / kCells[0]; ++cx) {
        const Chunk* c = chunk(cx, cy, cz);
        if (c == nullptr) continue;
        const int bx0 = std::max(a[0] / kBrickX - cx * kChunkX, 0),
                  bx1 = std::min(b[0] / kBrickX - cx * kChunkX, kChunkX - 1);
        const int by0 = std::max(a[1] / kBrickY - cy * kChunkY, 0),
                  by1 = std::min(b[1] / kBrickY - cy * kChunkY, kChunkY - 1);
        const int bz0 = std::max(a[2] / kBrickZ - cz * kChunkZ, 0),
                  bz1 = std::min(b[2] / kBrickZ - cz * kChunkZ, kChunkZ - 1);
        const std::uint64_t mask = (bitRange(bx0, bx1) * 0x1111111111111111ull) &
                                   bitRange(by0 * kChunkX, by1 * kChunkX + kChunkX - 1);
        for (int z = bz0; z <= bz1; ++z) {
          if ((c->nonEmpty[static_cast<std::size_t>(z)] & mask) != 0) return true;
        }
      }
    }
  }
  return false;
}

std::size_t VoxelGrid::memoryBytes() const noexcept {
  std::size_t bytes = sizeof(*this) + chunkIds_.capacity() * sizeof(std::uint32_t) +
                      chunks_.capacity() * sizeof(Chunk) + bricks_.capacity() * sizeof(Brick);
  for (const auto& b : boundaries_) bytes += b.capacity() * sizeof(double);
  bytes += rowSummaries_.capacity() * sizeof(std::uint16_t) + dense_.capacity() * sizeof(std::uint64_t);
  // unordered_map: a bucket pointer each, and a node (next pointer + key + value, rounded) per leaf.
  bytes += coarseLeaves_.bucket_count() * sizeof(void*) + coarseLeaves_.size() * 32;
  return bytes;
}

}  // namespace voxbench::collision
