#pragma once
// voxbench::bench::WriterLock: one writer per results database.
//
// An exclusive flock(2) on `DB.lock` beside the database, holding the writer's pid, host and
// start time. It is taken before the database is read, written or (--force) deleted, and held
// until the writer ends; the kernel releases it when the process dies, however it dies, so a
// killed run never leaves a database locked. Readers (export, figures, replay) take no lock.
#include <filesystem>
#include <string>

#include "voxbench/core/error.hpp"

namespace voxbench::bench {

class WriterLock {
 public:
  /// Takes the lock of database `db` without waiting. Fails, naming the holder ("DB is being
  /// written by pid N on HOST since T"), when another writer holds it.
  [[nodiscard]] static core::Result<WriterLock> acquire(const std::filesystem::path& db);

  WriterLock(WriterLock&&) noexcept;
  WriterLock& operator=(WriterLock&&) noexcept;
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  ~WriterLock();

  /// `DB.lock` for database `db`.
  [[nodiscard]] static std::filesystem::path lockPath(const std::filesystem::path& db);

 private:
  WriterLock(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  void release() noexcept;
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace voxbench::bench
