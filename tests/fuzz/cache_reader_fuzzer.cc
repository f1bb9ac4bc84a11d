// libFuzzer target: the dataset cache reader (io/dataset_cache.h), both as a
// whole file (header, metadata checksum, footer, record table, records) and
// as one record's payload (DecodeCachedScene, which the record checksums
// otherwise shield from a mutating fuzzer). The input's first byte picks
// the mode. The file goes through a memfd, so the real pread path is used.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/dataset_cache.h"

namespace {

void FuzzWholeFile(const uint8_t* data, size_t size) {
  const int fd = ::memfd_create("fuzz.cache", 0);
  if (fd < 0) std::abort();
  if (size > 0 && ::write(fd, data, size) != static_cast<ssize_t>(size)) std::abort();
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  {
    ssli::io::DatasetCacheReader reader;
    std::string error;
    if (reader.Open(path, &error)) {
      uint32_t digest;
      reader.ContentDigest(&digest, &error);
      for (int i = 0; i < reader.size(); ++i) {
        ssli::io::CachedScene scene;
        if (!reader.Read(i, &scene, &error) && error.empty()) std::abort();
      }
    } else if (error.empty()) {
      std::abort();
    }
  }
  ::close(fd);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  if (data[0] & 1) {
    FuzzWholeFile(data + 1, size - 1);
    return 0;
  }
  ssli::io::CachedScene scene;
  std::string error;
  const std::string_view payload(reinterpret_cast<const char*>(data + 1), size - 1);
  if (ssli::io::DecodeCachedScene(payload, &scene, &error)) {
    // An accepted record encodes back to the same bytes.
    std::string again;
    ssli::io::EncodeCachedScene(scene, &again);
    if (again != payload) std::abort();
  } else if (error.empty()) {
    std::abort();
  }
  return 0;
}
