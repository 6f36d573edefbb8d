// Voxel surface meshing: occupied leaves -> a sparse bit grid of finest cells in 16^3 blocks
// -> exposed faces by bit arithmetic -> greedy rectangles per 16x16 slice, blocks meshed in
// parallel (count pass, then write pass into one array allocated once), grouped by face
// direction and 32^3-cell chunk.
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <memory>
#include <numeric>
#include <thread>
#include <vector>

#include "voxbench/render/voxel_mesh.hpp"

namespace voxbench::render {
namespace {

constexpr int kBlock = 16;  // cells per block side
constexpr int kBlockShift = 4;
constexpr std::uint32_t kRowMask = 0xFFFFu;
constexpr int kKeyOrigin = 32768;  // octomap's tree_max_val
constexpr int kChunkShift = 1;     // a chunk is 2^kChunkShift blocks per side (32 cells)

// One 16^3 block: rows[z * 16 + y] holds the occupancy of x = 0..15 as bits.
struct Block {
  std::array<std::uint16_t, kBlock * kBlock> rows{};
};

using BlockKey = std::uint64_t;

BlockKey packKey(int bx, int by, int bz) {
  return (static_cast<BlockKey>(bx) << 32) | (static_cast<BlockKey>(by) << 16) | static_cast<BlockKey>(bz);
}

// Block key -> block index, open addressing with linear probing (no allocation per block,
// unlike std::unordered_map; a sparse map has hundreds of thousands of blocks).
class BlockIndex {
 public:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};

  std::uint32_t find(BlockKey k) const {
    if (slots_.empty()) return kNone;
    for (std::size_t i = hash(k) & mask_;; i = (i + 1) & mask_) {
      if (slots_[i].value == kNone) return kNone;
      if (slots_[i].key == k) return slots_[i].value;
    }
  }
  // The index stored for `k`, inserting `value` when there is none; second = inserted.
  std::pair<std::uint32_t, bool> findOrInsert(BlockKey k, std::uint32_t value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (std::size_t i = hash(k) & mask_;; i = (i + 1) & mask_) {
      if (slots_[i].value == kNone) {
        slots_[i] = {k, value};
        ++size_;
        return {value, true};
      }
      if (slots_[i].key == k) return {slots_[i].value, false};
    }
  }

 private:
  struct Slot {
    BlockKey key = 0;
    std::uint32_t value = kNone;
  };
  static std::size_t hash(BlockKey k) { return static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> 20); }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(std::max<std::size_t>(1024, old.size() * 2), Slot{});
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.value == kNone) continue;
      std::size_t i = hash(s.key) & mask_;
      while (slots_[i].value != kNone) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

// Blocks in pages of 4096 (in order of first touch, so meshing order is deterministic; pages
// never move, so growing copies nothing) with a key -> index map for neighbour lookups.
class BlockGrid {
 public:
  static constexpr std::uint32_t kNone = BlockIndex::kNone;

  std::uint32_t find(int bx, int by, int bz) const {
    if (bx < 0 || by < 0 || bz < 0) return kNone;
    return index_.find(packKey(bx, by, bz));
  }
  std::size_t size() const { return keys_.size(); }
  const Block& block(std::size_t i) const { return pages_[i >> kPageShift][i & (kPageSize - 1)]; }
  BlockKey key(std::size_t i) const { return keys_[i]; }

  // Marks cells [x0, x0+n) x {y} x {z} occupied.
  void setRun(int x0, int n, int y, int z) {
    const int by = y >> kBlockShift, bz = z >> kBlockShift;
    const int row = (z & (kBlock - 1)) * kBlock + (y & (kBlock - 1));
    int x = x0;
    const int xEnd = x0 + n;
    while (x < xEnd) {
      const int bx = x >> kBlockShift;
      const int lo = x & (kBlock - 1);
      const int hi = std::min(kBlock, lo + (xEnd - x));
      const std::uint32_t bits = ((hi - lo) >= 32 ? ~0u : ((1u << (hi - lo)) - 1u)) << lo;
      Block& blk = cached(bx, by, bz);
      blk.rows[row] = static_cast<std::uint16_t>(blk.rows[row] | (bits & kRowMask));
      x += hi - lo;
    }
  }

