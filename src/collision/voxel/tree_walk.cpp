#include "tree_walk.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace voxbench::collision::detail {

namespace {

enum class Class { kOut, kIn, kMaybe };

// The axis-aligned box with centre m and half sides h against the query box, on the 3 grid axes
// and the 3 box axes: kOut when one separates them, kIn when it lies inside, kMaybe otherwise.
// `depth` is how far the box reaches past the query box's faces relative to their half widths
// (<= 1 inside): undecided boxes with the smaller value are searched first.
// The same as two flags (kOut: out; kIn: inside and not out), without branching.
VOXBENCH_ALWAYS_INLINE void classifyFlags(const Query& q, const double m[3], const double h[3], double& depth,
                                          bool& out, bool& inside) noexcept {
  const double d0 = m[0] - q.c[0], d1 = m[1] - q.c[1], d2 = m[2] - q.c[2];
  out = (std::abs(d0) > h[0] + q.e[0] + kMargin) | (std::abs(d1) > h[1] + q.e[1] + kMargin) |
        (std::abs(d2) > h[2] + q.e[2] + kMargin);
  inside = true;
  depth = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double l = std::abs(q.R[0][k] * d0 + q.R[1][k] * d1 + q.R[2][k] * d2);
    const double r = q.Q[0][k] * h[0] + q.Q[1][k] * h[1] + q.Q[2][k] * h[2];
    out = out | (l > r + q.B[k] + kMargin);
    inside = inside & (l + r < q.B[k] - kMargin);
    depth = std::max(depth, (l + r) * q.invB[k]);
  }
}
VOXBENCH_ALWAYS_INLINE Class classify(const Query& q, const double m[3], const double h[3],
                                      double& depth) noexcept {
  bool out, inside;
  classifyFlags(q, m, h, depth, out, inside);
  return out ? Class::kOut : (inside ? Class::kIn : Class::kMaybe);
}

// True when the centre of cell c lies inside the query box (so the cell, if occupied, collides),
// without branching.
VOXBENCH_ALWAYS_INLINE bool centreInside(const Query& q, const double c[3]) noexcept {
  const double d[3] = {c[0] + 0.5 - q.c[0], c[1] + 0.5 - q.c[1], c[2] + 0.5 - q.c[2]};
  bool in = true;
  for (int k = 0; k < 3; ++k)
    in = in & (std::abs(q.R[0][k] * d[0] + q.R[1][k] * d[1] + q.R[2][k] * d[2]) < q.B[k] - kMargin);
  return in;
}

// Undecided children in the order they are searched (ascending depth), by insertion.
template <typename T, int N>
struct Undecided {
  T item[N];
  double key[N];
  int count = 0;
  [[nodiscard]] bool full() const noexcept { return count == N; }
  VOXBENCH_ALWAYS_INLINE void add(const T& t, double k) noexcept {
    int i = count++;
    for (; i > 0 && key[i - 1] > k; --i) {
      item[i] = item[i - 1];
      key[i] = key[i - 1];
    }
    item[i] = t;
    key[i] = k;
  }
};

// Tight bounds of the set bits of a block word (VoxelTree::blockBounds()), w != 0, as centre and
// half sides relative to the block's lower corner.
VOXBENCH_ALWAYS_INLINE void blockBox(std::uint64_t w, double m[3], double h[3]) noexcept {
  int lo[3], hi[3];
  VoxelTree::blockBounds(w, lo, hi);
  for (int a = 0; a < 3; ++a) {
    m[a] = (lo[a] + hi[a] + 1) * 0.5;
    h[a] = (hi[a] + 1 - lo[a]) * 0.5;
  }
}

// Children masks (bit = x + 4 y + 16 z) of the children whose coordinate on one axis lies in
// [lo, hi]: kAxisMask[axis][lo][hi].
constexpr auto kAxisMask = [] {
  std::array<std::array<std::array<std::uint64_t, 4>, 4>, 3> t{};
  for (int axis = 0; axis < 3; ++axis) {
    for (int lo = 0; lo < 4; ++lo) {
      for (int hi = lo; hi < 4; ++hi) {
        for (int b = 0; b < 64; ++b) {
          const int v = axis == 0 ? (b & 3) : axis == 1 ? ((b >> 2) & 3) : (b >> 4);
          if (v >= lo && v <= hi) t[axis][lo][hi] |= 1ull << b;
        }
      }
    }
  }
  return t;
}();

