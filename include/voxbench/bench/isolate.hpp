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
  enum class Kind { Ok, Crash, Timeout, OutOfMemory, Error, Stopped };
  Kind kind = Kind::Error;
  std::string payload;     // what the work returned (Ok only)
  std::string message;     // "SIGSEGV", "SIGABRT: File.cpp:107 assertion", or the error text
  std::string stderrText;  // what the child wrote to stderr (the first 16 KiB)
  int signal = 0;
  double wallSeconds = 0.0;
  double usedMb = 0.0;  // the child's peak resident set over its own at the start of the work, MB
};

/// The memory a run allocates, as OMPL's Benchmark means its `memory` column: the process's
/// peak resident set from now on (the peak is reset here through /proc/self/clear_refs) over
/// its resident set now, in MB. Pages inherited from a parent do not count.
class RunMemory {
 public:
  RunMemory();
  /// MB above the resident set at construction, at the peak since then (>= 0).
  [[nodiscard]] double usedMb() const;
  /// The resident set at construction, KiB.
  [[nodiscard]] long startKb() const noexcept { return startKb_; }

 private:
  long startKb_ = 0;
};

/// Runs `work` in a child process under `limits` and reports how it ended. An exception
/// thrown by `work` is an Error outcome with its message. Not thread-safe (forks).
[[nodiscard]] ChildOutcome runInChild(const std::function<std::string()>& work, const ChildLimits& limits);

/// Runs `work` in this process (isolation: none), catching exceptions and bad_alloc.
[[nodiscard]] ChildOutcome runInProcess(const std::function<std::string()>& work);

/// Asks every running and future runInChild() to stop: its child is killed and the outcome is
/// Stopped. Async-signal-safe: made for SIGINT, SIGTERM and SIGHUP handlers.
void requestStop() noexcept;
/// True once requestStop() was called.
[[nodiscard]] bool stopRequested() noexcept;
/// Installs requestStop() as the handler of SIGINT, SIGTERM and SIGHUP (without SA_RESTART, so
/// that a wait in progress returns). Children reset them to the default.
void stopOnTerminationSignals();

/// One short phrase for a child's stderr: "File.cpp:107 assertion" for a failed assert(), else
/// its last non-empty line (at most 120 characters); "" for none.
[[nodiscard]] std::string stderrSummary(const std::string& text);

/// "SIGSEGV" for 11, etc.
[[nodiscard]] std::string signalName(int signal);

}  // namespace voxbench::bench
