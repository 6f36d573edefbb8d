#pragma once
// The query's code for x86-64-v3 (AVX2, BMI1/2, LZCNT, MOVBE, FMA): Debian builds for baseline
// x86-64, so the hot query functions are compiled twice, once as they are and once with
// VOXBENCH_X86_V3_TARGET, and the checker picks one per CPU (VoxelChecker::Strategy::x86v3). Both are the
// same source: the bodies are always-inline functions that each wrapper gets a copy of (the tree
// walk, which recurses, is instead included twice by tree_walk.cpp, the second time under
// `#pragma GCC target`, each copy in its own namespace). Functions they call that are not inlined
// stay baseline code, so nothing outside a wrapper needs the newer instructions. Internal to the
// collision module.
//
// The module is compiled with -ffp-contract=off (CMakeLists.txt): with FMA available, the compiler
// would otherwise fuse multiplies and adds, and FCL's own box-box test (box_box_sat.hpp) would no
// longer round as FCL does. Without fusion the scalar SSE and AVX arithmetic is the same IEEE
// arithmetic, bit for bit. (GCC only: other compilers get the baseline code alone.)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define VOXBENCH_X86_V3 1
#define VOXBENCH_X86_V3_TARGET [[gnu::target("arch=x86-64-v3")]]
#else
#define VOXBENCH_X86_V3 0
#define VOXBENCH_X86_V3_TARGET
#endif
#define VOXBENCH_ALWAYS_INLINE [[gnu::always_inline]] inline
#define VOXBENCH_LAMBDA_ALWAYS_INLINE __attribute__((always_inline))

namespace voxbench::collision::detail {

/// True when this CPU runs x86-64-v3 code.
inline bool x86v3Supported() noexcept {
#if VOXBENCH_X86_V3
  return __builtin_cpu_supports("x86-64-v3") != 0;
#else
  return false;
#endif
}

}  // namespace voxbench::collision::detail
