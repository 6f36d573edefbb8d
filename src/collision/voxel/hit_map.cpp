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

}  // namespace

HitMap HitMap::build(const VoxelTree& tree, Bound bound, Shape shape, double radius, double halfHeight,
                     std::size_t maxBytes, std::size_t maxWork, Index lookup, std::size_t maxDenseBytes) {
  HitMap map;
  if (tree.empty() || !(radius > 0.0) || (shape == Shape::kCylinder && !(halfHeight > 0.0))) return map;
  std::array<int, 3> lo{INT_MAX, INT_MAX, INT_MAX}, hi{INT_MIN, INT_MIN, INT_MIN};
  tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
    int blo[3], bhi[3];
    VoxelTree::blockBounds(w, blo, bhi);
    const int o[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      lo[static_cast<std::size_t>(a)] = std::min(lo[static_cast<std::size_t>(a)], o[a] + blo[a]);
      hi[static_cast<std::size_t>(a)] = std::max(hi[static_cast<std::size_t>(a)], o[a] + bhi[a]);
    }
  });

  for (int log2 = 0; log2 <= 6; ++log2) {
    const int g = 1 << log2;
    // How far apart (cells, per axis) a point of a unit and an occupied cell of the unit k units
    // away can lie: the point's unit spans [0, g], the cell [g k, g k + g - 1] + [0, 1]; at most
    // (kCertain: whatever their positions, the shape reaches) or at least (kPossible: for some).
    const bool certain = bound == Bound::kCertain;
    auto gap = [g, certain](int k) {
      return static_cast<double>(certain ? g * (std::abs(k) + 1) - 1 : g * std::max(std::abs(k) - 1, 0));
    };
    // kCertain: the open shape reaches; kPossible: the closed shape may reach.
    auto within = [certain](double d, double r) { return certain ? d < r : d <= r; };
    if (!within(gap(0), radius) || (shape == Shape::kCylinder && !within(gap(0), halfHeight)))
      break;        // coarser: worse
    int reach = 0;  // largest |k| with gap(k) within the radius
    while (within(gap(reach + 1), radius)) ++reach;
    int reachZ = reach;
    if (shape == Shape::kCylinder) {
      reachZ = 0;
      while (within(gap(reachZ + 1), halfHeight)) ++reachZ;
    }
    std::vector<StampRow> stamp;
    int widest = 0;
    for (int kz = -reachZ; kz <= reachZ; ++kz) {
      for (int ky = -reach; ky <= reach; ++ky) {
        int w = -1;
        for (int kx = 0; kx <= reach; ++kx) {
          const double d2 =
              gap(kx) * gap(kx) + gap(ky) * gap(ky) + (shape == Shape::kBall ? gap(kz) * gap(kz) : 0.0);
          if (!within(d2, radius * radius)) break;
          w = kx;
        }
        if (w < 0) continue;
        stamp.push_back({ky, kz, w});
        widest = std::max(widest, w);
      }
    }
    // No offset certain at this unit size (the shape is smaller than a unit's diagonal): coarser is
    // worse.
    if (certain && stamp.empty()) break;
    // A stamp of one cell is the occupancy itself (VoxelTree::occupied() answers that).
    if (certain && log2 == 0 && stamp.size() == 1 && stamp[0].w == 0) break;
    std::array<int, 3> ulo{}, uhi{};
    for (std::size_t a = 0; a < 3; ++a) {
      const int pad = a == 2 ? reachZ : reach;
      ulo[a] = (lo[a] >> log2) - pad;
      uhi[a] = (hi[a] >> log2) + pad;
    }
    const std::array<unsigned, 3> dims{static_cast<unsigned>(uhi[0] - ulo[0] + 1),
                                       static_cast<unsigned>(uhi[1] - ulo[1] + 1),
                                       static_cast<unsigned>(uhi[2] - ulo[2] + 1)};
    const std::array<unsigned, 3> bdims{(dims[0] + 7) / 8, (dims[1] + 7) / 8, (dims[2] + 7) / 8};
    const std::array<unsigned, 3> tdims{(bdims[0] + 7) / 8, (bdims[1] + 7) / 8, (bdims[2] + 7) / 8};
    const std::size_t words = (dims[0] + 63) / 64;
    const std::size_t topCount = static_cast<std::size_t>(tdims[0]) * tdims[1] * tdims[2];
    if (topCount * sizeof(std::uint32_t) > maxBytes) continue;
    if (static_cast<std::uint64_t>(dims[0]) * dims[1] >= (std::uint64_t{1} << 32)) continue;
    // One layer of bricks at a time: the occupied units of its z range widened by the stamp's
    // reach (x-rows of `words` words, each with the range of words it may fill), dilated into the
    // layer's 8 z-units. The buffers of one layer must stay small beside the budget.
    const std::size_t srcLayers = 8 + 2 * static_cast<std::size_t>(reachZ);
    const std::size_t layerWords = static_cast<std::size_t>(dims[1]) * words;
    if ((srcLayers + 8) * layerWords * sizeof(std::uint64_t) > 2 * maxBytes) continue;

    // The occupied units by z (counting sort), each as y dims[0] + x.
    std::vector<std::size_t> zStart(dims[2] + 1, 0);
    auto forEachUnit = [&](auto&& fn) {
      tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
        if (log2 >= 2) return fn(x, y, z);  // the whole 4^3 block lies in one unit
        for (; w != 0; w &= w - 1) {
          const int b = std::countr_zero(w);
          fn(x + (b & 3), y + ((b >> 2) & 3), z + (b >> 4));
        }
      });
    };
    forEachUnit([&](int, int, int cz) { ++zStart[static_cast<std::size_t>((cz >> log2) - ulo[2]) + 1]; });
    for (std::size_t z = 0; z < dims[2]; ++z) zStart[z + 1] += zStart[z];
    std::vector<std::uint32_t> units(zStart[dims[2]]);
    {
      std::vector<std::size_t> next(zStart.begin(), zStart.end() - 1);
      forEachUnit([&](int cx, int cy, int cz) {
        const auto x = static_cast<std::uint32_t>((cx >> log2) - ulo[0]);
        const auto y = static_cast<std::uint32_t>((cy >> log2) - ulo[1]);
        const auto z = static_cast<std::size_t>((cz >> log2) - ulo[2]);
        units[next[z]++] = y * dims[0] + x;
      });
    }

    std::sort(stamp.begin(), stamp.end(), [](const StampRow& a, const StampRow& b) { return a.w < b.w; });
    const int ext = widest / 64 + 1;  // words a row's range grows by in the dilation along x
    std::vector<std::uint64_t> src(srcLayers * layerWords, 0), out(8 * layerWords, 0);
    std::vector<int> srcLo(srcLayers * dims[1], INT_MAX), srcHi(srcLayers * dims[1], -1);
    std::vector<int> outLo(8 * static_cast<std::size_t>(dims[1]), INT_MAX),
        outHi(8 * static_cast<std::size_t>(dims[1]), -1);
    std::vector<std::size_t> rows;  // the non-empty source rows of the layer
    std::vector<std::uint64_t> any(words, 0);
    const std::size_t layerBricks = static_cast<std::size_t>(bdims[0]) * bdims[1];
    std::vector<std::uint32_t> index(8 * layerBricks, 0);  // one layer of superbricks
    std::vector<std::uint32_t> top(topCount, 0);
    decltype(HitMap::tables_) tables;
    decltype(HitMap::bricks_) bricks;
    Layout layout;
    std::size_t work = 0;
    auto bytes = [&] {
      return top.size() * sizeof(std::uint32_t) + tables.size() * sizeof(std::uint32_t) +
             bricks.size() * sizeof(Brick);
    };
    // The dilation's work, counted before doing it (the rows' ranges and, per source layer, the
    // stamp rows that land in the brick layer): a unit size that would exceed it costs no build.
    {
      std::vector<std::size_t> perZ(srcLayers, static_cast<std::size_t>(widest));
      for (const StampRow& st : stamp) {
        for (std::size_t zs = 0; zs < srcLayers; ++zs) {
          const long z = static_cast<long>(zs) - reachZ - st.kz;
          if (z >= 0 && z < 8) ++perZ[zs];
        }
      }
      std::size_t estimate = 0;
      for (unsigned bz = 0; bz < bdims[2] && estimate <= maxWork; ++bz) {
        const long z0 = static_cast<long>(bz) * 8 - reachZ;
        rows.clear();
        for (std::size_t zs = 0; zs < srcLayers; ++zs) {
          const long z = z0 + static_cast<long>(zs);
          if (z < 0 || z >= static_cast<long>(dims[2])) continue;
          for (std::size_t i = zStart[static_cast<std::size_t>(z)];
               i < zStart[static_cast<std::size_t>(z) + 1]; ++i) {
            const std::uint32_t y = units[i] / dims[0], x = units[i] % dims[0];
            const std::size_t r = zs * dims[1] + y;
            if (srcHi[r] < 0) rows.push_back(r);
            srcLo[r] = std::min(srcLo[r], static_cast<int>(x / 64));
            srcHi[r] = std::max(srcHi[r], static_cast<int>(x / 64));
          }
        }
        for (const std::size_t r : rows) {
          const int span =
              std::min(srcHi[r] + ext, static_cast<int>(words) - 1) - std::max(srcLo[r] - ext, 0) + 1;
          estimate += static_cast<std::size_t>(span) * perZ[r / dims[1]];
          srcLo[r] = INT_MAX;
          srcHi[r] = -1;
        }
      }
      if (estimate > maxWork) continue;
    }
    bool fits = true;
    for (unsigned bz = 0; bz < bdims[2] && fits; ++bz) {
      const long z0 = static_cast<long>(bz) * 8 - reachZ;  // unit z of the first source layer
      rows.clear();
      for (std::size_t zs = 0; zs < srcLayers; ++zs) {
        const long z = z0 + static_cast<long>(zs);
        if (z < 0 || z >= static_cast<long>(dims[2])) continue;
        for (std::size_t i = zStart[static_cast<std::size_t>(z)]; i < zStart[static_cast<std::size_t>(z) + 1];
             ++i) {
          const std::uint32_t y = units[i] / dims[0], x = units[i] % dims[0];
          const std::size_t r = zs * dims[1] + y;
          src[r * words + x / 64] |= 1ull << (x % 64);
          if (srcHi[r] < 0) rows.push_back(r);
          srcLo[r] = std::min(srcLo[r], static_cast<int>(x / 64));
          srcHi[r] = std::max(srcHi[r], static_cast<int>(x / 64));
        }
      }
      for (const std::size_t r : rows) {
        srcLo[r] = std::max(srcLo[r] - ext, 0);
        srcHi[r] = std::min(srcHi[r] + ext, static_cast<int>(words) - 1);
      }
      // Dilation: the stamp's rows by width, each ORing the occupied units dilated along x by its
      // width into the rows of this layer it reaches.
      int width = 0;
      for (const StampRow& s : stamp) {
        for (; width < s.w; ++width) {
          for (const std::size_t r : rows) {
            dilateX(src.data() + r * words, srcLo[r], srcHi[r]);
            work += static_cast<std::size_t>(srcHi[r] - srcLo[r] + 1);
          }
        }
        for (const std::size_t r : rows) {
          const long y = static_cast<long>(r % dims[1]) - s.ky;
          const long z = static_cast<long>(r / dims[1]) - reachZ - s.kz;  // within the layer
          if (y < 0 || z < 0 || y >= static_cast<long>(dims[1]) || z >= 8) continue;
          const std::size_t d = static_cast<std::size_t>(z) * dims[1] + static_cast<std::size_t>(y);
          const std::uint64_t* from = src.data() + r * words;
          std::uint64_t* to = out.data() + d * words;
          for (int i = srcLo[r]; i <= srcHi[r]; ++i) to[i] |= from[i];
          outLo[d] = std::min(outLo[d], srcLo[r]);
          outHi[d] = std::max(outHi[d], srcHi[r]);
          work += static_cast<std::size_t>(srcHi[r] - srcLo[r] + 1);
        }
      }
      if (work > maxWork) {
        fits = false;
        break;
      }
      // The layer's bricks: all clear, all set or stored. Words no row's range holds are clear.
      std::uint32_t* layer = index.data() + (bz % 8) * layerBricks;
      for (unsigned by = 0; by < bdims[1]; ++by) {
        int wlo = INT_MAX, whi = -1;
        for (unsigned lz = 0; lz < 8; ++lz) {
          for (unsigned ly = 0; ly < 8 && by * 8 + ly < dims[1]; ++ly) {
            const std::size_t d = lz * dims[1] + by * 8 + ly;
            wlo = std::min(wlo, outLo[d]);
            whi = std::max(whi, outHi[d]);
          }
        }
        layout.clearBricks += bdims[0];
        if (whi < 0) continue;
        // The OR of the brick row's 64 x-rows: a brick whose byte is clear there is all clear.
        std::fill(any.begin() + wlo, any.begin() + whi + 1, 0);
        for (unsigned lz = 0; lz < 8; ++lz) {
          for (unsigned ly = 0; ly < 8 && by * 8 + ly < dims[1]; ++ly) {
            const std::uint64_t* row = out.data() + (lz * dims[1] + by * 8 + ly) * words;
            for (int i = wlo; i <= whi; ++i) any[static_cast<std::size_t>(i)] |= row[i];
          }
        }
        const unsigned bx1 = std::min(bdims[0], static_cast<unsigned>(whi + 1) * 8);
        for (unsigned bx = static_cast<unsigned>(wlo) * 8; bx < bx1; ++bx) {
          if (((any[bx / 8] >> ((bx % 8) * 8)) & 0xFFu) == 0) continue;
          Brick b{};
          bool clear = true, full = true;
          for (unsigned lz = 0; lz < 8; ++lz) {
            std::uint64_t v = 0;
            for (unsigned ly = 0; ly < 8 && by * 8 + ly < dims[1]; ++ly) {
              const std::uint64_t w = out[(lz * dims[1] + by * 8 + ly) * words + bx / 8];
              v |= ((w >> ((bx % 8) * 8)) & 0xFFu) << (ly * 8);
            }
            b.w[lz] = v;
            clear = clear && v == 0;
            full = full && v == ~0ull;
          }
          if (clear) continue;
          --layout.clearBricks;
          if (full) {
            ++layout.setBricks;
            layer[static_cast<std::size_t>(by) * bdims[0] + bx] = 1;
          } else {
            ++layout.storedBricks;
            bricks.push_back(b);
            layer[static_cast<std::size_t>(by) * bdims[0] + bx] =
                static_cast<std::uint32_t>(bricks.size() + 1);
          }
        }
      }
      if (bytes() > maxBytes) {
        fits = false;
        break;
      }
      // Clear the layer's buffers for the next one.
      for (const std::size_t r : rows) {
        std::fill(src.data() + r * words + srcLo[r], src.data() + r * words + srcHi[r] + 1, 0);
        srcLo[r] = INT_MAX;
        srcHi[r] = -1;
      }
      for (std::size_t d = 0; d < outLo.size(); ++d) {
        if (outHi[d] < 0) continue;
        std::fill(out.data() + d * words + outLo[d], out.data() + d * words + outHi[d] + 1, 0);
        outLo[d] = INT_MAX;
        outHi[d] = -1;
      }
      // A finished layer of superbricks: one flag each where all its bricks have the same flag.
      if (bz % 8 == 7 || bz + 1 == bdims[2]) {
        const unsigned tz = bz / 8;
        for (unsigned ty = 0; ty < tdims[1]; ++ty) {
          for (unsigned tx = 0; tx < tdims[0]; ++tx) {
            std::array<std::uint32_t, 512> t{};
            for (unsigned k = 0; k < 512; ++k) {
              const unsigned x = tx * 8 + (k & 7), y = ty * 8 + ((k >> 3) & 7), z = k >> 6;
              if (x < bdims[0] && y < bdims[1] && tz * 8 + z < bdims[2])
                t[k] = index[(z * bdims[1] + y) * static_cast<std::size_t>(bdims[0]) + x];
            }
            const bool uniform =
                t[0] < 2 && std::all_of(t.begin(), t.end(), [&](std::uint32_t e) { return e == t[0]; });
            std::uint32_t& e = top[(static_cast<std::size_t>(tz) * tdims[1] + ty) * tdims[0] + tx];
            if (uniform) {
              e = t[0];
              ++layout.flaggedSuperbricks;
            } else {
              e = static_cast<std::uint32_t>(tables.size() / 512 + 2);
              tables.insert(tables.end(), t.begin(), t.end());
              ++layout.tables;
            }
          }
        }
        std::fill(index.begin(), index.end(), 0);
        if (bytes() > maxBytes) fits = false;
      }
    }
    if (!fits) continue;
    map.bound_ = bound;
    map.log2_ = log2;
    map.invUnit_ = 1.0 / g;
    map.lo_ = ulo;
    map.dims_ = dims;
    map.topDims_ = tdims;
    top.shrink_to_fit();
    tables.shrink_to_fit();
    bricks.shrink_to_fit();
    map.top_ = std::move(top);
    map.tables_ = std::move(tables);
    map.bricks_ = std::move(bricks);
    map.layout_ = layout;
    map.brickDims_ = bdims;
    // Brick (ux, uy, uz)'s entry in the superbricks' tables (0 clear, 1 set, 2 + brick), and every
    // brick in turn (by its first unit).
    auto entryOf = [&map](unsigned ux, unsigned uy, unsigned uz) {
      const std::uint32_t e = map.superbrick(ux, uy, uz);
      return e >= 2 ? map.tables_[tableEntry(e, ux, uy, uz)] : e;
    };
    auto forEachBrick = [&bdims](auto&& fn) {
      for (unsigned z = 0; z < bdims[2]; ++z) {
        for (unsigned y = 0; y < bdims[1]; ++y) {
          for (unsigned x = 0; x < bdims[0]; ++x) fn(x * 8, y * 8, z * 8);
        }
      }
    };
    const std::size_t direct = layerBricks * bdims[2];
    // Every brick, where they take at most maxDenseBytes: one load a lookup.
    if (lookup == Index::kDense || (lookup == Index::kAuto && direct * sizeof(Brick) <= maxDenseBytes)) {
      map.layout_.dense = true;
      map.dense_.resize(direct);
      forEachBrick([&](unsigned ux, unsigned uy, unsigned uz) {
        const std::uint32_t e = entryOf(ux, uy, uz);
        Brick& b = map.dense_[map.directEntry(ux, uy, uz)];
        if (e == 1) std::fill(std::begin(b.w), std::end(b.w), ~std::uint64_t{0});
        if (e >= 2) b = map.bricks_[e - 2];
      });
      map.tables_ = decltype(map.tables_)();
      map.bricks_ = decltype(map.bricks_)();
      return map;
    }
    // One entry per brick instead of the superbricks' tables, where that takes no more than twice
    // their memory or at most 256 KiB: one dependent load less a lookup.
    const bool small =
        direct * sizeof(std::uint32_t) <=
        std::max<std::size_t>(2 * (map.top_.size() + map.tables_.size()) * sizeof(std::uint32_t), 256 << 10);
    const bool fitsDirect =
        (map.top_.size() + direct) * sizeof(std::uint32_t) + map.bricks_.size() * sizeof(Brick) <= maxBytes;
    if (lookup == Index::kDirect || (lookup == Index::kAuto && small && fitsDirect)) {
      map.layout_.direct = true;
      map.direct_.resize(direct);
      forEachBrick([&](unsigned ux, unsigned uy, unsigned uz) {
        map.direct_[map.directEntry(ux, uy, uz)] = entryOf(ux, uy, uz);
      });
      map.tables_ = decltype(map.tables_)();
    }
    return map;
  }
  return map;
}

bool HitMap::unitSet(int ux, int uy, int uz) const noexcept {
  if (empty()) return false;
  return bit(static_cast<unsigned>(ux - lo_[0]), static_cast<unsigned>(uy - lo_[1]),
             static_cast<unsigned>(uz - lo_[2]));
}

}  // namespace voxbench::collision
