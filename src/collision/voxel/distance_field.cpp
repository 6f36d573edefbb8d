#include "distance_field.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "voxel_tree.hpp"

namespace voxbench::collision {

namespace {

// Dense bit set over a block grid.
struct BlockBits {
  std::array<int, 3> dims{};
  std::vector<std::uint64_t> words;
  [[nodiscard]] std::size_t index(int x, int y, int z) const noexcept {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims[0]) *
               (static_cast<std::size_t>(y) +
                static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(z));
  }
  void set(int x, int y, int z) noexcept {
    const std::size_t i = index(x, y, z);
    words[i / 64] |= 1ull << (i % 64);
  }
  [[nodiscard]] bool get(int x, int y, int z) const noexcept {
    if (x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2]) return false;
    const std::size_t i = index(x, y, z);
    return ((words[i / 64] >> (i % 64)) & 1u) != 0;
  }
};

// The k^3-block occupancy of `tree` (k a power of two, 2^log2).
BlockBits occupiedBlocks(const VoxelTree& tree, int log2) {
  const int k = 1 << log2;
  BlockBits bits;
  for (int a = 0; a < 3; ++a) bits.dims[a] = (tree.dims()[a] + k - 1) / k;
  bits.words.assign((static_cast<std::size_t>(bits.dims[0]) * static_cast<std::size_t>(bits.dims[1]) *
                         static_cast<std::size_t>(bits.dims[2]) +
                     63) /
                        64,
                    0);
  tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
    for (; w != 0; w &= w - 1) {
      const int b = std::countr_zero(w);
      bits.set((x + (b & 3)) >> log2, (y + ((b >> 2) & 3)) >> log2, (z + (b >> 4)) >> log2);
      if (log2 >= 2) break;  // the whole 4^3 block lies in one k^3 block
    }
  });
  return bits;
}

}  // namespace

DistanceField DistanceField::build(const VoxelTree& grid, double saturation, double minBlock,
                                   std::size_t maxBytes, std::size_t maxWork) {
  DistanceField df;
  if (grid.empty()) return df;
  int log2 = 0;
  while (log2 < 10 && (1 << log2) * grid.resolution() < minBlock * (1 - 1e-9)) ++log2;

  for (;; ++log2) {
    const int k = 1 << log2;
    const double blockMetres = k * grid.resolution();
    const int smax = std::max(1, static_cast<int>(std::ceil(saturation / blockMetres)) + 1);
    double blocks = 1.0;
    for (int a = 0; a < 3; ++a) blocks *= (grid.dims()[a] + k - 1) / k + 2.0 * smax;
    if (log2 < 10 && blocks / 8.0 > static_cast<double>(maxBytes))
      continue;  // even the occupancy bits are too big
    const BlockBits occ = occupiedBlocks(grid, log2);
    // Surface blocks: an occupied block all of whose 26 neighbours are occupied is never the
    // nearest one (a neighbour towards any outside point is at least as near in the gap metric).
    auto forEachOccupied = [&occ](auto&& fn) {
      const std::size_t nx = static_cast<std::size_t>(occ.dims[0]),
                        ny = static_cast<std::size_t>(occ.dims[1]);
      for (std::size_t w = 0; w < occ.words.size(); ++w) {
        for (std::uint64_t bits = occ.words[w]; bits != 0; bits &= bits - 1) {
          const std::size_t i = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
          fn(std::array<int, 3>{static_cast<int>(i % nx), static_cast<int>((i / nx) % ny),
                                static_cast<int>(i / (nx * ny))});
        }
      }
    };
    std::vector<std::array<int, 3>> surface;
    forEachOccupied([&](const std::array<int, 3>& b) {
      bool inside = true;
      for (int dz = -1; dz <= 1 && inside; ++dz) {
        for (int dy = -1; dy <= 1 && inside; ++dy) {
          for (int dx = -1; dx <= 1 && inside; ++dx) inside = occ.get(b[0] + dx, b[1] + dy, b[2] + dz);
        }
      }
      if (!inside) surface.push_back(b);
    });
    const std::size_t side = static_cast<std::size_t>(2 * smax + 1);
    const std::size_t work = surface.size() * side * side * side;

    DistanceField f;
    f.cellsPerBlock_ = k;
    f.log2_ = log2;
    f.unit_ = smax * blockMetres / 255.0;
    for (int a = 0; a < 3; ++a) {
      f.grid_.origin[a] = -smax;
      f.grid_.extent[a] = static_cast<unsigned>(occ.dims[a] + 2 * smax);
      f.grid_.tileDims[a] = (f.grid_.extent[a] + kTile - 1) / kTile;
    }
    const std::size_t tileTable = f.grid_.tileDims[0] * f.grid_.tileDims[1] * f.grid_.tileDims[2];
    // Tiles touched by the stamps.
    std::vector<std::uint32_t> ids(tileTable, 0);
    std::size_t touched = 0;
    auto touch = [&](const std::array<int, 3>& b, int reach) {
      std::size_t lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<std::size_t>(b[a] - reach - f.grid_.origin[a]) / kTile;
        hi[a] = static_cast<std::size_t>(b[a] + reach - f.grid_.origin[a]) / kTile;
      }
      for (std::size_t z = lo[2]; z <= hi[2]; ++z) {
        for (std::size_t y = lo[1]; y <= hi[1]; ++y) {
          for (std::size_t x = lo[0]; x <= hi[0]; ++x) {
            std::uint32_t& id = ids[x + f.grid_.tileDims[0] * (y + f.grid_.tileDims[1] * z)];
            if (id == 0) id = static_cast<std::uint32_t>(++touched);
          }
        }
      }
    };
    for (const auto& b : surface) touch(b, smax);
    forEachOccupied([&](const std::array<int, 3>& b) { touch(b, 0); });
    const std::size_t bytes = tileTable * sizeof(std::uint32_t) + touched * sizeof(Tile);
    const bool lastTry = log2 >= 10;
    if (!lastTry && (bytes > maxBytes || work > maxWork)) continue;

    f.tileIds_ = std::move(ids);
    f.tiles_.assign(touched + 1, Tile{});
    for (Tile& t : f.tiles_) t.fill(255);

    // Quantised bound for a squared gap s (blocks^2): floor(sqrt(s) * 255 / smax), kept below the
    // true value by a relative 1e-9 against rounding; 255 from s >= smax^2 on.
    const int s2max = smax * smax;
    std::vector<std::uint8_t> q(static_cast<std::size_t>(s2max) + 1);
    for (int s = 0; s <= s2max; ++s) {
      const double v = std::sqrt(static_cast<double>(s)) * 255.0 / smax * (1.0 - 1e-9);
      q[static_cast<std::size_t>(s)] =
          s >= s2max ? 255 : static_cast<std::uint8_t>(std::min(254.0, std::floor(v)));
    }
    auto gap2 = [](int d) {
      const int g = std::max(std::abs(d) - 1, 0);
      return g * g;
    };
    std::vector<std::uint8_t> rowVals(side);
    for (const auto& b : surface) {
      for (int dz = -smax; dz <= smax; ++dz) {
        const int gz = gap2(dz);
        if (gz >= s2max) continue;
        const unsigned z = static_cast<unsigned>(b[2] + dz - f.grid_.origin[2]);
        for (int dy = -smax; dy <= smax; ++dy) {
          const int gyz = gz + gap2(dy);
          if (gyz >= s2max) continue;
          const unsigned y = static_cast<unsigned>(b[1] + dy - f.grid_.origin[1]);
          for (int dx = -smax; dx <= smax; ++dx) {
            rowVals[static_cast<std::size_t>(dx + smax)] =
                q[static_cast<std::size_t>(std::min(gyz + gap2(dx), s2max))];
          }
          const std::size_t rowBase = f.grid_.tileDims[0] * (y / kTile + f.grid_.tileDims[1] * (z / kTile));
          const std::size_t inTile = kTile * ((y % kTile) + kTile * (z % kTile));
          unsigned x = static_cast<unsigned>(b[0] - smax - f.grid_.origin[0]);
          const unsigned xEnd = x + static_cast<unsigned>(side);
          const std::uint8_t* src = rowVals.data();
          while (x < xEnd) {
            const unsigned segEnd = std::min(xEnd, (x / kTile + 1) * kTile);
            std::uint8_t* dst = f.tiles_[f.tileIds_[rowBase + x / kTile]].data() + inTile + (x % kTile);
            for (unsigned n = 0; n < segEnd - x; ++n) dst[n] = std::min(dst[n], src[n]);
            src += segEnd - x;
            x = segEnd;
          }
        }
      }
    }
    // Occupied blocks far inside a solid: no stamp reaches them, but their clearance is 0.
    forEachOccupied([&](const std::array<int, 3>& b) {
      std::size_t tile;
      unsigned l[3];
      if (f.grid_.locate(b[0], b[1], b[2], tile, l))
        f.tiles_[f.tileIds_[tile]][l[0] + kTile * (l[1] + kTile * l[2])] = 0;
    });
    return f;
  }
}

