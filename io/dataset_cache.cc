#include "io/dataset_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

#include <glog/logging.h>

#include "io/atomic_file.h"
#include "io/byte_stream.h"
#include "io/cache_horizon.h"
#include "io/output_files.h"

namespace ssli::io {
namespace {

constexpr char kHeaderMagic[8] = {'S', 'S', 'L', 'I', 'C', 'A', 'C', 'H'};
constexpr char kFooterMagic[8] = {'S', 'S', 'L', 'I', 'E', 'N', 'D', '1'};
constexpr uint32_t kRecordMagic = 0x43455253;  // "SREC"
constexpr size_t kRecordHeaderSize = 4 + 4 + 8;
constexpr size_t kFooterTail = 8 + 4 + 8;  // n, crc, magic

void EncodeGraph(const LaneGraph& g, ByteWriter* w) {
  w->PutMatrix(g.ctrs);
  w->PutMatrix(g.feats);
  w->PutMatrix(g.turn);
  w->PutMatrix(g.control);
  w->PutMatrix(g.intersect);
  w->PutU64(g.lane_id.size());
  w->PutBytes(g.lane_id.data(), g.lane_id.size() * sizeof(int64_t));
  for (const auto& e : g.pre) w->PutEdges(e);
  for (const auto& e : g.suc) w->PutEdges(e);
  w->PutEdges(g.left);
  w->PutEdges(g.right);
}

bool DecodeGraph(ByteReader* r, LaneGraph* g) {
  if (!r->GetMatrix(&g->ctrs) || !r->GetMatrix(&g->feats) || !r->GetMatrix(&g->turn) ||
      !r->GetMatrix(&g->control) || !r->GetMatrix(&g->intersect))
    return false;
  uint64_t n;
  if (!r->GetU64(&n) || n > r->remaining() / sizeof(int64_t)) return false;
  g->lane_id.resize(n);
  if (!r->GetBytes(g->lane_id.data(), n * sizeof(int64_t))) return false;
  for (auto& e : g->pre)
    if (!r->GetEdges(&e)) return false;
  for (auto& e : g->suc)
    if (!r->GetEdges(&e)) return false;
  return r->GetEdges(&g->left) && r->GetEdges(&g->right);
}

bool PRead(int fd, uint64_t offset, size_t n, void* out) {
  char* p = static_cast<char*>(out);
  while (n > 0) {
    ssize_t got = ::pread(fd, p, n, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got, n -= static_cast<size_t>(got), offset += static_cast<uint64_t>(got);
  }
  return true;
}

}  // namespace

uint32_t Crc32(std::string_view bytes, uint32_t seed) {
  return static_cast<uint32_t>(
      ::crc32_z(seed, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

void EncodeCachedScene(const CachedScene& scene, std::string* bytes) {
  const SceneTensors& t = scene.tensors;
  ByteWriter w;
  w.PutString(t.name);
  w.PutString(t.city);
  w.PutF64(t.frame.origin.x());
  w.PutF64(t.frame.origin.y());
  w.PutF64(t.frame.heading);
  w.PutU64(t.track_id.size());
  for (size_t i = 0; i < t.track_id.size(); ++i) {
    w.PutString(t.track_id[i]);
    w.PutU8(static_cast<uint8_t>(t.agent_class[i]));
    w.PutU8(static_cast<uint8_t>(t.object_type[i]));
  }
  w.PutMatrix(t.past);
  w.PutMatrix(t.ctrs);
  w.PutMatrix(t.future);
  w.PutMatrix(t.future_valid);
  EncodeGraph(t.graph, &w);
  w.PutU64(scene.sections.size());
  for (const auto& [tag, data] : scene.sections) {
    w.PutU32(tag);
    w.PutString(data);
  }
  *bytes = std::move(w.mutable_bytes());
}

bool DecodeCachedScene(std::string_view bytes, CachedScene* scene, std::string* error) {
  *scene = CachedScene();
  SceneTensors& t = scene->tensors;
  ByteReader r(bytes);
  auto fail = [&](const char* what) {
    *error = std::string("cached scene: ") + what;
    return false;
  };
  double ox, oy, heading;
  uint64_t n;
  if (!r.GetString(&t.name) || !r.GetString(&t.city) || !r.GetF64(&ox) || !r.GetF64(&oy) ||
      !r.GetF64(&heading) || !r.GetU64(&n) || n > r.remaining())
    return fail("truncated header");
  t.frame = TargetFrame::FromOriginAndHeading({ox, oy}, heading);
  t.track_id.resize(n);
  t.agent_class.resize(n);
  t.object_type.resize(n);
  for (uint64_t i = 0; i < n; ++i) {
    uint8_t cls, type;
    if (!r.GetString(&t.track_id[i]) || !r.GetU8(&cls) || !r.GetU8(&type))
      return fail("truncated actor list");
    if (cls > static_cast<uint8_t>(AgentClass::kPedestrian) ||
        type > static_cast<uint8_t>(ObjectType::kOthers))
      return fail("bad actor class or type");
    t.agent_class[i] = static_cast<AgentClass>(cls);
    t.object_type[i] = static_cast<ObjectType>(type);
  }
  if (!r.GetMatrix(&t.past) || !r.GetMatrix(&t.ctrs) || !r.GetMatrix(&t.future) ||
      !r.GetMatrix(&t.future_valid))
    return fail("truncated actor tensors");
  if (t.ctrs.rows() != static_cast<Eigen::Index>(n) || t.past.rows() != t.ctrs.rows() ||
      t.future.rows() != t.ctrs.rows() || t.future_valid.rows() != t.ctrs.rows())
    return fail("inconsistent actor counts");
  if (!DecodeGraph(&r, &t.graph)) return fail("truncated lane graph");
  uint64_t sections;
  if (!r.GetU64(&sections) || sections > r.remaining()) return fail("truncated sections");
  for (uint64_t i = 0; i < sections; ++i) {
    uint32_t tag;
    std::string data;
    if (!r.GetU32(&tag) || !r.GetString(&data)) return fail("truncated section");
    // The writer puts sections in ascending tag order, each once; anything
    // else would not be the record it claims to be (and would not encode back).
    if (!scene->sections.empty() && tag <= scene->sections.rbegin()->first)
      return fail("section tags repeated or out of order");
    scene->sections.emplace(tag, std::move(data));
  }
  if (!r.AtEnd()) return fail("trailing bytes");
  return true;
}

// ---------------------------------------------------------------- writer

DatasetCacheWriter::~DatasetCacheWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_path_.c_str());
  }
}

bool DatasetCacheWriter::WriteAll(const std::string& bytes, std::string* error) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *error = path_ + ": write failed: " + std::strerror(errno);
      return false;
    }
    p += n, left -= static_cast<size_t>(n);
  }
  position_ += bytes.size();
  return true;
}