// 1 / VoxelTree::side(level) (powers of two: exact), without a division.
constexpr auto kInvSide = [] {
  std::array<double, VoxelTree::kMaxLevels + 1> t{};
  for (int level = 0; level <= VoxelTree::kMaxLevels; ++level)
    t[static_cast<std::size_t>(level)] = 1.0 / VoxelTree::side(level);
  return t;
}();

// The children of a node with lower corner o and children of side 1 / inv that the query's
// axis-aligned bounds reach.
VOXBENCH_ALWAYS_INLINE std::uint64_t reachable(const Query& q, const int o[3], double inv) noexcept {
  std::uint64_t mask = ~0ull;
  for (int a = 0; a < 3; ++a) {
    const double lo = (q.c[a] - q.e[a] - kMargin - o[a]) * inv, hi = (q.c[a] + q.e[a] + kMargin - o[a]) * inv;
    if (hi < 0.0 || lo >= 4.0) return 0;
    const int l = lo <= 0.0 ? 0 : static_cast<int>(lo), h = hi >= 3.0 ? 3 : static_cast<int>(hi);
    mask &= kAxisMask[static_cast<std::size_t>(a)][static_cast<std::size_t>(l)][static_cast<std::size_t>(h)];
  }
  return mask;
}

// Depth-first walk of the tree for one query.
class Walker {
 public:
  Walker(const VoxelTree& tree, const Query& q, const core::Pose& pose, const core::BoxSize& box,
         bool prefetch)
      : t_(tree),
        q_(q),
        exact_(tree, pose, box),
        prefetch_(prefetch),
        thin_(2.0 * std::min(q.B[0], std::min(q.B[1], q.B[2]))) {}

