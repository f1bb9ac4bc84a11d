#include "io/byte_stream.h"

namespace ssli::io {

void ByteWriter::PutMatrix(const MatrixXfR& m) {
  PutU64(static_cast<uint64_t>(m.rows()));
  PutU64(static_cast<uint64_t>(m.cols()));
  PutBytes(m.data(), sizeof(float) * m.size());
}

void ByteWriter::PutInts(const std::vector<int32_t>& v) {
  PutU64(v.size());
  PutBytes(v.data(), sizeof(int32_t) * v.size());
}

bool ByteReader::GetString(std::string* s) {
  uint64_t n;
  if (!GetU64(&n) || n > remaining()) return false;
  s->resize(n);
  return GetBytes(s->data(), n);
}

bool ByteReader::GetMatrix(MatrixXfR* m) {
  uint64_t rows, cols;
  if (!GetU64(&rows) || !GetU64(&cols)) return false;
  // Eigen::Index is signed: a huge dimension of an empty matrix must not wrap.
  constexpr uint64_t kMaxDimension = uint64_t{1} << 31;
  if (rows > kMaxDimension || cols > kMaxDimension) return false;
  if (cols != 0 && rows > remaining() / sizeof(float) / cols) return false;
  m->resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  return GetBytes(m->data(), sizeof(float) * rows * cols);
}

bool ByteReader::GetInts(std::vector<int32_t>* v) {
  uint64_t n;
  if (!GetU64(&n) || n > remaining() / sizeof(int32_t)) return false;
  v->resize(n);
  return GetBytes(v->data(), sizeof(int32_t) * n);
}

}  // namespace ssli::io