bool DatasetCacheWriter::Open(const std::string& path, const std::string& metadata_json,
                              std::string* error) {
  CHECK_LT(fd_, 0) << "DatasetCacheWriter opened twice";
  path_ = path;
  RemoveStaleTemporaryFiles(path);
  tmp_path_ = TemporaryPathFor(path);
  fd_ = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd_ < 0) {
    *error = path + ": cannot create cache: " + std::strerror(errno);
    return false;
  }
  ByteWriter w;
  w.PutBytes(kHeaderMagic, 8);
  w.PutU32(kDatasetCacheVersion);
  w.PutString(metadata_json);
  w.PutU32(Crc32(metadata_json));
  return WriteAll(w.bytes(), error);
}

bool DatasetCacheWriter::Append(const CachedScene& scene, std::string* error) {
  CHECK_GE(fd_, 0) << "Append before Open";
  EncodeCachedScene(scene, &buffer_);
  ByteWriter w;
  w.PutU32(kRecordMagic);
  w.PutU32(Crc32(buffer_));
  w.PutU64(buffer_.size());
  offsets_.push_back(position_);
  return WriteAll(w.bytes(), error) && WriteAll(buffer_, error);
}

bool DatasetCacheWriter::Finish(std::string* error) {
  CHECK_GE(fd_, 0) << "Finish before Open";
  ByteWriter w;
  for (uint64_t off : offsets_) w.PutU64(off);
  w.PutU64(offsets_.size());
  const uint32_t crc = Crc32(w.bytes());
  w.PutU32(crc);
  w.PutBytes(kFooterMagic, 8);
  if (!WriteAll(w.bytes(), error)) return false;
  if (::fsync(fd_) != 0 || ::close(fd_) != 0) {
    fd_ = -1;
    *error = path_ + ": cannot flush cache: " + std::strerror(errno);
    ::unlink(tmp_path_.c_str());
    return false;
  }
  fd_ = -1;
  return CommitTemporaryFile(tmp_path_, path_, error);
}

// ---------------------------------------------------------------- reader