  // Non-empty node `n` of level L >= 1 with lower corner o, already undecided. A real call in each
  // instruction set's code (isa.hpp): the walk recurses through it.
  template <Isa I>
  bool node(int level, const VoxelTree::Node& n, const int o[3]) noexcept;
  template <Isa I>
  VOXBENCH_ALWAYS_INLINE bool nodeBody(int level, const VoxelTree::Node& n, const int o[3]) noexcept {
    if (n.first == VoxelTree::kFull) return fullNode<I>(level, o);
    const int cs = VoxelTree::side(level - 1);
    struct Child {
      std::uint32_t index;
      int b;
    };
    Undecided<Child, 64> undecided;
    const VoxelTree::Node* below = level >= 2 ? t_.nodes(level - 1) : nullptr;
    const std::uint64_t* blocks = t_.blocks();
    const double inv = kInvSide[static_cast<std::size_t>(level - 1)];
    const std::uint64_t near = reachable(q_, o, inv);
    // On a tree beyond the caches, the reachable children's records (which may span many cache
    // lines) are all asked for before the classification's branches.
    for (std::uint64_t bits = prefetch_ ? n.mask & near : 0; bits != 0; bits &= bits - 1) {
      const std::uint32_t index = VoxelTree::childIndex(n, std::countr_zero(bits));
      if (below == nullptr) {
        __builtin_prefetch(blocks + index);
      } else {
        __builtin_prefetch(below + index);
      }
    }
    // Every reachable child is classified before any is searched: where children are no wider
    // than the box is thin, first its whole cube on the box's axes (a few additions, without
    // branching on the outcome), then its tight bounds. The cube test works in units of the child side (a
    // power of two): the body coordinates of child 0's centre, and a cube's reach along the body axes.
    std::uint64_t kept = n.mask & near;
    if (cs <= thin_) {
      tables();
      double base[3], reach[3];
      for (int k = 0; k < 3; ++k) {
        base[k] = q_.R[0][k] * ((o[0] - q_.c[0]) * inv + 0.5) + q_.R[1][k] * ((o[1] - q_.c[1]) * inv + 0.5) +
                  q_.R[2][k] * ((o[2] - q_.c[2]) * inv + 0.5);
        reach[k] = q_.q[k] + (q_.B[k] + kMargin) * inv;
      }
      kept = 0;
      for (std::uint64_t bits = n.mask & near; bits != 0; bits &= bits - 1) {
        const int b = std::countr_zero(bits);
        kept |= static_cast<std::uint64_t>(!separated(base, reach, b)) << b;
      }
    }
    // Then the kept children's tight bounds and witness cells, without branching on the outcome: a
    // hit when a child lies inside the box or its witness cell's centre does, the others searched
    // in order of depth.
    {
      std::uint64_t hit = 0, maybe = 0;
      double depthOf[64];
      std::uint32_t indexOf[64];
      for (std::uint64_t bits = kept; bits != 0; bits &= bits - 1) {
        const int b = std::countr_zero(bits);
        const std::uint32_t index = VoxelTree::childIndex(n, b);
        const double co[3] = {static_cast<double>(o[0] + (b & 3) * cs),
                              static_cast<double>(o[1] + ((b >> 2) & 3) * cs),
                              static_cast<double>(o[2] + (b >> 4) * cs)};
        double m[3], h[3];
        bool witness = false;
        if (below == nullptr) {
          blockBox(blocks[index], m, h);
        } else {
          const VoxelTree::Node& c = below[index];
          for (int a = 0; a < 3; ++a) {
            m[a] = (c.lo[a] + c.hi[a] + 1) * 0.5;
            h[a] = (c.hi[a] + 1 - c.lo[a]) * 0.5;
          }
          const double rep[3] = {co[0] + c.rep[0], co[1] + c.rep[1], co[2] + c.rep[2]};
          witness = centreInside(q_, rep);
        }
        for (int a = 0; a < 3; ++a) m[a] += co[a];
        double depth;
        bool out, inside;
        classifyFlags(q_, m, h, depth, out, inside);
        hit |= static_cast<std::uint64_t>((inside | witness) & !out) << b;
        maybe |= static_cast<std::uint64_t>(!out & !inside) << b;
        depthOf[b] = depth;
        indexOf[b] = index;
      }
      if (hit != 0) return true;
      for (; maybe != 0; maybe &= maybe - 1) {
        const int b = std::countr_zero(maybe);
        undecided.add({indexOf[b], b}, depthOf[b]);
      }
    }
    // The children's own children are read next: ask for them all at once.
    if (below != nullptr) {
      for (int u = 0; u < undecided.count; ++u) prefetchChildren(level - 1, below[undecided.item[u].index]);
    }
    for (int u = 0; u < undecided.count; ++u) {
      const auto [i, b] = undecided.item[u];
      const int co[3] = {o[0] + (b & 3) * cs, o[1] + ((b >> 2) & 3) * cs, o[2] + (b >> 4) * cs};
      if (below == nullptr ? block(blocks[i], co) : node<I>(level - 1, below[i], co)) return true;
    }
    return false;
  }

  // True when the cube of child b, whose centre lies at `base` plus the step_ table's offsets (in
  // units of its side), lies beyond `reach` on a body axis: separated from the box.
  [[nodiscard]] VOXBENCH_ALWAYS_INLINE bool separated(const double base[3], const double reach[3],
                                                      int b) const noexcept {
    const int x = b & 3, y = (b >> 2) & 3, z = b >> 4;
    return (std::abs(base[0] + step_[0][0][x] + step_[0][1][y] + step_[0][2][z]) > reach[0]) |
           (std::abs(base[1] + step_[1][0][x] + step_[1][1][y] + step_[1][2][z]) > reach[1]) |
           (std::abs(base[2] + step_[2][0][x] + step_[2][1][y] + step_[2][2][z]) > reach[2]);
  }

