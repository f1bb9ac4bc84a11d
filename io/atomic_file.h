// Atomic file replacement: write everything to "<path>.tmp.<pid>", fsync,
// then rename over `path`. A reader never sees a half-written file and a
// crash leaves the previous version intact (caches, checkpoints, reports).
//
//   std::string error;
//   if (!ssli::io::WriteFileAtomically(path, bytes, &error)) LOG(ERROR) << error;
#pragma once

#include <string>
#include <string_view>

namespace ssli::io {

bool WriteFileAtomically(const std::string& path, std::string_view contents, std::string* error);

// Reads a whole regular file (at most kMaxInputFileBytes, io/regular_file.h);
// false with "<path>: <reason>" on failure.
bool ReadFileToString(const std::string& path, std::string* contents, std::string* error);

// Temporary name used for `path` by this process (same directory, so the
// final rename stays on one file system).
std::string TemporaryPathFor(const std::string& path);

// Renames `from` over `to`, fsyncing the directory; false with a message.
bool CommitTemporaryFile(const std::string& from, const std::string& to, std::string* error);

}  // namespace ssli::io
