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

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <string>
#include <vector>

namespace voxbench::bench {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 3;
constexpr int kExitOutOfMemory = 4;

int gResultFd = -1;  // the child's write end, for the new-handler
volatile std::sig_atomic_t gStop = 0;
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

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

// A "VmHWM:" or "VmRSS:" line of /proc/self/status, KiB (0 if absent).
long statusKb(const char* key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(status, line)) {
    if (line.compare(0, n, key) == 0) return std::strtol(line.c_str() + n, nullptr, 10);
  }
  return 0;
}

[[noreturn]] void childMain(int fd, const std::function<std::string()>& work, const ChildLimits& limits) {
  gResultFd = fd;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed benchmark takes its running child with it
  ::signal(SIGPIPE, SIG_IGN);
  for (int sig : kStopSignals) ::signal(sig, SIG_DFL);
  if (limits.memoryMb > 0) {
    std::size_t virt = 0, res = 0;
    memoryNow(virt, res);
    const auto cap = static_cast<rlim_t>(virt + static_cast<std::size_t>(limits.memoryMb * 1024.0 * 1024.0));
    const rlimit rl{cap, cap};
    ::setrlimit(RLIMIT_AS, &rl);
  }
  std::set_new_handler(outOfMemoryHandler);
  // The resident set the work starts from, for the memory of a run that dies.
  const RunMemory memory;
  writeAll(fd, "B" + std::to_string(memory.startKb()) + "\n");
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

constexpr std::size_t kMaxStderr = 16384;  // of a child's stderr, kept with its run

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string stderrSummary(const std::string& text) {
  // glibc: "prog: /path/File.cpp:107: void f(): Assertion `x' failed."
  const auto at = text.find(": Assertion `");
  if (at != std::string::npos) {
    const auto lineStart = text.rfind('\n', at);
    const std::string line = text.substr(lineStart == std::string::npos ? 0 : lineStart + 1,
                                         at - (lineStart == std::string::npos ? 0 : lineStart + 1));
    // The "file:line" field: the last ": "-separated field with a ':' and digits after it.
    std::size_t end = line.size();
    while (end != std::string::npos && end > 0) {
      const auto sep = line.rfind(": ", end - 1);
      const std::string field =
          line.substr(sep == std::string::npos ? 0 : sep + 2, end - (sep == std::string::npos ? 0 : sep + 2));
      const auto colon = field.rfind(':');
      if (colon != std::string::npos && colon + 1 < field.size() &&
          field.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
        const auto slash = field.rfind('/', colon);
        return field.substr(slash == std::string::npos ? 0 : slash + 1) + " assertion";
      }
      if (sep == std::string::npos) break;
      end = sep;
    }
    return "assertion";
  }
  // Otherwise the last non-empty line, short.
  std::size_t end = text.find_last_not_of(" \n\r\t");
  if (end == std::string::npos) return "";
  const auto start = text.rfind('\n', end);
  std::string last = text.substr(start == std::string::npos ? 0 : start + 1,
                                 end + 1 - (start == std::string::npos ? 0 : start + 1));
  if (last.size() > 120) last = last.substr(0, 117) + "...";
  return last;
}

void requestStop() noexcept {
  gStop = 1;
}

bool stopRequested() noexcept {
  return gStop != 0;
}

void stopOnTerminationSignals() {
  struct sigaction sa {};
  // A second signal ends the process at once (the default action), e.g. a second Ctrl-C.
  sa.sa_handler = [](int sig) {
    if (stopRequested()) {
      ::signal(sig, SIG_DFL);
      ::raise(sig);
    }
    requestStop();
  };
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART
  for (int sig : kStopSignals) ::sigaction(sig, &sa, nullptr);
}

RunMemory::RunMemory() {
  {
    std::ofstream reset("/proc/self/clear_refs");
    reset << "5";  // resets VmHWM (the peak) to the current resident set
  }
  startKb_ = statusKb("VmRSS:");
}

double RunMemory::usedMb() const {
  return std::max(0.0, static_cast<double>(statusKb("VmHWM:") - startKb_) / 1024.0);
}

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
    if (c.err >= 0) ::close(c.err);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

bool ChildPool::start(int id, const std::function<std::string()>& work, const ChildLimits& limits,
                      const std::vector<int>& cpus, std::string& error) {
  assert(children_.count(id) == 0);
  int fds[2], err[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    error = std::string("pipe failed: ") + std::strerror(errno);
    return false;
  }
  if (::pipe2(err, O_CLOEXEC) != 0) {
    error = std::string("pipe failed: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return false;
  }
  Child c;
  std::fflush(nullptr);
  c.t0 = std::chrono::steady_clock::now();
  c.limits = limits;
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {fds[0], fds[1], err[0], err[1]}) ::close(fd);
    error = std::string("fork failed: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    ::close(err[0]);
    ::dup2(err[1], STDERR_FILENO);  // the parent keeps it with the run (assertion texts, OMPL errors)
    ::close(err[1]);
    if (!cpus.empty()) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (int cpu : cpus) CPU_SET(cpu, &set);
      ::sched_setaffinity(0, sizeof set, &set);
    }
    childMain(fds[1], work, limits);
  }
  ::close(fds[1]);
  ::close(err[1]);
  c.pid = pid;
  c.fd = fds[0];
  c.err = err[0];
  children_.emplace(id, std::move(c));
  return true;
}

