#include "voxel_tree.hpp"

#include <algorithm>
#include <bit>
#include <climits>
#include <utility>

namespace voxbench::collision {

namespace {

struct Leaf {
  std::array<int, 3> key;  // lowest key of the cube
  int size;                // cells per side
};

// A leaf FCL's traversal reaches (env::collectOccupiedLeaves() and the .bt stream mark them).
Leaf leafOf(const env::OccupiedLeaf& l) noexcept {
  return {{l.key[0], l.key[1], l.key[2]}, l.size()};
}

// FCL's computeChildBV: the faces of every cell along one axis, bit-identical.
void splitBoundaries(std::vector<double>& b, std::size_t lo, std::size_t hi) {
  if (hi - lo < 2) return;
  const std::size_t mid = lo + (hi - lo) / 2;
  b[mid] = (b[lo] + b[hi]) * 0.5;
  splitBoundaries(b, lo, mid);
  splitBoundaries(b, mid, hi);
}

// Node coordinates (< 2^16 each) packed into one key.
std::uint64_t pack(int x, int y, int z) noexcept {
  return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << 20) |
         (static_cast<std::uint64_t>(z) << 40);
}
std::array<int, 3> unpack(std::uint64_t k) noexcept {
  return {static_cast<int>(k & 0xFFFFF), static_cast<int>((k >> 20) & 0xFFFFF), static_cast<int>(k >> 40)};
}
std::uint64_t parentOf(std::uint64_t k) noexcept {
  const auto c = unpack(k);
  return pack(c[0] >> 2, c[1] >> 2, c[2] >> 2);
}
int childBit(std::uint64_t k) noexcept {
  const auto c = unpack(k);
  return (c[0] & 3) + 4 * (c[1] & 3) + 16 * (c[2] & 3);
}

std::uint64_t packCell(int i, int j, int k) noexcept {
  return static_cast<std::uint64_t>(i) | (static_cast<std::uint64_t>(j) << 21) |
         (static_cast<std::uint64_t>(k) << 42);
}

}  // namespace

// build()'s phases, in the order it runs them, and what they pass on to each other.
class VoxelTree::Builder {
 public:
  Builder(VoxelTree& t, const std::vector<env::OccupiedLeaf>& leaves) : t_(t), leaves_(leaves) {
    lo_ = {INT_MAX, INT_MAX, INT_MAX};
    hi_ = {INT_MIN, INT_MIN, INT_MIN};
    for (const env::OccupiedLeaf& o : leaves_) {
      if (!o.fclVisible) continue;
      const Leaf l = leafOf(o);
      for (int a = 0; a < 3; ++a) {
        lo_[a] = std::min(lo_[a], l.key[a]);
        hi_[a] = std::max(hi_[a], l.key[a] + l.size - 1);
      }
    }
  }

  // The top level (the lowest whose nodes are at least minTopSide wide, raised while the root
  // table would exceed 2^21 entries); nodes are aligned to its side in key space.
  void chooseTop(int minTopSide) {
    for (t_.top_ = 1;; ++t_.top_) {
      const int s = side(t_.top_);
      std::size_t entries = 1;
      for (int a = 0; a < 3; ++a) {
        t_.keyOrigin_[a] = lo_[a] / s * s;
        t_.rootDims_[a] = (hi_[a] - t_.keyOrigin_[a]) / s + 1;
        t_.dims_[a] = t_.rootDims_[a] * s;
        entries *= static_cast<std::size_t>(t_.rootDims_[a]);
      }
      if ((entries <= (std::size_t{1} << 21) && s >= minTopSide) || t_.top_ == kMaxLevels) break;
    }
  }

  // The cells' faces along each axis, as FCL computes them.
  void computeBoundaries(int keys) {
    // FCL's root box is [-delta, delta], delta = 2^depth * resolution / 2, halved per level.
    std::vector<double> all(static_cast<std::size_t>(keys) + 1);
    const double delta = static_cast<double>(keys) * t_.resolution_ / 2;
    all.front() = -delta;
    all.back() = delta;
    splitBoundaries(all, 0, all.size() - 1);
    for (int a = 0; a < 3; ++a) {
      const auto first = all.begin() + t_.keyOrigin_[a];
      t_.boundaries_[a].assign(first, first + t_.dims_[a] + 1);
    }
  }