 private:
  static constexpr int kPageShift = 12;
  static constexpr std::size_t kPageSize = std::size_t{1} << kPageShift;

  Block& cached(int bx, int by, int bz) {
    const BlockKey k = packKey(bx, by, bz);
    if (last_ == kNone || lastKey_ != k) {
      const auto [i, inserted] = index_.findOrInsert(k, static_cast<std::uint32_t>(keys_.size()));
      if (inserted) {
        if ((i & (kPageSize - 1)) == 0) pages_.push_back(std::make_unique<Block[]>(kPageSize));
        keys_.push_back(k);
      }
      last_ = i;
      lastKey_ = k;
    }
    return pages_[last_ >> kPageShift][last_ & (kPageSize - 1)];
  }

  std::vector<std::unique_ptr<Block[]>> pages_;
  std::vector<BlockKey> keys_;
  BlockIndex index_;
  std::uint32_t last_ = kNone;
  BlockKey lastKey_ = ~BlockKey{0};
};

// Packs one rectangle; `cell` is the cell index along the face's axis.
VoxelQuad packQuad(int dir, int cell, int u0, int w, int v0, int h) {
  const int axis = dir >> 1;
  std::array<int, 3> p{};
  p[axis] = cell;
  p[faceUAxis(axis)] = u0;
  p[faceVAxis(axis)] = v0;
  return {static_cast<std::uint16_t>(p[0]), static_cast<std::uint16_t>(p[1]),
          static_cast<std::uint16_t>(p[2]),
          static_cast<std::uint16_t>((w - 1) | ((h - 1) << 4) | (dir << 8))};
}

// Greedy rectangles over a 16x16 bit plane (rows v, bits u); calls emit(u0, w, v0, h).
template <typename Emit>
void greedy(std::array<std::uint32_t, kBlock>& plane, bool merge, Emit&& emit) {
  for (int v = 0; v < kBlock; ++v) {
    while (plane[v] != 0) {
      const int u0 = std::countr_zero(plane[v]);
      int w = 1;
      if (merge) {
        w = std::countr_one(plane[v] >> u0);
      }
      const std::uint32_t run = ((1u << w) - 1u) << u0;
      int h = 1;
      if (merge) {
        while (v + h < kBlock && (plane[v + h] & run) == run) {
          plane[v + h] &= ~run;
          ++h;
        }
      }
      plane[v] &= ~run;
      emit(u0, w, v, h);
    }
  }
}

