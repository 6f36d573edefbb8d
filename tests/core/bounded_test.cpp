// core::runBounded: a function that may never return runs in a child bounded in time and memory.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "voxbench/core/bounded.hpp"

namespace voxbench::core {
namespace {

using namespace std::chrono_literals;

TEST(Bounded, AFunctionThatReturnsOrThrowsFinishes) {
  EXPECT_EQ(runBounded([] {}), BoundedEnd::Finished);
  EXPECT_EQ(runBounded([] { throw std::runtime_error("no"); }), BoundedEnd::Finished);
}

TEST(Bounded, AnEndlessLoopIsKilledAtTheTimeLimit) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(runBounded(
                [] {
                  for (;;) std::this_thread::sleep_for(1ms);
                },
                {.time = 200ms}),
            BoundedEnd::TimedOut);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s) << "killed, not waited for";
}

TEST(Bounded, ACrashIsReportedAndTheCallerLives) {
  EXPECT_EQ(runBounded([] { std::abort(); }), BoundedEnd::Crashed);
}

TEST(Bounded, AnAllocationLoopStopsAtTheMemoryLimit) {
  const auto end = runBounded(
      [] {
        std::vector<std::unique_ptr<char[]>> blocks;
        for (;;) {
          blocks.push_back(std::make_unique<char[]>(std::size_t{16} << 20));
          blocks.back()[0] = 1;
        }
      },
      {.time = 20s, .extraMemoryBytes = std::size_t{64} << 20});
  EXPECT_EQ(end, BoundedEnd::OutOfMemory);
}

TEST(Bounded, TheChildChangesNothingInTheCaller) {
  int value = 1;
  EXPECT_EQ(runBounded([&value] { value = 2; }), BoundedEnd::Finished);
  EXPECT_EQ(value, 1);
}

}  // namespace
}  // namespace voxbench::core