  // Level 0 words and full nodes, keyed by node coordinates, from the leaves.
  void stampLeaves() {
    for (const env::OccupiedLeaf& o : leaves_) {
      if (!o.fclVisible) continue;
      const Leaf l = leafOf(o);
      const int c[3] = {l.key[0] - t_.keyOrigin_[0], l.key[1] - t_.keyOrigin_[1],
                        l.key[2] - t_.keyOrigin_[2]};
      t_.occupiedCells_ += static_cast<std::size_t>(l.size) * static_cast<std::size_t>(l.size) *
                           static_cast<std::size_t>(l.size);
      if (l.size > 1) {
        const int log2 = std::countr_zero(static_cast<unsigned>(l.size));
        t_.coarseLeaves_.emplace(packCell(c[0], c[1], c[2]), static_cast<std::uint8_t>(log2));
        t_.coarseSizes_ |= 1u << log2;
      }
      if (l.size < 4) {
        for (int z = c[2]; z < c[2] + l.size; ++z) {
          for (int y = c[1]; y < c[1] + l.size; ++y) {
            for (int x = c[0]; x < c[0] + l.size; ++x) {
              words_[pack(x >> 2, y >> 2, z >> 2)] |= 1ull << ((x & 3) + 4 * (y & 3) + 16 * (z & 3));
            }
          }
        }
        continue;
      }
      int level = 0;
      while (level < t_.top_ && side(level + 1) <= l.size) ++level;
      const int s = side(level), n = l.size / s;
      for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
          for (int x = 0; x < n; ++x) {
            const std::uint64_t k = pack(c[0] / s + x, c[1] / s + y, c[2] / s + z);
            if (level == 0) {
              words_[k] = ~0ull;
            } else {
              full_[static_cast<std::size_t>(level)].push_back(k);
            }
          }
        }
      }
    }
  }

  // The keys of every level in top-down order: the top level by key; below, children grouped by
  // parent order, then child bit. A node exists when a child or itself (full) does.
  void orderKeys() {
    std::array<std::vector<std::uint64_t>, kMaxLevels + 1> levelKeys;
    levelKeys[0].reserve(words_.size());
    for (const auto& [k, w] : words_) levelKeys[0].push_back(k);
    for (int L = 1; L <= t_.top_; ++L) {
      auto& keysL = levelKeys[static_cast<std::size_t>(L)];
      for (std::uint64_t k : levelKeys[static_cast<std::size_t>(L - 1)]) keysL.push_back(parentOf(k));
      keysL.insert(keysL.end(), full_[static_cast<std::size_t>(L)].begin(),
                   full_[static_cast<std::size_t>(L)].end());
      std::sort(keysL.begin(), keysL.end());
      keysL.erase(std::unique(keysL.begin(), keysL.end()), keysL.end());
    }
    for (auto& f : full_) std::sort(f.begin(), f.end());

    // Top-down order: the top level by key; below, children grouped by parent order, then child bit.
    ordered_[static_cast<std::size_t>(t_.top_)] = std::move(levelKeys[static_cast<std::size_t>(t_.top_)]);
    for (int L = t_.top_; L >= 1; --L) {
      const auto& parents = ordered_[static_cast<std::size_t>(L)];
      std::unordered_map<std::uint64_t, std::uint32_t> position;
      position.reserve(parents.size());
      for (std::size_t i = 0; i < parents.size(); ++i)
        position.emplace(parents[i], static_cast<std::uint32_t>(i));
      // (Pruned leaves are disjoint: no key lies inside a full node.)
      auto children = std::move(levelKeys[static_cast<std::size_t>(L - 1)]);
      // Sort by (parent's position, child bit), looked up once per child.
      std::vector<std::pair<std::uint64_t, std::uint64_t>> byParent(children.size());
      for (std::size_t i = 0; i < children.size(); ++i) {
        const std::uint64_t order = (static_cast<std::uint64_t>(position.at(parentOf(children[i]))) << 6) |
                                    static_cast<std::uint64_t>(childBit(children[i]));
        byParent[i] = {order, children[i]};
      }
      std::sort(byParent.begin(), byParent.end());
      for (std::size_t i = 0; i < children.size(); ++i) children[i] = byParent[i].second;
      ordered_[static_cast<std::size_t>(L - 1)] = std::move(children);
    }
  }

  // Blocks, then nodes bottom-up with masks, first-child indices, tight bounds and representatives.
  void buildNodes() {
    const auto& blockKeys = ordered_[0];
    t_.blocks_.resize(blockKeys.size());
    for (std::size_t i = 0; i < blockKeys.size(); ++i) t_.blocks_[i] = words_.at(blockKeys[i]);
    for (int L = 1; L <= t_.top_; ++L) {
      const auto& keysL = ordered_[static_cast<std::size_t>(L)];
      const auto& below = ordered_[static_cast<std::size_t>(L - 1)];
      auto& nodesL = t_.nodes_[static_cast<std::size_t>(L - 1)];
      nodesL.assign(keysL.size(), Node{});
      const int childSide = side(L - 1);
      std::size_t next = 0;  // children of node i are below[next...] while their parent is keysL[i]
      for (std::size_t i = 0; i < keysL.size(); ++i) {
        Node& n = nodesL[i];
        if (fullAt(L, keysL[i])) {
          n.mask = ~0ull;
          n.first = kFull;
          for (int a = 0; a < 3; ++a) {
            n.lo[a] = 0;
            n.hi[a] = static_cast<std::uint8_t>(side(L) - 1);
            n.rep[a] = static_cast<std::uint8_t>(side(L) / 2);
          }
          continue;
        }
        n.first = static_cast<std::uint32_t>(next);
        const std::size_t firstChild = next;
        int blo[3] = {INT_MAX, INT_MAX, INT_MAX}, bhi[3] = {INT_MIN, INT_MIN, INT_MIN};
        while (next < below.size() && parentOf(below[next]) == keysL[i]) {
          const int b = childBit(below[next]);
          n.mask |= 1ull << b;
          int clo[3]{}, chi[3]{};
          if (L == 1) {
            blockBounds(t_.blocks_[next], clo, chi);
          } else {
            const Node& c = t_.nodes_[static_cast<std::size_t>(L - 2)][next];
            std::copy(c.lo, c.lo + 3, clo);
            std::copy(c.hi, c.hi + 3, chi);
          }
          const int off[3] = {(b & 3) * childSide, ((b >> 2) & 3) * childSide, (b >> 4) * childSide};
          for (int a = 0; a < 3; ++a) {
            blo[a] = std::min(blo[a], off[a] + clo[a]);
            bhi[a] = std::max(bhi[a], off[a] + chi[a]);
          }
          ++next;
        }
        for (int a = 0; a < 3; ++a) {
          n.lo[a] = static_cast<std::uint8_t>(blo[a]);
          n.hi[a] = static_cast<std::uint8_t>(bhi[a]);
        }
        // The representative: of the children's occupied cells (their representatives above level
        // 1), the one nearest the centre of the bounds (doubled coordinates, to stay integral).
        long best = LONG_MAX;
        auto consider = [&](int x, int y, int z) {
          const long dx = 2 * x + 1 - (blo[0] + bhi[0] + 1), dy = 2 * y + 1 - (blo[1] + bhi[1] + 1),
                     dz = 2 * z + 1 - (blo[2] + bhi[2] + 1);
          const long d = dx * dx + dy * dy + dz * dz;
          if (d >= best) return;
          best = d;
          n.rep[0] = static_cast<std::uint8_t>(x);
          n.rep[1] = static_cast<std::uint8_t>(y);
          n.rep[2] = static_cast<std::uint8_t>(z);
        };
        std::size_t c = firstChild;
        for (std::uint64_t bits = n.mask; bits != 0; bits &= bits - 1, ++c) {
          const int b = std::countr_zero(bits);
          const int off[3] = {(b & 3) * childSide, ((b >> 2) & 3) * childSide, (b >> 4) * childSide};
          if (L == 1) {
            for (std::uint64_t w = t_.blocks_[c]; w != 0; w &= w - 1) {
              const int cb = std::countr_zero(w);
              consider(off[0] + (cb & 3), off[1] + ((cb >> 2) & 3), off[2] + (cb >> 4));
            }
          } else {
            const Node& ch = t_.nodes_[static_cast<std::size_t>(L - 2)][c];
            consider(off[0] + ch.rep[0], off[1] + ch.rep[1], off[2] + ch.rep[2]);
          }
        }
      }
    }
  }

  // The root table over the top level's nodes.
  void buildRoot() {
    const auto& tops = ordered_[static_cast<std::size_t>(t_.top_)];
    t_.root_.assign(static_cast<std::size_t>(t_.rootDims_[0]) * static_cast<std::size_t>(t_.rootDims_[1]) *
                        static_cast<std::size_t>(t_.rootDims_[2]),
                    0u);
    t_.rootBits_.assign((t_.root_.size() + 63) / 64, 0);
    for (std::size_t i = 0; i < tops.size(); ++i) {
      const auto c = unpack(tops[i]);
      const std::size_t r = t_.rootIndex(c[0], c[1], c[2]);
      t_.root_[r] = static_cast<std::uint32_t>(i + 1);
      t_.rootBits_[r / 64] |= 1ull << (r % 64);
    }
    for (auto& n : t_.nodes_) n.shrink_to_fit();
  }

  // The dense bitmap over the occupied cells' bounds, in bricks of 8^3 cells, when small; its
  // summaries, and a slab's flat columns and their layers.
  void buildDense() {
    std::size_t bricks = 1;
    for (std::size_t a = 0; a < 3; ++a) {
      t_.denseLo_[a] = lo_[a] - t_.keyOrigin_[a];
      t_.denseDims_[a] = static_cast<unsigned>(hi_[a] - lo_[a] + 1);
      t_.denseBricks_[a] = (t_.denseDims_[a] + 7) / 8;
      bricks *= t_.denseBricks_[a];
    }
    if (bricks * 64 <= kDenseBytes) {
      t_.dense_.assign(bricks * 8, 0);
      t_.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
        for (; w != 0; w &= w - 1) {
          const int b = std::countr_zero(w);
          const auto cx = static_cast<unsigned>(x + (b & 3) - t_.denseLo_[0]);
          const auto cy = static_cast<unsigned>(y + ((b >> 2) & 3) - t_.denseLo_[1]);
          const auto cz = static_cast<unsigned>(z + (b >> 4) - t_.denseLo_[2]);
          const std::size_t at =
              static_cast<std::size_t>(t_.denseBrick(cx >> 3, cy >> 3, cz >> 3) - t_.dense_.data());
          t_.dense_[at + (cz & 7u)] |= 1ull << (((cy & 7u) << 3) | (cx & 7u));
        }
      });
      // One bit per brick that holds a cell.
      t_.summaryWords_ = (t_.denseBricks_[0] + 63) / 64;
      t_.summary_.assign(std::size_t{t_.summaryWords_} * t_.denseBricks_[1] * t_.denseBricks_[2], 0);
      t_.layerSummary_.assign(t_.summary_.size() * 8, 0);
      // A slab's flat columns (the OR of each column of bricks' layers) and their summary bits, from
      // the same pass.
      const bool flat = t_.denseBricks_[2] <= kFlatBricks;
      if (flat) {
        t_.flat_.assign(std::size_t{t_.denseBricks_[0]} * t_.denseBricks_[1], 0);
        t_.flatSummary_.assign(std::size_t{t_.summaryWords_} * t_.denseBricks_[1], 0);
      }
      for (unsigned bz = 0; bz < t_.denseBricks_[2]; ++bz) {
        for (unsigned by = 0; by < t_.denseBricks_[1]; ++by) {
          std::uint64_t* row = t_.summary_.data() + t_.summaryOffset(by, bz);
          for (unsigned bx = 0; bx < t_.denseBricks_[0]; ++bx) {
            const std::uint64_t* w = t_.denseBrick(bx, by, bz);
            const std::uint64_t any = w[0] | w[1] | w[2] | w[3] | w[4] | w[5] | w[6] | w[7];
            if (any == 0) continue;
            row[bx / 64] |= 1ull << (bx % 64);
            for (unsigned k = 0; k < 8; ++k) {
              if (w[k] == 0) continue;
              t_.layerSummary_[t_.layerSummaryOffset(by, bz * 8 + k) + bx / 64] |= 1ull << (bx % 64);
            }
            if (flat) {
              t_.flat_[std::size_t{by} * t_.denseBricks_[0] + bx] |= any;
              t_.flatSummary_[std::size_t{by} * t_.summaryWords_ + bx / 64] |= 1ull << (bx % 64);
            }
          }
        }
      }
      if (flat) {
        // The columns' layers, by column of bricks that holds a cell (block 0: the others').
        static_assert(kFlatBricks * 8 <= 16, "a column's layers in 16 bits");
        t_.flatLayerBlocks_.assign(t_.flat_.size(), 0);
        t_.flatLayers_.assign(64, 0);
        for (unsigned by = 0; by < t_.denseBricks_[1]; ++by) {
          for (unsigned bx = 0; bx < t_.denseBricks_[0]; ++bx) {
            const std::size_t column = std::size_t{by} * t_.denseBricks_[0] + bx;
            if (t_.flat_[column] == 0) continue;
            const std::size_t first = t_.flatLayers_.size();
            t_.flatLayerBlocks_[column] = static_cast<std::uint32_t>(first / 64);
            t_.flatLayers_.resize(first + 64, 0);
            for (unsigned bz = 0; bz < t_.denseBricks_[2]; ++bz) {
              const std::uint64_t* w = t_.denseBrick(bx, by, bz);
              for (unsigned k = 0; k < 8; ++k) {
                for (std::uint64_t bits = w[k]; bits != 0; bits &= bits - 1)
                  t_.flatLayers_[first + static_cast<std::size_t>(std::countr_zero(bits))] |=
                      static_cast<std::uint16_t>(1u << (bz * 8 + k));
              }
            }
          }
        }
      }
    } else {
      t_.denseBricks_ = {};
    }
  }

 private:
  [[nodiscard]] bool fullAt(int L, std::uint64_t k) const {
    const auto& f = full_[static_cast<std::size_t>(L)];
    return std::binary_search(f.begin(), f.end(), k);
  }

  VoxelTree& t_;
  const std::vector<env::OccupiedLeaf>& leaves_;
  std::array<int, 3> lo_{}, hi_{};                                  // the leaves' key bounds
  std::unordered_map<std::uint64_t, std::uint64_t> words_;          // level 0 words by block key
  std::array<std::vector<std::uint64_t>, kMaxLevels + 1> full_;     // full_[L]: full nodes of level L >= 1
  std::array<std::vector<std::uint64_t>, kMaxLevels + 1> ordered_;  // every level's keys, top-down order
};

