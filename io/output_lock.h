// An exclusive lock on one output (a cache file or a run directory), held
// for the life of the object: a second ssli process writing the same output
// fails at once with a clear message instead of interleaving two runs.
//
// The lock is flock(2) on a side file, "<file>.lock" for a file output and
// "<dir>/.ssli.lock" for a directory, so it is released by the kernel when
// the process dies (kill -9 included) and never needs cleaning up; the side
// file stays (removing it would race with a process about to lock it). The
// holder's pid is written into it for the message. Advisory: it guards ssli
// against ssli, not against other programs.
//
//   ssli::io::OutputLock lock;
//   if (!lock.Acquire(run_dir, ssli::io::OutputKind::kDirectory, &error)) return Fail(error);
#pragma once

#include <string>

namespace ssli::io {

enum class OutputKind { kFile, kDirectory };

class OutputLock {
 public:
  OutputLock() = default;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

  // Locks `path` (which need not exist yet; a directory's parent, or the
  // directory itself, must). False with "<path>: ..." if another process
  // holds the lock ("in use by another ssli process (pid N)") or the lock
  // file cannot be created.
  bool Acquire(const std::string& path, OutputKind kind, std::string* error);

  // The side file for `path` (e.g. to ignore it when checking a directory).
  static std::string LockFilePath(const std::string& path, OutputKind kind);
  static constexpr const char* kDirectoryLockName = ".ssli.lock";

 private:
  int fd_ = -1;
};

}  // namespace ssli::io
