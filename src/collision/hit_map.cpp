#include "voxbench/collision/hit_map.hpp"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdlib>

#include "voxbench/collision/voxel_tree.hpp"

namespace voxbench::collision {

namespace {

// One row of the stamp: unit offsets (kx, ky, kz) with |kx| <= w.
struct StampRow {
  int ky, kz, w;
};

// Dilates each listed x-row of `bits` (words per row) by one unit along x.
void dilateX(std::vector<std::uint64_t>& bits, std::size_t words, const std::vector<std::size_t>& rows) {
  for (const std::size_t r : rows) {
    std::uint64_t* row = bits.data() + r * words;
    std::uint64_t prev = 0;
    for (std::size_t i = 0; i < words; ++i) {
      const std::uint64_t v = row[i], next = i + 1 < words ? row[i + 1] : 0;
      row[i] = v | (v << 1) | (prev >> 63) | (v >> 1) | (next << 63);
      prev = v;
    }
  }
}

}  // namespace

HitMap HitMap::build(const VoxelTree& tree, Bound bound, Shape shape, double radius, double halfHeight,
                     std::size_t maxBytes, std::size_t maxWork) {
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
    const std::size_t words = (dims[0] + 63) / 64;
    const std::size_t rowCount = static_cast<std::size_t>(dims[1]) * dims[2];
    if (words * rowCount * sizeof(std::uint64_t) > maxBytes) continue;

    // The occupied units.
    std::vector<std::uint64_t> occupied(words * rowCount, 0);
    auto set = [&](int cx, int cy, int cz) {
      const std::size_t x = static_cast<std::size_t>((cx >> log2) - ulo[0]);
      const std::size_t y = static_cast<std::size_t>((cy >> log2) - ulo[1]);
      const std::size_t z = static_cast<std::size_t>((cz >> log2) - ulo[2]);
      occupied[(z * dims[1] + y) * words + x / 64] |= 1ull << (x % 64);
    };
    tree.forEachBlock([&](int x, int y, int z, std::uint64_t w) {
      if (log2 >= 2) return set(x, y, z);  // the whole 4^3 block lies in one unit
      for (; w != 0; w &= w - 1) {
        const int b = std::countr_zero(w);
        set(x + (b & 3), y + ((b >> 2) & 3), z + (b >> 4));
      }
    });
    std::vector<std::size_t> rows;  // the non-empty x-rows (dilation along x keeps them so)
    for (std::size_t r = 0; r < rowCount; ++r) {
      const auto* first = occupied.data() + r * words;
      if (std::any_of(first, first + words, [](std::uint64_t v) { return v != 0; })) rows.push_back(r);
    }
    if (rows.size() * words * (stamp.size() + static_cast<std::size_t>(widest)) > maxWork) continue;

    // Dilation: the stamp's rows by width, each ORing the occupied units dilated along x by its
    // width into the rows it reaches.
    std::sort(stamp.begin(), stamp.end(), [](const StampRow& a, const StampRow& b) { return a.w < b.w; });
    std::vector<std::uint64_t> out(occupied.size(), 0);
    int width = 0;
    for (const StampRow& s : stamp) {
      for (; width < s.w; ++width) dilateX(occupied, words, rows);
      for (const std::size_t r : rows) {
        const long y = static_cast<long>(r % dims[1]) - s.ky, z = static_cast<long>(r / dims[1]) - s.kz;
        if (y < 0 || z < 0 || y >= static_cast<long>(dims[1]) || z >= static_cast<long>(dims[2])) continue;
        const std::uint64_t* src = occupied.data() + r * words;
        std::uint64_t* dst =
            out.data() + (static_cast<std::size_t>(z) * dims[1] + static_cast<std::size_t>(y)) * words;
        for (std::size_t i = 0; i < words; ++i) dst[i] |= src[i];
      }
    }
    map.bound_ = bound;
    map.log2_ = log2;
    map.invUnit_ = 1.0 / g;
    map.lo_ = ulo;
    map.dims_ = dims;
    map.words_ = words;
    map.bits_ = std::move(out);
    return map;
  }
  return map;
}

bool HitMap::unitSet(int ux, int uy, int uz) const noexcept {
  const unsigned x = static_cast<unsigned>(ux - lo_[0]), y = static_cast<unsigned>(uy - lo_[1]),
                 z = static_cast<unsigned>(uz - lo_[2]);
  if (empty() || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return false;
  return ((bits_[(static_cast<std::size_t>(z) * dims_[1] + y) * words_ + x / 64] >> (x % 64)) & 1u) != 0;
}

}  // namespace voxbench::collision