// Meshes block `index` of `grid`: exposed faces by bit arithmetic against the six neighbour
// blocks, greedy rectangles per 16x16 slice, each passed to quad(dir, cell, u0, w, v0, h) (cell
// along the face's axis, u and v as faceUAxis()/faceVAxis()). Returns the number of exposed
// faces.
template <typename Quad>
std::size_t meshBlock(const BlockGrid& grid, std::size_t index, bool merge, Quad&& quad) {
  static const Block kEmpty{};
  const Block& blk = grid.block(index);
  const BlockKey key = grid.key(index);
  const int bx = static_cast<int>(key >> 32), by = static_cast<int>((key >> 16) & 0xFFFF),
            bz = static_cast<int>(key & 0xFFFF);
  const int ox = bx * kBlock, oy = by * kBlock, oz = bz * kBlock;
  auto nb = [&](int dx, int dy, int dz) -> const Block& {
    const std::uint32_t i = grid.find(bx + dx, by + dy, bz + dz);
    return i == BlockGrid::kNone ? kEmpty : grid.block(i);
  };
  const Block& px = nb(1, 0, 0);
  const Block& mx = nb(-1, 0, 0);
  const Block& py = nb(0, 1, 0);
  const Block& my = nb(0, -1, 0);
  const Block& pz = nb(0, 0, 1);
  const Block& mz = nb(0, 0, -1);
  auto row = [&](const Block& b, int y, int z) -> std::uint32_t { return b.rows[z * kBlock + y]; };

  // Most blocks of a sparse map hold a few cells: visit only non-empty z slices, and run the
  // greedy pass only over planes that received faces (it clears every bit it takes, so the
  // planes are all zero again afterwards).
  std::uint32_t zSlices = 0;
  for (int z = 0; z < kBlock; ++z) {
    std::uint32_t any = 0;
    for (int y = 0; y < kBlock; ++y) any |= row(blk, y, z);
    zSlices |= (any != 0 ? 1u : 0u) << z;
  }
  auto forEachBit = [](std::uint32_t bits, auto&& f) {
    while (bits) {
      f(std::countr_zero(bits));
      bits &= bits - 1;
    }
  };

  std::size_t exposed = 0;
  std::array<std::array<std::uint32_t, kBlock>, kBlock> planes{};  // [slice][row]
  for (int sign : {1, -1}) {
    // Faces perpendicular to x: bits over x; transpose into planes[x][z] with bits over y.
    std::uint32_t touched = 0;
    forEachBit(zSlices, [&](int z) {
      for (int y = 0; y < kBlock; ++y) {
        const std::uint32_t b = row(blk, y, z);
        if (b == 0) continue;
        const std::uint32_t other = sign > 0 ? ((b >> 1) | ((row(px, y, z) & 1u) << 15))
                                             : (((b << 1) | (row(mx, y, z) >> 15)) & kRowMask);
        std::uint32_t face = b & ~other;
        exposed += static_cast<std::size_t>(std::popcount(face));
        touched |= face;
        while (face) {
          const int x = std::countr_zero(face);
          face &= face - 1;
          planes[x][z] |= 1u << y;
        }
      }
    });
    forEachBit(touched, [&](int x) {
      greedy(planes[x], merge, [&](int u0, int w, int v0, int h) {
        quad(sign > 0 ? kPosX : kNegX, ox + x, oy + u0, w, oz + v0, h);
      });
    });
    // Faces perpendicular to y (planes[y][z]) and to z (planes[z][y]), bits over x: the row one
    // step along the axis, from this block or from the neighbour across its face.
    for (int axis : {1, 2}) {
      const Block& across = axis == 1 ? (sign > 0 ? py : my) : (sign > 0 ? pz : mz);
      touched = 0;
      forEachBit(zSlices, [&](int z) {
        for (int y = 0; y < kBlock; ++y) {
          const std::uint32_t b = row(blk, y, z);
          if (b == 0) continue;
          int c[2] = {y, z};  // (y, z) of the row one step along the axis
          int& step = c[axis - 1];
          step += sign;
          const bool inside = step >= 0 && step < kBlock;
          step = (step + kBlock) % kBlock;
          const std::uint32_t face = b & ~row(inside ? blk : across, c[0], c[1]);
          exposed += static_cast<std::size_t>(std::popcount(face));
          const int slice = axis == 1 ? y : z;
          planes[slice][axis == 1 ? z : y] = face;
          touched |= (face != 0 ? 1u : 0u) << slice;
        }
      });
      forEachBit(touched, [&](int slice) {
        greedy(planes[slice], merge, [&](int u0, int w, int v0, int h) {
          if (axis == 1) {
            quad(sign > 0 ? kPosY : kNegY, oy + slice, ox + u0, w, oz + v0, h);
          } else {
            quad(sign > 0 ? kPosZ : kNegZ, oz + slice, ox + u0, w, oy + v0, h);
          }
        });
      });
    }
  }
  return exposed;
}

