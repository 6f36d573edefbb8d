#include "voxbench/bench/isolate.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>

namespace voxbench::bench {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 3;
constexpr int kExitOutOfMemory = 4;

int gResultFd = -1;  // the child's write end, for the new-handler

// Called by operator new in any thread of the child when an allocation fails under the cap.
void outOfMemoryHandler() {
  static const char kMsg[] = "out of memory";
  if (gResultFd >= 0) {
    [[maybe_unused]] ssize_t n = ::write(gResultFd, kMsg, sizeof kMsg - 1);
  }
  ::_exit(kExitOutOfMemory);
}

bool writeAll(int fd, const std::string& data) {
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// The current size of this process's address space and resident set, in bytes.
void memoryNow(std::size_t& virtualBytes, std::size_t& residentBytes) {
  std::ifstream statm("/proc/self/statm");
  std::size_t pagesVirt = 0, pagesRes = 0;
  statm >> pagesVirt >> pagesRes;
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  virtualBytes = pagesVirt * page;
  residentBytes = pagesRes * page;
}

[[noreturn]] void childMain(int fd, const std::function<std::string()>& work, const ChildLimits& limits) {
  gResultFd = fd;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed benchmark takes its running child with it
  ::signal(SIGPIPE, SIG_IGN);
  if (limits.memoryMb > 0) {
    std::size_t virt = 0, res = 0;
    memoryNow(virt, res);
    const auto cap = static_cast<rlim_t>(virt + static_cast<std::size_t>(limits.memoryMb * 1024.0 * 1024.0));
    const rlimit rl{cap, cap};
    ::setrlimit(RLIMIT_AS, &rl);
  }
  std::set_new_handler(outOfMemoryHandler);
  int code = kExitOk;
  std::string out;
  try {
    out = "R" + work();
  } catch (const std::bad_alloc&) {
    out = "out of memory";
    code = kExitOutOfMemory;
  } catch (const std::exception& e) {
    out = std::string("E") + e.what();
    code = kExitError;
  } catch (...) {
    out = "Eunknown exception";
    code = kExitError;
  }
  writeAll(fd, out);
  ::close(fd);
  ::_exit(code);  // no atexit handlers, no stdio flush of the parent's buffers
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string signalName(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  if (abbrev) return std::string("SIG") + abbrev;
  return "signal " + std::to_string(sig);
}

ChildOutcome runInChild(const std::function<std::string()>& work, const ChildLimits& limits) {
  ChildOutcome outcome;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    outcome.message = std::string("pipe failed: ") + std::strerror(errno);
    return outcome;
  }
  std::size_t parentVirt = 0, parentRes = 0;
  memoryNow(parentVirt, parentRes);
  std::fflush(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    outcome.message = std::string("fork failed: ") + std::strerror(errno);
    return outcome;
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(fds[1], work, limits);
  }
  ::close(fds[1]);

  std::string data;
  bool timedOut = false;
  char buf[65536];
  for (;;) {
    int waitMs = -1;
    if (limits.wallSeconds > 0) {
      const double left = limits.wallSeconds - secondsSince(t0);
      if (left <= 0) {
        timedOut = true;
        break;
      }
      waitMs = static_cast<int>(left * 1000.0) + 1;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, waitMs);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue;  // re-check the deadline
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child closed its end or died
    data.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timedOut) ::kill(pid, SIGKILL);

  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  outcome.wallSeconds = secondsSince(t0);
  const double peak = static_cast<double>(usage.ru_maxrss) * 1024.0;  // ru_maxrss is in KiB
  outcome.peakRssMb = std::max(0.0, (peak - static_cast<double>(parentRes)) / (1024.0 * 1024.0));

  if (timedOut) {
    outcome.kind = ChildOutcome::Kind::Timeout;
    outcome.message = "killed after " + std::to_string(limits.wallSeconds) + " s wall-clock limit";
    return outcome;
  }
  if (WIFSIGNALED(status)) {
    outcome.kind = ChildOutcome::Kind::Crash;
    outcome.signal = WTERMSIG(status);
    outcome.message = signalName(outcome.signal);
    return outcome;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kExitOutOfMemory) {
    outcome.kind = ChildOutcome::Kind::OutOfMemory;
    outcome.message =
        "out of memory (max_memory " + std::to_string(static_cast<long>(limits.memoryMb)) + " MB)";
    return outcome;
  }
  if (code == kExitOk && !data.empty() && data[0] == 'R') {
    outcome.kind = ChildOutcome::Kind::Ok;
    outcome.payload = data.substr(1);
    return outcome;
  }
  outcome.kind = ChildOutcome::Kind::Error;
  outcome.message =
      !data.empty() && data[0] == 'E' ? data.substr(1) : "child exited with code " + std::to_string(code);
  return outcome;
}

ChildOutcome runInProcess(const std::function<std::string()>& work) {
  ChildOutcome outcome;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    outcome.payload = work();
    outcome.kind = ChildOutcome::Kind::Ok;
  } catch (const std::bad_alloc&) {
    outcome.kind = ChildOutcome::Kind::OutOfMemory;
    outcome.message = "out of memory";
  } catch (const std::exception& e) {
    outcome.kind = ChildOutcome::Kind::Error;
    outcome.message = e.what();
  }
  outcome.wallSeconds = secondsSince(t0);
  return outcome;
}

}  // namespace voxbench::bench
