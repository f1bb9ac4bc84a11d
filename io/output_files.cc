#include "io/output_files.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace ssli::io {

bool CheckWritableFilePath(const std::string& path, std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) {
    *error = "empty output path";
    return false;
  }
  if (fs::is_directory(path, ec)) {
    *error = path + ": is a directory, expected a file path";
    return false;
  }
  std::string dir = fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) {
    *error = path + ": directory " + dir + " does not exist";
    return false;
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    *error = path + ": directory " + dir + " is not writable: " + std::strerror(errno);
    return false;
  }
  return true;
}

namespace {

// Removes the entries of `dir` named "<stem>.tmp.<pid>" of dead processes
// whose stem is `stem` (any stem when empty).
int RemoveDeadTemporaries(const std::filesystem::path& dir, const std::string& stem) {
  namespace fs = std::filesystem;
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t mark = name.rfind(".tmp.");
    if (mark == std::string::npos || mark == 0) continue;
    if (!stem.empty() && name.compare(0, mark, stem) != 0) continue;
    if (!stem.empty() && mark != stem.size()) continue;
    const std::string digits = name.substr(mark + 5);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to signal)
    std::error_code remove_error;
    if (fs::remove_all(it->path(), remove_error) > 0) ++removed;  // a file or a staged directory
  }
  return removed;
}

}  // namespace

int RemoveStaleTemporaryFiles(const std::string& path) {
  const std::filesystem::path target(path);
  std::filesystem::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  return RemoveDeadTemporaries(dir, target.filename().string());
}

int RemoveStaleTemporariesIn(const std::string& dir) {
  return RemoveDeadTemporaries(dir.empty() ? "." : dir, "");
}

}  // namespace ssli::io