// Runs work(i, thread) for i in [0, n) on up to `threads` threads (thread = 0 .. threads - 1),
// in chunks handed out in order.
template <typename Work>
void parallelFor(std::size_t n, unsigned threads, Work&& work) {
  constexpr std::size_t kChunk = 256;
  std::atomic<std::size_t> next{0};
  auto run = [&](unsigned thread) {
    for (std::size_t start = next.fetch_add(kChunk); start < n; start = next.fetch_add(kChunk)) {
      const std::size_t end = std::min(n, start + kChunk);
      for (std::size_t i = start; i < end; ++i) work(i, thread);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads && t * kChunk < n; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& t : pool) t.join();
}

}  // namespace

core::Result<VoxelMesh> buildVoxelMesh(const octomap::OcTree& tree, const VoxelMeshOptions& options) {
  VoxelMesh mesh;
  const unsigned maxDepth = tree.getTreeDepth();
  const int lod = std::clamp(options.lodLevel, 0, static_cast<int>(maxDepth) - 1);
  const double res = tree.getResolution() * static_cast<double>(1 << lod);
  const int origin = kKeyOrigin >> lod;
  mesh.resolution = res;
  mesh.lodLevel = lod;
  mesh.origin = origin;

  // Highest cell z index to keep: centre (kz - origin + 0.5) * res <= cutAboveZ.
  long maxKz = 65535;
  if (std::isfinite(options.cutAboveZ)) {
    maxKz = static_cast<long>(std::floor(options.cutAboveZ / res - 0.5)) + origin;
  }

  BlockGrid grid;
  std::array<long, 3> lo{65536, 65536, 65536}, hi{-1, -1, -1};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey fine = it.getIndexKey();
    const std::array<int, 3> k{fine[0] >> lod, fine[1] >> lod, fine[2] >> lod};
    const int n = std::max(1, (1 << (maxDepth - it.getDepth())) >> lod);
    const int zEnd = static_cast<int>(std::min<long>(k[2] + n - 1, maxKz));
    if (zEnd < k[2]) continue;
    for (int z = k[2]; z <= zEnd; ++z) {
      for (int y = k[1]; y < k[1] + n; ++y) grid.setRun(k[0], n, y, z);
    }
    mesh.cells +=
        static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * static_cast<std::size_t>(zEnd - k[2] + 1);
    const std::array<long, 3> top{k[0] + n - 1, k[1] + n - 1, zEnd};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min<long>(lo[a], k[a]);
      hi[a] = std::max<long>(hi[a], top[a]);
    }
  }
  if (mesh.cells == 0) return mesh;
  mesh.bounds = {{(lo[0] - origin) * res, (lo[1] - origin) * res, (lo[2] - origin) * res},
                 {(hi[0] + 1 - origin) * res, (hi[1] + 1 - origin) * res, (hi[2] + 1 - origin) * res}};

  // Blocks grouped by chunk (chunks in key order, blocks by key within one): chunk c owns
  // order[chunkStart[c], chunkStart[c + 1]).
  const std::size_t blocks = grid.size();
  auto chunkKey = [&](std::size_t i) {
    const BlockKey k = grid.key(i);
    return packKey(static_cast<int>(k >> 32) >> kChunkShift,
                   static_cast<int>((k >> 16) & 0xFFFF) >> kChunkShift,
                   static_cast<int>(k & 0xFFFF) >> kChunkShift);
  };
  std::vector<std::uint32_t> order(blocks);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const BlockKey ca = chunkKey(a), cb = chunkKey(b);
    return ca != cb ? ca < cb : grid.key(a) < grid.key(b);
  });
  std::vector<std::size_t> chunkStart;
  for (std::size_t i = 0; i < blocks; ++i) {
    if (i == 0 || chunkKey(order[i]) != chunkKey(order[i - 1])) chunkStart.push_back(i);
  }
  chunkStart.push_back(blocks);
  const std::size_t chunks = chunkStart.size() - 1;

  // Blocks are meshed in parallel, each into its thread's buffer direction by direction, with
  // their occupied cells' bounds; then the quads are copied to prefix-sum offsets (direction,
  // then chunk, then block). The mesh is the same for any thread count.
  struct BlockCounts {
    std::array<std::uint32_t, kFaceDirections> quads{};
    unsigned thread = 0;
    std::size_t offset = 0;  // of the block's quads in its thread's buffer
    std::size_t exposed = 0;
    std::array<int, 3> lo{}, hi{};  // occupied cells, inclusive
  };
  const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
  std::vector<BlockCounts> counts(blocks);
  std::vector<std::vector<VoxelQuad>> buffers(threads);
  std::vector<std::array<std::vector<VoxelQuad>, kFaceDirections>> scratch(threads);
  parallelFor(blocks, threads, [&](std::size_t i, unsigned t) {
    BlockCounts& c = counts[i];
    auto& perDir = scratch[t];
    c.exposed = meshBlock(grid, i, options.mergeFaces, [&](int dir, int cell, int u0, int w, int v0, int h) {
      perDir[dir].push_back(packQuad(dir, cell, u0, w, v0, h));
    });
    c.thread = t;
    c.offset = buffers[t].size();
    for (int d = 0; d < kFaceDirections; ++d) {
      c.quads[d] = static_cast<std::uint32_t>(perDir[d].size());
      buffers[t].insert(buffers[t].end(), perDir[d].begin(), perDir[d].end());
      perDir[d].clear();
    }
    const BlockKey key = grid.key(i);
    const std::array<int, 3> o{static_cast<int>(key >> 32) * kBlock,
                               static_cast<int>((key >> 16) & 0xFFFF) * kBlock,
                               static_cast<int>(key & 0xFFFF) * kBlock};
    std::array<int, 3> blo{kBlock, kBlock, kBlock}, bhi{-1, -1, -1};
    const Block& blk = grid.block(i);
    for (int z = 0; z < kBlock; ++z) {
      for (int y = 0; y < kBlock; ++y) {
        const std::uint32_t r = blk.rows[z * kBlock + y];
        if (r == 0) continue;
        blo = {std::min(blo[0], std::countr_zero(r)), std::min(blo[1], y), std::min(blo[2], z)};
        bhi = {std::max(bhi[0], 31 - std::countl_zero(r)), std::max(bhi[1], y), std::max(bhi[2], z)};
      }
    }
    for (int a = 0; a < 3; ++a) c.lo[a] = o[a] + blo[a], c.hi[a] = o[a] + bhi[a];
  });
  std::vector<std::array<std::uint64_t, kFaceDirections>> start(blocks);
  std::uint64_t quads = 0;
  for (int d = 0; d < kFaceDirections; ++d) {
    for (std::size_t i = 0; i < blocks; ++i) {
      start[order[i]][d] = quads;
      quads += counts[order[i]].quads[d];
    }
  }
  for (const BlockCounts& c : counts) mesh.exposedFaces += c.exposed;
  if (quads > 0xFFFFFFFFu / 4) {
    return core::Error{"voxel mesh exceeds 2^30 quads; use --cut-z or a coarser map"};
  }
  mesh.chunks.resize(chunks);
  for (std::size_t c = 0; c < chunks; ++c) {
    VoxelChunk& chunk = mesh.chunks[c];
    std::array<int, 3> clo{1 << 30, 1 << 30, 1 << 30}, chi{-1, -1, -1};
    for (std::size_t i = chunkStart[c]; i < chunkStart[c + 1]; ++i) {
      const BlockCounts& b = counts[order[i]];
      for (int a = 0; a < 3; ++a) clo[a] = std::min(clo[a], b.lo[a]), chi[a] = std::max(chi[a], b.hi[a]);
      for (int d = 0; d < kFaceDirections; ++d) chunk.count[d] += static_cast<std::uint32_t>(b.quads[d]);
    }
    for (int d = 0; d < kFaceDirections; ++d) {
      chunk.first[d] = static_cast<std::uint32_t>(start[order[chunkStart[c]]][d]);
    }
    chunk.bounds = {{(clo[0] - origin) * res, (clo[1] - origin) * res, (clo[2] - origin) * res},
                    {(chi[0] + 1 - origin) * res, (chi[1] + 1 - origin) * res, (chi[2] + 1 - origin) * res}};
  }
  mesh.quads.resize(static_cast<std::size_t>(quads));
  parallelFor(blocks, threads, [&](std::size_t i, unsigned) {
    const BlockCounts& c = counts[i];
    const VoxelQuad* in = buffers[c.thread].data() + c.offset;
    for (int d = 0; d < kFaceDirections; ++d) {
      std::copy(in, in + c.quads[d], mesh.quads.data() + start[i][d]);
      in += c.quads[d];
    }
  });
  return mesh;
}

