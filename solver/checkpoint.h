// Training checkpoints: parameters, the Adam state (moments, counters, RNG,
// the epoch's sample order) and the run's options, in a versioned binary
// file with a CRC32, written atomically (io/atomic_file.h: a crash leaves
// the previous checkpoint intact).
//
// Layout (little-endian):
//   "SSLICKPT" | u32 version | u64 payload size | u32 crc32(payload) | payload
//   payload: string architecture | string options_json | f64 best_score |
//            floats parameters | floats m | floats v | u8 initialized |
//            i64 iteration | i64 adam_step | i32 epoch | i64 batch_in_epoch |
//            i64s order | u64 rng[4] | i32 consecutive_nonfinite |
//            i64 total_nonfinite | f64 epoch_loss_sum | i64 epoch_accepted
//   (floats / i64s: u64 count, then the values; strings: u64 size, bytes)
// The architecture string is a fingerprint of the model (its config and
// parameter layout); ReadCheckpoint rejects a checkpoint written for another
// one with both fingerprints in the message. Values are stored bit for bit,
// so a resumed run continues exactly.
//
//   Checkpoint c{.architecture = fingerprint, .options_json = AdamOptionsToJson(options),
//                .parameters = params, .state = state};
//   if (!WriteCheckpoint(run_dir + "/last.ckpt", c, &error)) ...
//   if (!ReadCheckpoint(run_dir + "/last.ckpt", fingerprint, &c, &error)) LOG(ERROR) << error;
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "solver/adam_state.h"

namespace ssli::solver {

inline constexpr uint32_t kCheckpointVersion = 1;

struct Checkpoint {
  std::string architecture;  // fingerprint of the model the parameters belong to
  std::string options_json;  // the run's options (AdamOptionsToJson, or the trainer's)
  // The best score seen so far (CheckpointCallback: lower is better).
  double best_score = std::numeric_limits<double>::infinity();
  std::vector<float> parameters;
  AdamState state;
};

// Writes atomically; false with "<path>: <reason>" (the previous file, if
// any, is untouched).
bool WriteCheckpoint(const std::string& path, const Checkpoint& checkpoint, std::string* error);

// Reads and verifies magic, version, size, checksum and the architecture
// (an empty expected_architecture accepts any); false with "<path>: <reason>"
// for a missing, truncated, corrupted, foreign or wrong-architecture file,
// leaving *checkpoint unspecified.
bool ReadCheckpoint(const std::string& path, const std::string& expected_architecture,
                    Checkpoint* checkpoint, std::string* error);

// The same for the file's bytes in memory; `display_path` names it in messages.
bool ParseCheckpoint(std::string_view bytes, const std::string& display_path,
                     const std::string& expected_architecture, Checkpoint* checkpoint,
                     std::string* error);

}  // namespace ssli::solver
