#include "voxbench/bench/isolate.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <vector>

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

std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (::sched_getaffinity(0, sizeof set, &set) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
    }
  }
  if (cpus.empty()) cpus.push_back(0);
  return cpus;
}

ChildPool::~ChildPool() {
  for (auto& [id, c] : children_) {
    ::kill(c.pid, SIGKILL);
    ::close(c.fd);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

bool ChildPool::start(int id, const std::function<std::string()>& work, const ChildLimits& limits,
                      const std::vector<int>& cpus, std::string& error) {
  assert(children_.count(id) == 0);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    error = std::string("pipe failed: ") + std::strerror(errno);
    return false;
  }
  Child c;
  std::size_t parentVirt = 0;
  memoryNow(parentVirt, c.parentResident);
  std::fflush(nullptr);
  c.t0 = std::chrono::steady_clock::now();
  c.limits = limits;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    error = std::string("fork failed: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    if (!cpus.empty()) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (int cpu : cpus) CPU_SET(cpu, &set);
      ::sched_setaffinity(0, sizeof set, &set);
    }
    childMain(fds[1], work, limits);
  }
  ::close(fds[1]);
  c.pid = pid;
  c.fd = fds[0];
  children_.emplace(id, std::move(c));
  return true;
}

namespace {
// How a child that has closed its pipe (or was killed at its limit) ended.
ChildOutcome reap(pid_t pid, bool timedOut, const ChildLimits& limits,
                  std::chrono::steady_clock::time_point t0, std::size_t parentResident, std::string& data) {
  ChildOutcome outcome;
  if (timedOut) ::kill(pid, SIGKILL);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  outcome.wallSeconds = secondsSince(t0);
  const double peak = static_cast<double>(usage.ru_maxrss) * 1024.0;  // ru_maxrss is in KiB
  outcome.peakRssMb = std::max(0.0, (peak - static_cast<double>(parentResident)) / (1024.0 * 1024.0));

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
}  // namespace

std::pair<int, ChildOutcome> ChildPool::next() {
  assert(!children_.empty());
  std::vector<pollfd> polls;
  std::vector<int> ids;
  char buf[65536];
  for (;;) {
    // The nearest deadline bounds the wait; a child past its deadline is killed and reported.
    polls.clear();
    ids.clear();
    int waitMs = -1;
    for (auto& [id, c] : children_) {
      if (c.limits.wallSeconds > 0) {
        const double left = c.limits.wallSeconds - secondsSince(c.t0);
        if (left <= 0) {
          const int doneId = id;
          ::close(c.fd);
          Child done = std::move(c);
          children_.erase(doneId);
          return {doneId, reap(done.pid, true, done.limits, done.t0, done.parentResident, done.data)};
        }
        const int ms = static_cast<int>(left * 1000.0) + 1;
        waitMs = waitMs < 0 ? ms : std::min(waitMs, ms);
      }
      polls.push_back({c.fd, POLLIN, 0});
      ids.push_back(id);
    }
    const int r = ::poll(polls.data(), polls.size(), waitMs);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;  // re-check the deadlines
    for (std::size_t k = 0; k < polls.size(); ++k) {
      if (polls[k].revents == 0) continue;
      Child& c = children_.at(ids[k]);
      const ssize_t n = ::read(c.fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        c.data.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      // EOF: the child closed its end or died.
      ::close(c.fd);
      Child done = std::move(c);
      const int id = ids[k];
      children_.erase(id);
      return {id, reap(done.pid, false, done.limits, done.t0, done.parentResident, done.data)};
    }
  }
}

ChildOutcome runInChild(const std::function<std::string()>& work, const ChildLimits& limits) {
  ChildPool pool;
  std::string error;
  if (!pool.start(0, work, limits, {}, error)) {
    ChildOutcome outcome;
    outcome.message = error;
    return outcome;
  }
  return pool.next().second;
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
