#include "io/atomic_directory.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "io/atomic_file.h"

namespace ssli::io {
namespace {

namespace fs = std::filesystem;

void SyncParentOf(const std::string& path) {
  std::string parent = fs::path(path).parent_path().string();
  if (parent.empty()) parent = ".";
  const int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

bool Fail(const std::string& staged, const std::string& message, std::string* error) {
  *error = message;
  std::error_code ec;
  fs::remove_all(staged, ec);
  return false;
}

}  // namespace

bool PublishDirectory(const std::string& staged, const std::string& dir, std::string* error) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir, ec))) {
    if (::rename(staged.c_str(), dir.c_str()) != 0)
      return Fail(staged,
                  dir + ": cannot rename the new directory into place: " + std::strerror(errno),
                  error);
    SyncParentOf(dir);
    return true;
  }
  if (!fs::is_directory(fs::symlink_status(dir, ec)))
    return Fail(staged, dir + ": exists and is not a directory", error);
  if (::renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS)
      return Fail(staged, dir + ": cannot swap in the new directory: " + std::strerror(errno),
                  error);
    const std::string aside = TemporaryPathFor(dir + ".old");
    if (::rename(dir.c_str(), aside.c_str()) != 0)
      return Fail(staged, dir + ": cannot move the old directory aside: " + std::strerror(errno),
                  error);
    if (::rename(staged.c_str(), dir.c_str()) != 0) {
      const std::string reason = std::strerror(errno);
      ::rename(aside.c_str(), dir.c_str());
      return Fail(staged, dir + ": cannot rename the new directory into place: " + reason, error);
    }
    SyncParentOf(dir);
    fs::remove_all(aside, ec);
    return true;
  }
  SyncParentOf(dir);
  fs::remove_all(staged, ec);  // the old tree
  return true;
}

}  // namespace ssli::io
