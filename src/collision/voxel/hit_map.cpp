#include "hit_map.hpp"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <iterator>

#include "voxel_tree.hpp"

namespace voxbench::collision {

namespace {

// One row of the stamp: unit offsets (kx, ky, kz) with |kx| <= w.
struct StampRow {
  int ky, kz, w;
};

// Dilates x-row `row` by one unit along x over its words [lo, hi] (the words beyond are clear and
// stay clear: the range was widened by the widest dilation beforehand).
void dilateX(std::uint64_t* row, int lo, int hi) {
  std::uint64_t prev = 0;
  for (int i = lo; i <= hi; ++i) {
    const std::uint64_t v = row[i], next = i < hi ? row[i + 1] : 0;
    row[i] = v | (v << 1) | (prev >> 63) | (v >> 1) | (next << 63);
    prev = v;
  }
}

// The stamp of one unit size g: the unit offsets k whose units the shape reaches (kCertain:
// whatever the positions of the centre in its unit and of the cell in its; kPossible: for some), as
// rows along x by ascending width.
struct Stamp {
  std::vector<StampRow> rows;
  int reach = 0, reachZ = 0;  // largest |k| along x and y, and along z
  int widest = 0;             // largest row width
};

// The stamp of units of 2^log2 cells; false when neither this unit size nor any coarser one can
// give a useful map (the shape is smaller than a unit, or would only repeat the occupied cells).
bool makeStamp(HitMap::Bound bound, HitMap::Shape shape, double radius, double halfHeight, int log2,
               Stamp& stamp) {
  const int g = 1 << log2;
  // How far apart (cells, per axis) a point of a unit and an occupied cell of the unit k units away
  // can lie: the point's unit spans [0, g], the cell [g k, g k + g - 1] + [0, 1]; at most (kCertain:
  // whatever their positions, the shape reaches) or at least (kPossible: for some).
  const bool certain = bound == HitMap::Bound::kCertain;
  auto gap = [g, certain](int k) {
    return static_cast<double>(certain ? g * (std::abs(k) + 1) - 1 : g * std::max(std::abs(k) - 1, 0));
  };
  // kCertain: the open shape reaches; kPossible: the closed shape may reach.
  auto within = [certain](double d, double r) { return certain ? d < r : d <= r; };
  const bool cylinder = shape == HitMap::Shape::kCylinder;
  if (!within(gap(0), radius) || (cylinder && !within(gap(0), halfHeight))) return false;  // coarser: worse
  stamp = Stamp{};
  while (within(gap(stamp.reach + 1), radius)) ++stamp.reach;
  stamp.reachZ = stamp.reach;
  if (cylinder) {
    stamp.reachZ = 0;
    while (within(gap(stamp.reachZ + 1), halfHeight)) ++stamp.reachZ;
  }
  for (int kz = -stamp.reachZ; kz <= stamp.reachZ; ++kz) {
    for (int ky = -stamp.reach; ky <= stamp.reach; ++ky) {
      int w = -1;
      for (int kx = 0; kx <= stamp.reach; ++kx) {
        const double d2 = gap(kx) * gap(kx) + gap(ky) * gap(ky) + (cylinder ? 0.0 : gap(kz) * gap(kz));
        if (!within(d2, radius * radius)) break;
        w = kx;
      }
      if (w < 0) continue;
      stamp.rows.push_back({ky, kz, w});
      stamp.widest = std::max(stamp.widest, w);
    }
  }
  // No offset certain at this unit size (the shape is smaller than a unit's diagonal): coarser is
  // worse. A stamp of one cell is the occupancy itself (VoxelTree::occupied() answers that).
  if (certain && stamp.rows.empty()) return false;
  if (certain && log2 == 0 && stamp.rows.size() == 1 && stamp.rows[0].w == 0) return false;
  std::sort(stamp.rows.begin(), stamp.rows.end(),
            [](const StampRow& a, const StampRow& b) { return a.w < b.w; });
  return true;
}

// The tight bounds of the tree's occupied cells.
void occupiedBounds(const VoxelTree& tree, std::array<int, 3>& lo, std::array<int, 3>& hi) {
  lo = {INT_MAX, INT_MAX, INT_MAX};
  hi = {INT_MIN, INT_MIN, INT_MIN};
  tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
    int blo[3], bhi[3];
    VoxelTree::blockBounds(w, blo, bhi);
    const int o[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      lo[static_cast<std::size_t>(a)] = std::min(lo[static_cast<std::size_t>(a)], o[a] + blo[a]);
      hi[static_cast<std::size_t>(a)] = std::max(hi[static_cast<std::size_t>(a)], o[a] + bhi[a]);
    }
  });
}

}  // namespace

