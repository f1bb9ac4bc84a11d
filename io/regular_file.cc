#include "io/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ssli::io {
namespace {

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

// Closes the descriptor on every return path.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string ByteLimitText(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 30) && bytes % (uint64_t{1} << 30) == 0)
    return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (uint64_t{1} << 20) && bytes % (uint64_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

FileReadStatus ReadRegularFile(const std::string& path, uint64_t max_bytes, std::string* contents,
                               std::string* error) {
  // O_NONBLOCK: opening a FIFO without a writer would otherwise block here.
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return FileReadStatus::kCannotOpen;
  }
  struct stat info;
  if (::fstat(fd.get(), &info) != 0) {
    *error = path + ": cannot stat: " + std::strerror(errno);
    return FileReadStatus::kReadError;
  }
  if (!S_ISREG(info.st_mode)) {
    *error = path + ": is " + FileKind(info.st_mode) + ", not a regular file";
    return FileReadStatus::kNotRegularFile;
  }
  const uint64_t size = static_cast<uint64_t>(info.st_size);
  const std::string over_limit = ", over the " + ByteLimitText(max_bytes) + " limit for this file";
  if (size > max_bytes) {
    *error = path + ": " + std::to_string(size) + " bytes" + over_limit;
    return FileReadStatus::kTooLarge;
  }
  // st_size is a hint (the file may grow while read): read to EOF, but never
  // keep more than max_bytes.
  std::string text(static_cast<size_t>(size) + 1, '\0');
  size_t used = 0;
  while (true) {
    if (used == text.size()) {
      if (used > max_bytes) {
        *error =
            path + ": grew past " + std::to_string(max_bytes) + " bytes while read" + over_limit;
        return FileReadStatus::kTooLarge;
      }
      text.resize(std::min<uint64_t>(2 * used, max_bytes + 1));
    }
    const ssize_t n = ::read(fd.get(), text.data() + used, text.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = path + ": read error: " + std::strerror(errno);
      return FileReadStatus::kReadError;
    }
    if (n == 0) break;
    used += static_cast<size_t>(n);
  }
  if (used > max_bytes) {
    *error = path + ": grew past " + std::to_string(max_bytes) + " bytes while read" + over_limit;
    return FileReadStatus::kTooLarge;
  }
  text.resize(used);
  *contents = std::move(text);
  return FileReadStatus::kOk;
}

}  // namespace ssli::io
