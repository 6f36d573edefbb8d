// ShardedCounter: no count is lost, whether threads have their own slot or share the last one.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "voxbench/core/counter.hpp"

namespace voxbench::core {
namespace {

TEST(ShardedCounter, CountsEveryAddFromMoreThreadsThanItHasSlots) {
  ShardedCounter counter;
  constexpr int kThreads = static_cast<int>(ShardedCounter::kSlots) + 8;  // some share the last slot
  constexpr int kAdds = 20000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&counter] {
      for (int i = 0; i < kAdds; ++i) counter.add();
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(counter.total(), static_cast<std::uint64_t>(kThreads) * kAdds);
}

TEST(ShardedCounter, EachCounterCountsOnlyItsOwnAdds) {
  ShardedCounter a, b;
  for (int i = 0; i < 5; ++i) a.add();
  b.add();
  EXPECT_EQ(a.total(), 5u);
  EXPECT_EQ(b.total(), 1u);
}

}  // namespace
}  // namespace voxbench::core