// One unit size's attempt at a map: the unit grid, the occupied units by z, and the dilation, one
// layer of bricks at a time (the occupied units of its z range widened by the stamp's reach, in
// x-rows of `words_` words each with the range of words it may fill, dilated into the layer's 8
// z-units), each brick stored or flagged as it is finished.
class HitMap::Builder {
 public:
  Builder(const VoxelTree& tree, const Stamp& stamp, int log2, const std::array<int, 3>& lo,
          const std::array<int, 3>& hi)
      : tree_(tree), stamp_(stamp), log2_(log2) {
    for (std::size_t a = 0; a < 3; ++a) {
      const int pad = a == 2 ? stamp.reachZ : stamp.reach;
      ulo_[a] = (lo[a] >> log2) - pad;
      const int uhi = (hi[a] >> log2) + pad;
      dims_[a] = static_cast<unsigned>(uhi - ulo_[a] + 1);
      bdims_[a] = (dims_[a] + 7) / 8;
      tdims_[a] = (bdims_[a] + 7) / 8;
    }
    words_ = (dims_[0] + 63) / 64;
    topCount_ = static_cast<std::size_t>(tdims_[0]) * tdims_[1] * tdims_[2];
    srcLayers_ = 8 + 2 * static_cast<std::size_t>(stamp.reachZ);
    layerWords_ = static_cast<std::size_t>(dims_[1]) * words_;
    layerBricks_ = static_cast<std::size_t>(bdims_[0]) * bdims_[1];
  }

  // The top table within the budget, row indices within 32 bits, and one layer's buffers small
  // beside the budget.
  [[nodiscard]] bool fits(std::size_t maxBytes) const {
    if (topCount_ * sizeof(std::uint32_t) > maxBytes) return false;
    if (static_cast<std::uint64_t>(dims_[0]) * dims_[1] >= (std::uint64_t{1} << 32)) return false;
    return (srcLayers_ + 8) * layerWords_ * sizeof(std::uint64_t) <= 2 * maxBytes;
  }

  // The occupied units by z (counting sort), each as y dims[0] + x, and the layer buffers.
  void prepare() {
    zStart_.assign(dims_[2] + 1, 0);
    forEachUnit([&](int, int, int cz) { ++zStart_[static_cast<std::size_t>((cz >> log2_) - ulo_[2]) + 1]; });
    for (std::size_t z = 0; z < dims_[2]; ++z) zStart_[z + 1] += zStart_[z];
    units_.resize(zStart_[dims_[2]]);
    std::vector<std::size_t> next(zStart_.begin(), zStart_.end() - 1);
    forEachUnit([&](int cx, int cy, int cz) {
      const auto x = static_cast<std::uint32_t>((cx >> log2_) - ulo_[0]);
      const auto y = static_cast<std::uint32_t>((cy >> log2_) - ulo_[1]);
      const auto z = static_cast<std::size_t>((cz >> log2_) - ulo_[2]);
      units_[next[z]++] = y * dims_[0] + x;
    });
    ext_ = stamp_.widest / 64 + 1;
    src_.assign(srcLayers_ * layerWords_, 0);
    out_.assign(8 * layerWords_, 0);
    srcLo_.assign(srcLayers_ * dims_[1], INT_MAX);
    srcHi_.assign(srcLayers_ * dims_[1], -1);
    outLo_.assign(8 * static_cast<std::size_t>(dims_[1]), INT_MAX);
    outHi_.assign(8 * static_cast<std::size_t>(dims_[1]), -1);
    any_.assign(words_, 0);
    index_.assign(8 * layerBricks_, 0);
    top_.assign(topCount_, 0);
  }

