#pragma once
// voxbench::core seeds. Every random choice flows from the config's recorded seed through
// deriveSeed(), so that a problem or run can be reproduced alone, in any order.
#include <cstdint>
#include <initializer_list>

namespace voxbench::core {

/// SplitMix64 finaliser: a well-mixed 64-bit function of x.
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A child seed of `base` for the path of integer tags (e.g. {space, problem, planner, run}).
/// Deterministic and independent of call order.
[[nodiscard]] constexpr std::uint64_t deriveSeed(std::uint64_t base,
                                                 std::initializer_list<std::uint64_t> tags) noexcept {
  std::uint64_t s = mix64(base);
  for (std::uint64_t t : tags) s = mix64(s ^ mix64(t + 0x632BE59BD9B4E019ull));
  return s;
}

/// A stable 64-bit hash of a string (FNV-1a), for using names as seed tags.
[[nodiscard]] constexpr std::uint64_t hashName(const char* s) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (; *s; ++s) h = (h ^ static_cast<unsigned char>(*s)) * 0x100000001b3ull;
  return h;
}

}  // namespace voxbench::core