ClearBits::ClearBits(const DistanceField& field, double clearance) {
  if (field.empty()) return;
  beyond_ = field.saturation() > clearance;
  grid_ = field.grid_;
  // Tile 0 is the saturated one (the field's id 0); every tile whose bits are all alike maps to it
  // or to the shared all-blocked tile 1.
  Tile saturated{}, blocked{};
  saturated.fill(beyond_ ? ~std::uint64_t{0} : 0);
  tiles_ = {saturated, blocked};
  std::vector<std::uint32_t> remap(field.tiles_.size(), 0);
  for (std::size_t i = 1; i < field.tiles_.size(); ++i) {
    Tile t{};
    for (int z = 0; z < kTile; ++z) {
      for (int b = 0; b < kTile * kTile; ++b) {
        if (field.tiles_[i][static_cast<std::size_t>(z * kTile * kTile + b)] * field.unit_ > clearance)
          t[static_cast<std::size_t>(z)] |= std::uint64_t{1} << b;
      }
    }
    if (t == saturated) {
      remap[i] = 0;
    } else if (t == blocked) {
      remap[i] = 1;
    } else {
      remap[i] = static_cast<std::uint32_t>(tiles_.size());
      tiles_.push_back(t);
    }
  }
  tileIds_.resize(field.tileIds_.size());
  for (std::size_t i = 0; i < tileIds_.size(); ++i) tileIds_[i] = remap[field.tileIds_[i]];
  allClear_.assign((tileIds_.size() + 63) / 64, 0);
  Tile clear;
  clear.fill(~std::uint64_t{0});
  for (std::size_t i = 0; i < tileIds_.size(); ++i) {
    if (tiles_[tileIds_[i]] == clear) allClear_[i / 64] |= std::uint64_t{1} << (i % 64);
  }
}

std::size_t ClearBits::memoryBytes() const noexcept {
  return sizeof(*this) + tileIds_.capacity() * sizeof(std::uint32_t) + tiles_.capacity() * sizeof(Tile) +
         allClear_.capacity() * sizeof(std::uint64_t);
}

std::size_t DistanceField::memoryBytes() const noexcept {
  return sizeof(*this) + tileIds_.capacity() * sizeof(std::uint32_t) + tiles_.capacity() * sizeof(Tile);
}

}  // namespace voxbench::collision
