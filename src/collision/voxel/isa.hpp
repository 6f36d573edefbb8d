#pragma once
// The query's two instruction sets, from one source (docs/collision.md, "Two instruction sets").
//
// Debian builds for baseline x86-64; the query is faster in x86-64-v3's code (AVX2, BMI1/2, LZCNT,
// FMA). Each hot function is a template on `Isa`, written once as an always-inline body; the few
// that are real calls (the query, the sweeps, the columns, the walk's recursive steps) are stamped
// twice by VOXBENCH_ISA_COPIES: the Isa::kBaseline copy as the build compiles it, the Isa::kX86V3
// copy under GCC's target("arch=x86-64-v3"). The bodies inline into each copy and take its
// instructions; functions they call that are not inlined stay baseline, so nothing outside a
// kX86V3 copy needs the newer instructions. The checker runs the kX86V3 copies only where the CPU
// has them (VoxelStrategy::code).
//
// The module is compiled with -ffp-contract=off (CMakeLists.txt): with FMA available, the compiler
// would otherwise fuse multiplies and adds, and FCL's box-box test (box_box_sat.hpp) would no longer
// round as FCL does. Other compilers than GCC on x86-64 get two baseline copies.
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

enum class Isa { kBaseline, kX86V3 };

/// True when this CPU runs x86-64-v3 code.
inline bool x86v3Supported() noexcept {
#if VOXBENCH_X86_V3
  return __builtin_cpu_supports("x86-64-v3") != 0;
#else
  return false;
#endif
}

}  // namespace voxbench::collision::detail

/// Declares both copies of `template <Isa I> RET NAME PARAMS noexcept`, after the template's own
/// declaration (for a member function, at namespace scope after its class). PARAMS is the
/// parenthesised parameter list, with a member function's trailing `const` if it has one.
#define VOXBENCH_ISA_DECLARE(RET, NAME, PARAMS)                            \
  template <>                                                              \
  RET NAME<::voxbench::collision::detail::Isa::kBaseline> PARAMS noexcept; \
  template <>                                                              \
  VOXBENCH_X86_V3_TARGET RET NAME<::voxbench::collision::detail::Isa::kX86V3> PARAMS noexcept;

/// Defines both copies declared by VOXBENCH_ISA_DECLARE, each returning BODY<I> ARGS, where BODY is
/// the always-inline template that holds the code.
#define VOXBENCH_ISA_COPIES(RET, NAME, BODY, PARAMS, ARGS)                                      \
  template <>                                                                                   \
  RET NAME<::voxbench::collision::detail::Isa::kBaseline> PARAMS noexcept {                     \
    return BODY<::voxbench::collision::detail::Isa::kBaseline> ARGS;                            \
  }                                                                                             \
  template <>                                                                                   \
  VOXBENCH_X86_V3_TARGET RET NAME<::voxbench::collision::detail::Isa::kX86V3> PARAMS noexcept { \
    return BODY<::voxbench::collision::detail::Isa::kX86V3> ARGS;                               \
  }