  // The dilation's work (word operations), counted before doing it from the rows' ranges and, per
  // source layer, the stamp rows that land in the brick layer; stops counting beyond `maxWork`.
  [[nodiscard]] std::size_t estimateWork(std::size_t maxWork) {
    std::vector<std::size_t> perZ(srcLayers_, static_cast<std::size_t>(stamp_.widest));
    for (const StampRow& st : stamp_.rows) {
      for (std::size_t zs = 0; zs < srcLayers_; ++zs) {
        const long z = static_cast<long>(zs) - stamp_.reachZ - st.kz;
        if (z >= 0 && z < 8) ++perZ[zs];
      }
    }
    std::size_t estimate = 0;
    for (unsigned bz = 0; bz < bdims_[2] && estimate <= maxWork; ++bz) {
      gatherRows(bz, false);
      for (const std::size_t r : rows_) {
        const int span =
            std::min(srcHi_[r] + ext_, static_cast<int>(words_) - 1) - std::max(srcLo_[r] - ext_, 0) + 1;
        estimate += static_cast<std::size_t>(span) * perZ[r / dims_[1]];
        srcLo_[r] = INT_MAX;
        srcHi_[r] = -1;
      }
    }
    return estimate;
  }

  // Every layer of bricks in turn; false as soon as the work or the memory exceeds its budget.
  [[nodiscard]] bool dilateAll(std::size_t maxBytes, std::size_t maxWork) {
    for (unsigned bz = 0; bz < bdims_[2]; ++bz) {
      gatherRows(bz, true);
      for (const std::size_t r : rows_) {
        srcLo_[r] = std::max(srcLo_[r] - ext_, 0);
        srcHi_[r] = std::min(srcHi_[r] + ext_, static_cast<int>(words_) - 1);
      }
      dilateLayer();
      if (work_ > maxWork) return false;
      storeBricks(bz);
      if (bytes() > maxBytes) return false;
      clearLayer();
      if (bz % 8 == 7 || bz + 1 == bdims_[2]) {
        storeSuperbricks(bz / 8);
        if (bytes() > maxBytes) return false;
      }
    }
    return true;
  }

  // The finished map (its superbricks' tables: HitMap::chooseIndex() may replace them).
  [[nodiscard]] HitMap take(Bound bound) {
    HitMap map;
    map.bound_ = bound;
    map.log2_ = log2_;
    map.invUnit_ = 1.0 / (1 << log2_);
    map.lo_ = ulo_;
    map.dims_ = dims_;
    map.topDims_ = tdims_;
    map.brickDims_ = bdims_;
    top_.shrink_to_fit();
    tables_.shrink_to_fit();
    bricks_.shrink_to_fit();
    map.top_ = std::move(top_);
    map.tables_ = std::move(tables_);
    map.bricks_ = std::move(bricks_);
    map.layout_ = layout_;
    return map;
  }

