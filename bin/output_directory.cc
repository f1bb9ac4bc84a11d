#include "bin/output_directory.h"

#include <filesystem>
#include <vector>

namespace ssli {

OutputDirectory::~OutputDirectory() {
  if (keep_ || !created_) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> lock_files;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    if (entry.path().extension() != ".lock") return;  // the run wrote something: keep
    lock_files.push_back(entry.path());
  }
  for (const fs::path& lock_file : lock_files) fs::remove(lock_file, ec);
  fs::remove(dir_, ec);
}

bool OutputDirectory::Open(const std::string& dir, std::string* error) {
  dir_ = dir;
  std::error_code ec;
  created_ = std::filesystem::create_directories(dir, ec);
  if (ec) {
    *error = dir + ": cannot create directory: " + ec.message();
    return false;
  }
  return lock_.Acquire(dir, io::OutputKind::kDirectory, error);
}

}  // namespace ssli