  // The per-query tables of node() and block(), computed on first use.
  VOXBENCH_ALWAYS_INLINE void tables() noexcept {
    if (tables_) return;
    // Body-axis offsets of v cells (or children) along each grid axis, in their own units.
    for (int k = 0; k < 3; ++k) {
      for (int v = 0; v < 4; ++v) {
        for (int a = 0; a < 3; ++a) step_[k][a][v] = q_.R[a][k] * v;
      }
      touch_[k] = q_.B[k] + q_.q[k] + kMargin;
      in_[k] = q_.B[k] - kMargin;
      reach_[k] = 0.5 + q_.e[k] + kMargin;
    }
    tables_ = true;
  }

  // Starts loading the children of node n of level L >= 1.
  VOXBENCH_ALWAYS_INLINE void prefetchChildren(int level, const VoxelTree::Node& n) const noexcept {
    if (n.first == VoxelTree::kFull) return;
    if (level == 1) {
      __builtin_prefetch(t_.blocks() + n.first);
    } else {
      __builtin_prefetch(t_.nodes(level - 1) + n.first);
    }
  }

  // A full node of level L >= 1 (every cell occupied) with lower corner o, already undecided (a
  // real call, as node()).
  template <Isa I>
  bool fullNode(int level, const int o[3]) noexcept;
  template <Isa I>
  VOXBENCH_ALWAYS_INLINE bool fullNodeBody(int level, const int o[3]) noexcept {
    const int cs = VoxelTree::side(level - 1);
    Undecided<int, 64> undecided;
    const double h[3] = {cs * 0.5, cs * 0.5, cs * 0.5};
    for (std::uint64_t bits = reachable(q_, o, kInvSide[static_cast<std::size_t>(level - 1)]); bits != 0;
         bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const double m[3] = {o[0] + ((b & 3) + 0.5) * cs, o[1] + (((b >> 2) & 3) + 0.5) * cs,
                           o[2] + ((b >> 4) + 0.5) * cs};
      double depth;
      const Class k = classify(q_, m, h, depth);
      if (k == Class::kIn) return true;
      if (k == Class::kMaybe) undecided.add(b, depth);
    }
    for (int u = 0; u < undecided.count; ++u) {
      const int b = undecided.item[u];
      const int co[3] = {o[0] + (b & 3) * cs, o[1] + ((b >> 2) & 3) * cs, o[2] + (b >> 4) * cs};
      if (level >= 2 ? fullNode<I>(level - 1, co) : block(~0ull, co)) return true;
    }
    return false;
  }

  // The occupied cells of block word w with lower corner o, already undecided: classified without
  // branching on the outcome, then a cell whose centre is inside collides; the others that may
  // touch the box wait for FCL's test.
  VOXBENCH_ALWAYS_INLINE bool block(std::uint64_t w, const int o[3]) noexcept {
    tables();
    const double base[3] = {o[0] + 0.5 - q_.c[0], o[1] + 0.5 - q_.c[1], o[2] + 0.5 - q_.c[2]};
    double l0[3];
    for (int k = 0; k < 3; ++k) l0[k] = q_.R[0][k] * base[0] + q_.R[1][k] * base[1] + q_.R[2][k] * base[2];
    // Cells beyond the box's axis-aligned bounds, by coordinate within the block.
    std::uint64_t reachable = ~0ull;
    for (int a = 0; a < 3; ++a) {
      for (int v = 0; v < 4; ++v) {
        if (std::abs(base[a] + v) > reach_[a])
          reachable &= ~kAxisMask[static_cast<std::size_t>(a)][static_cast<std::size_t>(v)]
                                 [static_cast<std::size_t>(v)];
      }
    }
    std::uint64_t inside = 0, maybe = 0;
    for (std::uint64_t bits = w & reachable; bits != 0; bits &= bits - 1) {
      const int b = std::countr_zero(bits);
      const int x = b & 3, y = (b >> 2) & 3, z = b >> 4;
      const double l0b = std::abs(l0[0] + step_[0][0][x] + step_[0][1][y] + step_[0][2][z]);
      const double l1b = std::abs(l0[1] + step_[1][0][x] + step_[1][1][y] + step_[1][2][z]);
      const double l2b = std::abs(l0[2] + step_[2][0][x] + step_[2][1][y] + step_[2][2][z]);
      const bool out = (l0b > touch_[0]) | (l1b > touch_[1]) | (l2b > touch_[2]);
      const bool centre = (l0b < in_[0]) & (l1b < in_[1]) & (l2b < in_[2]);
      inside |= static_cast<std::uint64_t>(centre) << b;  // the cell holds a point of the box
      maybe |= static_cast<std::uint64_t>(!out & !centre) << b;
    }
    if (inside != 0) return true;
    for (; maybe != 0; maybe &= maybe - 1) {
      const int b = std::countr_zero(maybe);
      const int cell[3] = {o[0] + (b & 3), o[1] + ((b >> 2) & 3), o[2] + (b >> 4)};
      if (deferred_.add(cell, exact_)) return true;
    }
    return false;
  }