 private:
  // Every occupied unit (its cell coordinates; one per block from 4-cell units up).
  template <typename Fn>
  void forEachUnit(Fn&& fn) const {
    tree_.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
      if (log2_ >= 2) return fn(x, y, z);  // the whole 4^3 block lies in one unit
      for (; w != 0; w &= w - 1) {
        const int b = std::countr_zero(w);
        fn(x + (b & 3), y + ((b >> 2) & 3), z + (b >> 4));
      }
    });
  }

  // The source rows of brick layer bz (its z-units widened by the stamp's reach) that hold units,
  // with their range of words; `fill`: their bits too.
  void gatherRows(unsigned bz, bool fill) {
    const long z0 = static_cast<long>(bz) * 8 - stamp_.reachZ;  // unit z of the first source layer
    rows_.clear();
    for (std::size_t zs = 0; zs < srcLayers_; ++zs) {
      const long z = z0 + static_cast<long>(zs);
      if (z < 0 || z >= static_cast<long>(dims_[2])) continue;
      for (std::size_t i = zStart_[static_cast<std::size_t>(z)]; i < zStart_[static_cast<std::size_t>(z) + 1];
           ++i) {
        const std::uint32_t y = units_[i] / dims_[0], x = units_[i] % dims_[0];
        const std::size_t r = zs * dims_[1] + y;
        if (fill) src_[r * words_ + x / 64] |= 1ull << (x % 64);
        if (srcHi_[r] < 0) rows_.push_back(r);
        srcLo_[r] = std::min(srcLo_[r], static_cast<int>(x / 64));
        srcHi_[r] = std::max(srcHi_[r], static_cast<int>(x / 64));
      }
    }
  }

  // The stamp's rows by width, each ORing the occupied units dilated along x by its width into the
  // rows of this layer it reaches.
  void dilateLayer() {
    int width = 0;
    for (const StampRow& s : stamp_.rows) {
      for (; width < s.w; ++width) {
        for (const std::size_t r : rows_) {
          dilateX(src_.data() + r * words_, srcLo_[r], srcHi_[r]);
          work_ += static_cast<std::size_t>(srcHi_[r] - srcLo_[r] + 1);
        }
      }
      for (const std::size_t r : rows_) {
        const long y = static_cast<long>(r % dims_[1]) - s.ky;
        const long z = static_cast<long>(r / dims_[1]) - stamp_.reachZ - s.kz;  // within the layer
        if (y < 0 || z < 0 || y >= static_cast<long>(dims_[1]) || z >= 8) continue;
        const std::size_t d = static_cast<std::size_t>(z) * dims_[1] + static_cast<std::size_t>(y);
        const std::uint64_t* from = src_.data() + r * words_;
        std::uint64_t* to = out_.data() + d * words_;
        for (int i = srcLo_[r]; i <= srcHi_[r]; ++i) to[i] |= from[i];
        outLo_[d] = std::min(outLo_[d], srcLo_[r]);
        outHi_[d] = std::max(outHi_[d], srcHi_[r]);
        work_ += static_cast<std::size_t>(srcHi_[r] - srcLo_[r] + 1);
      }
    }
  }

  // The layer's bricks: all clear, all set or stored. Words no row's range holds are clear.
  void storeBricks(unsigned bz) {
    std::uint32_t* layer = index_.data() + (bz % 8) * layerBricks_;
    for (unsigned by = 0; by < bdims_[1]; ++by) {
      int wlo = INT_MAX, whi = -1;
      for (unsigned lz = 0; lz < 8; ++lz) {
        for (unsigned ly = 0; ly < 8 && by * 8 + ly < dims_[1]; ++ly) {
          const std::size_t d = lz * dims_[1] + by * 8 + ly;
          wlo = std::min(wlo, outLo_[d]);
          whi = std::max(whi, outHi_[d]);
        }
      }
      layout_.clearBricks += bdims_[0];
      if (whi < 0) continue;
      // The OR of the brick row's 64 x-rows: a brick whose byte is clear there is all clear.
      std::fill(any_.begin() + wlo, any_.begin() + whi + 1, 0);
      for (unsigned lz = 0; lz < 8; ++lz) {
        for (unsigned ly = 0; ly < 8 && by * 8 + ly < dims_[1]; ++ly) {
          const std::uint64_t* row = out_.data() + (lz * dims_[1] + by * 8 + ly) * words_;
          for (int i = wlo; i <= whi; ++i) any_[static_cast<std::size_t>(i)] |= row[i];
        }
      }
      const unsigned bx1 = std::min(bdims_[0], static_cast<unsigned>(whi + 1) * 8);
      for (unsigned bx = static_cast<unsigned>(wlo) * 8; bx < bx1; ++bx) {
        if (((any_[bx / 8] >> ((bx % 8) * 8)) & 0xFFu) == 0) continue;
        Brick b{};
        bool clear = true, full = true;
        for (unsigned lz = 0; lz < 8; ++lz) {
          std::uint64_t v = 0;
          for (unsigned ly = 0; ly < 8 && by * 8 + ly < dims_[1]; ++ly) {
            const std::uint64_t w = out_[(lz * dims_[1] + by * 8 + ly) * words_ + bx / 8];
            v |= ((w >> ((bx % 8) * 8)) & 0xFFu) << (ly * 8);
          }
          b.w[lz] = v;
          clear = clear && v == 0;
          full = full && v == ~0ull;
        }
        if (clear) continue;
        --layout_.clearBricks;
        if (full) {
          ++layout_.setBricks;
          layer[static_cast<std::size_t>(by) * bdims_[0] + bx] = 1;
        } else {
          ++layout_.storedBricks;
          bricks_.push_back(b);
          layer[static_cast<std::size_t>(by) * bdims_[0] + bx] =
              static_cast<std::uint32_t>(bricks_.size() + 1);
        }
      }
    }
  }

  // Clears the layer's buffers for the next one.
  void clearLayer() {
    for (const std::size_t r : rows_) {
      std::fill(src_.data() + r * words_ + srcLo_[r], src_.data() + r * words_ + srcHi_[r] + 1, 0);
      srcLo_[r] = INT_MAX;
      srcHi_[r] = -1;
    }
    for (std::size_t d = 0; d < outLo_.size(); ++d) {
      if (outHi_[d] < 0) continue;
      std::fill(out_.data() + d * words_ + outLo_[d], out_.data() + d * words_ + outHi_[d] + 1, 0);
      outLo_[d] = INT_MAX;
      outHi_[d] = -1;
    }
  }

  // A finished layer tz of superbricks: one flag each where all its bricks have the same flag, else
  // a table.
  void storeSuperbricks(unsigned tz) {
    for (unsigned ty = 0; ty < tdims_[1]; ++ty) {
      for (unsigned tx = 0; tx < tdims_[0]; ++tx) {
        std::array<std::uint32_t, 512> t{};
        for (unsigned k = 0; k < 512; ++k) {
          const unsigned x = tx * 8 + (k & 7), y = ty * 8 + ((k >> 3) & 7), z = k >> 6;
          if (x < bdims_[0] && y < bdims_[1] && tz * 8 + z < bdims_[2])
            t[k] = index_[(z * bdims_[1] + y) * static_cast<std::size_t>(bdims_[0]) + x];
        }
        const bool uniform =
            t[0] < 2 && std::all_of(t.begin(), t.end(), [&](std::uint32_t e) { return e == t[0]; });
        std::uint32_t& e = top_[(static_cast<std::size_t>(tz) * tdims_[1] + ty) * tdims_[0] + tx];
        if (uniform) {
          e = t[0];
          ++layout_.flaggedSuperbricks;
        } else {
          e = static_cast<std::uint32_t>(tables_.size() / 512 + 2);
          tables_.insert(tables_.end(), t.begin(), t.end());
          ++layout_.tables;
        }
      }
    }
    std::fill(index_.begin(), index_.end(), 0);
  }

  [[nodiscard]] std::size_t bytes() const noexcept {
    return top_.size() * sizeof(std::uint32_t) + tables_.size() * sizeof(std::uint32_t) +
           bricks_.size() * sizeof(Brick);
  }

  const VoxelTree& tree_;
  const Stamp& stamp_;
  int log2_;
  std::array<int, 3> ulo_{};                            // unit coordinate of the first unit
  std::array<unsigned, 3> dims_{}, bdims_{}, tdims_{};  // units, bricks and superbricks per axis
  std::size_t words_ = 0, topCount_ = 0, srcLayers_ = 0, layerWords_ = 0, layerBricks_ = 0;
  int ext_ = 0;  // words a row's range grows by in the dilation along x
  std::vector<std::size_t> zStart_;
  std::vector<std::uint32_t> units_;
  std::vector<std::uint64_t> src_, out_;            // a layer's source rows and dilated rows
  std::vector<int> srcLo_, srcHi_, outLo_, outHi_;  // their ranges of words
  std::vector<std::size_t> rows_;                   // the non-empty source rows of the layer
  std::vector<std::uint64_t> any_;
  std::vector<std::uint32_t> index_;  // one layer of superbricks
  std::vector<std::uint32_t> top_;
  decltype(HitMap::tables_) tables_;
  decltype(HitMap::bricks_) bricks_;
  Layout layout_;
  std::size_t work_ = 0;
};

