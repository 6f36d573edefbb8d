#pragma once
// voxbench::bench process isolation: run a piece of work in a forked child with a wall-clock
// limit and a memory cap, so that a segfault, an abort, an endless loop or memory exhaustion in
// a planner is recorded as an outcome instead of killing the benchmark.
//
// The child inherits the parent's memory (the map and the collision checker are built before
// forking and shared copy-on-write), sends its result back through a pipe as a string, and
// never touches the parent's database. The parent must be single-threaded when it forks.
#include <functional>
#include <string>

namespace voxbench::bench {

struct ChildLimits {
  double wallSeconds = 0.0;  // kill with SIGKILL after this long (<= 0: no limit)
  double memoryMb = 0.0;     // address space the child may add beyond the parent's (<= 0: none)
};

struct ChildOutcome {
  enum class Kind { Ok, Crash, Timeout, OutOfMemory, Error };
  Kind kind = Kind::Error;
  std::string payload;  // what the work returned (Ok only)
  std::string message;  // signal name ("SIGSEGV"), or the error text
  int signal = 0;
  double wallSeconds = 0.0;
  double peakRssMb = 0.0;  // the child's peak resident set growth over the parent's, MB
};

/// Runs `work` in a child process under `limits` and reports how it ended. An exception
/// thrown by `work` is an Error outcome with its message. Not thread-safe (forks).
[[nodiscard]] ChildOutcome runInChild(const std::function<std::string()>& work, const ChildLimits& limits);

/// Runs `work` in this process (isolation: none), catching exceptions and bad_alloc.
[[nodiscard]] ChildOutcome runInProcess(const std::function<std::string()>& work);

/// "SIGSEGV" for 11, etc.
[[nodiscard]] std::string signalName(int signal);

}  // namespace voxbench::bench
