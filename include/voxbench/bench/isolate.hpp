#pragma once
// voxbench::bench process isolation: run a piece of work in a forked child with a wall-clock
// limit and a memory cap, so that a segfault, an abort, an endless loop or memory exhaustion in
// a planner is recorded as an outcome instead of killing the benchmark.
//
// The child inherits the parent's memory (the map and the collision checker are built before
// forking and shared copy-on-write), sends its result back through a pipe as a string, and
// never touches the parent's database. The parent must be single-threaded when it forks.
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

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

/// Children running at once: each started with its own limits and, where given, pinned to its own
/// cores (sched_setaffinity), so that parallel time-limited runs never share a core. The parent
/// polls every child's pipe in one thread; a child that ends is reported by next(). Not
/// thread-safe (forks); the parent must be single-threaded when it starts a child.
class ChildPool {
 public:
  ChildPool() = default;
  ~ChildPool();  // kills and reaps every child still running
  ChildPool(const ChildPool&) = delete;
  ChildPool& operator=(const ChildPool&) = delete;

  /// Starts `work` in a child under `limits`, pinned to `cpus` (empty: the parent's affinity).
  /// `id` names it in next(). False, with the reason in `error`, when the child cannot start.
  [[nodiscard]] bool start(int id, const std::function<std::string()>& work, const ChildLimits& limits,
                           const std::vector<int>& cpus, std::string& error);
  /// Blocks until one running child ends (or is killed at its limit); its id and outcome.
  /// Precondition: running() > 0.
  [[nodiscard]] std::pair<int, ChildOutcome> next();
  [[nodiscard]] std::size_t running() const noexcept { return children_.size(); }

 private:
  struct Child {
    pid_t pid = -1;
    int fd = -1;
    std::chrono::steady_clock::time_point t0;
    ChildLimits limits;
    std::size_t parentResident = 0;
    std::string data;
  };
  std::map<int, Child> children_;
};

/// The CPUs this process may run on (sched_getaffinity), in ascending order.
[[nodiscard]] std::vector<int> allowedCpus();

/// Runs `work` in this process (isolation: none), catching exceptions and bad_alloc.
[[nodiscard]] ChildOutcome runInProcess(const std::function<std::string()>& work);

/// "SIGSEGV" for 11, etc.
[[nodiscard]] std::string signalName(int signal);

}  // namespace voxbench::bench