HitMap HitMap::build(const VoxelTree& tree, Bound bound, Shape shape, double radius, double halfHeight,
                     std::size_t maxBytes, std::size_t maxWork, Index lookup, std::size_t maxDenseBytes) {
  if (tree.empty() || !(radius > 0.0) || (shape == Shape::kCylinder && !(halfHeight > 0.0))) return HitMap{};
  std::array<int, 3> lo, hi;
  occupiedBounds(tree, lo, hi);
  // The smallest unit that fits the budgets.
  for (int log2 = 0; log2 <= 6; ++log2) {
    Stamp stamp;
    if (!makeStamp(bound, shape, radius, halfHeight, log2, stamp)) break;
    Builder builder(tree, stamp, log2, lo, hi);
    if (!builder.fits(maxBytes)) continue;
    builder.prepare();
    if (builder.estimateWork(maxWork) > maxWork) continue;
    if (!builder.dilateAll(maxBytes, maxWork)) continue;
    HitMap map = builder.take(bound);
    map.chooseIndex(lookup, maxDenseBytes, maxBytes);
    return map;
  }
  return HitMap{};
}

void HitMap::chooseIndex(Index lookup, std::size_t maxDenseBytes, std::size_t maxBytes) {
  // Brick (ux, uy, uz)'s entry in the superbricks' tables (0 clear, 1 set, 2 + brick), and every
  // brick in turn (by its first unit).
  auto entryOf = [this](unsigned ux, unsigned uy, unsigned uz) {
    const std::uint32_t e = superbrick(ux, uy, uz);
    return e >= 2 ? tables_[tableEntry(e, ux, uy, uz)] : e;
  };
  const auto bdims = brickDims_;
  auto forEachBrick = [&bdims](auto&& fn) {
    for (unsigned z = 0; z < bdims[2]; ++z) {
      for (unsigned y = 0; y < bdims[1]; ++y) {
        for (unsigned x = 0; x < bdims[0]; ++x) fn(x * 8, y * 8, z * 8);
      }
    }
  };
  const std::size_t direct = static_cast<std::size_t>(bdims[0]) * bdims[1] * bdims[2];
  // Every brick, where they take at most maxDenseBytes: one load a lookup.
  if (lookup == Index::kDense || (lookup == Index::kAuto && direct * sizeof(Brick) <= maxDenseBytes)) {
    layout_.dense = true;
    dense_.resize(direct);
    forEachBrick([&](unsigned ux, unsigned uy, unsigned uz) {
      const std::uint32_t e = entryOf(ux, uy, uz);
      Brick& b = dense_[directEntry(ux, uy, uz)];
      if (e == 1) std::fill(std::begin(b.w), std::end(b.w), ~std::uint64_t{0});
      if (e >= 2) b = bricks_[e - 2];
    });
    tables_ = decltype(tables_)();
    bricks_ = decltype(bricks_)();
    return;
  }
  // One entry per brick instead of the superbricks' tables, where that takes no more than twice
  // their memory or at most 256 KiB: one dependent load less a lookup.
  const bool small =
      direct * sizeof(std::uint32_t) <=
      std::max<std::size_t>(2 * (top_.size() + tables_.size()) * sizeof(std::uint32_t), 256 << 10);
  const bool fitsDirect =
      (top_.size() + direct) * sizeof(std::uint32_t) + bricks_.size() * sizeof(Brick) <= maxBytes;
  if (lookup == Index::kDirect || (lookup == Index::kAuto && small && fitsDirect)) {
    layout_.direct = true;
    direct_.resize(direct);
    forEachBrick([&](unsigned ux, unsigned uy, unsigned uz) {
      direct_[directEntry(ux, uy, uz)] = entryOf(ux, uy, uz);
    });
    tables_ = decltype(tables_)();
  }
}

bool HitMap::unitSet(int ux, int uy, int uz) const noexcept {
  if (empty()) return false;
  return bit(static_cast<unsigned>(ux - lo_[0]), static_cast<unsigned>(uy - lo_[1]),
             static_cast<unsigned>(uz - lo_[2]));
}

}  // namespace voxbench::collision