std::array<core::Vec3, 4> quadCorners(const VoxelMesh& mesh, const VoxelQuad& quad) {
  const int dir = quad.direction(), axis = dir >> 1;
  const bool positive = (dir & 1) == 0;
  const int uAxis = faceUAxis(axis), vAxis = faceVAxis(axis);
  // (u, v) right-handed (cross(u, v) = +axis) for x and z faces, left-handed for y faces; the
  // corners run counter-clockwise around the outward normal.
  const bool rightHanded = ((uAxis + 1) % 3) == vAxis;
  const bool swap = rightHanded != positive;
  std::array<int, 3> base{quad.x, quad.y, quad.z};
  if (positive) ++base[axis];
  std::array<core::Vec3, 4> out;
  constexpr std::array<std::array<int, 2>, 4> kCorners = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int c = 0; c < 4; ++c) {
    const int cu = swap ? kCorners[c][1] : kCorners[c][0];
    const int cv = swap ? kCorners[c][0] : kCorners[c][1];
    std::array<int, 3> p = base;
    p[uAxis] += cu * quad.width();
    p[vAxis] += cv * quad.height();
    out[c] = {(p[0] - mesh.origin) * mesh.resolution, (p[1] - mesh.origin) * mesh.resolution,
              (p[2] - mesh.origin) * mesh.resolution};
  }
  return out;
}

