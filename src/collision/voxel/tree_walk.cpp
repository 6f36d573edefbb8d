#include "tree_walk.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>

#include "isa.hpp"

namespace voxbench::collision::detail {

namespace baseline {
#include "tree_walk_body.inc"
}  // namespace baseline

#if VOXBENCH_X86_V3
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace x86v3 {
#include "tree_walk_body.inc"
}  // namespace x86v3
#pragma GCC pop_options
#endif

bool probesHit(const VoxelTree& tree, const Query& q) noexcept {
  return baseline::probeLattice(tree, q);
}

bool walkTree(const VoxelTree& tree, const Query& q, const core::Pose& pose, const core::BoxSize& box,
              double radius, bool probes, bool prefetch) noexcept {
  return baseline::walk(tree, q, pose, box, radius, probes, prefetch);
}

bool walkTreeX86V3(const VoxelTree& tree, const Query& q, const core::Pose& pose, const core::BoxSize& box,
                   double radius, bool probes, bool prefetch) noexcept {
#if VOXBENCH_X86_V3
  return x86v3::walk(tree, q, pose, box, radius, probes, prefetch);
#else
  return baseline::walk(tree, q, pose, box, radius, probes, prefetch);
#endif
}

}  // namespace voxbench::collision::detail
