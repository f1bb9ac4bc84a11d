#include "io/progress.h"

#include <unistd.h>

#include <cstdio>

namespace ssli::io {

ProgressLine::ProgressLine(std::string label, long long total, std::string unit, bool enabled,
                           double interval_seconds)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled),
      interval_(interval_seconds),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

double ProgressLine::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::Update(long long done, const std::string& tail) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_draw_).count() < interval_) return;
  last_draw_ = now;
  Draw(done, tail, false);
}

void ProgressLine::Finish(long long done, const std::string& tail) {
  if (enabled_) Draw(done, tail, true);
}

void ProgressLine::Draw(long long done, const std::string& tail, bool final_line) {
  const double elapsed = ElapsedSeconds();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  char eta[32] = "--";
  if (rate > 0 && total_ > done) std::snprintf(eta, sizeof eta, "%.0fs", (total_ - done) / rate);
  // \r redraws in place on a terminal; in a log every update is a line.
  const bool tty = ::isatty(STDERR_FILENO);
  std::fprintf(stderr, "%s%s %lld/%lld %s  %.1f %s/s  elapsed %.1fs  ETA %s%s%s%s",
               tty ? "\r\033[K" : "", label_.c_str(), done, total_, unit_.c_str(), rate,
               unit_.c_str(), elapsed, final_line ? "0s" : eta, tail.empty() ? "" : "  ",
               tail.c_str(), (final_line || !tty) ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace ssli::io
