// A command's output directory for one run: created if missing and locked
// (io/output_lock.h) for the life of the object. If the run fails before
// Keep(), a directory this object created is removed again when it holds
// nothing but lock files (*.lock, e.g. its own and its cache's), so a failed command leaves no
// empty directory.
//
//   OutputDirectory out;
//   if (!out.Open(FLAGS_out, &error)) return Fail(error);
//   ... write into it; on success:  out.Keep();
#pragma once

#include <string>

#include "io/output_lock.h"

namespace ssli {

class OutputDirectory {
 public:
  OutputDirectory() = default;
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;
  ~OutputDirectory();

  // False with "<dir>: ..." if it cannot be created or another process holds it.
  bool Open(const std::string& dir, std::string* error);
  void Keep() { keep_ = true; }

 private:
  std::string dir_;
  bool created_ = false;
  bool keep_ = false;
  io::OutputLock lock_;
};

}  // namespace ssli