  // FCL's test on every cell left undecided.
  VOXBENCH_ALWAYS_INLINE bool finish() noexcept { return deferred_.anyHit(exact_); }

 private:
  const VoxelTree& t_;
  const Query& q_;
  detail::ExactCellTest exact_;  // FCL's test of the cells left undecided
  bool prefetch_;                // prefetch every reachable child before classifying them
  double thin_;                  // the box's smallest side
  bool tables_ = false;          // tables() computed
  double step_[3][3][4];         // step_[k][a][v]: body coordinate k of v cells along grid axis a
  double touch_[3], in_[3], reach_[3];
  DeferredCells<256> deferred_;  // the cells left for exact_
};

VOXBENCH_ISA_DECLARE(bool, Walker::node, (int level, const VoxelTree::Node& n, const int o[3]))
VOXBENCH_ISA_DECLARE(bool, Walker::fullNode, (int level, const int o[3]))
VOXBENCH_ISA_COPIES(bool, Walker::node, Walker::nodeBody,
                    (int level, const VoxelTree::Node& n, const int o[3]), (level, n, o))
VOXBENCH_ISA_COPIES(bool, Walker::fullNode, Walker::fullNodeBody, (int level, const int o[3]), (level, o))

}  // namespace

VOXBENCH_ALWAYS_INLINE bool probeLattice(const VoxelTree& tree, const Query& q) noexcept {
  double step[3][3];  // step[m]: grid offset of one lattice step along body axis m
  for (int m = 0; m < 3; ++m) {
    const double inset = std::max(q.B[m] - 0.5, 0.5 * q.B[m]);
    for (int a = 0; a < 3; ++a) step[m][a] = q.R[a][m] * inset;
  }
  const bool lattice = tree.denseBitmap();
  const int around = lattice ? 3 : 1;
  static constexpr int kOrder[3] = {0, -1, 1};
  for (int dz : {-1, 0, 1}) {
    if (!lattice && dz == 1) break;
    for (int iy = 0; iy < around; ++iy) {
      for (int ix = 0; ix < around; ++ix) {
        const int dx = kOrder[ix], dy = kOrder[iy];
        const double p0 = q.c[0] + dx * step[0][0] + dy * step[1][0] + dz * step[2][0];
        const double p1 = q.c[1] + dx * step[0][1] + dy * step[1][1] + dz * step[2][1];
        const double p2 = q.c[2] + dx * step[0][2] + dy * step[1][2] + dz * step[2][2];
        if (tree.occupied(floorWide(p0), floorWide(p1), floorWide(p2))) return true;
      }
    }
  }
  return false;
}

