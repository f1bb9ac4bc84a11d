#include "solver/checkpoint.h"

#include <cstring>

#include "io/atomic_file.h"
#include "io/byte_stream.h"
#include "io/dataset_cache.h"
#include "io/echo_text.h"
#include "io/output_files.h"

namespace ssli::solver {
namespace {

constexpr char kMagic[8] = {'S', 'S', 'L', 'I', 'C', 'K', 'P', 'T'};
constexpr size_t kHeaderBytes = 8 + 4 + 8 + 4;

template <typename T>
void PutArray(const std::vector<T>& v, io::ByteWriter* w) {
  w->PutU64(v.size());
  w->PutBytes(v.data(), v.size() * sizeof(T));
}

template <typename T>
bool GetArray(io::ByteReader* r, std::vector<T>* v) {
  uint64_t n;
  if (!r->GetU64(&n) || n > r->remaining() / sizeof(T)) return false;
  v->resize(n);
  return r->GetBytes(v->data(), n * sizeof(T));
}

void EncodePayload(const Checkpoint& c, io::ByteWriter* w) {
  const AdamState& s = c.state;
  w->PutString(c.architecture);
  w->PutString(c.options_json);
  w->PutF64(c.best_score);
  PutArray(c.parameters, w);
  PutArray(s.first_moment, w);
  PutArray(s.second_moment, w);
  w->PutU8(s.initialized ? 1 : 0);
  w->PutPod<int64_t>(s.iteration);
  w->PutPod<int64_t>(s.adam_step);
  w->PutPod<int32_t>(s.epoch);
  w->PutPod<int64_t>(s.batch_in_epoch);
  PutArray(s.order, w);
  w->PutBytes(s.rng.data(), sizeof(s.rng));
  w->PutPod<int32_t>(s.consecutive_nonfinite);
  w->PutPod<int64_t>(s.total_nonfinite);
  w->PutF64(s.epoch_loss_sum);
  w->PutPod<int64_t>(s.epoch_accepted);
}

bool DecodePayload(io::ByteReader* r, Checkpoint* c) {
  AdamState& s = c->state;
  uint8_t initialized;
  int32_t epoch, consecutive;
  bool ok = r->GetString(&c->architecture) && r->GetString(&c->options_json) &&
            r->GetF64(&c->best_score) && GetArray(r, &c->parameters) &&
            GetArray(r, &s.first_moment) && GetArray(r, &s.second_moment) &&
            r->GetU8(&initialized) && r->GetPod(&s.iteration) && r->GetPod(&s.adam_step) &&
            r->GetPod(&epoch) && r->GetPod(&s.batch_in_epoch) && GetArray(r, &s.order);
  ok = ok && r->GetBytes(s.rng.data(), sizeof(s.rng)) && r->GetPod(&consecutive) &&
       r->GetPod(&s.total_nonfinite) && r->GetF64(&s.epoch_loss_sum) &&
       r->GetPod(&s.epoch_accepted);
  if (!ok) return false;
  s.initialized = initialized != 0;
  s.epoch = epoch;
  s.consecutive_nonfinite = consecutive;
  return true;
}

}  // namespace

bool WriteCheckpoint(const std::string& path, const Checkpoint& checkpoint, std::string* error) {
  io::ByteWriter payload;
  EncodePayload(checkpoint, &payload);
  io::ByteWriter file;
  file.PutBytes(kMagic, sizeof(kMagic));
  file.PutU32(kCheckpointVersion);
  file.PutU64(payload.bytes().size());
  file.PutU32(io::Crc32(payload.bytes()));
  file.PutBytes(payload.bytes().data(), payload.bytes().size());
  io::RemoveStaleTemporaryFiles(path);  // a checkpoint's temporary is as big as the model
  return io::WriteFileAtomically(path, file.bytes(), error);
}

bool ReadCheckpoint(const std::string& path, const std::string& expected_architecture,
                    Checkpoint* checkpoint, std::string* error) {
  std::string bytes;
  if (!io::ReadFileToString(path, &bytes, error)) return false;
  return ParseCheckpoint(bytes, path, expected_architecture, checkpoint, error);
}

bool ParseCheckpoint(std::string_view bytes, const std::string& path,
                     const std::string& expected_architecture, Checkpoint* checkpoint,
                     std::string* error) {
  auto fail = [&](const std::string& reason) {
    *error = path + ": " + reason;
    return false;
  };
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return fail("not an ssli checkpoint (bad magic)");
  }
  if (bytes.size() < kHeaderBytes) {
    return fail("truncated checkpoint header (" + std::to_string(bytes.size()) + " bytes)");
  }
  io::ByteReader header(bytes.substr(sizeof(kMagic)));
  uint32_t version, crc;
  uint64_t size;
  header.GetU32(&version);
  header.GetU64(&size);
  header.GetU32(&crc);
  if (version != kCheckpointVersion) {
    return fail("checkpoint format version " + std::to_string(version) +
                " is not supported (this build reads version " +
                std::to_string(kCheckpointVersion) + ")");
  }
  if (bytes.size() - kHeaderBytes != size) {
    return fail("checkpoint is " +
                std::string(bytes.size() - kHeaderBytes < size ? "truncated" : "too long") +
                ": header says " + std::to_string(size) + " payload bytes, file has " +
                std::to_string(bytes.size() - kHeaderBytes));
  }
  const std::string_view payload = bytes.substr(kHeaderBytes);
  if (io::Crc32(payload) != crc) return fail("checkpoint checksum mismatch (corrupted file)");
  io::ByteReader reader(payload);
  if (!DecodePayload(&reader, checkpoint) || !reader.AtEnd()) {
    return fail("malformed checkpoint payload");
  }
  if (!expected_architecture.empty() && checkpoint->architecture != expected_architecture) {
    return fail("checkpoint is for architecture " +
                io::QuotedExcerpt(checkpoint->architecture, 400) + ", not this model's " +
                io::QuotedExcerpt(expected_architecture, 400));
  }
  const size_t n = checkpoint->parameters.size();
  const AdamState& s = checkpoint->state;
  if (s.initialized && (s.first_moment.size() != n || s.second_moment.size() != n)) {
    return fail("checkpoint holds " + std::to_string(n) + " parameters but " +
                std::to_string(s.first_moment.size()) + " / " +
                std::to_string(s.second_moment.size()) + " moments");
  }
  return true;
}

}  // namespace ssli::solver
