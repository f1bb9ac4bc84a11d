#include "metrics/eval_predictions_stream.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unordered_set>

#include <glog/logging.h>

#include "io/atomic_file.h"
#include "io/output_files.h"

namespace ssli::metrics {

bool AppendPredictionRows(const std::vector<TrackPrediction>& tracks, std::string* rows,
                          std::string* error) {
  CHECK(rows != nullptr);
  std::unordered_set<std::string> seen;
  std::vector<TrackPrediction> one(1);
  std::string text;
  for (const TrackPrediction& t : tracks) {
    // FormatPredictionsCsv checks one call's tracks for duplicates only.
    if (!seen.insert(t.scene + "\n" + t.track).second) {
      if (error) *error = t.scene + "/" + t.track + ": given twice";
      return false;
    }
    one[0] = t;
    if (!FormatPredictionsCsv(one, &text, error)) return false;
    // FormatPredictionsCsv starts with the header line; append only the rows.
    const size_t header_end = text.find('\n');
    CHECK_NE(header_end, std::string::npos);
    rows->append(text, header_end + 1, std::string::npos);
  }
  return true;
}

PredictionsCsvStream::~PredictionsCsvStream() { Abandon(); }

void PredictionsCsvStream::Abandon() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  std::remove(tmp_path_.c_str());
}

bool PredictionsCsvStream::Open(const std::string& path, std::string* error) {
  CHECK(fd_ < 0) << "PredictionsCsvStream opened twice";
  path_ = path;
  io::RemoveStaleTemporaryFiles(path);
  tmp_path_ = io::TemporaryPathFor(path);
  fd_ = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd_ < 0) {
    if (error) *error = path + ": cannot create temporary file: " + std::strerror(errno);
    return false;
  }
  // The header, as FormatPredictionsCsv writes it for no tracks.
  std::string header;
  CHECK(FormatPredictionsCsv({}, &header, nullptr));
  return Append(header, error);
}

bool PredictionsCsvStream::Append(const std::string& rows, std::string* error) {
  CHECK(fd_ >= 0) << "PredictionsCsvStream not open";
  const char* p = rows.data();
  size_t left = rows.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (error) *error = path_ + ": write failed: " + std::strerror(errno);
      Abandon();
      return false;
    }
    p += n;
    left -= static_cast<size_t>(n);
    written_ += n;
  }
  if (written_ - writeback_start_ >= writeback_bytes_) {
    // Only a hint: a failure here leaves the bytes to Finish's fsync.
    ::sync_file_range(fd_, writeback_start_, written_ - writeback_start_, SYNC_FILE_RANGE_WRITE);
    writeback_start_ = written_;
  }
  return true;
}

bool PredictionsCsvStream::Finish(std::string* error) {
  CHECK(fd_ >= 0) << "PredictionsCsvStream not open";
  if (::fsync(fd_) != 0) {
    if (error) *error = path_ + ": cannot flush: " + std::strerror(errno);
    Abandon();
    return false;
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    if (error) *error = path_ + ": cannot close: " + std::strerror(errno);
    std::remove(tmp_path_.c_str());
    return false;
  }
  std::string problem;
  if (!io::CommitTemporaryFile(tmp_path_, path_, &problem)) {
    if (error) *error = problem;
    return false;
  }
  return true;
}

}  // namespace ssli::metrics
