// Reading an input file whole, safely: only regular files, never more than a
// stated number of bytes. A FIFO named "x.csv" would block forever, a symlink
// to /dev/zero or a huge sparse file would exhaust memory; each is refused
// with a message that names the path and the limit, before any allocation.
//
//   std::string text, error;
//   if (ssli::io::ReadRegularFile(path, ssli::kMaxSceneCsvBytes, &text, &error) !=
//       ssli::io::FileReadStatus::kOk) { ...skip, report error... }
#pragma once

#include <cstdint>
#include <string>

namespace ssli::io {

// A real Argoverse scene CSV is ~100 KB; 16 MiB leaves 160x headroom.
inline constexpr uint64_t kMaxSceneCsvBytes = uint64_t{16} << 20;
// Maps, checkpoints, predictions and JSON files (a checkpoint of the full
// model with Adam moments is ~25 MB, a 3,000-scene predictions.csv ~300 MB).
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{4} << 30;

enum class FileReadStatus {
  kOk,
  kCannotOpen,      // missing, permission denied, ...
  kNotRegularFile,  // directory, FIFO, device, socket (symlinks are followed)
  kTooLarge,        // more than max_bytes
  kReadError,
};

// Reads all of `path` into *contents. On failure *contents is unchanged and
// *error is "<path>: <problem>", e.g. "d/z.csv: is a character device, not
// a regular file" or "d/big.csv: 3221225472 bytes, over the 16 MiB limit".
// Never blocks on a FIFO (opened non-blocking, refused after fstat).
FileReadStatus ReadRegularFile(const std::string& path, uint64_t max_bytes, std::string* contents,
                               std::string* error);

// "16 MiB", "4 GiB", "1000 bytes": a limit as messages state it.
std::string ByteLimitText(uint64_t bytes);

}  // namespace ssli::io
