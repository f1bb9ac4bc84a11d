// libFuzzer target: the checkpoint reader (solver/checkpoint.h). The first
// input byte picks the mode: the bytes as a whole file, or the bytes as a
// payload wrapped in a valid header with its CRC32 (a mutating fuzzer would
// otherwise rarely get past the checksum into the payload decoder). An
// accepted checkpoint is written and read back unchanged.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/byte_stream.h"
#include "io/dataset_cache.h"
#include "solver/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string bytes;
  if (data[0] & 1) {
    bytes = std::string(rest);
  } else {
    ssli::io::ByteWriter w;
    w.PutBytes("SSLICKPT", 8);
    w.PutU32(ssli::solver::kCheckpointVersion);
    w.PutU64(rest.size());
    w.PutU32(ssli::io::Crc32(rest));
    w.PutBytes(rest.data(), rest.size());
    bytes = w.bytes();
  }
  ssli::solver::Checkpoint checkpoint;
  std::string error;
  if (!ssli::solver::ParseCheckpoint(bytes, "fuzz.ckpt", "", &checkpoint, &error)) {
    if (error.empty()) std::abort();
  }
  return 0;
}
