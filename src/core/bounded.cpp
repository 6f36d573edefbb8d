#include "voxbench/core/bounded.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <new>

#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define VOXBENCH_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VOXBENCH_ASAN 1
#endif
#endif

namespace voxbench::core {
namespace {

constexpr int kOutOfMemory = 3;
constexpr int kParentGone = 4;

// The bytes of address space this process maps now (/proc/self/statm's first field), or 0.
std::size_t mappedBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

[[noreturn]] void childMain(const std::function<void()>& work, const Bounds& bounds, pid_t parent) {
  // Tied to the caller: a killed caller takes the child with it, the caller's signal handlers
  // and files (a writer's lock among them) are not the child's, and a crash dumps no core.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(kParentGone);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGALRM}) ::signal(sig, SIG_DFL);
  ::close_range(3, ~0U, 0);
  const rlimit noCore{0, 0};
  ::setrlimit(RLIMIT_CORE, &noCore);
#ifndef VOXBENCH_ASAN
  // AddressSanitizer reserves terabytes of shadow memory: an address-space limit would stop it
  // at once, so under it only the time limit holds.
  if (const std::size_t now = mappedBytes(); now > 0) {
    const rlimit limit{now + bounds.extraMemoryBytes, now + bounds.extraMemoryBytes};
    ::setrlimit(RLIMIT_AS, &limit);
  }
#else
  (void)bounds;
#endif
  int code = 0;
  try {
    work();
  } catch (const std::bad_alloc&) {
    code = kOutOfMemory;
  } catch (...) {
  }
  ::_exit(code);  // no atexit handlers, no buffered output of the parent's written twice
}

// Waits for the child up to `ms`: true if it ended (status filled).
bool waitFor(pid_t pid, std::chrono::milliseconds ms, int& status) {
  const auto deadline = std::chrono::steady_clock::now() + ms;
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      status = -1;  // the child is no longer ours to wait for: its ending is unknown
      break;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      if (pidfd >= 0) ::close(pidfd);
      return false;
    }
    if (pidfd >= 0) {
      pollfd p{pidfd, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(left.count()));
    } else {
      ::usleep(1000);
    }
  }
  if (pidfd >= 0) ::close(pidfd);
  return true;
}

}  // namespace

BoundedEnd runBounded(const std::function<void()>& work, const Bounds& bounds) {
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    try {
      work();
    } catch (...) {
    }
    return BoundedEnd::Finished;
  }
  if (pid == 0) childMain(work, bounds, parent);
  int status = 0;
  if (!waitFor(pid, bounds.time, status)) {
    ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return BoundedEnd::TimedOut;
  }
  if (status == -1 || WIFSIGNALED(status)) return BoundedEnd::Crashed;
  if (WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemory) return BoundedEnd::OutOfMemory;
  return BoundedEnd::Finished;
}

}  // namespace voxbench::core