DatasetCacheReader::~DatasetCacheReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool DatasetCacheReader::Open(const std::string& path, std::string* error) {
  path_ = path;
  auto fail = [&](const std::string& what) {
    *error = path + ": " + what;
    return false;
  };
  fd_ = ::open(path.c_str(), O_RDONLY);
  if (fd_ < 0) return fail(std::string("cannot open cache: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) return fail("not a regular file");
  file_size_ = static_cast<uint64_t>(st.st_size);
  char magic[8];
  uint32_t version;
  uint64_t meta_size;
  if (file_size_ < 8 + 4 + 8 + 4 + kFooterTail || !PRead(fd_, 0, 8, magic) ||
      std::memcmp(magic, kHeaderMagic, 8) != 0)
    return fail("not an ssli dataset cache (bad magic)");
  if (!PRead(fd_, 8, 4, &version) || version != kDatasetCacheVersion)
    return fail("cache version " + std::to_string(version) + ", this build reads " +
                std::to_string(kDatasetCacheVersion) + ": rebuild the cache");
  if (!PRead(fd_, 12, 8, &meta_size) || meta_size > file_size_ - 24 - kFooterTail)
    return fail("truncated header");
  metadata_.resize(meta_size);
  uint32_t meta_crc;
  if (!PRead(fd_, 20, meta_size, metadata_.data()) || !PRead(fd_, 20 + meta_size, 4, &meta_crc))
    return fail("truncated header");
  if (Crc32(metadata_) != meta_crc) return fail("corrupted metadata (checksum mismatch)");
  std::string horizon_error;
  if (!MetadataHorizon(metadata_, &horizon_, &horizon_error)) return fail(horizon_error);
  const uint64_t records_begin = 24 + meta_size;

  char tail[kFooterTail];
  if (!PRead(fd_, file_size_ - kFooterTail, kFooterTail, tail) ||
      std::memcmp(tail + 12, kFooterMagic, 8) != 0)
    return fail("truncated or corrupted cache (footer missing)");
  uint64_t n;
  uint32_t crc;
  std::memcpy(&n, tail, 8);
  std::memcpy(&crc, tail + 8, 4);
  if (n > (file_size_ - records_begin - kFooterTail) / 8) return fail("corrupted footer");
  std::string table(n * 8 + 8, '\0');
  const uint64_t table_begin = file_size_ - kFooterTail - n * 8;
  if (!PRead(fd_, table_begin, n * 8, table.data())) return fail("truncated footer");
  std::memcpy(table.data() + n * 8, &n, 8);
  if (Crc32(table) != crc) return fail("corrupted footer (checksum mismatch)");
  offsets_.resize(n);
  // An empty cache has no offsets: memcpy may not be given their null data().
  if (n > 0) std::memcpy(offsets_.data(), table.data(), n * 8);
  uint64_t expect = records_begin;
  for (uint64_t i = 0; i < n; ++i) {
    if (offsets_[i] != expect && offsets_[i] < expect) return fail("corrupted record table");
    expect = offsets_[i] + kRecordHeaderSize;
    if (expect > table_begin) return fail("corrupted record table");
  }
  offsets_.push_back(table_begin);
  return true;
}

bool DatasetCacheReader::ContentDigest(uint32_t* digest, std::string* error) const {
  std::string crcs;
  crcs.reserve(4 * static_cast<size_t>(size()));
  for (int i = 0; i < size(); ++i) {
    char crc[4];
    if (!PRead(fd_, offsets_[i] + 4, 4, crc)) {
      *error = path_ + ": record " + std::to_string(i) + ": truncated";
      return false;
    }
    crcs.append(crc, 4);
  }
  *digest = Crc32(crcs);
  return true;
}

bool DatasetCacheReader::Read(int index, CachedScene* scene, std::string* error) const {
  CHECK(index >= 0 && index + 1 < static_cast<int>(offsets_.size())) << "record " << index;
  const uint64_t begin = offsets_[index], end = offsets_[index + 1];
  auto fail = [&](const std::string& what) {
    *error = path_ + ": record " + std::to_string(index) + ": " + what;
    return false;
  };
  char head[kRecordHeaderSize];
  if (!PRead(fd_, begin, kRecordHeaderSize, head)) return fail("truncated");
  uint32_t magic, crc;
  uint64_t size;
  std::memcpy(&magic, head, 4);
  std::memcpy(&crc, head + 4, 4);
  std::memcpy(&size, head + 8, 8);
  if (magic != kRecordMagic || size != end - begin - kRecordHeaderSize)
    return fail("corrupted record header");
  std::string payload(size, '\0');
  if (!PRead(fd_, begin + kRecordHeaderSize, size, payload.data())) return fail("truncated");
  if (Crc32(payload) != crc) return fail("checksum mismatch (corrupted data)");
  std::string decode_error;
  if (!DecodeCachedScene(payload, scene, &decode_error)) return fail(decode_error);
  if (scene->tensors.num_actors() > 0 && scene->tensors.horizon() != horizon_) {
    return fail("scene '" + scene->tensors.name + "' has horizon " +
                scene->tensors.horizon().Name() + ", the cache's is " + horizon_.Name() +
                " (one cache holds one horizon)");
  }
  return true;
}

}  // namespace ssli::io
