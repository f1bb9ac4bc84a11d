// A one-line progress display for long jobs: done/total, rate, ETA, and a
// caller-supplied tail (e.g. a loss). Redraws at most every `interval`
// seconds; Finish() prints the final line and a newline.
//
//   ssli::io::ProgressLine progress("label", total, "scenes");
//   for (...) progress.Update(done, "skipped 3");
//   progress.Finish(done);
#pragma once

#include <chrono>
#include <string>

namespace ssli::io {

class ProgressLine {
 public:
  ProgressLine(std::string label, long long total, std::string unit, bool enabled = true,
               double interval_seconds = 0.5);
  void Update(long long done, const std::string& tail = "");
  void Finish(long long done, const std::string& tail = "");
  double ElapsedSeconds() const;

 private:
  void Draw(long long done, const std::string& tail, bool final_line);
  std::string label_, unit_;
  long long total_;
  bool enabled_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ssli::io
