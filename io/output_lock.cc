#include "io/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <glog/logging.h>

namespace ssli::io {

std::string OutputLock::LockFilePath(const std::string& path, OutputKind kind) {
  return kind == OutputKind::kDirectory ? path + "/" + kDirectoryLockName : path + ".lock";
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

bool OutputLock::Acquire(const std::string& path, OutputKind kind, std::string* error) {
  CHECK_LT(fd_, 0) << "OutputLock acquired twice";
  const std::string lock_path = LockFilePath(path, kind);
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = path + ": cannot create lock file " + lock_path + ": " + std::strerror(errno);
    return false;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int lock_errno = errno;
    char holder[32] = {};
    const ssize_t n = ::pread(fd, holder, sizeof(holder) - 1, 0);
    std::string pid(holder, n > 0 ? static_cast<size_t>(n) : 0);
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == '\0')) pid.pop_back();
    ::close(fd);
    if (lock_errno == EWOULDBLOCK) {
      *error = path + ": in use by another ssli process" +
               (pid.empty() ? std::string() : " (pid " + pid + ")") +
               "; wait for it to finish or choose another output";
    } else {
      *error = path + ": cannot lock " + lock_path + ": " + std::strerror(lock_errno);
    }
    return false;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  const bool recorded = ::ftruncate(fd, 0) == 0 &&
                        ::pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
  (void)recorded;  // best effort: without the pid only a rival's message is less specific
  fd_ = fd;
  return true;
}

}  // namespace ssli::io
