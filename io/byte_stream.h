// Little-endian binary encoding for the dataset cache and checkpoints.
// ByteWriter appends to a string; ByteReader reads with bounds checks and
// turns truncation into a `false` return, never into garbage.
//
//   ssli::io::ByteWriter w;  w.PutU32(7);  w.PutString("x");
//   ssli::io::ByteReader r(w.bytes());  uint32_t v;  std::string s;
//   if (!r.GetU32(&v) || !r.GetString(&s)) error("truncated");
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/scene_tensors.h"

namespace ssli::io {

class ByteWriter {
 public:
  void PutBytes(const void* data, size_t n) {
    if (n > 0) bytes_.append(static_cast<const char*>(data), n);
  }
  template <typename T>
  void PutPod(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    PutBytes(&value, sizeof(T));
  }
  void PutU8(uint8_t v) { PutPod(v); }
  void PutU32(uint32_t v) { PutPod(v); }
  void PutU64(uint64_t v) { PutPod(v); }
  void PutF64(double v) { PutPod(v); }
  void PutString(std::string_view s) {
    PutU64(s.size());
    PutBytes(s.data(), s.size());
  }
  void PutMatrix(const MatrixXfR& m);  // rows, cols, row-major floats
  void PutInts(const std::vector<int32_t>& v);
  void PutEdges(const EdgeList& e) { PutInts(e.u), PutInts(e.v); }

  const std::string& bytes() const { return bytes_; }
  std::string& mutable_bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  // `out` may be null when n == 0 (an empty vector's data()).
  bool GetBytes(void* out, size_t n) {
    if (n > bytes_.size() - pos_) return false;
    if (n == 0) return true;  // memcpy's arguments must be non-null even for 0 bytes
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  template <typename T>
  bool GetPod(T* value) {
    static_assert(std::is_trivially_copyable_v<T>);
    return GetBytes(value, sizeof(T));
  }
  bool GetU8(uint8_t* v) { return GetPod(v); }
  bool GetU32(uint32_t* v) { return GetPod(v); }
  bool GetU64(uint64_t* v) { return GetPod(v); }
  bool GetF64(double* v) { return GetPod(v); }
  bool GetString(std::string* s);
  bool GetMatrix(MatrixXfR* m);
  bool GetInts(std::vector<int32_t>* v);
  bool GetEdges(EdgeList* e) {
    return GetInts(&e->u) && GetInts(&e->v) && e->u.size() == e->v.size();
  }

  size_t remaining() const { return bytes_.size() - pos_; }
  bool AtEnd() const { return pos_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

}  // namespace ssli::io
