// HugePageAllocator: large arrays on 2 MiB boundaries (where huge pages can back them), small ones
// as operator new gives them; both hold and keep their contents like std::allocator's.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "voxbench/core/huge_pages.hpp"

namespace voxbench::core {
namespace {

using Words = std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>>;

TEST(HugePageAllocator, PlacesLargeArraysOnHugePageBoundaries) {
  Words big(3 << 18);  // 6 MiB
#if defined(__linux__)
  EXPECT_TRUE(HugePageAllocator<std::uint64_t>::huge(big.size() * sizeof(std::uint64_t)));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % HugePageAllocator<std::uint64_t>::kHugePage, 0u);
#endif
  std::iota(big.begin(), big.end(), 0u);
  EXPECT_EQ(big.front(), 0u);
  EXPECT_EQ(big.back(), big.size() - 1);
  // At the threshold and just below it: both paths hold their contents.
  constexpr std::size_t kWords = HugePageAllocator<std::uint64_t>::kHugePage / sizeof(std::uint64_t);
  Words at(kWords, 7), below(kWords - 1, 9);
  if (HugePageAllocator<std::uint64_t>::huge(at.size() * sizeof(std::uint64_t))) {
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(at.data()) % HugePageAllocator<std::uint64_t>::kHugePage, 0u);
  }
  EXPECT_FALSE(HugePageAllocator<std::uint64_t>::huge(below.size() * sizeof(std::uint64_t)));
  EXPECT_EQ(at.back() + below.back(), 16u);
}

TEST(HugePageAllocator, GrowsAcrossTheThresholdKeepingItsContents) {
  Words w;
  for (std::uint64_t i = 0; i < (std::uint64_t{1} << 19); ++i) w.push_back(i * 3);  // 4 MiB by doubling
  for (std::uint64_t i = 0; i < w.size(); i += 4099) ASSERT_EQ(w[i], i * 3);
  w.resize(10);
  w.shrink_to_fit();  // back below the threshold: freed by the other path
  EXPECT_EQ(w[9], 27u);
  struct alignas(64) Line {
    std::uint64_t v[8];
  };
  std::vector<Line, HugePageAllocator<Line>> lines(5);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(lines.data()) % 64, 0u);
}

}  // namespace
}  // namespace voxbench::core
