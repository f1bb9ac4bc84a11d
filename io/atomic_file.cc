#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/regular_file.h"

namespace ssli::io {

std::string TemporaryPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

bool CommitTemporaryFile(const std::string& from, const std::string& to, std::string* error) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    *error = to + ": cannot rename temporary file: " + std::strerror(errno);
    std::remove(from.c_str());
    return false;
  }
  // Make the rename itself durable.
  std::string dir = std::filesystem::path(to).parent_path().string();
  if (dir.empty()) dir = ".";
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  return true;
}

bool WriteFileAtomically(const std::string& path, std::string_view contents, std::string* error) {
  const std::string tmp = TemporaryPathFor(path);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    *error = path + ": cannot create temporary file: " + std::strerror(errno);
    return false;
  }
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = path + ": write failed: " + std::strerror(errno);
      ::close(fd);
      std::remove(tmp.c_str());
      return false;
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    *error = path + ": cannot flush: " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return CommitTemporaryFile(tmp, path, error);
}

bool ReadFileToString(const std::string& path, std::string* contents, std::string* error) {
  return ReadRegularFile(path, kMaxInputFileBytes, contents, error) == FileReadStatus::kOk;
}

}  // namespace ssli::io
