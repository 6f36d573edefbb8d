#include "voxbench/bench/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace voxbench::bench {
namespace {

std::string holderText(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  buf[n] = '\0';
  std::string text(buf);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string describeSelf() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown");
  const std::time_t t = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return "pid " + std::to_string(::getpid()) + " on " + host + " since " + when + "\n";
}

}  // namespace

std::filesystem::path WriterLock::lockPath(const std::filesystem::path& db) {
  return std::filesystem::path(db.string() + ".lock");
}

core::Result<WriterLock> WriterLock::acquire(const std::filesystem::path& db) {
  const std::filesystem::path path = lockPath(db);
  // A holder removes its lock file when it ends; a file locked after that removal is not the
  // one at `path` any more, so lock again until the locked file is the one the path names.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      return core::Error{db.string() + ": cannot create the writer lock " + path.string() + ": " +
                         std::strerror(errno)};
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      std::string holder = err == EWOULDBLOCK ? holderText(fd) : "";
      // The holder writes who it is just after it locks: give it a moment to do so.
      for (int wait = 0; err == EWOULDBLOCK && holder.empty() && wait < 50; ++wait) {
        ::usleep(10000);
        holder = holderText(fd);
      }
      ::close(fd);
      if (err != EWOULDBLOCK) {
        return core::Error{db.string() + ": cannot lock " + path.string() + ": " + std::strerror(err)};
      }
      if (holder.empty()) holder = "another process";
      return core::Error{db.string() + " is being written by " + holder +
                         "; wait for it to finish or stop it (its lock: " + path.string() + ")"};
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) != 0 || ::stat(path.c_str(), &named) != 0 || held.st_ino != named.st_ino ||
        held.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    const std::string me = describeSelf();
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
      const int err = errno;
      ::unlink(path.c_str());
      ::close(fd);
      return core::Error{db.string() + ": cannot write the writer lock " + path.string() + ": " +
                         std::strerror(err)};
    }
    return WriterLock(fd, path);
  }
  return core::Error{db.string() + ": cannot take the writer lock " + path.string() +
                     ": it keeps being replaced"};
}

WriterLock::WriterLock(WriterLock&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) {
  o.fd_ = -1;
}

WriterLock& WriterLock::operator=(WriterLock&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}

WriterLock::~WriterLock() {
  release();
}

void WriterLock::release() noexcept {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still locked: a waiting writer then sees a new file
  ::close(fd_);
  fd_ = -1;
}

}  // namespace voxbench::bench
