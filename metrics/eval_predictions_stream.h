// predictions.csv (metrics/predictions_csv.h) written scene by scene, so a
// run over many scenes never holds the whole file in memory: rows are
// formatted (and checked) by FormatPredictionsCsv, one scene's tracks at a
// time, and appended to "<path>.tmp.<pid>", which Finish() renames over
// `path` (io/atomic_file.h); an unfinished stream removes its temporary
// file and leaves `path` untouched.
//
//   ssli::metrics::PredictionsCsvStream stream;
//   if (!stream.Open("out/predictions.csv", &error)) ...
//   std::string rows;   // reused: its capacity stays
//   rows.clear();
//   if (!ssli::metrics::AppendPredictionRows(scene_tracks, &rows, &error) ||   // any thread
//       !stream.Append(rows, &error)) ...
//   if (!stream.Finish(&error)) ...
//
// Reading the result with ReadPredictionsCsv gives back every double
// exactly. A (scene, track) pair must not be appended twice (the reader
// rejects such a file); AppendPredictionRows checks it within one call only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "metrics/predictions_csv.h"

namespace ssli::metrics {

// Appends the rows of `tracks` (no header line) to *rows; false with
// "<scene>/<track>: <problem>" as FormatPredictionsCsv (*rows then holds
// the rows of the tracks before the bad one). Formats track by track, so
// that no allocation grows with the scene (a fresh large block costs a page
// fault per 4 KiB on this kind of VM, more than the formatting itself) and
// a *rows reused across scenes keeps its capacity.
bool AppendPredictionRows(const std::vector<TrackPrediction>& tracks, std::string* rows,
                          std::string* error);

class PredictionsCsvStream {
 public:
  // Bytes appended between two starts of the file's writeback.
  static constexpr int64_t kWritebackBytes = int64_t{64} << 20;

  // Every `writeback_bytes` appended, the kernel is asked to start writing
  // them to disk (sync_file_range, asynchronous), so that Finish's fsync
  // waits for the last few only instead of the whole file (an evaluation's
  // predictions.csv is gigabytes; docs/kernels.md, "predictions.csv's
  // writeback").
  explicit PredictionsCsvStream(int64_t writeback_bytes = kWritebackBytes)
      : writeback_bytes_(writeback_bytes) {}
  PredictionsCsvStream(const PredictionsCsvStream&) = delete;
  PredictionsCsvStream& operator=(const PredictionsCsvStream&) = delete;
  ~PredictionsCsvStream();  // an unfinished file is removed

  // Creates the temporary file and writes the header; false with
  // "<path>: <reason>".
  bool Open(const std::string& path, std::string* error);
  // Appends rows made by AppendPredictionRows.
  bool Append(const std::string& rows, std::string* error);
  // fsync, close and rename over the path.
  bool Finish(std::string* error);
  bool is_open() const { return fd_ >= 0; }

 private:
  void Abandon();
  std::string path_, tmp_path_;
  int fd_ = -1;
  int64_t writeback_bytes_;
  int64_t written_ = 0;          // bytes appended
  int64_t writeback_start_ = 0;  // first byte whose writeback was not started
};

}  // namespace ssli::metrics