template <Isa I>
VOXBENCH_ALWAYS_INLINE bool walk(const VoxelTree& tree, const Query& q, const core::Pose& pose,
                                 const core::BoxSize& box, double radius, bool probes,
                                 bool prefetch) noexcept {
  const int top = tree.top(), ts = VoxelTree::side(top);
  const double invTs = 1.0 / ts;  // a power of two
  int r0[3], r1[3];
  for (int a = 0; a < 3; ++a) {
    r0[a] = std::max(floorWide((q.c[a] - radius - 1.0) * invTs), 0);
    r1[a] = std::min(floorWide((q.c[a] + radius + 1.0) * invTs), tree.rootDims()[a] - 1);
  }
  const VoxelTree::Node* tops = tree.nodes(top);
  const double reach2 = (radius + kMargin) * (radius + kMargin);
  struct TopNode {
    std::uint32_t index;
    int o[3];
  };
  TopNode near[64];
  int nearCount = 0;
  bool overflow = false;  // more than 64 (a box far larger than the top level's nodes): scan again
  for (int z = r0[2]; z <= r1[2]; ++z) {
    for (int y = r0[1]; y <= r1[1]; ++y) {
      for (int x = r0[0]; x <= r1[0]; ++x) {
        if (!tree.rootOccupied(x, y, z)) continue;
        const TopNode t{tree.root(x, y, z) - 1, {x * ts, y * ts, z * ts}};
        const VoxelTree::Node& n = tops[t.index];
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double lo = t.o[a] + n.lo[a], hi = t.o[a] + n.hi[a] + 1.0;
          const double g = q.c[a] < lo ? lo - q.c[a] : (q.c[a] > hi ? q.c[a] - hi : 0.0);
          d2 += g * g;
        }
        if (d2 > reach2) continue;
        if (nearCount < static_cast<int>(std::size(near))) {
          near[nearCount++] = t;
        } else {
          overflow = true;
        }
      }
    }
  }
  if (nearCount == 0) return false;

  // 6. Probes (probeLattice()), where they pay off on this map (see the constructor).
  if (probes && probeLattice(tree, q)) return true;

  // 7. The walk: the top-level nodes, all classified before any is descended.
  Walker walker(tree, q, pose, box, prefetch);
  Undecided<TopNode, 64> undecided;
  auto classifyTop = [&](const TopNode& t) {  // true on a certain hit
    const VoxelTree::Node& n = tops[t.index];
    double m[3], h[3];
    for (int a = 0; a < 3; ++a) {
      m[a] = t.o[a] + (n.lo[a] + n.hi[a] + 1) * 0.5;
      h[a] = (n.hi[a] + 1 - n.lo[a]) * 0.5;
    }
    double depth;
    const Class k = classify(q, m, h, depth);
    if (k == Class::kIn) return true;
    if (k == Class::kOut) return false;
    const double rep[3] = {static_cast<double>(t.o[0] + n.rep[0]), static_cast<double>(t.o[1] + n.rep[1]),
                           static_cast<double>(t.o[2] + n.rep[2])};
    if (centreInside(q, rep)) return true;
    if (!undecided.full()) {
      undecided.add(t, depth);
      return false;
    }
    return walker.node<I>(top, n, t.o);
  };
  if (!overflow) {
    for (int i = 0; i < nearCount; ++i) {
      if (classifyTop(near[i])) return true;
    }
  } else {
    for (int z = r0[2]; z <= r1[2]; ++z) {
      for (int y = r0[1]; y <= r1[1]; ++y) {
        for (int x = r0[0]; x <= r1[0]; ++x) {
          if (tree.rootOccupied(x, y, z) && classifyTop({tree.root(x, y, z) - 1, {x * ts, y * ts, z * ts}})) {
            return true;
          }
        }
      }
    }
  }
  for (int i = 0; i < undecided.count; ++i) walker.prefetchChildren(top, tops[undecided.item[i].index]);
  for (int i = 0; i < undecided.count; ++i) {
    if (walker.node<I>(top, tops[undecided.item[i].index], undecided.item[i].o)) return true;
  }
  // 8. FCL's test on the cells left undecided.
  return walker.finish();
}

bool probesHit(const VoxelTree& tree, const Query& q) noexcept {
  return probeLattice(tree, q);
}

VOXBENCH_ISA_COPIES(bool, walkTree, walk,
                    (const VoxelTree& tree, const Query& q, const core::Pose& pose, const core::BoxSize& box,
                     double radius, bool probes, bool prefetch),
                    (tree, q, pose, box, radius, probes, prefetch))

}  // namespace voxbench::collision::detail
