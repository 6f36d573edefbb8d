// core::runBounded: a function that may never return runs in a child bounded in time and memory.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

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
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory leaves no room for an address-space limit";
#endif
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

// The child holds none of the caller's files (a writer's lock among them) beyond stdin, stdout and
// stderr: a caller's pipe reaches end-of-file when the caller closes its end.
TEST(Bounded, TheChildHoldsNoneOfTheCallersFiles) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const int w = fds[1];
  EXPECT_EQ(runBounded([w] {
              if (::fcntl(w, F_GETFD) != -1) std::abort();
            }),
            BoundedEnd::Finished);
  ::close(fds[0]);
  ::close(fds[1]);
}

}  // namespace
}  // namespace voxbench::core