core::Vec3 faceNormal(int direction) {
  core::Vec3 n{};
  const double s = (direction & 1) ? -1.0 : 1.0;
  (direction >> 1 == 0 ? n.x : direction >> 1 == 1 ? n.y : n.z) = s;
  return n;
}

core::Aabb occupiedBounds(const octomap::OcTree& tree, double cutAboveZ) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  core::Aabb b{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = it.getSize() / 2;
    const octomap::point3d c = it.getCoordinate();
    const double zLo = c.z() - half;
    if (zLo + 0.5 * res > cutAboveZ) continue;
    const double zHi = std::min(c.z() + half, (std::floor(cutAboveZ / res - 0.5) + 1.0) * res);
    b.min = {std::min(b.min.x, c.x() - half), std::min(b.min.y, c.y() - half), std::min(b.min.z, zLo)};
    b.max = {std::max(b.max.x, c.x() + half), std::max(b.max.y, c.y() + half), std::max(b.max.z, zHi)};
  }
  return b;
}

int chooseLodLevel(double resolution, double distance, double fovYDeg, double orthoHeight, int imageHeight,
                   double maxCellPixels) {
  if (!(resolution > 0) || imageHeight <= 0) return 0;
  const double metresPerPixel = fovYDeg > 0 ? 2.0 * distance * std::tan(fovYDeg * M_PI / 360.0) / imageHeight
                                            : orthoHeight / imageHeight;
  int level = 0;
  while (level < 12 && resolution * static_cast<double>(2 << level) <= maxCellPixels * metresPerPixel)
    ++level;
  return level;
}

}  // namespace voxbench::render