namespace {
void appendStderr(std::string& text, const char* buf, ssize_t n) {
  const auto room = kMaxStderr - std::min(kMaxStderr, text.size());
  text.append(buf, std::min(room, static_cast<std::size_t>(n)));
}
}  // namespace

ChildOutcome ChildPool::finish(Child& c, bool timedOut, bool stopped) {
  ChildOutcome outcome;
  outcome.stderrText = std::move(c.stderrText);
  char buf[65536];
  // What the child wrote to stderr just before it ended.
  if (c.err >= 0) {
    ::fcntl(c.err, F_SETFL, O_NONBLOCK);
    for (ssize_t n; (n = ::read(c.err, buf, sizeof buf)) > 0;) appendStderr(outcome.stderrText, buf, n);
    ::close(c.err);
    c.err = -1;
  }
  ::close(c.fd);
  if (timedOut || stopped) ::kill(c.pid, SIGKILL);
  int status = 0;
  rusage usage{};
  while (::wait4(c.pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  outcome.wallSeconds = secondsSince(c.t0);
  std::string& data = c.data;
  if (!data.empty() && data[0] == 'B') {
    const auto eol = data.find('\n');
    const long startKb = std::strtol(data.c_str() + 1, nullptr, 10);
    // ru_maxrss (KiB) is the child's peak since RunMemory reset it.
    outcome.usedMb = std::max(0.0, static_cast<double>(usage.ru_maxrss - startKb) / 1024.0);
    data.erase(0, eol == std::string::npos ? data.size() : eol + 1);
  }
  if (stopped) {
    outcome.kind = ChildOutcome::Kind::Stopped;
    outcome.message = "stopped";
    return outcome;
  }
  if (timedOut) {
    outcome.kind = ChildOutcome::Kind::Timeout;
    outcome.message = "killed after " + std::to_string(c.limits.wallSeconds) + " s wall-clock limit";
    return outcome;
  }
  if (WIFSIGNALED(status)) {
    outcome.kind = ChildOutcome::Kind::Crash;
    outcome.signal = WTERMSIG(status);
    outcome.message = signalName(outcome.signal);
    if (const std::string why = stderrSummary(outcome.stderrText); !why.empty())
      outcome.message += ": " + why;
    return outcome;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kExitOutOfMemory) {
    outcome.kind = ChildOutcome::Kind::OutOfMemory;
    outcome.message =
        "out of memory (max_memory " + std::to_string(static_cast<long>(c.limits.memoryMb)) + " MB)";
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

std::pair<int, ChildOutcome> ChildPool::next() {
  assert(!children_.empty());
  std::vector<pollfd> polls;
  std::vector<int> ids;
  char buf[65536];
  auto done = [this](int id, bool timedOut, bool stopped) {
    Child c = std::move(children_.at(id));
    children_.erase(id);
    return std::pair<int, ChildOutcome>{id, finish(c, timedOut, stopped)};
  };
  for (;;) {
    if (stopRequested()) return done(children_.begin()->first, false, true);
    // The nearest deadline bounds the wait; a child past its deadline is killed and reported.
    polls.clear();
    ids.clear();
    int waitMs = 100;  // at most: a stop request is seen within this
    for (auto& [id, c] : children_) {
      if (c.limits.wallSeconds > 0) {
        const double left = c.limits.wallSeconds - secondsSince(c.t0);
        if (left <= 0) return done(id, true, false);
        waitMs = std::min(waitMs, static_cast<int>(left * 1000.0) + 1);
      }
      polls.push_back({c.fd, POLLIN, 0});
      ids.push_back(id);
      polls.push_back({c.err, POLLIN, 0});  // a negative descriptor (closed) is ignored
      ids.push_back(id);
    }
    const int r = ::poll(polls.data(), polls.size(), waitMs);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;  // re-check the deadlines and the stop request
    for (std::size_t k = 0; k < polls.size(); ++k) {
      if ((polls[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      Child& c = children_.at(ids[k]);
      if (k % 2 == 1) {  // stderr
        const ssize_t n = ::read(c.err, buf, sizeof buf);
        if (n > 0) {
          appendStderr(c.stderrText, buf, n);
        } else if (n == 0 || errno != EINTR) {
          ::close(c.err);
          c.err = -1;
        }
        continue;
      }
      const ssize_t n = ::read(c.fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        c.data.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      return done(ids[k], false, false);  // EOF: the child closed its end or died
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
