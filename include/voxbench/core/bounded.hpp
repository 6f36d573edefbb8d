#pragma once
// voxbench::core::runBounded: runs a function that may never return (a third-party parser on
// hostile input) in a forked child process, bounded in wall time and in memory, and says how it
// ended. The child shares nothing back but its ending: the caller runs the function again in
// its own process once it is known to finish. Where fork() fails, the function runs in the
// calling process, unbounded.
#include <chrono>
#include <cstddef>
#include <functional>

namespace voxbench::core {

enum class BoundedEnd {
  Finished,     // returned or threw
  TimedOut,     // still running at the time limit; killed
  OutOfMemory,  // an allocation failed at the memory limit
  Crashed,      // ended by a signal (a crash inside the function)
};

struct Bounds {
  std::chrono::milliseconds time{3000};
  std::size_t extraMemoryBytes = std::size_t{512} << 20;  // over what the process maps already
};

BoundedEnd runBounded(const std::function<void()>& work, const Bounds& bounds = {});

}  // namespace voxbench::core
