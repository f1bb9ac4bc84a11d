#include "io/csv_text.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "io/regular_file.h"

namespace ssli::io {

CsvLineScanner::CsvLineScanner(std::string_view text) : text_(text) {
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (text_.starts_with(kByteOrderMark)) pos_ = kByteOrderMark.size();
}

bool CsvLineScanner::Next(std::string_view* line) {
  while (pos_ < text_.size()) {
    const char* begin = text_.data() + pos_;
    const size_t left = text_.size() - pos_;
    const void* newline = std::memchr(begin, '\n', left);
    const size_t length = newline ? static_cast<const char*>(newline) - begin : left;
    pos_ += newline ? length + 1 : length;
    ++line_number_;
    std::string_view candidate(begin, length);
    if (!candidate.empty() && candidate.back() == '\r') candidate.remove_suffix(1);
    if (!candidate.empty()) {
      *line = candidate;
      return true;
    }
  }
  return false;
}

int SplitCsvFields(std::string_view line, std::string_view* fields, int max_fields) {
  int count = 0;
  const char* p = line.data();
  const char* const end = p + line.size();
  while (true) {
    const void* comma = std::memchr(p, ',', end - p);
    const char* field_end = comma ? static_cast<const char*>(comma) : end;
    if (count < max_fields) fields[count] = std::string_view(p, field_end - p);
    ++count;
    if (!comma) return count;
    p = field_end + 1;
  }
}

NumberStatus ParseFiniteDouble(std::string_view text, double* value) {
  double parsed = 0.0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, parsed);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || ptr != end) return NumberStatus::kNotANumber;
  if (!std::isfinite(parsed)) return NumberStatus::kNotFinite;
  *value = parsed;
  return NumberStatus::kOk;
}

const char* NumberStatusProblem(NumberStatus status) {
  switch (status) {
    case NumberStatus::kOk:
      return "is a number";
    case NumberStatus::kNotANumber:
      return "is not a number";
    case NumberStatus::kNotFinite:
      return "is not finite";
    case NumberStatus::kOutOfRange:
      return "is out of double range";
  }
  return "is not a number";
}

void AppendShortestDouble(double value, std::string* out) {
  char buffer[32];  // the shortest round-trip form of a double has <= 24 chars
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, ptr);
}

bool ReadTextFile(const std::string& path, std::string* contents, std::string* error) {
  return ReadRegularFile(path, kMaxInputFileBytes, contents, error) == FileReadStatus::kOk;
}

}  // namespace ssli::io