VoxelTree VoxelTree::build(const env::OccupiedLeaves& leaves, int minTopSide) {
  VoxelTree t;
  t.resolution_ = leaves.resolution;
  constexpr int keys = 1 << env::kTreeDepth;
  if (std::none_of(leaves.leaves.begin(), leaves.leaves.end(),
                   [](const env::OccupiedLeaf& l) { return l.fclVisible; })) {
    return t;
  }
  Builder b(t, leaves.leaves);
  b.chooseTop(minTopSide);
  b.computeBoundaries(keys);
  b.stampLeaves();
  b.orderKeys();
  b.buildNodes();
  b.buildRoot();
  b.buildDense();
  return t;
}

bool VoxelTree::occupiedInTree(int i, int j, int k) const noexcept {
  if (empty() || i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return false;
  const int ts = side(top_);
  std::uint32_t id = root(i / ts, j / ts, k / ts);
  if (id == 0) return false;
  const Node* n = &nodes(top_)[id - 1];
  for (int L = top_; L >= 1; --L) {
    if (n->first == kFull) return true;
    const int cs = side(L - 1);
    const int b = ((i / cs) & 3) + 4 * ((j / cs) & 3) + 16 * ((k / cs) & 3);
    if (((n->mask >> b) & 1u) == 0) return false;
    const std::uint32_t index = childIndex(*n, b);
    if (L == 1) {
      return ((blocks_[index] >> ((i & 3) + 4 * (j & 3) + 16 * (k & 3))) & 1u) != 0;
    }
    n = &nodes(L - 1)[index];
  }
  return false;
}

bool VoxelTree::coarseLeaf(int i, int j, int k, int lo[3], int hi[3]) const {
  if (coarseSizes_ == 0) return false;
  const int cell[3] = {i, j, k};
  for (std::uint32_t sizes = coarseSizes_; sizes != 0; sizes &= sizes - 1) {
    const int log2 = std::countr_zero(sizes);
    const int s = 1 << log2;
    int first[3];
    for (int a = 0; a < 3; ++a) first[a] = ((cell[a] + keyOrigin_[a]) & ~(s - 1)) - keyOrigin_[a];
    const auto it = coarseLeaves_.find(packCell(first[0], first[1], first[2]));
    if (it == coarseLeaves_.end() || it->second != log2) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = first[a];
      hi[a] = first[a] + s - 1;
    }
    return true;
  }
  return false;
}

std::size_t VoxelTree::memoryBytes() const noexcept {
  std::size_t bytes = sizeof(*this) + root_.capacity() * sizeof(std::uint32_t) +
                      rootBits_.capacity() * sizeof(std::uint64_t) +
                      blocks_.capacity() * sizeof(std::uint64_t);
  for (const auto& n : nodes_) bytes += n.capacity() * sizeof(Node);
  bytes += (dense_.capacity() + summary_.capacity() + layerSummary_.capacity() + flat_.capacity() +
            flatSummary_.capacity()) *
           sizeof(std::uint64_t);
  bytes +=
      flatLayerBlocks_.capacity() * sizeof(std::uint32_t) + flatLayers_.capacity() * sizeof(std::uint16_t);
  for (const auto& b : boundaries_) bytes += b.capacity() * sizeof(double);
  // unordered_map: a bucket pointer each, and a node (next pointer + key + value, rounded) per leaf.
  bytes += coarseLeaves_.bucket_count() * sizeof(void*) + coarseLeaves_.size() * 32;
  return bytes;
}

}  // namespace voxbench::collision
